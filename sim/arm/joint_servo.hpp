// joint_servo.hpp - joint-space servo dynamics of a six-axis arm at a fixed
// tick (default 1 kHz), one independent loop per axis.
//
// Per axis, the command c_k given at tick k passes a transport delay of D
// ticks and becomes a piecewise-linear reference: over tick k (t_k -> t_k+dt)
// r(t) ramps from c_{k-D-1} to c_{k-D}, so with D = 0 the command of tick k is
// the reference position at the end of that tick. The axis follows
//   qdd = wn^2 (r - q) + 2 zeta wn (kff rdot - qd),
// a second-order position loop with velocity feed-forward kff (1: no lag on
// ramps; 0: the plain low-pass wn^2 / (s^2 + 2 zeta wn s + wn^2)).
//
// Discretisation: while no limit engages, each tick is stepped EXACTLY: with
// rdot constant over the tick the error e = r - q obeys the homogeneous
// equation about its constant particular value, and is advanced by the
// matrix exponential of the 2x2 loop matrix (computed once, by scaling and
// squaring of its Taylor series). When the exact step would exceed the
// speed limit, the acceleration limit (checked at both ends of the tick) or a
// position limit, the tick is integrated instead in `substeps` sub-steps with
// the acceleration clamped to +-amax, the speed clamped to +-vmax (exact
// kinematics for constant acceleration within a sub-step) and the position
// stopped at its limit; the flags say which limit engaged. Nothing is
// silently clipped: every clamp sets a flag.
//
// The reported acceleration is the tick's mean, (qd_{k+1} - qd_k) / dt. The
// instantaneous one carries a sawtooth at the tick rate: at each knot of the
// piecewise-linear reference the feed-forward velocity steps by dt rddot, so
// qdd steps by 2 zeta wn kff dt rddot (13 % of rddot at 10 Hz, 1 kHz), far
// above every sloshing mode; its tick mean is what a plant stepped at the
// tick rate needs.
//
// Defaults and why: wn = 2 pi 10 rad/s, zeta = 1 - industrial arms close their
// position loops at 5-15 Hz, below the first structural resonance (10-20 Hz
// for a 6 kg, 1.4 m arm); critical damping gives no overshoot. D = 3 ticks:
// the command path of an industrial controller (interpolator, drive bus)
// adds a few milliseconds. amax = vmax / 0.25 s (the published speed reached
// in a quarter second; the manufacturer does not publish accelerations).
#pragma once

#include <array>
#include <vector>

#include "smart_six.hpp"

namespace slosh::sim {

using robot::Joints;

struct ServoConfig {
    double dt = 1e-3;                 // tick, s
    std::array<double, 6> wn;         // loop natural frequency per axis, rad/s
    std::array<double, 6> zeta;       // damping ratio per axis
    std::array<double, 6> amax;       // acceleration limit per axis, rad/s^2
    double velocity_feedforward = 1;  // kff in [0, 1]
    int delay_ticks = 3;              // transport delay D, ticks (0 ... 1000)
    int substeps = 20;                // sub-steps of a tick with a limit engaged
    // Defaults for the given arm limits (amax = vmax / 0.25 s).
    static ServoConfig defaults(const std::array<robot::JointLimit, 6> &limits);
};

struct AxisFlags {
    bool position_limit = false;          // stopped at a joint position limit
    bool velocity_saturated = false;      // speed clamped at vmax
    bool acceleration_saturated = false;  // acceleration clamped at amax
};

struct JointState {
    // q, qd at the end of the tick; qdd the mean acceleration over the tick,
    // (qd_end - qd_start) / dt (see the header comment).
    Joints q{}, qd{}, qdd{};
    std::array<AxisFlags, 6> flags{};
    bool any_flag() const;
};

class JointServo {
public:
    // At rest at q0, the delay line filled with q0. Throws
    // robot::RobotInputError on a bad configuration or non-finite q0.
    JointServo(const ServoConfig &cfg, const std::array<robot::JointLimit, 6> &limits, const Joints &q0);

    // Advances one tick with command c (throws robot::RobotInputError, state
    // unchanged, on a non-finite command); returns the state at the tick's end.
    const JointState &step(const Joints &c);
    const JointState &state() const { return s_; }
    const ServoConfig &config() const { return cfg_; }

private:
    ServoConfig cfg_;
    std::array<robot::JointLimit, 6> lim_;
    JointState s_;
    std::vector<Joints> hist_;  // ring of the last D + 2 commands
    size_t head_ = 0;           // index of the newest
    std::array<Eigen::Matrix2d, 6> phi_;

    const Joints &past(int k) const;  // the command k ticks ago (0: newest)
    void step_axis(int i, double r0, double slope);
};

}  // namespace slosh::sim
