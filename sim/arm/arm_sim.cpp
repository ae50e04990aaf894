// arm_sim.cpp - IK per tick, joint servo, FK of the actual joints (see header).
#include "arm_sim.hpp"

#include <cmath>

namespace slosh::sim {

using robot::IkResult;
using robot::IkStatus;
using robot::Pose;
using robot::RobotInputError;
using robot::SmartSix;
using robot::ToolMotion;

namespace {

constexpr double kPi = 3.14159265358979323846;

SmartSix with_tool(SmartSix arm, const Pose &mount)
{
    arm.set_tool(mount);
    return arm;
}

Joints start_joints(const SmartSix &arm, const ArmSimConfig &cfg, const Pose &start, const Joints &seed)
{
    std::string why = robot::pose_problem(cfg.workspace_origin);
    if (!why.empty()) throw RobotInputError("workspace origin: " + why);
    why = robot::pose_problem(start);
    if (!why.empty()) throw RobotInputError("start pose: " + why);
    const IkResult r = arm.inverse(robot::compose(cfg.workspace_origin, start), seed);
    if (r.status != IkStatus::ok && r.status != IkStatus::singular)
        throw RobotInputError(std::string("start pose: ") + robot::ik_status_name(r.status) + ": " + r.detail);
    return r.q;
}

}  // namespace

ArmSimConfig ArmSimConfig::defaults()
{
    ArmSimConfig c;
    c.workspace_origin.p = Eigen::Vector3d(0.925, 0.0, 0.70);
    c.tray_mount.R = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    c.tray_mount.p = Eigen::Vector3d(0, 0, 0.10);
    c.servo = ServoConfig::defaults(SmartSix::standard().limits());
    return c;
}

ArmSim::ArmSim(const SmartSix &arm, const ArmSimConfig &cfg, const Pose &start, const Joints &seed)
    : arm_(with_tool(arm, cfg.tray_mount)),
      cfg_(cfg),
      servo_(cfg.servo, arm.limits(), start_joints(arm_, cfg, start, seed)),
      q_cmd_prev_(servo_.state().q)
{
    tick_.q_cmd = q_cmd_prev_;
    tick_.actual = servo_.state();
    tick_.tray = tray_motion(tick_.actual.q, tick_.actual.qd, tick_.actual.qdd);
}

ToolMotion ArmSim::tray_motion(const Joints &q, const Joints &qd, const Joints &qdd) const
{
    const ToolMotion b = arm_.forward_motion(q, qd, qdd);
    const Eigen::Matrix3d Rt = cfg_.workspace_origin.R.transpose();
    ToolMotion m;
    m.pose = robot::compose(robot::inverse(cfg_.workspace_origin), b.pose);
    m.v = Rt * b.v;
    m.a = Rt * b.a;
    m.w = Rt * b.w;
    m.dw = Rt * b.dw;
    return m;
}

const ArmTick &ArmSim::step(const Pose &tray_cmd)
{
    const std::string why = robot::pose_problem(tray_cmd);
    if (!why.empty()) throw RobotInputError("tray pose command at tick " + std::to_string(k_) + ": " + why);
    const Pose target = robot::compose(cfg_.workspace_origin, tray_cmd);
    const IkResult r = arm_.inverse(target, q_cmd_prev_);

    ArmTick t;
    t.tick = k_;
    t.t = static_cast<double>(k_ + 1) * cfg_.servo.dt;
    t.ik_status = r.status;
    t.wrist_sin = r.wrist_sin;
    const bool solved = r.status == IkStatus::ok || r.status == IkStatus::singular || r.status == IkStatus::joint_limit;
    t.q_cmd = solved ? r.q : q_cmd_prev_;
    if (r.status != IkStatus::ok && ev_.first_detail.empty()) ev_.first_detail = r.detail;
    if (r.status == IkStatus::unreachable || r.status == IkStatus::invalid_input) {
        ++ev_.unreachable_ticks;
        if (ev_.first_unreachable < 0) ev_.first_unreachable = k_;
    }
    if (r.status == IkStatus::singular && ev_.first_singular < 0) ev_.first_singular = k_;
    if (r.status == IkStatus::joint_limit && ev_.first_joint_limit < 0) {
        ev_.first_joint_limit = k_;
        ev_.joint_limit_joint = r.limit_joint + 1;
        ev_.joint_limit_excess = r.limit_excess;
    }
    bool over = false;
    for (int i = 0; i < 6; ++i) {
        const double speed = (t.q_cmd[i] - q_cmd_prev_[i]) / cfg_.servo.dt;
        t.cmd_speed_over[i] = std::fabs(speed) > arm_.limits()[i].vmax;
        if (t.cmd_speed_over[i] && !over && ev_.first_speed_over < 0) {
            ev_.first_speed_over = k_;
            ev_.speed_over_joint = i + 1;
            ev_.speed_over_value = speed;
        }
        over = over || t.cmd_speed_over[i];
    }
    if (over) ++ev_.speed_over_ticks;

    t.actual = servo_.step(t.q_cmd);
    if (t.actual.any_flag() && ev_.first_servo_saturation < 0) ev_.first_servo_saturation = k_;
    t.tray = tray_motion(t.actual.q, t.actual.qd, t.actual.qdd);
    t.position_error = robot::position_error(tray_cmd, t.tray.pose);
    t.orientation_error = robot::orientation_error(tray_cmd, t.tray.pose);
    ev_.max_position_error = std::max(ev_.max_position_error, t.position_error);
    ev_.max_orientation_error = std::max(ev_.max_orientation_error, t.orientation_error);

    q_cmd_prev_ = t.q_cmd;
    tick_ = t;
    ++k_;
    return tick_;
}

}  // namespace slosh::sim
