// Controller tick: a property test over a million random setpoints, the
// first-mode zero stage, rejection behaviour, and compensation physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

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

// Whether the setpoint's moves, from where the planners are now, would be
// accepted by the same planners with 16 times their buffers.
bool fits_with_larger_buffers(const slosh_ctrl &c, const slosh_setpoint &sp)
{
    slosh_ctrl_output here;  // where the planners are, and their active limits
    if (slosh_ctrl_rest_output(&c, &here) != SLOSH_OK) return false;
    for (int rotation = 0; rotation < 2; ++rotation) {
        const slosh_planner *p = slosh_ctrl_planner(&c, rotation);
        std::vector<double> mem(16 * p->cfg.capacity);
        slosh_planner_config pc = p->cfg;
        pc.memory = mem.data();
        pc.capacity = mem.size();
        slosh_planner big;
        if (slosh_planner_init(&big, &pc, rotation ? &here.gamma : here.centre,
                               rotation ? &here.rot_active : &here.lin_active) != SLOSH_OK)
            return false;
        if (slosh_planner_check_target(&big, rotation ? &sp.gamma : sp.target, rotation ? &sp.rot : &sp.lin) != SLOSH_OK)
            return false;
    }
    return true;
}

}  // namespace

// 2 x 10^6 ticks with random setpoints in bursts separated by rest windows
// (14 323 setpoints, 28.2 % of them invalid: NaN/Inf, outside the workspace,
// non-positive limits, gamma beyond its bound, acceleration too large for the
// tilt bound, bad tilt flag). Each burst lasts 1..1000 ticks and opens with a
// setpoint; during it a new setpoint arrives with probability 0.05 per tick.
// Then nothing is sent until both planners are at rest, and for 1..200 ticks
// more, so new limits (which apply only at rest) and tilt switches (only with
// the translation at rest) are exercised hundreds of times, not once.
// Checked on every tick: finite outputs, |v|, |a|, |gamma'|, |gamma''| within
// the active limits (1e-6 relative), the tilt bound, continuity, and exact
// stillness at rest. Counted and checked: no invalid setpoint accepted, no
// valid one rejected (except moves too long for the FIR buffers, counted
// apart); a setpoint accepted with a planner at rest makes its limits that
// planner's active ones, one accepted mid-motion leaves them unchanged; tilt
// switches only at rest; every limit is reached (to 1e-3).
TEST(Ctrl, PropertyRandomSetpoints)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    cfg.tilt_max = 0.5;
    auto c = make_ctrl(cfg);
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u01(0, 1), ws(-1.4, 1.4);
    const double kTol = 1e-6;
    const long kTicks = 2000000;
    long sent = 0, invalid_sent = 0, accepted = 0, rejected = 0, accepted_invalid = 0, rejected_valid = 0;
    long rejected_for_buffers = 0, rest_not_still = 0;
    long rest_ticks = 0, rest_setpoints = 0, lin_applied = 0, rot_applied = 0, kept_mid_motion = 0;
    long limit_mismatch = 0, tilt_on_ticks = 0, tilt_switches = 0, tilt_switch_moving = 0, moving = 0, bursts = 0;
    double worst_v = 0, worst_a = 0, worst_w = 0, worst_dw = 0, worst_tilt = 0;
    double prev_pos[3] = {0, 0, 0}, prev_vel[3] = {0, 0, 0};
    slosh_limits prev_lin = cfg.lin, prev_rot = cfg.rot;
    long burst_left = 0, rest_left = 0;
    bool prev_moving = false;
    int tilt_requested = 1, tilt_active = 1;  // the controller starts with tilt compensation on
    auto same = [](const slosh_limits &a, const slosh_limits &b) {
        return a.vel == b.vel && a.acc == b.acc && a.jerk == b.jerk && a.snap == b.snap;
    };
    for (long k = 0; k < kTicks; ++k) {
        bool send = false;
        if (burst_left > 0) {
            send = u01(rng) < 0.05;
            --burst_left;
        } else if (!prev_moving) {
            ++rest_ticks;
            if (rest_left == 0) {
                rest_left = 1 + static_cast<long>(u01(rng) * 200);
            } else if (--rest_left == 0) {
                burst_left = 1 + static_cast<long>(u01(rng) * 1000);
                send = true;
                ++bursts;
            }
        }
        slosh_setpoint sp;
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
        const bool lin_at_rest = !slosh_planner_moving(slosh_ctrl_planner(c.get(), 0)),
                   rot_at_rest = !slosh_planner_moving(slosh_ctrl_planner(c.get(), 1));
        const int tilt_before = tilt_active;
        slosh_ctrl_output o;
        const slosh_status st = slosh_ctrl_step(c.get(), send ? &sp : nullptr, &o);
        if (send) {
            ++sent;
            invalid_sent += expect_bad;
            if (st == SLOSH_OK) {
                ++accepted;
                if (expect_bad) ++accepted_invalid;
                EXPECT_FALSE(o.flags & SLOSH_CTRL_REJECTED) << "tick " << k;
                if (lin_at_rest && rot_at_rest) ++rest_setpoints;
                // Limits: the new ones where the planner was at rest (and the target moved), else the old ones.
                if (lin_at_rest) {
                    ++lin_applied;
                    limit_mismatch += !same(o.lin_active, sp.lin);
                } else {
                    limit_mismatch += !same(o.lin_active, prev_lin);
                }
                if (rot_at_rest) {
                    ++rot_applied;
                    limit_mismatch += !same(o.rot_active, sp.rot);
                } else {
                    limit_mismatch += !same(o.rot_active, prev_rot);
                }
                kept_mid_motion += !lin_at_rest || !rot_at_rest;
            } else {
                ++rejected;
                if (!expect_bad && st == SLOSH_E_RANGE && lin_at_rest && rot_at_rest &&
                    fits_with_larger_buffers(*c, sp)) {
                    ++rejected_for_buffers;  // the move's stages would not fit the FIR buffers
                } else if (!expect_bad) {
                    ++rejected_valid;
                    ADD_FAILURE() << "rejected a valid setpoint at tick " << k << " (status " << st << ")";
                }
                EXPECT_TRUE(o.flags & SLOSH_CTRL_REJECTED) << "tick " << k;
                limit_mismatch += !same(o.lin_active, prev_lin) + !same(o.rot_active, prev_rot);
            }
        } else {
            limit_mismatch += !same(o.lin_active, prev_lin) + !same(o.rot_active, prev_rot);
        }
        prev_lin = o.lin_active;
        prev_rot = o.rot_active;
        ASSERT_TRUE(all_finite(o)) << "tick " << k;
        const bool was_moving = prev_moving;
        prev_moving = o.flags & SLOSH_CTRL_MOVING;
        moving += prev_moving;
        if (!prev_moving && !was_moving) {  // at rest means at rest: no velocity, no acceleration, no drift
            rest_not_still += norm3(o.centre_vel) != 0 || norm3(o.centre_acc) != 0 || o.dgamma != 0 ||
                              o.ddgamma != 0 || o.centre[0] != prev_pos[0] || o.centre[1] != prev_pos[1] ||
                              o.centre[2] != prev_pos[2];
        }
        // Tilt compensation switches on or off only with the translation at rest.
        // The law in force, from the outputs: the requested one unless a change is pending.
        if (send && st == SLOSH_OK) tilt_requested = sp.tilt;
        tilt_active = (o.flags & SLOSH_CTRL_TILT_PENDING) ? !tilt_requested : tilt_requested;
        if (tilt_active != tilt_before) {
            ++tilt_switches;
            if (!lin_at_rest) ++tilt_switch_moving;
        }
        tilt_on_ticks += o.tilt > 1e-6;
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
    std::printf("float tick: %ld setpoints in %ld bursts, %ld invalid (%.1f %%): %ld accepted, %ld rejected; "
                "accepted invalid %ld, rejected valid %ld, valid but too long for the FIR buffers %ld\n",
                sent, bursts, invalid_sent, 100.0 * invalid_sent / sent, accepted, rejected, accepted_invalid,
                rejected_valid, rejected_for_buffers);
    std::printf("at rest on %ld ticks (%.1f %%), moving on %.1f %%; accepted with the translation at rest %ld, "
                "rotation at rest %ld, both %ld, mid-motion %ld; active-limit mismatches %ld; at rest but not still %ld\n",
                rest_ticks, 100.0 * rest_ticks / kTicks, 100.0 * moving / kTicks, lin_applied, rot_applied, rest_setpoints,
                kept_mid_motion, limit_mismatch, rest_not_still);
    std::printf("worst ratio to the active limit: velocity %.6f, acceleration %.6f, gamma rate %.6f, gamma acc %.6f; "
                "worst tilt %.4f rad (bound %.2f), tilted on %.1f %% of ticks; %ld tilt switches, %ld with the translation moving\n",
                worst_v, worst_a, worst_w, worst_dw, worst_tilt, cfg.tilt_max, 100.0 * tilt_on_ticks / kTicks, tilt_switches, tilt_switch_moving);
    EXPECT_EQ(accepted_invalid, 0);
    EXPECT_EQ(rejected_valid, 0);
    EXPECT_EQ(limit_mismatch, 0);
    EXPECT_EQ(accepted + rejected, sent);
    EXPECT_LE(rejected_for_buffers, sent / 100);
    EXPECT_GT(sent, 10000);
    EXPECT_GT(invalid_sent, sent / 5);
    EXPECT_EQ(rest_not_still, 0);
    EXPECT_GT(lin_applied, 400);  // measured 518
    EXPECT_GT(rot_applied, 400);
    EXPECT_GT(kept_mid_motion, 5000);
    EXPECT_GT(rest_ticks, 40000);  // measured 54 053
    EXPECT_GT(worst_v, 0.999);  // the limits were actually reached
    EXPECT_GT(worst_a, 0.999);
    EXPECT_GT(worst_w, 0.999);
    EXPECT_GT(worst_dw, 0.999);
    EXPECT_EQ(tilt_switch_moving, 0);
    EXPECT_GT(tilt_switches, 300);  // measured 425
    EXPECT_GT(worst_tilt, 0.3);     // compensation was on (measured 0.345; a 4.5 m/s^2 limit allows 0.476)
}

namespace {

// Rest-to-rest 0.4 m move, tilt off: peak and residual of the PMD height.
void move_heights(int zero_periods, const slosh_limits &lim, double *peak, double *residual)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    // The modes' residual: the published PMD N = 3 (the calibrated height adds
    // its residual c = 1.5 mm at rest and damps the waves faster).
    cfg.estimator = SLOSH_CTRL_ESTIMATOR_PUBLISHED;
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
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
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

// A move whose equal longest stages cannot fit the FIR buffers (here the
// rotation: 4.72 rad at 2.26 rad/s^2 needs two 1446-sample stages, 4398 of
// the 4096 values) is rejected with SLOSH_E_RANGE and leaves the tick at rest;
// a larger acceleration limit makes the same target fit. (The property test
// below counts such setpoints apart from the invalid ones.)
TEST(Ctrl, MoveTooLongForTheBuffersIsRejected)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    cfg.initial_gamma = 2.695423815676067;
    auto c = make_ctrl(cfg);
    slosh_setpoint sp{{0, 0, 0}, -2.0288429551508487, cfg.lin, {3.7711480798130967, 2.2563604799623009, 110.81939604122329, 0}, 1};
    EXPECT_TRUE(fits_with_larger_buffers(*c, sp));
    slosh_ctrl_output o;
    EXPECT_EQ(slosh_ctrl_check_setpoint(c.get(), &sp), SLOSH_OK);  // the state-free checks pass
    EXPECT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_E_RANGE);
    EXPECT_TRUE(o.flags & SLOSH_CTRL_REJECTED);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
    EXPECT_EQ(o.gamma, cfg.initial_gamma);
    sp.rot.acc = 4.0;
    EXPECT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
    EXPECT_TRUE(o.flags & SLOSH_CTRL_MOVING);
}

// With the rotation centre at the first-mode mass, a compensated move leaves
// the first-mode pendulum at rest: PEN-tan predicts (almost) nothing.
TEST(Ctrl, CompensationAboutThePendulumMassCancelsTheFirstMode)
{
    for (int centre : {1, 0}) {
        double peak[2] = {0, 0};
        for (int tilt = 0; tilt <= 1; ++tilt) {
            slosh_ctrl_config cfg;
            slosh_container water;
            slosh_container_water(&water, 0.049, 0.078);
            slosh_ctrl_config_default(&cfg, &water);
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

namespace {

// The braking target the link session computed itself before the controller
// had slosh_ctrl_stop_setpoint, from the last output (planned centre,
// velocity, gamma, its rate, active limits): x + v |v| / (2 a), clamped.
slosh_setpoint session_braking_target(const slosh_ctrl_config &cfg, const slosh_ctrl_output &o, int tilt_active)
{
    slosh_setpoint sp;
    double v2 = 0;
    for (int i = 0; i < 3; ++i) v2 += o.centre_vel[i] * o.centre_vel[i];
    const double k = std::sqrt(v2) / (2.0 * o.lin_active.acc);
    for (int i = 0; i < 3; ++i) {
        double x = o.centre[i] + k * o.centre_vel[i];
        if (x < cfg.workspace_min[i]) x = cfg.workspace_min[i];
        if (x > cfg.workspace_max[i]) x = cfg.workspace_max[i];
        sp.target[i] = x;
    }
    const double w = o.dgamma;
    double g = o.gamma + w * std::fabs(w) / (2.0 * o.rot_active.acc);
    if (g > cfg.gamma_max) g = cfg.gamma_max;
    if (g < -cfg.gamma_max) g = -cfg.gamma_max;
    sp.gamma = g;
    sp.lin = o.lin_active;
    sp.rot = o.rot_active;
    sp.tilt = tilt_active;
    return sp;
}

bool same_setpoint(const slosh_setpoint &a, const slosh_setpoint &b)
{
    auto same_limits = [](const slosh_limits &x, const slosh_limits &y) {
        return x.vel == y.vel && x.acc == y.acc && x.jerk == y.jerk && x.snap == y.snap;
    };
    return a.target[0] == b.target[0] && a.target[1] == b.target[1] && a.target[2] == b.target[2] &&
           a.gamma == b.gamma && same_limits(a.lin, b.lin) && same_limits(a.rot, b.rot) && a.tilt == b.tilt;
}

bool same_output(const slosh_ctrl_output &a, const slosh_ctrl_output &b)
{
    auto same = [](const double *x, const double *y, int n) {
        for (int i = 0; i < n; ++i)
            if (!(x[i] == y[i])) return false;
        return true;
    };
    const double *pa = &a.position[0], *pb = &b.position[0];
    const int n = static_cast<int>(&a.eta_pen + 1 - pa);  // every double before the flags
    const slosh_limits *la[2] = {&a.lin_active, &a.rot_active}, *lb[2] = {&b.lin_active, &b.rot_active};
    for (int j = 0; j < 2; ++j)
        if (!same(&la[j]->vel, &lb[j]->vel, 1) || !same(&la[j]->acc, &lb[j]->acc, 1) ||
            !same(&la[j]->jerk, &lb[j]->jerk, 1) || !same(&la[j]->snap, &lb[j]->snap, 1))
            return false;
    return same(pa, pb, n) && a.flags == b.flags;
}

}  // namespace

// A move (with a turn) interrupted at several
// ticks by the stop setpoint: the setpoint is the braking target the session
// used to compute, the tick accepts it, brakes within the active limits
// (velocity, acceleration, rotation rate and acceleration, tilt bound) and
// comes to rest at it, inside the workspace.
TEST(Ctrl, StopSetpointBringsTheTickToRestWithinTheLimits)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    const slosh_setpoint sp{{0.9, 0.3, 0.1}, 2.5, {0.8, 2.5, 30, 0}, {3, 10, 100, 0}, 1};
    const double kTol = 1e-6;
    for (int stop_at : {1, 60, 200, 450, 700, 900}) {
        SCOPED_TRACE(stop_at);
        auto c = make_ctrl(cfg);
        slosh_ctrl_output o;
        ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
        for (int k = 1; k < stop_at; ++k) slosh_ctrl_step(c.get(), nullptr, &o);
        ASSERT_TRUE(o.flags & SLOSH_CTRL_MOVING);
        slosh_setpoint stop;
        ASSERT_EQ(slosh_ctrl_stop_setpoint(c.get(), &stop), SLOSH_OK);
        EXPECT_TRUE(same_setpoint(stop, session_braking_target(cfg, o, sp.tilt)));  // no tilt change pending
        for (int i = 0; i < 3; ++i) {
            EXPECT_GE(stop.target[i], cfg.workspace_min[i]);
            EXPECT_LE(stop.target[i], cfg.workspace_max[i]);
        }
        EXPECT_EQ(slosh_ctrl_check_setpoint(c.get(), &stop), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_step(c.get(), &stop, &o), SLOSH_OK);
        int k = 0;
        for (; k < 6000 && (o.flags & SLOSH_CTRL_MOVING); ++k) {
            slosh_ctrl_step(c.get(), nullptr, &o);
            ASSERT_LE(norm3(o.centre_vel), sp.lin.vel * (1 + kTol)) << "tick " << k;
            ASSERT_LE(norm3(o.centre_acc), sp.lin.acc * (1 + kTol)) << "tick " << k;
            ASSERT_LE(std::fabs(o.dgamma), sp.rot.vel * (1 + kTol)) << "tick " << k;
            ASSERT_LE(std::fabs(o.ddgamma), sp.rot.acc * (1 + kTol)) << "tick " << k;
            ASSERT_LE(o.tilt, cfg.tilt_max + kTol) << "tick " << k;
            ASSERT_FALSE(o.flags & SLOSH_CTRL_REJECTED);
        }
        EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING) << "did not come to rest";
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(o.centre[i], stop.target[i], 1e-9);
        EXPECT_NEAR(o.gamma, stop.gamma, 1e-9);
    }
}

TEST(Ctrl, StopSetpointAtRestIsWhereItIs)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    cfg.initial_position[1] = 0.2;
    cfg.initial_gamma = -0.5;
    auto c = make_ctrl(cfg);
    slosh_setpoint stop;
    ASSERT_EQ(slosh_ctrl_stop_setpoint(c.get(), &stop), SLOSH_OK);
    EXPECT_EQ(stop.target[0], 0.0);
    EXPECT_EQ(stop.target[1], 0.2);
    EXPECT_EQ(stop.gamma, -0.5);
    EXPECT_EQ(stop.tilt, 1);
    slosh_ctrl_output o;
    ASSERT_EQ(slosh_ctrl_step(c.get(), &stop, &o), SLOSH_OK);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
    EXPECT_EQ(slosh_ctrl_stop_setpoint(nullptr, &stop), SLOSH_E_NULL);
    EXPECT_EQ(slosh_ctrl_stop_setpoint(c.get(), nullptr), SLOSH_E_NULL);
    cfg.dt = -1;  // a failed init leaves the controller not ready
    EXPECT_NE(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_stop_setpoint(c.get(), &stop), SLOSH_E_STATE);
}

// Before the first tick: exactly the state the commanded-motion runner used
// to build by hand (base centre d below the start point, R = Rz(gamma_0),
// start limits); after a move has come to rest: the tick's own output there.
TEST(Ctrl, RestOutputIsTheOutputAtRest)
{
    for (int centre : {0, 1}) {
        SCOPED_TRACE(centre);
        slosh_ctrl_config cfg;
        slosh_container water;
        slosh_container_water(&water, 0.049, 0.078);
        slosh_ctrl_config_default(&cfg, &water);
        cfg.centre_at_pendulum = centre;
        cfg.centre_height = 0.02;
        cfg.initial_position[0] = 0.1;
        cfg.initial_position[2] = -0.3;
        cfg.initial_gamma = 0.7;
        auto c = make_ctrl(cfg);
        slosh_ctrl_output r;
        ASSERT_EQ(slosh_ctrl_rest_output(c.get(), &r), SLOSH_OK);
        slosh_ctrl_output h{};  // the runner's former hand-built sample
        slosh_params p;
        ASSERT_GE(slosh_params_compute(&cfg.container, 3, &p), 0);
        const double d = centre ? 0.5 * cfg.container.fill_height + p.mode[0].height : cfg.centre_height;
        h.quat[0] = std::cos(0.5 * cfg.initial_gamma);
        h.quat[3] = std::sin(0.5 * cfg.initial_gamma);
        slosh_rotation_from_quat(h.quat, h.rot);
        for (int i = 0; i < 3; ++i) h.centre[i] = h.position[i] = cfg.initial_position[i];
        h.position[2] -= d;
        h.gamma = cfg.initial_gamma;
        h.lin_active = cfg.lin;
        h.rot_active = cfg.rot;
        EXPECT_TRUE(same_output(r, h));

        const slosh_setpoint sp{{0.4, -0.2, 0.1}, -1.0, cfg.lin, cfg.rot, 1};
        slosh_ctrl_output o;
        ASSERT_EQ(slosh_ctrl_step(c.get(), &sp, &o), SLOSH_OK);
        for (int k = 0; k < 5000 && (o.flags & SLOSH_CTRL_MOVING); ++k) slosh_ctrl_step(c.get(), nullptr, &o);
        ASSERT_FALSE(o.flags & SLOSH_CTRL_MOVING);
        slosh_ctrl_step(c.get(), nullptr, &o);
        ASSERT_EQ(slosh_ctrl_rest_output(c.get(), &r), SLOSH_OK);
        for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(r.centre[i], o.centre[i]);
            EXPECT_NEAR(r.position[i], o.position[i], 1e-15);
            EXPECT_EQ(r.velocity[i], 0.0);
            EXPECT_EQ(r.acceleration[i], 0.0);
            EXPECT_EQ(r.omega[i], 0.0);
        }
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.quat[i], o.quat[i], 1e-15);
        for (int i = 0; i < 9; ++i) EXPECT_NEAR(r.rot[i], o.rot[i], 1e-15);
        EXPECT_EQ(r.gamma, o.gamma);
        EXPECT_NEAR(r.tilt, o.tilt, 1e-15);
        EXPECT_EQ(r.eta_pmd, o.eta_pmd);  // the last predicted heights
        EXPECT_EQ(r.eta_pen, o.eta_pen);
        EXPECT_EQ(r.flags, o.flags);
    }
}

// slosh_ctrl_set_start_next_tick: a move from rest starts one tick after its
// setpoint. Given each later setpoint one tick later too, the delayed
// controller's planned path and pose (every output but the predicted heights
// and MOVING) are the default one's one tick later, bit for bit; the heights
// differ only because the estimators' schedule meets the move one tick later.
// MOVING is set from the setpoint's tick on; statuses are the setpoint's tick's.
TEST(Ctrl, StartOnTheNextTickDelaysTheMoveByOneTick)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    const slosh_setpoint go{{0.5, 0.1, 0.05}, 3.0, {1.0, 3.0, 30, 0}, {6, 20, 300, 0}, 1};
    const slosh_setpoint retarget{{0.3, -0.1, 0.0}, 2.0, {1.0, 3.0, 30, 0}, {6, 20, 300, 0}, 1};
    const slosh_setpoint back{{0.0, 0.0, 0.0}, 0.0, {0.8, 2.0, 20, 0}, {6, 20, 300, 0}, 0};  // new limits, tilt off
    auto a = make_ctrl(cfg), b = make_ctrl(cfg);
    EXPECT_EQ(slosh_ctrl_set_start_next_tick(b.get(), 2), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_ctrl_set_start_next_tick(b.get(), 1), SLOSH_OK);
    const int n = 5000;
    std::vector<slosh_ctrl_output> oa(n), ob(n);
    std::vector<slosh_status> sa(n), sb(n);
    for (int k = 0; k < n; ++k) {  // moves from rest at 0 and 3000, a retarget mid-motion at 400 (401 for b)
        sa[k] = slosh_ctrl_step(a.get(), k == 0 ? &go : k == 400 ? &retarget : k == 3000 ? &back : nullptr, &oa[k]);
        sb[k] = slosh_ctrl_step(b.get(), k == 0 ? &go : k == 401 ? &retarget : k == 3000 ? &back : nullptr, &ob[k]);
    }
    EXPECT_EQ(sa[0], SLOSH_OK);
    EXPECT_EQ(sb[0], SLOSH_OK);
    EXPECT_EQ(sa[400], sb[401]);
    EXPECT_EQ(sa[3000], sb[3000]);
    ASSERT_FALSE(oa[2999].flags & SLOSH_CTRL_MOVING);  // at rest before the second move
    for (int k : {0, 3000}) {
        EXPECT_TRUE(ob[k].flags & SLOSH_CTRL_MOVING) << k;  // waiting to start, where it rests
        for (int i = 0; i < 3; ++i) EXPECT_EQ(ob[k].centre[i], k == 0 ? cfg.initial_position[i] : oa[2999].centre[i]);
    }
    double eta = 0;
    const unsigned kMask = ~static_cast<unsigned>(SLOSH_CTRL_MOVING);
    for (int t = 0; t + 1 < n; ++t) {
        slosh_ctrl_output x = oa[t], y = ob[t + 1];
        eta = std::max({eta, std::fabs(x.eta_pmd - y.eta_pmd), std::fabs(x.eta_pen - y.eta_pen)});
        x.eta_pmd = y.eta_pmd = x.eta_pen = y.eta_pen = 0;
        x.flags &= kMask;
        y.flags &= kMask;
        ASSERT_TRUE(same_output(x, y)) << "tick " << t;
        ASSERT_EQ((oa[t].flags & SLOSH_CTRL_MOVING) || t + 1 == 3000, (ob[t + 1].flags & SLOSH_CTRL_MOVING) != 0) << t;
    }
    std::printf("moves started on the next tick: pose the same one tick later; heights within %.2e mm\n", eta * 1e3);
    // Both estimators are within 0.05 / 0.1 mm of RK4 at every sample (test_multirate); here they see the
    // same motion with their schedules one tick apart: measured 1.12e-3 mm, guard about 2 x.
    EXPECT_LE(eta, 2.5e-6);
}

// While a move waits for its tick: a law cannot start, the choice cannot
// change; a setpoint on the next tick finds the move started (a host that
// repeats its setpoint every tick still moves).
TEST(Ctrl, StartOnTheNextTickWhileAMoveWaits)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    const slosh_setpoint go{{0.5, 0.0, 0.0}, 1.0, {1.0, 3.0, 30, 0}, {6, 20, 300, 0}, 1};
    auto c = make_ctrl(cfg);
    EXPECT_EQ(slosh_ctrl_set_start_next_tick(nullptr, 1), SLOSH_E_NULL);
    ASSERT_EQ(slosh_ctrl_set_start_next_tick(c.get(), 1), SLOSH_OK);
    slosh_law law{};
    const slosh_status at_rest = slosh_ctrl_play_law(c.get(), &law);  // an empty law: refused, but not for the state
    EXPECT_NE(at_rest, SLOSH_E_STATE);
    slosh_ctrl_output o;
    ASSERT_EQ(slosh_ctrl_step(c.get(), &go, &o), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_play_law(c.get(), &law), SLOSH_E_STATE);
    EXPECT_EQ(slosh_ctrl_set_start_next_tick(c.get(), 0), SLOSH_E_STATE);
    auto d = make_ctrl(cfg);  // the default tick, given the same setpoint on every tick
    slosh_ctrl_output od;
    for (int k = 0; k < 200; ++k) {
        ASSERT_EQ(slosh_ctrl_step(d.get(), &go, &od), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_step(c.get(), &go, &o), SLOSH_OK);
        ASSERT_EQ(o.centre[0], od.centre[0]) << k;  // c one tick behind: its tick k + 1 is d's tick k
    }
    EXPECT_GT(o.centre[0], 1e-3);  // moving along the line
    EXPECT_TRUE(o.flags & SLOSH_CTRL_MOVING);
    // A setpoint where the planners rest is no move: taken at once, MOVING stays off (a host that repeats
    // its last setpoint at rest can start a law).
    auto r = make_ctrl(cfg);
    ASSERT_EQ(slosh_ctrl_set_start_next_tick(r.get(), 1), SLOSH_OK);
    const slosh_setpoint here{{0.0, 0.0, 0.0}, 0.0, {0.8, 2.0, 20, 0}, {6, 20, 300, 0}, 0};  // new limits, tilt off
    for (int k = 0; k < 5; ++k) {
        ASSERT_EQ(slosh_ctrl_step(r.get(), &here, &o), SLOSH_OK);
        EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING) << k;
    }
    EXPECT_NE(slosh_ctrl_play_law(r.get(), &law), SLOSH_E_STATE);
    EXPECT_EQ(slosh_ctrl_set_start_next_tick(r.get(), 0), SLOSH_OK);
    // Re-initialised with a move waiting: no move waits, moves start on their setpoint's tick again.
    ASSERT_EQ(slosh_ctrl_set_start_next_tick(r.get(), 1), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_step(r.get(), &go, &o), SLOSH_OK);
    ASSERT_TRUE(r->start_pending[0]);
    ASSERT_EQ(slosh_ctrl_init(r.get(), &cfg), SLOSH_OK);
    EXPECT_EQ(r->start_next_tick, 0);
    EXPECT_FALSE(r->start_pending[0] || r->start_pending[1]);
    ASSERT_EQ(slosh_ctrl_step(r.get(), nullptr, &o), SLOSH_OK);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);  // the waiting move is gone
    ASSERT_EQ(slosh_ctrl_step(r.get(), &go, &o), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_step(d.get(), nullptr, &od), SLOSH_OK);  // (d keeps its own move)
    EXPECT_GT(o.centre[0], 0.0);  // started on its own tick
}
