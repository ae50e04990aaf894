// scene_state.cpp - scene checks and DH frames (see header).
#include "scene_state.hpp"

#include <cmath>

namespace slosh::sim {

std::string scene_problem(const SceneState &s)
{
    if (!std::isfinite(s.t)) return "time is not finite";
    for (double q : s.q)
        if (!std::isfinite(q)) return "a joint is not finite";
    std::string why = robot::pose_problem(s.tray);
    if (!why.empty()) return "tray pose: " + why;
    for (double v : s.tray_size)
        if (!(std::isfinite(v) && v > 0 && v < 10)) return "tray size must be in (0, 10) m";
    if (s.containers.size() > 64) return "more than 64 containers";
    for (size_t i = 0; i < s.containers.size(); ++i) {
        const ContainerView &c = s.containers[i];
        const std::string at = "container " + std::to_string(i + 1) + ": ";
        why = robot::pose_problem(c.pose);
        if (!why.empty()) return at + "pose: " + why;
        why = surface_problem(c.surface);
        if (!why.empty()) return at + why;
        if (!(std::isfinite(c.wall_height) && c.wall_height > 0 && c.wall_height < 10)) return at + "wall height must be in (0, 10) m";
        if (!(std::isfinite(c.wall_thickness) && c.wall_thickness > 0 && c.wall_thickness < c.surface.radius))
            return at + "wall thickness must be in (0, R)";
    }
    return {};
}

std::array<robot::Pose, 7> dh_frames(const robot::SmartSix &arm, const std::array<double, 6> &q)
{
    std::array<robot::Pose, 7> T;
    for (int i = 0; i < 6; ++i) {
        const robot::DhLink &l = arm.dh()[static_cast<size_t>(i)];
        const double th = q[static_cast<size_t>(i)] + l.offset;
        const double ct = std::cos(th), st = std::sin(th), ca = std::cos(l.alpha), sa = std::sin(l.alpha);
        robot::Pose A;
        A.R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
        A.p << l.a * ct, l.a * st, l.d;
        T[static_cast<size_t>(i) + 1] = robot::compose(T[static_cast<size_t>(i)], A);
    }
    return T;
}

}  // namespace slosh::sim
