// scene_state.hpp - one instant of the simulated scene in plain structs: the
// arm's joints, the tray, and each container with its liquid surface. The
// renderer draws it; the renderer node fills it from the simulator's messages.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "free_surface.hpp"
#include "smart_six.hpp"

namespace slosh::sim {

struct ContainerView {
    robot::Pose pose;            // base centre and orientation in the world (robot base) frame
    LiquidSurface surface;       // liquid in the container frame (z up from the base)
    double wall_height = 0.13;   // rim above the base [m]
    double wall_thickness = 0.002;  // [m], the wall's outer radius is R + thickness
};

struct SceneState {
    double t = 0;                   // simulation time [s]
    bool arm = true;                // draw the Smart-Six
    std::array<double, 6> q{};      // its joints [rad]
    robot::Pose tray;               // tray frame in the world frame
    double tray_size[3] = {0.50, 0.30, 0.012};  // tray plate (x, y, thickness) [m], top face at the tray origin
    std::vector<ContainerView> containers;
};

// Empty when the state may be drawn (finite joints, proper rotations, usable
// surfaces and walls), else what is wrong.
std::string scene_problem(const SceneState &s);

// Link frames of a Smart-Six-like arm from its DH table (T[0] = base ...
// T[6] = flange), the chain forward_flange() composes.
std::array<robot::Pose, 7> dh_frames(const robot::SmartSix &arm, const std::array<double, 6> &q);

}  // namespace slosh::sim
