// bench_plant.cpp - throughput of the reference liquid plant: container-ticks
// per second (one container advanced by one 1 kHz interval) for N = 5 modes,
// on a smooth 10 s tray motion (figure-eight translation, rotation about the
// vertical and a tilt). Prints figures; asserts nothing.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "liquid_plant.hpp"

using slosh::sim::LiquidPlant;
using slosh::sim::PlantConfig;
using slosh::sim::PlantStatus;
using slosh::sim::TrayKinematics;

namespace {

// Tray pose R = Rz(theta) Ry(psi) with analytic rates; p a figure eight.
TrayKinematics tray_at(double t)
{
    const double a = 0.3, W = 2 * M_PI / 5.0;  // one figure eight in 5 s
    TrayKinematics k;
    k.t = t;
    k.p = {a * std::sin(W * t), 0.5 * a * std::sin(2 * W * t), 0.1 * std::sin(W * t)};
    k.v = {a * W * std::cos(W * t), a * W * std::cos(2 * W * t), 0.1 * W * std::cos(W * t)};
    k.a = {-a * W * W * std::sin(W * t), -2 * a * W * W * std::sin(2 * W * t), -0.1 * W * W * std::sin(W * t)};
    const double th = 0.8 * std::sin(W * t), dth = 0.8 * W * std::cos(W * t), ddth = -0.8 * W * W * std::sin(W * t);
    const double ps = 0.3 * std::sin(2 * W * t), dps = 0.6 * W * std::cos(2 * W * t),
                 ddps = -1.2 * W * W * std::sin(2 * W * t);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(ps, Eigen::Vector3d::UnitY()).toRotationMatrix();
    k.R = Rz * Ry;
    const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ(), ey = Rz * Eigen::Vector3d::UnitY();
    k.w = dth * ez + dps * ey;
    k.dw = ddth * ez + ddps * ey + (dth * ez).cross(dps * ey);
    return k;
}

void run(slosh_model_kind model, const char *name, size_t n_containers, double rtol)
{
    PlantConfig cfg;
    cfg.model = model;
    cfg.modes = 5;
    cfg.rtol = rtol;
    cfg.container_offsets.clear();
    for (size_t i = 0; i < n_containers; ++i)
        cfg.container_offsets.push_back({0.1 * static_cast<double>(i), 0.05, 0});
    const int ticks = 10000;
    std::vector<TrayKinematics> path(ticks + 1);
    for (int i = 0; i <= ticks; ++i) path[i] = tray_at(1e-3 * i);
    double best = 1e300;
    unsigned long steps = 0, rejected = 0;
    double peak = 0;
    for (int rep = 0; rep < 5; ++rep) {
        LiquidPlant plant(cfg);
        plant.reset(path[0]);
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 1; i <= ticks; ++i)
            if (plant.advance(path[i]) != PlantStatus::Ok) {
                std::printf("%s: advance failed at tick %d\n", name, i);
                return;
            }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::min(best, s);
        steps = rejected = 0;
        for (size_t c = 0; c < plant.containers(); ++c) {
            steps += plant.container(c).steps;
            rejected += plant.container(c).rejected;
            peak = std::max(peak, plant.container(c).peak);
        }
    }
    const double ct = static_cast<double>(ticks) * static_cast<double>(n_containers);
    std::printf("%-5s N=5 containers=%zu rtol=%.0e: %.1f ms for 10 s, %.3g container-ticks/s (%.2f us each), "
                "%.2f steps and %.3f rejected per tick, peak %.2f mm\n",
                name, n_containers, rtol, best * 1e3, ct / best, best / ct * 1e6, steps / ct, rejected / ct,
                peak * 1e3);
}

}  // namespace

int main()
{
    std::printf("liquid plant throughput (best of 5, 10 s tray motion at 1 kHz)\n");
    run(SLOSH_MODEL_PMSD, "PMSD", 1, 1e-10);
    run(SLOSH_MODEL_PMSD, "PMSD", 4, 1e-10);
    run(SLOSH_MODEL_PMD, "PMD", 1, 1e-10);
    run(SLOSH_MODEL_PEN, "PEN", 1, 1e-10);
    run(SLOSH_MODEL_PMSD, "PMSD", 1, 1e-8);
    return 0;
}
