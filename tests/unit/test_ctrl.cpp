// Controller tick: a property test over a million random setpoints, the
// first-mode zero stage, rejection behaviour, and compensation physics.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "slosh/slosh_ctrl.h"

namespace {

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

std::unique_ptr<slosh_ctrl> make_ctrl(const slosh_ctrl_config &cfg)
{
    auto c = std::make_unique<slosh_ctrl>();
    EXPECT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
    return c;
}

bool all_finite(const slosh_ctrl_output &o)
{
    const double *p = &o.position[0];
    const double *end = &o.eta_pen + 1;
    for (; p < end; ++p)
        if (!std::isfinite(*p)) return false;
    return true;
}

}  // namespace

// >= 10^6 setpoints, about a third of them invalid (NaN/Inf, outside the
// workspace, non-positive limits, gamma beyond its bound, acceleration too
// large for the tilt bound). Tolerance on the limits: 1e-6 relative.
TEST(Ctrl, PropertyRandomSetpoints)
{
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, 0.049, 0.078);
    cfg.tilt_max = 0.5;
    auto c = make_ctrl(cfg);
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u01(0, 1), ws(-1.4, 1.4);
    const double kTol = 1e-6;
    long rejected = 0, accepted = 0, moving = 0;
    double worst_v = 0, worst_a = 0, worst_w = 0, worst_dw = 0, worst_tilt = 0;
    double prev_pos[3] = {0, 0, 0}, prev_vel[3] = {0, 0, 0};
    for (long k = 0; k < 1000000; ++k) {
        slosh_setpoint sp;
        // Mostly hold the last target; new ones arrive every few ticks to tens of ticks.
        const bool send = u01(rng) < 0.05;
        for (int i = 0; i < 3; ++i) sp.target[i] = ws(rng) * 0.3;
        sp.gamma = (u01(rng) - 0.5) * 6.0;
        sp.lin = {0.2 + 1.5 * u01(rng), 0.5 + 4.0 * u01(rng), 5 + 80 * u01(rng), 0};
        sp.rot = {0.5 + 5 * u01(rng), 2 + 30 * u01(rng), 50 + 500 * u01(rng), 0};
        sp.tilt = u01(rng) < 0.7;
        const double bad = u01(rng);
        bool expect_bad = true;
        if (bad < 0.05) sp.target[k % 3] = NAN;
        else if (bad < 0.08) sp.gamma = INFINITY;
        else if (bad < 0.12) sp.target[k % 3] = 2.0 * (k % 2 ? 1 : -1);  // outside the box
        else if (bad < 0.15) sp.lin.acc = -1;
        else if (bad < 0.18) sp.rot.vel = 0;
        else if (bad < 0.21) sp.gamma = 7.0;  // beyond 2 pi
        else if (bad < 0.24) sp.lin.acc = 6.0;  // tilt atan(6/(g-6)) > 0.5
        else if (bad < 0.26) sp.lin.jerk = NAN;
        else if (bad < 0.27) sp.tilt = 3;
        else if (bad < 0.28) sp.lin.snap = -INFINITY;
        else expect_bad = false;
        slosh_ctrl_output o;
        const slosh_status st = slosh_ctrl_step(c.get(), send ? &sp : nullptr, &o);
        if (send) {
            if (expect_bad) {
                ASSERT_LT(st, 0) << "accepted an invalid setpoint at tick " << k;
                ASSERT_TRUE(o.flags & SLOSH_CTRL_REJECTED);
                ++rejected;
            } else if (st == SLOSH_OK) {
                ++accepted;
            }
        }
        ASSERT_TRUE(all_finite(o)) << "tick " << k;
        if (o.flags & SLOSH_CTRL_MOVING) ++moving;
        worst_v = std::max(worst_v, norm3(o.centre_vel) / o.lin_active.vel);
        worst_a = std::max(worst_a, norm3(o.centre_acc) / o.lin_active.acc);
        worst_w = std::max(worst_w, std::fabs(o.dgamma) / o.rot_active.vel);
        worst_dw = std::max(worst_dw, std::fabs(o.ddgamma) / o.rot_active.acc);
        worst_tilt = std::max(worst_tilt, o.tilt);
        ASSERT_LE(norm3(o.centre_vel), o.lin_active.vel * (1 + kTol)) << "tick " << k;
        ASSERT_LE(norm3(o.centre_acc), o.lin_active.acc * (1 + kTol)) << "tick " << k;
        ASSERT_LE(std::fabs(o.dgamma), o.rot_active.vel * (1 + kTol)) << "tick " << k;
        ASSERT_LE(std::fabs(o.ddgamma), o.rot_active.acc * (1 + kTol)) << "tick " << k;
        ASSERT_LE(o.tilt, cfg.tilt_max + kTol) << "tick " << k;
        // Continuity: no jumps beyond what the limits allow in one tick.
        double dp[3], dv[3];
        for (int i = 0; i < 3; ++i) dp[i] = o.centre[i] - prev_pos[i], dv[i] = o.centre_vel[i] - prev_vel[i];
        ASSERT_LE(norm3(dp), 1e-3 * 1.7 * (1 + kTol)) << "tick " << k;
        ASSERT_LE(norm3(dv), 1e-3 * 4.5 * (1 + kTol)) << "tick " << k;
        for (int i = 0; i < 3; ++i) prev_pos[i] = o.centre[i], prev_vel[i] = o.centre_vel[i];
    }
    std::printf("setpoints: %ld accepted, %ld rejected; moving %.1f %% of ticks\n", accepted, rejected, moving / 1e4);
    std::printf("worst ratio to the active limit: velocity %.6f, acceleration %.6f, gamma rate %.6f, gamma acc %.6f; "
                "worst tilt %.4f rad (bound %.2f)\n",
                worst_v, worst_a, worst_w, worst_dw, worst_tilt, cfg.tilt_max);
    EXPECT_GT(accepted, 10000);
    EXPECT_GT(rejected, 5000);
    EXPECT_GT(worst_a, 0.5);  // the limits were actually exercised
}

namespace {

// Rest-to-rest 0.4 m move, tilt off: peak and residual of the PMD height.
void move_heights(int zero_periods, const slosh_limits &lim, double *peak, double *residual)
{
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, 0.049, 0.078);
    cfg.zero_mode_periods = zero_periods;
    auto c = make_ctrl(cfg);
    slosh_setpoint sp{{0.4, 0, 0}, 0, lim, cfg.rot, 0};
    slosh_ctrl_output o;
    ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
    *peak = *residual = 0;
    int rest_ticks = 0;
    for (int k = 0; k < 8000; ++k) {
        slosh_ctrl_step(c.get(), nullptr, &o);
        if (o.flags & SLOSH_CTRL_MOVING) {
            *peak = std::max(*peak, o.eta_pmd);
        } else {
            ++rest_ticks;
            *residual = std::max(*residual, o.eta_pmd);
        }
    }
    EXPECT_GT(rest_ticks, 5000);
}

}  // namespace

TEST(Ctrl, FirstModeStageRemovesResidualSloshing)
{
    // A moderate move (1 m/s^2) meets 1 %; a violent one (3 m/s^2, 34 mm peak) is
    // reported: there the amplitude-dependent frequency of the nonlinear first
    // mode and the untouched second mode leave about 3 %.
    const slosh_limits moderate{0.5, 1.0, 10, 0}, violent{0.8, 3.0, 30, 0};
    for (const slosh_limits *lim : {&moderate, &violent}) {
        double peak0, res0, peak1, res1;
        move_heights(0, *lim, &peak0, &res0);
        move_heights(1, *lim, &peak1, &res1);
        std::printf("a_max %.1f m/s^2: PMD N=3 without the 2 pi/omega_1 stage: peak %.3f mm, residual %.3f mm; with "
                    "it: peak %.3f mm, residual %.4f mm (%.2f %% of the peak without)\n",
                    lim->acc, peak0 * 1e3, res0 * 1e3, peak1 * 1e3, res1 * 1e3, 100 * res1 / peak0);
        if (lim == &moderate) {
            EXPECT_LT(res1, 0.01 * peak0);
        }
        EXPECT_LT(res1, 0.05 * res0);
    }
}

TEST(Ctrl, RejectedSetpointKeepsTheLastTarget)
{
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, 0.049, 0.078);
    auto c = make_ctrl(cfg);
    slosh_setpoint sp{{0.3, 0.1, 0.0}, 1.0, cfg.lin, cfg.rot, 1};
    slosh_ctrl_output o;
    ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
    slosh_setpoint bad = sp;
    bad.target[0] = NAN;
    EXPECT_EQ(slosh_ctrl_step(c.get(), &bad, &o), SLOSH_E_NONFINITE);
    bad = sp;
    bad.target[1] = 5;
    EXPECT_EQ(slosh_ctrl_step(c.get(), &bad, &o), SLOSH_E_RANGE);
    for (int k = 0; k < 6000; ++k) slosh_ctrl_step(c.get(), nullptr, &o);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
    EXPECT_NEAR(o.centre[0], 0.3, 1e-12);
    EXPECT_NEAR(o.centre[1], 0.1, 1e-12);
    EXPECT_NEAR(o.gamma, 1.0, 1e-12);
    // A target equal to the current one leaves the output at rest.
    const slosh_ctrl_output before = o;
    ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(o.position[i], before.position[i]);
    // Bad configurations.
    slosh_ctrl_config bc = cfg;
    bc.tilt_max = 2.0;
    slosh_ctrl tmp;
    EXPECT_EQ(slosh_ctrl_init(&tmp, &bc), SLOSH_E_RANGE);
    bc = cfg;
    bc.initial_position[2] = 9;
    EXPECT_EQ(slosh_ctrl_init(&tmp, &bc), SLOSH_E_RANGE);
    bc = cfg;
    bc.dt = NAN;
    EXPECT_EQ(slosh_ctrl_init(&tmp, &bc), SLOSH_E_NONFINITE);
}

// With the rotation centre at the first-mode mass, a compensated move leaves
// the first-mode pendulum at rest: PEN-tan predicts (almost) nothing.
TEST(Ctrl, CompensationAboutThePendulumMassCancelsTheFirstMode)
{
    for (int centre : {1, 0}) {
        double peak[2] = {0, 0};
        for (int tilt = 0; tilt <= 1; ++tilt) {
            slosh_ctrl_config cfg;
            slosh_ctrl_config_default(&cfg, 0.049, 0.078);
            cfg.centre_at_pendulum = centre;
            auto c = make_ctrl(cfg);
            slosh_setpoint sp{{0.5, 0, 0}, 3.14159265, {1.2, 3.0, 30, 0}, {6, 20, 300, 0}, tilt};
            slosh_ctrl_output o;
            ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
            for (int k = 0; k < 4000; ++k) {
                slosh_ctrl_step(c.get(), nullptr, &o);
                peak[tilt] = std::max(peak[tilt], o.eta_pen);
            }
        }
        std::printf("rotation centre %s: PEN-tan peak %.3f mm uncompensated, %.3f mm compensated (%.1f %%)\n",
                    centre ? "at the pendulum mass" : "at the base centre", peak[0] * 1e3, peak[1] * 1e3,
                    100 * peak[1] / peak[0]);
        if (centre) {
            EXPECT_LT(peak[1], 0.02 * peak[0]);
        }
    }
}
