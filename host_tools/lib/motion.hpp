// motion.hpp - container motion samples as the host tools handle them.
//
// The motion is always the trajectory of the container base centre (world
// frame, z up, SI units) plus the container orientation, one of:
//   Scara: rotation theta about the container axis (vertical), R = Rz(theta)
//   Tilt:  rotation psi about a horizontal y axis,           R = Ry(psi)
//   Pose:  any orientation as a unit quaternion (w, x, y, z) with body-frame
//          angular velocity and acceleration (general 6-DOF).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "slosh/slosh_excitation.h"

namespace slosh {

using Vec3 = std::array<double, 3>;

enum class RotationKind { Scara, Tilt, Pose };

const char *rotation_kind_name(RotationKind k);

struct MotionSample {
    double t = 0;
    Vec3 pos{}, vel{}, acc{};
    // Scara / Tilt: the angle and its derivatives.
    double angle = 0, rate = 0, accel = 0;
    // Pose: orientation and body-frame rates.
    std::array<double, 4> quat{1, 0, 0, 0};
    Vec3 w{}, dw{};
};

struct Motion {
    RotationKind kind = RotationKind::Scara;
    std::vector<MotionSample> samples;
    double duration() const { return samples.empty() ? 0.0 : samples.back().t - samples.front().t; }
};

// Excitation of one sample; returns the firmware status.
slosh_status motion_excitation(RotationKind kind, const MotionSample &s, double g, slosh_excitation *e);

// The same sample held at rest (velocities and accelerations zero).
MotionSample rest_of(const MotionSample &s);

}  // namespace slosh
