// The simulated arm (sim/arm/arm_sim.hpp): reach of the default workspace,
// tracking of a paper-size straight line against the commanded path (delayed
// by the servo's transport delay) and the loop's analytic lag bound, the
// event reports, a full turn of the tray about the vertical, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "arm_sim.hpp"

using namespace slosh;
using namespace slosh::sim;
using robot::IkStatus;
using robot::Pose;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d rot(const Eigen::Vector3d &axis, double angle)
{
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Cycloidal rest-to-rest law s(tau), tau in [0, 1], and its derivatives.
struct Law {
    double s, ds, dds, d4s;
};
Law cycloidal(double tau)
{
    tau = std::min(1.0, std::max(0.0, tau));
    const double c = 2 * kPi;
    return {tau - std::sin(c * tau) / c, 1 - std::cos(c * tau), c * std::sin(c * tau),
            -c * c * c * std::sin(c * tau)};
}

}  // namespace

// The default workspace (header claim): every grid point of a centred
// 0.5 x 0.5 x 0.3 m box with the tray level at four rotations about the
// vertical, and of a 0.4 x 0.4 x 0.3 m box tilted by 30 degrees in eight
// directions, solves on the home branch within every joint limit, with
// |sin q5| above 0.3 (17 degrees from the wrist singularity).
TEST(ArmSim, DefaultWorkspaceReachesPaperSizePaths)
{
    const ArmSimConfig cfg = ArmSimConfig::defaults();
    robot::SmartSix arm = robot::SmartSix::standard();
    arm.set_tool(cfg.tray_mount);
    const robot::IkResult home = arm.inverse(robot::compose(cfg.workspace_origin, Pose{}), robot::SmartSix::home());
    ASSERT_EQ(home.status, IkStatus::ok);
    int n = 0;
    for (int tilted = 0; tilted < 2; ++tilted) {
        const double hx = tilted ? 0.2 : 0.25, hz = 0.15;
        for (int ix = -2; ix <= 2; ++ix)
            for (int iy = -2; iy <= 2; ++iy)
                for (int iz = -2; iz <= 2; ++iz)
                    for (int j = 0; j < (tilted ? 8 : 4); ++j) {
                        Pose T;
                        T.p = Eigen::Vector3d(hx * ix / 2, hx * iy / 2, hz * iz / 2);
                        T.R = tilted ? rot({std::cos(j * kPi / 4), std::sin(j * kPi / 4), 0}, kPi / 6)
                                     : rot({0, 0, 1}, j * kPi / 2);
                        const robot::IkResult r = arm.inverse(robot::compose(cfg.workspace_origin, T), home.q);
                        ++n;
                        EXPECT_EQ(r.status, IkStatus::ok) << T.p.transpose() << " " << r.detail;
                        EXPECT_EQ(r.branch.shoulder, home.branch.shoulder);
                        EXPECT_EQ(r.branch.elbow, home.branch.elbow);
                        EXPECT_GT(r.wrist_sin, 0.3);
                    }
    }
    EXPECT_EQ(n, 125 * 12);
}

// A 0.5 m straight line (x from -0.25 to +0.25 m, 1.5 s, cycloidal law, peak
// 0.67 m/s and 1.4 m/s^2) with the tray level. Against the command D ticks
// earlier the actual tray position lags only by the loop's acceleration
// error: with velocity feed-forward, e = r - q obeys e'' + 2 zeta wn e' + wn^2 e
// = r'' - (feed-forward) -> |e| <= max|r''| / wn^2 (1.4 / 3948 = 0.36 mm) for a
// slowly varying r''; the bound used is that plus 10 %. Against the current
// command the error adds the delay, D dt max|v| (2 mm). The actual tray
// acceleration (tick mean) matches the command's at t - (D + 1/2) dt within
// the loop's acceleration error: the law starts and stops with a jerk step J
// (L (2 pi)^2 / T^3), whose transient J t exp(-wn t) peaks at J / (e wn), plus
// max|r''''| / wn^2 from the smooth part; bound: 1.1 times their sum plus
// 1e-3 max|r''|. No event is reported.
TEST(ArmSim, TracksAPaperSizeStraightLine)
{
    const ArmSimConfig cfg = ArmSimConfig::defaults();
    Pose start;
    start.p = Eigen::Vector3d(-0.25, 0, 0);
    ArmSim sim(robot::SmartSix::standard(), cfg, start);
    const double T = 1.5, L = 0.5, dt = cfg.servo.dt;
    const int D = cfg.servo.delay_ticks;
    auto cmd_at = [&](double t) {
        Pose p;
        p.p = start.p + Eigen::Vector3d(L * cycloidal(t / T).s, 0, 0);
        return p;
    };
    const double wn = cfg.servo.wn[0];
    const double amax = L * 2 * kPi / (T * T), a4max = L * std::pow(2 * kPi, 3) / std::pow(T, 4);
    const double lag_bound = 1.1 * amax / (wn * wn);
    double max_lag = 0, max_err = 0, max_acc_err = 0, max_ang = 0;
    const int ticks = static_cast<int>((T + 0.5) / dt);
    for (int k = 0; k < ticks; ++k) {
        const double t_cmd = k * dt;  // the command of tick k is the pose for the end of the tick
        const ArmTick &r = sim.step(cmd_at(t_cmd));
        EXPECT_EQ(r.ik_status, IkStatus::ok);
        const double t_ref = (k - D) * dt;
        max_lag = std::max(max_lag, (r.tray.pose.p - cmd_at(t_ref).p).norm());
        max_err = std::max(max_err, r.position_error);
        max_ang = std::max(max_ang, r.orientation_error);
        const double tm = t_ref - 0.5 * dt;
        const Eigen::Vector3d a_ref(tm > 0 && tm < T ? L * cycloidal(tm / T).dds / (T * T) : 0, 0, 0);
        if (k > D + 1) max_acc_err = std::max(max_acc_err, (r.tray.a - a_ref).norm());
    }
    EXPECT_LT(max_lag, lag_bound);
    EXPECT_LT(max_err, lag_bound + D * dt * 2 * L / T);
    EXPECT_LT(max_ang, 1e-9);  // the line keeps the orientation: only rounding
    const double jerk = L * std::pow(2 * kPi, 2) / std::pow(T, 3);
    EXPECT_LT(max_acc_err, 1.1 * (jerk / (std::exp(1.0) * wn) + a4max / (wn * wn)) + 1e-3 * amax);
    const ArmEvents &ev = sim.events();
    EXPECT_EQ(ev.first_unreachable, -1);
    EXPECT_EQ(ev.first_speed_over, -1);
    EXPECT_EQ(ev.first_joint_limit, -1);
    EXPECT_EQ(ev.first_servo_saturation, -1);
    // At rest at the end: on the target within 1e-9 m.
    EXPECT_LT((sim.last().tray.pose.p - cmd_at(T).p).norm(), 1e-9);
}

// A full turn of the level tray about the vertical in 2 s: joint 6 carries
// it, continuously (one full turn, no wrap), the other wrist joints stay put.
TEST(ArmSim, FullTurnAboutTheVerticalRunsOnJointSix)
{
    const ArmSimConfig cfg = ArmSimConfig::defaults();
    ArmSim sim(robot::SmartSix::standard(), cfg, Pose{});
    const double q6_0 = sim.last().actual.q[5], q4_0 = sim.last().actual.q[3];
    const double T = 2.0;
    for (int k = 0; k < 3000; ++k) {
        Pose p;
        p.R = rot({0, 0, 1}, 2 * kPi * cycloidal(k * 1e-3 / T).s);
        const ArmTick &r = sim.step(p);
        ASSERT_EQ(r.ik_status, IkStatus::ok);
        EXPECT_NEAR(r.q_cmd[3], q4_0, 1e-9);
    }
    EXPECT_NEAR(std::fabs(sim.last().actual.q[5] - q6_0), 2 * kPi, 1e-6);
    EXPECT_LT(sim.last().orientation_error, 1e-6);
    EXPECT_EQ(sim.events().first_speed_over, -1);
}

// A jump of the command (0.2 m in one tick) asks for joint speeds far above
// the limits: the first such tick is reported with the joint, the servo
// saturates and says so; a pose out of reach is reported at its first tick
// with the distance, and the joint command holds.
TEST(ArmSim, ReportsSpeedLimitAndUnreachableTicks)
{
    const ArmSimConfig cfg = ArmSimConfig::defaults();
    ArmSim sim(robot::SmartSix::standard(), cfg, Pose{});
    Pose p;
    for (int k = 0; k < 5; ++k) sim.step(p);
    p.p.y() = 0.2;
    const ArmTick &r = sim.step(p);
    EXPECT_TRUE(r.cmd_speed_over[0]);  // joint 1 swings the arm sideways
    EXPECT_EQ(sim.events().first_speed_over, 5);
    EXPECT_EQ(sim.events().speed_over_joint, 1);
    EXPECT_GT(std::fabs(sim.events().speed_over_value), 2.443);
    for (int k = 0; k < 20; ++k) sim.step(p);
    EXPECT_GE(sim.events().first_servo_saturation, 5 + cfg.servo.delay_ticks);
    EXPECT_EQ(sim.events().speed_over_ticks, 1);

    const Joints held = sim.last().q_cmd;
    p.p.x() = 2.0;  // 1 m further out: beyond the reach
    const ArmTick &u = sim.step(p);
    EXPECT_EQ(u.ik_status, IkStatus::unreachable);
    EXPECT_EQ(u.q_cmd, held);
    EXPECT_EQ(sim.events().first_unreachable, 26);
    EXPECT_NE(sim.events().first_detail.find("beyond the outer reach"), std::string::npos)
        << sim.events().first_detail;
}

// A commanded pose beyond a joint limit (tilted towards 80 degrees: joint 5
// passes 130) is reported at its first tick with the joint number and an
// excess of at most one tick's motion; the servo stops joint 5 at its limit.
TEST(ArmSim, ReportsJointLimit)
{
    const ArmSimConfig cfg = ArmSimConfig::defaults();
    ArmSim sim(robot::SmartSix::standard(), cfg, Pose{});
    for (int k = 0; k < 2000; ++k) {
        Pose p;
        p.R = rot({0, 1, 0}, (80 * kPi / 180) * cycloidal(k * 1e-3 / 2.0).s);
        sim.step(p);
    }
    const ArmEvents &ev = sim.events();
    ASSERT_GE(ev.first_joint_limit, 0);
    EXPECT_EQ(ev.joint_limit_joint, 5);
    EXPECT_GT(ev.joint_limit_excess, 0);
    EXPECT_LT(ev.joint_limit_excess, robot::SmartSix::standard().limits()[4].vmax * 1e-3);
    EXPECT_LT(sim.last().actual.q[4], 130 * kPi / 180 + 1e-12);
}

// Bad input: NaN pose, non-orthonormal rotation: refused with a message, the
// state unchanged; a bad workspace origin or an unreachable start is refused.
TEST(ArmSim, BadInputIsRejected)
{
    const ArmSimConfig cfg = ArmSimConfig::defaults();
    ArmSim sim(robot::SmartSix::standard(), cfg, Pose{});
    sim.step(Pose{});
    const ArmTick before = sim.last();
    Pose p;
    p.p.z() = NAN;
    try {
        sim.step(p);
        FAIL() << "NaN accepted";
    } catch (const robot::RobotInputError &e) {
        EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    }
    p = Pose{};
    p.R(0, 1) = 0.1;
    try {
        sim.step(p);
        FAIL() << "non-orthonormal rotation accepted";
    } catch (const robot::RobotInputError &e) {
        EXPECT_NE(std::string(e.what()).find("orthonormal"), std::string::npos) << e.what();
    }
    EXPECT_EQ(sim.last().tick, before.tick);
    EXPECT_EQ(sim.last().actual.q, before.actual.q);
    ArmSimConfig bad = cfg;
    bad.workspace_origin.R *= 2;
    EXPECT_THROW(ArmSim(robot::SmartSix::standard(), bad, Pose{}), robot::RobotInputError);
    Pose far;
    far.p.x() = 3;
    EXPECT_THROW(ArmSim(robot::SmartSix::standard(), cfg, far), robot::RobotInputError);
}
