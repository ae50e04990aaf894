// arm_sim.hpp - the simulated Smart-Six carrying the tray: commanded tray
// poses in, actual tray motion out, one call per controller tick.
//
// Each tick: the commanded tray pose (the tool frame, in the controller's
// workspace frame) is mapped to the robot base, solved by the closed-form IK
// on the branch nearest the previous command (joints 4 and 6 continuous),
// passed through the joint servo (delay, finite bandwidth, saturations), and
// the actual joints are mapped back by forward kinematics with velocities and
// accelerations. Everything reported is in the workspace frame.
//
// Nothing is clipped silently. An unreachable (or invalid-IK) pose holds the
// previous joint command and is recorded; a commanded joint speed above the
// published limit (the difference of consecutive joint commands over dt) is
// recorded and the servo then saturates, which its flags show.
//
// Defaults: tray mounted 0.10 m below the flange face, its z axis up when the
// flange points down (flange_to_tray = Rx(pi), p = (0, 0, 0.10)); workspace
// origin at (0.925, 0, 0.70) m in the base frame with the base orientation
// (tray level there: q = [0, 12.5, 10.3, 0, 67.2, 0] deg). Around it a
// 0.5 x 0.5 x 0.3 m box (x, y, z centred) is reachable with the tray level at
// any rotation about the vertical (joint 6: +-7.5 turns), and a
// 0.4 x 0.4 x 0.3 m box with tilts of 30 degrees in any direction, on the home
// branch, within every joint limit and at least 17 degrees from the wrist
// singularity (tests/sim/test_arm_sim.cpp checks both). The Smart-Six's
// elbow folds only 50 degrees past the right angle (joint 3 <= 50 deg), which
// bounds the box on the near side; the outer reach bounds it on the far side.
// Paths longer than ~0.5 m (the paper's Sg runs 1 m in x) need another
// origin or the long axis along the base y axis.
#pragma once

#include <string>

#include "joint_servo.hpp"
#include "smart_six.hpp"

namespace slosh::sim {

struct ArmSimConfig {
    robot::Pose workspace_origin;  // workspace frame -> robot base
    robot::Pose tray_mount;        // flange -> tray (the tool frame)
    ServoConfig servo;
    static ArmSimConfig defaults();
};

struct ArmTick {
    long tick = 0;
    double t = 0;                    // time at the end of the tick, s
    Joints q_cmd{};                  // joint command sent to the servo
    robot::IkStatus ik_status = robot::IkStatus::ok;
    std::array<bool, 6> cmd_speed_over{};  // commanded joint speed above the limit
    JointState actual;               // servo state at the end of the tick
    robot::ToolMotion tray;          // actual tray motion (workspace frame)
    double position_error = 0;       // |p_cmd - p_actual|, m
    double orientation_error = 0;    // rotation angle of R_cmd^T R_actual, rad
    double wrist_sin = 0;            // IK conditioning of the command (see IkResult)
};

// First tick (0-based) of each event, -1 if none; joint numbers 1-based.
struct ArmEvents {
    long first_unreachable = -1;
    long first_singular = -1;
    long first_joint_limit = -1;  // IK solution beyond a position limit
    int joint_limit_joint = 0;
    double joint_limit_excess = 0;
    long first_speed_over = -1;   // commanded joint speed above the limit
    int speed_over_joint = 0;
    double speed_over_value = 0;  // the commanded speed, rad/s
    long first_servo_saturation = -1;
    long unreachable_ticks = 0, speed_over_ticks = 0;
    std::string first_detail;     // IK detail of the first IK event
    double max_position_error = 0, max_orientation_error = 0;
};

class ArmSim {
public:
    // Starts at rest at the IK solution of `start` (tray pose in the
    // workspace frame) nearest `seed`. Throws robot::RobotInputError if the
    // configuration or the start pose is bad or the start is not reachable
    // within the joint limits.
    ArmSim(const robot::SmartSix &arm, const ArmSimConfig &cfg, const robot::Pose &start,
           const Joints &seed = robot::SmartSix::home());

    // One tick with the commanded tray pose (workspace frame). A non-finite
    // or non-orthonormal pose throws robot::RobotInputError and changes nothing.
    const ArmTick &step(const robot::Pose &tray_cmd);

    const ArmTick &last() const { return tick_; }
    const ArmEvents &events() const { return ev_; }
    const robot::SmartSix &arm() const { return arm_; }
    // Actual tray motion of given joints (workspace frame).
    robot::ToolMotion tray_motion(const Joints &q, const Joints &qd, const Joints &qdd) const;

private:
    robot::SmartSix arm_;
    ArmSimConfig cfg_;
    JointServo servo_;
    Joints q_cmd_prev_;
    ArmTick tick_;
    ArmEvents ev_;
    long k_ = 0;
};

}  // namespace slosh::sim
