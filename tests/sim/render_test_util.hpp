// render_test_util.hpp - shared pieces of the renderer and virtual-camera
// tests: the paper's container, scenes around one container, and a tray
// motion run through the reference plant directly (no LCM).
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "free_surface.hpp"
#include "liquid_plant.hpp"
#include "scene_state.hpp"
#include "slosh/slosh_params.h"

namespace slosh::sim::test {

inline slosh_container paper_container()
{
    return {SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT, SLOSH_WATER_DENSITY, SLOSH_WATER_KINEMATIC_VISCOSITY, SLOSH_G0};
}

inline slosh_params paper_params(int modes = 5)
{
    const slosh_container c = paper_container();
    slosh_params p{};
    slosh_params_compute(&c, modes, &p);
    return p;
}

// One container at the world origin, no arm.
inline SceneState one_container(const LiquidSurface &s, double wall_height = 0.13)
{
    SceneState st;
    st.arm = false;
    ContainerView v;
    v.surface = s;
    v.wall_height = wall_height;
    st.containers.push_back(v);
    return st;
}

inline LiquidSurface single_mode(double amplitude, double direction, int n = 0, double spin = 0)
{
    const slosh_params p = paper_params();
    LiquidSurface s;
    s.radius = p.container.radius;
    s.fill_height = p.container.fill_height;
    s.gravity = p.container.gravity;
    s.modes = n + 1;
    for (int k = 0; k <= n; ++k) s.mode[static_cast<size_t>(k)].xi = p.mode[k].xi;
    s.mode[static_cast<size_t>(n)].amplitude = amplitude;
    s.mode[static_cast<size_t>(n)].direction = direction;
    s.spin = spin;
    return s;
}

// Cycloidal rise 0 -> 1 over [0, T] with its first two derivatives.
inline void cycloid(double t, double T, double &s, double &ds, double &dds)
{
    if (t <= 0 || t >= T) {
        s = t <= 0 ? 0 : 1;
        ds = dds = 0;
        return;
    }
    const double w = 2 * M_PI / T;
    s = t / T - std::sin(w * t) / (2 * M_PI);
    ds = (1 - std::cos(w * t)) / T;
    dds = w * std::sin(w * t) / T;
}

// Tray motions of the tests: a straight line along x (0.20 m in 0.6 s) and a
// planar move (x 0.25 m in 0.7 s, y 0.20 m in 0.5 s from 0.15 s, a turn of
// 1 rad about z in 0.8 s).
inline TrayKinematics line_motion(double t)
{
    TrayKinematics k;
    k.t = t;
    double s, ds, dds;
    cycloid(t, 0.6, s, ds, dds);
    k.p.x() = 0.20 * s;
    k.v.x() = 0.20 * ds;
    k.a.x() = 0.20 * dds;
    return k;
}

inline TrayKinematics planar_motion(double t)
{
    TrayKinematics k;
    k.t = t;
    double s, ds, dds;
    cycloid(t, 0.7, s, ds, dds);
    k.p.x() = 0.25 * s;
    k.v.x() = 0.25 * ds;
    k.a.x() = 0.25 * dds;
    cycloid(t - 0.15, 0.5, s, ds, dds);
    k.p.y() = 0.20 * s;
    k.v.y() = 0.20 * ds;
    k.a.y() = 0.20 * dds;
    cycloid(t, 0.8, s, ds, dds);
    k.R = Eigen::AngleAxisd(1.0 * s, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    k.w.z() = 1.0 * ds;
    k.dw.z() = 1.0 * dds;
    return k;
}

// The plant's surface of container i now.
inline LiquidSurface plant_surface(const LiquidPlant &plant, size_t i)
{
    const ContainerLiquid &c = plant.container(i);
    std::vector<ModeState4> st(static_cast<size_t>(c.modes));
    for (int n = 0; n < c.modes; ++n) {
        const ModeState &m = c.state[static_cast<size_t>(n)];
        st[static_cast<size_t>(n)] = {m.q0, m.q1, m.dq0, m.dq1};
    }
    return liquid_surface(plant.params(), plant.config().model, plant.formula(), c.modes, c.eta_mode.data(), st.data(),
                          c.excitation.w[2]);
}

// Runs the plant over [0, t_end] at 1 kHz and calls `frame` at every multiple
// of 1/fps (the plant's state at that instant).
inline void run_plant(LiquidPlant &plant, const std::function<TrayKinematics(double)> &motion, double t_end, double fps,
                      const std::function<void(double, const LiquidPlant &)> &frame)
{
    if (plant.reset(motion(0.0)) != PlantStatus::Ok) throw std::runtime_error("plant reset");
    frame(0.0, plant);
    long next = 1;
    const long ticks = std::lround(t_end * 1000);
    for (long k = 1; k <= ticks; ++k) {
        const double t = k * 1e-3;
        if (plant.advance(motion(t)) != PlantStatus::Ok) throw std::runtime_error("plant advance");
        // Frames fall on ticks: frame j at the first tick at or after j / fps.
        if (t + 1e-9 >= next / fps) {
            frame(t, plant);
            ++next;
        }
    }
}

}  // namespace slosh::sim::test
