// Joint servo (sim/arm/joint_servo.hpp) against independent references: the
// closed-form continuous step response of the critically damped loop (with
// and without velocity feed-forward), an RK4 integration of the continuous
// loop at 1/100 of the tick for an underdamped axis, tick counting for the
// delay, and the published limits for the saturations.
#include <gtest/gtest.h>

#include <cmath>

#include "joint_servo.hpp"

using namespace slosh;
using namespace slosh::sim;
using robot::JointLimit;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::array<JointLimit, 6> wide_limits()
{
    std::array<JointLimit, 6> l;
    for (auto &x : l) x = JointLimit{-100, 100, 1e6};
    return l;
}

ServoConfig linear_config(double kff, int delay)
{
    ServoConfig c = ServoConfig::defaults(wide_limits());
    for (int i = 0; i < 6; ++i) {
        c.wn[i] = 2 * kPi * (4 + 2 * i);  // 4 ... 14 Hz
        c.amax[i] = INFINITY;
    }
    c.velocity_feedforward = kff;
    c.delay_ticks = delay;
    return c;
}

// Continuous response to a unit ramp r = t (R), its derivative (the unit
// step response S) and the step response's derivative (dS), zeta = 1.
struct Responses {
    double R, S, dS;
};
Responses critically_damped(double w, double t, bool feedforward)
{
    if (t <= 0) return {0, 0, 0};
    const double e = std::exp(-w * t);
    if (feedforward)  // Q/R = (2 w s + w^2) / (s + w)^2
        return {t * (1 - e), 1 - e + w * t * e, e * (2 * w - w * w * t)};
    // Q/R = w^2 / (s + w)^2
    return {t - 2 / w + e * (t + 2 / w), 1 - (1 + w * t) * e, w * w * t * e};
}

}  // namespace

// A step of A at tick 0 becomes (D = 0) a reference ramp from 0 to A over the
// first tick, then a hold; by linearity the response is
//   q(t) = A (R(t) - R(t - dt)) / dt,
// with R the ramp response above. Compared at every tick end for 0.5 s: q and
// qd within 1e-12 A (per unit time), the tick-mean acceleration against
// (qd(t) - qd(t - dt)) / dt within 1e-9 A.
TEST(JointServo, StepResponseMatchesTheContinuousLoop)
{
    for (bool ff : {false, true}) {
        const ServoConfig cfg = linear_config(ff ? 1.0 : 0.0, 0);
        JointServo servo(cfg, wide_limits(), Joints{});
        const double A = 0.01, dt = cfg.dt;
        Joints cmd;
        cmd.fill(A);
        double qd_prev[6] = {0, 0, 0, 0, 0, 0};
        for (int k = 0; k < 500; ++k) {
            const JointState &s = servo.step(cmd);
            const double t = (k + 1) * dt;
            for (int i = 0; i < 6; ++i) {
                const Responses a = critically_damped(cfg.wn[i], t, ff), b = critically_damped(cfg.wn[i], t - dt, ff);
                const double q = A * (a.R - b.R) / dt, qd = A * (a.S - b.S) / dt;
                EXPECT_NEAR(s.q[i], q, 1e-12 * A) << "axis " << i << " tick " << k;
                EXPECT_NEAR(s.qd[i], qd, 1e-12 * A / dt) << "axis " << i << " tick " << k;
                EXPECT_NEAR(s.qdd[i], (qd - qd_prev[i]) / dt, 1e-9 * A / (dt * dt)) << "axis " << i;
                qd_prev[i] = qd;
                EXPECT_FALSE(s.flags[i].velocity_saturated || s.flags[i].acceleration_saturated);
            }
        }
        EXPECT_NEAR(servo.state().q[5], A, 1e-9 * A);  // 14 Hz axis: settled after 44 time constants
    }
}

// Underdamped axes (zeta 0.3 ... 0.8) on a smooth multi-frequency command,
// against RK4 of the continuous loop with the same piecewise-linear reference
// at 100 steps per tick: q within 1e-11 rad, qd within 1e-9 rad/s.
TEST(JointServo, UnderdampedAxesMatchAFineIntegration)
{
    ServoConfig cfg = linear_config(0.6, 2);
    for (int i = 0; i < 6; ++i) cfg.zeta[i] = 0.3 + 0.1 * i;
    JointServo servo(cfg, wide_limits(), Joints{});
    const int ticks = 400, D = cfg.delay_ticks;
    std::vector<Joints> cmds(ticks);
    for (int k = 0; k < ticks; ++k)
        for (int i = 0; i < 6; ++i)
            cmds[k][i] = 0.3 * std::sin(2 * kPi * 3 * k * cfg.dt + i) + 0.1 * std::sin(2 * kPi * 17 * k * cfg.dt);
    auto cmd_at = [&](int k, int i) { return k < 0 ? 0.0 : cmds[k][i]; };
    double q[6] = {0}, v[6] = {0};
    const int sub = 100;
    const double h = cfg.dt / sub;
    for (int k = 0; k < ticks; ++k) {
        const JointState &s = servo.step(cmds[k]);
        for (int i = 0; i < 6; ++i) {
            const double r0 = cmd_at(k - D - 1, i), slope = (cmd_at(k - D, i) - r0) / cfg.dt;
            const double w = cfg.wn[i], z = cfg.zeta[i], kff = cfg.velocity_feedforward;
            auto f = [&](double tau, double x, double xd, double &dx, double &dxd) {
                dx = xd;
                dxd = w * w * (r0 + slope * tau - x) + 2 * z * w * (kff * slope - xd);
            };
            for (int j = 0; j < sub; ++j) {
                const double tau = j * h;
                double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
                f(tau, q[i], v[i], k1x, k1v);
                f(tau + h / 2, q[i] + h / 2 * k1x, v[i] + h / 2 * k1v, k2x, k2v);
                f(tau + h / 2, q[i] + h / 2 * k2x, v[i] + h / 2 * k2v, k3x, k3v);
                f(tau + h, q[i] + h * k3x, v[i] + h * k3v, k4x, k4v);
                q[i] += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
                v[i] += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
            }
            EXPECT_NEAR(s.q[i], q[i], 1e-11) << "axis " << i << " tick " << k;
            EXPECT_NEAR(s.qd[i], v[i], 1e-9) << "axis " << i << " tick " << k;
        }
    }
}

// Two servos get the same commands except from tick 10 on: with a delay of D
// ticks their states agree bit for bit up to the step of tick 9 + D and
// differ from the step of tick 10 + D.
TEST(JointServo, TransportDelayIsExactInTicks)
{
    for (int D : {0, 1, 3, 7}) {
        const ServoConfig cfg = linear_config(1.0, D);
        JointServo a(cfg, wide_limits(), Joints{}), b(cfg, wide_limits(), Joints{});
        Joints c{}, c2{};
        c2[2] = 0.01;
        for (int k = 0; k < 30; ++k) {
            const JointState &sa = a.step(c);
            const JointState &sb = b.step(k >= 10 ? c2 : c);
            if (k < 10 + D) {
                EXPECT_EQ(sa.q[2], sb.q[2]) << "D " << D << " tick " << k;
            } else if (k == 10 + D) {
                EXPECT_NE(sa.q[2], sb.q[2]) << "D " << D << " tick " << k;
            }
        }
    }
}

// A joint command ramp at 1.5 times the speed limit: the servo saturates at
// the limit (never above it, 1e-12 relative), says so, and the acceleration
// stays within its limit; the lag grows, nothing is clipped silently.
TEST(JointServo, SpeedAboveTheLimitSaturatesAndIsFlagged)
{
    const auto limits = robot::SmartSix::standard().limits();
    const ServoConfig cfg = ServoConfig::defaults(limits);
    JointServo servo(cfg, limits, Joints{});
    const double v_cmd = 1.5 * limits[0].vmax;
    double vmax_seen = 0, amax_seen = 0;
    int saturated = 0, acc_saturated = 0;
    for (int k = 0; k < 1000; ++k) {
        Joints c{};
        c[0] = v_cmd * std::min(k * cfg.dt, 1.0);  // ramp for 1 s to 1.5 vmax * 1 s
        const JointState &s = servo.step(c);
        vmax_seen = std::max(vmax_seen, std::fabs(s.qd[0]));
        amax_seen = std::max(amax_seen, std::fabs(s.qdd[0]));
        saturated += s.flags[0].velocity_saturated;
        acc_saturated += s.flags[0].acceleration_saturated;
        EXPECT_FALSE(s.flags[1].velocity_saturated);
    }
    EXPECT_LE(vmax_seen, limits[0].vmax * (1 + 1e-12));
    EXPECT_NEAR(vmax_seen, limits[0].vmax, 1e-12 * limits[0].vmax);
    EXPECT_GT(saturated, 100);
    EXPECT_GT(acc_saturated, 0);  // the ramp's start demands more than 9.8 rad/s^2
    EXPECT_LE(amax_seen, cfg.amax[0] * (1 + 1e-12));
}

// A step too large for the acceleration limit: flagged, |qdd| <= amax, and
// the axis still arrives (within 1e-6 rad after 3 s).
TEST(JointServo, LargeStepSaturatesTheAccelerationAndArrives)
{
    const auto limits = robot::SmartSix::standard().limits();
    const ServoConfig cfg = ServoConfig::defaults(limits);
    JointServo servo(cfg, limits, Joints{});
    Joints c{};
    c[4] = 0.5;
    bool flagged = false;
    for (int k = 0; k < 3000; ++k) {
        const JointState &s = servo.step(c);
        flagged = flagged || s.flags[4].acceleration_saturated;
        EXPECT_LE(std::fabs(s.qdd[4]), cfg.amax[4] * (1 + 1e-12)) << k;
        EXPECT_LE(std::fabs(s.qd[4]), limits[4].vmax * (1 + 1e-12)) << k;
    }
    EXPECT_TRUE(flagged);
    EXPECT_NEAR(servo.state().q[4], 0.5, 1e-6);
}

// A command beyond the position limit: the axis stops exactly at the limit,
// never beyond it, and the flag is set.
TEST(JointServo, PositionLimitStopsTheAxis)
{
    const auto limits = robot::SmartSix::standard().limits();
    JointServo servo(ServoConfig::defaults(limits), limits, Joints{});
    Joints c{};
    c[1] = limits[1].hi + 0.2;
    bool flagged = false;
    for (int k = 0; k < 4000; ++k) {
        const JointState &s = servo.step(c);
        EXPECT_LE(s.q[1], limits[1].hi);
        flagged = flagged || s.flags[1].position_limit;
    }
    EXPECT_TRUE(flagged);
    EXPECT_EQ(servo.state().q[1], limits[1].hi);
    EXPECT_EQ(servo.state().qd[1], 0.0);
    EXPECT_TRUE(servo.state().flags[1].position_limit);
}

// Bad input: a non-finite command throws and leaves the state alone; bad
// configurations are refused with a message.
TEST(JointServo, BadInputIsRejected)
{
    const auto limits = robot::SmartSix::standard().limits();
    const ServoConfig cfg = ServoConfig::defaults(limits);
    JointServo servo(cfg, limits, Joints{});
    Joints c{};
    c[0] = 0.1;
    servo.step(c);
    const JointState before = servo.state();
    c[3] = NAN;
    EXPECT_THROW(servo.step(c), robot::RobotInputError);
    EXPECT_EQ(servo.state().q, before.q);
    EXPECT_EQ(servo.state().qd, before.qd);
    ServoConfig bad = cfg;
    bad.wn[2] = 0;
    EXPECT_THROW(JointServo(bad, limits, Joints{}), robot::RobotInputError);
    bad = cfg;
    bad.delay_ticks = -1;
    EXPECT_THROW(JointServo(bad, limits, Joints{}), robot::RobotInputError);
    bad = cfg;
    bad.velocity_feedforward = NAN;
    EXPECT_THROW(JointServo(bad, limits, Joints{}), robot::RobotInputError);
    Joints q0{};
    q0[5] = INFINITY;
    EXPECT_THROW(JointServo(cfg, limits, q0), robot::RobotInputError);
}
