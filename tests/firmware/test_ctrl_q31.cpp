// The fixed-point tick (slosh_ctrl_q31.h) against the double tick on the
// PIL line scenario and on a sequence with retargets, a tilt switch and
// rejected setpoints: commanded pose, tilt and rates, predicted heights
// (peak within 0.05 mm, trace within 0.1 mm), statuses and flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "slosh/slosh_qdesign.h"
#include "slosh/slosh_scenario_q31.h"


namespace {

constexpr double kPi = 3.14159265358979323846;

struct Timed {
    long tick;
    slosh_setpoint sp;
};

struct Worst {
    double pos = 0, vel = 0, acc = 0, tilt = 0, quat = 0, omega = 0, domega = 0, eta_trace = 0, eta_peak = 0;
    double peak_pmd = 0, peak_pen = 0;
    int flag_mismatch = 0, status_mismatch = 0;
};

// The double tick gets the setpoint as the fixed tick sees it.
slosh_setpoint from_q(const slosh_setpoint_q31 &q, const slosh_ctrl_q31_config &c, int tilt)
{
    slosh_setpoint sp;
    for (int i = 0; i < 3; ++i) sp.target[i] = std::ldexp(q.target[i], -c.lin_fmt.level_shift[0]);
    sp.gamma = std::ldexp(q.gamma, -c.rot_fmt.level_shift[0]);
    const int *L = c.lin_fmt.level_shift, *G = c.rot_fmt.level_shift;
    sp.lin = {std::ldexp(q.lin.vel, -L[1]), std::ldexp(q.lin.acc, -L[2]), std::ldexp(q.lin.jerk, -L[3]),
              std::ldexp(q.lin.snap, -L[4])};
    sp.rot = {std::ldexp(q.rot.vel, -G[1]), std::ldexp(q.rot.acc, -G[2]), std::ldexp(q.rot.jerk, -G[3]),
              std::ldexp(q.rot.snap, -G[4])};
    sp.tilt = tilt;
    return sp;
}

Worst run(const slosh_ctrl_config &cfg, const std::vector<Timed> &plan, long ticks, int start_next_tick = 0)
{
    slosh_ctrl_q31_config qc;
    EXPECT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    // The double tick starts from the limits the fixed tick holds.
    slosh_ctrl_config dcfg = cfg;
    const slosh_setpoint lim0 = from_q({{0, 0, 0}, 0, qc.lin, qc.rot, 1}, qc, 1);
    dcfg.lin = lim0.lin;
    dcfg.rot = lim0.rot;
    auto fd = std::make_unique<slosh_ctrl>();
    auto fq = std::make_unique<slosh_ctrl_q31>();
    EXPECT_EQ(slosh_ctrl_init(fd.get(), &dcfg), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_q31_init(fq.get(), &qc), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_set_start_next_tick(fd.get(), start_next_tick), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_q31_set_start_next_tick(fq.get(), start_next_tick), SLOSH_OK);
    const int s0 = qc.lin_fmt.level_shift[0], s1 = qc.lin_fmt.level_shift[1], s2 = qc.lin_fmt.level_shift[2];
    Worst w;
    double peak_fd_pmd = 0, peak_fq_pmd = 0, peak_fd_pen = 0, peak_fq_pen = 0;
    size_t next = 0;
    for (long k = 0; k < ticks; ++k) {
        const slosh_setpoint *spd = nullptr;
        const slosh_setpoint_q31 *spq = nullptr;
        slosh_setpoint d;
        slosh_setpoint_q31 q;
        if (next < plan.size() && plan[next].tick == k) {
            slosh_qdesign_setpoint(&plan[next].sp, &qc, &q);
            d = from_q(q, qc, plan[next].sp.tilt);
            spd = &d;
            spq = &q;
            ++next;
        }
        slosh_ctrl_output od;
        slosh_ctrl_q31_output oq;
        const slosh_status a = slosh_ctrl_step(fd.get(), spd, &od);
        const slosh_status b = slosh_ctrl_q31_step(fq.get(), spq, &oq);
        if (a != b) ++w.status_mismatch;
        if (od.flags != oq.flags) ++w.flag_mismatch;
        for (int i = 0; i < 3; ++i) {
            w.pos = std::max(w.pos, std::fabs(std::ldexp(oq.position[i], -s0) - od.position[i]));
            w.vel = std::max(w.vel, std::fabs(std::ldexp(oq.velocity[i], -s1) - od.velocity[i]));
            w.acc = std::max(w.acc, std::fabs(std::ldexp(oq.acceleration[i], -s2) - od.acceleration[i]));
            w.omega = std::max(w.omega, std::fabs(std::ldexp(oq.omega[i], -qc.tilt.omega_shift) - od.omega[i]));
            w.domega = std::max(w.domega, std::fabs(std::ldexp(oq.domega[i], -qc.tilt.domega_shift) - od.domega[i]));
        }
        double qp = 0, qm = 0;
        for (int i = 0; i < 4; ++i) {
            qp = std::max(qp, std::fabs(std::ldexp(oq.quat[i], -30) - od.quat[i]));
            qm = std::max(qm, std::fabs(std::ldexp(oq.quat[i], -30) + od.quat[i]));
        }
        w.quat = std::max(w.quat, std::min(qp, qm));
        w.tilt = std::max(w.tilt, std::fabs(static_cast<double>(oq.tilt) * kPi / 2147483648.0 - od.tilt));
        const double ep = std::ldexp(oq.eta_pmd, -s0), en = std::ldexp(oq.eta_pen, -s0);
        w.eta_trace = std::max({w.eta_trace, std::fabs(ep - od.eta_pmd), std::fabs(en - od.eta_pen)});
        peak_fd_pmd = std::max(peak_fd_pmd, od.eta_pmd);
        peak_fq_pmd = std::max(peak_fq_pmd, ep);
        peak_fd_pen = std::max(peak_fd_pen, od.eta_pen);
        peak_fq_pen = std::max(peak_fq_pen, en);
    }
    w.eta_peak = std::max(std::fabs(peak_fd_pmd - peak_fq_pmd), std::fabs(peak_fd_pen - peak_fq_pen));
    w.peak_pmd = peak_fd_pmd;
    w.peak_pen = peak_fd_pen;
    return w;
}

void report_and_check(const char *name, const Worst &w, slosh_ctrl_estimator preset)
{
    std::printf("%s: position %.2e m, velocity %.2e m/s, acceleration %.2e m/s^2, tilt %.2e rad, quaternion %.2e,\n"
                "  omega %.2e rad/s, domega %.2e rad/s^2, heights: trace %.2e mm, peak %.2e mm (peaks %.2f / %.2f mm);"
                " flag mismatches %d\n",
                name, w.pos, w.vel, w.acc, w.tilt, w.quat, w.omega, w.domega, w.eta_trace * 1e3, w.eta_peak * 1e3,
                w.peak_pmd * 1e3, w.peak_pen * 1e3, w.flag_mismatch);
    // Requirements: 1 um, 1e-4 rad, 0.1 mm (trace) and 0.05 mm (peak).
    EXPECT_LE(w.pos, 1e-6) << name;
    EXPECT_LE(w.tilt, 1e-4) << name;
    EXPECT_LE(w.quat, 1e-4) << name;
    EXPECT_LE(w.eta_trace, 0.1e-3) << name;
    EXPECT_LE(w.eta_peak, 0.05e-3) << name;
    // Regression guards, 3-4 x the worst measured over both scenarios (line; retargets):
    // position 7.95e-9 / 1.02e-8 m, velocity 2.61e-8 / 3.31e-8 m/s, acceleration 1.53e-6 / 1.31e-6 m/s^2,
    // tilt 1.26e-8 / 1.73e-8 rad, quaternion 4.93e-9 / 5.46e-9, omega 3.19e-7 / 3.63e-7 rad/s,
    // domega 3.05e-5 / 3.50e-5 rad/s^2, height trace 3.54e-8 / 6.77e-7 m, peak 1.65e-8 / 1.74e-8 m
    // (6.98e-8 / 7.02e-7 and 1.67e-8 / 5.57e-8 before the fixed multirate's weighted matched samples
    // and per-step extrapolation coefficients).
    EXPECT_LE(w.pos, 4e-8) << name;
    EXPECT_LE(w.vel, 1.2e-7) << name;
    EXPECT_LE(w.acc, 6e-6) << name;
    EXPECT_LE(w.tilt, 6e-8) << name;
    EXPECT_LE(w.quat, 2e-8) << name;
    EXPECT_LE(w.omega, 1.2e-6) << name;
    EXPECT_LE(w.domega, 1.2e-4) << name;
    if (preset == SLOSH_CTRL_ESTIMATOR_PUBLISHED) {
        EXPECT_LE(w.eta_trace, 2.5e-6) << name;
        EXPECT_LE(w.eta_peak, 2e-7) << name;
    } else {
        // The calibrated PMD estimator (the default), measured (line; retargets):
        // height trace 2.67e-8 / 2.67e-6 m, peak 1.65e-8 / 2.66e-6 m (the fixed twin's
        // calibrated terms; the published guards above hold for the published preset).
        EXPECT_LE(w.eta_trace, 1e-5) << name;
        EXPECT_LE(w.eta_peak, 1e-5) << name;
    }
    EXPECT_EQ(w.status_mismatch, 0) << name;
    EXPECT_EQ(w.flag_mismatch, 0) << name;
}

}  // namespace

TEST(CtrlQ31, LineScenarioMatchesTheDoubleTick)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    const slosh_setpoint sp = {{0.5, 0, 0}, kPi, {1.0, 3.0, 30.0, 0}, {6.0, 20.0, 300.0, 0}, 1};
    for (const slosh_ctrl_estimator e : {SLOSH_CTRL_ESTIMATOR_PUBLISHED, SLOSH_CTRL_ESTIMATOR_CALIBRATED}) {
        cfg.estimator = e;
        report_and_check(e ? "line 0.5 m + 180 deg, compensated, calibrated" : "line 0.5 m + 180 deg, compensated",
                         run(cfg, {{0, sp}}, 2500), e);
    }
}

TEST(CtrlQ31, RetargetsTiltSwitchAndRejectionsMatchTheDoubleTick)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.04, 0.06);
    slosh_ctrl_config_default(&cfg, &water);
    cfg.lin_order = 4;
    cfg.zero_mode_periods = 1;
    const slosh_limits lin = {0.8, 2.5, 40.0, 800.0}, rot = {3.0, 15.0, 200.0, 0};
    std::vector<Timed> plan = {
        {0, {{0.3, 0.2, 0.1}, 1.0, lin, rot, 1}},
        {400, {{-0.2, 0.4, 0.0}, -1.0, lin, rot, 1}},             // mid-motion retarget
        {900, {{0.0, 0.0, 0.0}, 0.0, {0.8, 9.0, 40, 800}, rot, 1}},  // acc beyond the tilt bound: rejected
        {3500, {{0.1, -0.3, 0.05}, 0.5, lin, rot, 0}},            // tilt off at rest, then a move
        {6000, {{0.1, -0.3, 0.05}, 0.5, lin, rot, 1}},            // tilt back on
        {6200, {{0.4, 0.0, 0.0}, 2.0, lin, rot, 1}},
        {6300, {{5.0, 0.0, 0.0}, 0.0, lin, rot, 1}},              // outside the workspace: rejected
    };
    for (const slosh_ctrl_estimator e : {SLOSH_CTRL_ESTIMATOR_PUBLISHED, SLOSH_CTRL_ESTIMATOR_CALIBRATED}) {
        cfg.estimator = e;
        report_and_check(e ? "retargets, tilt switch, rejections, calibrated" : "retargets, tilt switch, rejections",
                         run(cfg, plan, 9000), e);
    }
}

// Moves from rest started on the next tick (slosh_ctrl_q31_set_start_next_tick) in both ticks: the same
// agreement and the same guards as above.
TEST(CtrlQ31, StartOnTheNextTickMatchesTheDoubleTick)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    const slosh_limits lin = {1.0, 3.0, 30.0, 0}, rot = {6.0, 20.0, 300.0, 0};
    const std::vector<Timed> plan = {{0, {{0.5, 0, 0}, kPi, lin, rot, 1}},
                                     {400, {{0.3, -0.1, 0.0}, 2.0, lin, rot, 1}},   // mid-motion: taken at once
                                     {3000, {{0.0, 0.0, 0.0}, 0.0, lin, rot, 0}},   // from rest, tilt off
                                     {3001, {{0.1, 0.1, 0.0}, 0.5, lin, rot, 0}}};  // while it waits: started first
    for (const slosh_ctrl_estimator e : {SLOSH_CTRL_ESTIMATOR_PUBLISHED, SLOSH_CTRL_ESTIMATOR_CALIBRATED}) {
        cfg.estimator = e;
        report_and_check(e ? "moves started on the next tick, calibrated" : "moves started on the next tick",
                         run(cfg, plan, 6000, 1), e);
    }
}

// The fixed tick with and without the choice, the later setpoints one tick later for the delayed one:
// its pose (position, velocity, acceleration, orientation, rates, planned centre, gamma, tilt, active
// limits) is the default tick's one tick later, bit for bit; heights within 2e-3 mm (the estimators'
// schedule meets the move one tick later).
TEST(CtrlQ31, StartOnTheNextTickDelaysTheMoveByOneTick)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    slosh_ctrl_q31_config qc;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    const slosh_limits lin = {1.0, 3.0, 30.0, 0}, rot = {6.0, 20.0, 300.0, 0};
    const slosh_setpoint go = {{0.5, 0, 0}, kPi, lin, rot, 1}, retarget = {{0.3, -0.1, 0.0}, 2.0, lin, rot, 1};
    slosh_setpoint_q31 qgo, qre;
    slosh_qdesign_setpoint(&go, &qc, &qgo);
    slosh_qdesign_setpoint(&retarget, &qc, &qre);
    auto a = std::make_unique<slosh_ctrl_q31>(), b = std::make_unique<slosh_ctrl_q31>();
    ASSERT_EQ(slosh_ctrl_q31_init(a.get(), &qc), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_q31_init(b.get(), &qc), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_q31_set_start_next_tick(b.get(), -1), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_ctrl_q31_set_start_next_tick(b.get(), 1), SLOSH_OK);
    const int n = 3000;
    std::vector<slosh_ctrl_q31_output> oa(n), ob(n);
    for (int k = 0; k < n; ++k) {
        EXPECT_EQ(slosh_ctrl_q31_step(a.get(), k == 0 ? &qgo : k == 400 ? &qre : nullptr, &oa[k]), SLOSH_OK);
        EXPECT_EQ(slosh_ctrl_q31_step(b.get(), k == 0 ? &qgo : k == 401 ? &qre : nullptr, &ob[k]), SLOSH_OK);
    }
    EXPECT_TRUE(ob[0].flags & SLOSH_CTRL_MOVING);
    EXPECT_EQ(slosh_ctrl_q31_set_start_next_tick(nullptr, 1), SLOSH_E_NULL);
    double eta = 0;
    for (int t = 0; t + 1 < n; ++t) {
        slosh_ctrl_q31_output x = oa[t], y = ob[t + 1];
        eta = std::max({eta, std::fabs(std::ldexp(x.eta_pmd - y.eta_pmd, -qc.lin_fmt.level_shift[0])),
                        std::fabs(std::ldexp(x.eta_pen - y.eta_pen, -qc.lin_fmt.level_shift[0]))});
        x.eta_pmd = y.eta_pmd = x.eta_pen = y.eta_pen = 0;
        ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0) << "tick " << t;  // flags too: MOVING from tick 0 on
    }
    std::printf("fixed tick, moves started on the next tick: pose the same one tick later; heights within %.2e mm\n",
                eta * 1e3);
    EXPECT_LE(eta, 2.5e-6);  // measured 1.13e-3 mm (the schedules one tick apart, as the float test), guard about 2 x

    // At rest, a setpoint where the planners rest is taken at once (MOVING off); a re-init forgets a waiting move.
    slosh_setpoint_q31 here = qgo;
    for (int i = 0; i < 3; ++i) here.target[i] = ob[n - 1].centre[i];
    here.gamma = ob[n - 1].gamma;
    ASSERT_FALSE(ob[n - 1].flags & SLOSH_CTRL_MOVING);
    slosh_ctrl_q31_output o;
    for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(slosh_ctrl_q31_step(b.get(), &here, &o), SLOSH_OK);
        EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING) << k;
    }
    ASSERT_EQ(slosh_ctrl_q31_step(b.get(), &qgo, &o), SLOSH_OK);
    ASSERT_TRUE(b->start_pending[0]);
    ASSERT_EQ(slosh_ctrl_q31_init(b.get(), &qc), SLOSH_OK);
    EXPECT_EQ(b->start_next_tick, 0);
    EXPECT_FALSE(b->start_pending[0] || b->start_pending[1]);
    ASSERT_EQ(slosh_ctrl_q31_step(b.get(), nullptr, &o), SLOSH_OK);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
}

// The float tick's property test for the fixed tick: 3e5 ticks in blocks of
// 4000, each with a new random setpoint every 20 ticks on average over its
// first 1000 ticks and then quiet (so moves end and tilt switches take
// effect), about a third of the setpoints invalid (outside the
// workspace, non-positive limits, gamma beyond its bound, acceleration too
// large for the tilt bound, limits above the designed ceilings, bad tilt flag).
// Every rejection must match the float check (except the fixed build's
// ceilings), and the outputs stay within the active limits (1e-6 relative plus
// one LSB) and the tilt bound, with no estimator fault.
TEST(CtrlQ31, PropertyRandomSetpoints)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    cfg.tilt_max = 0.5;
    slosh_ctrl_q31_config qc;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    auto fq = std::make_unique<slosh_ctrl_q31>();
    auto fd = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_q31_init(fq.get(), &qc), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_init(fd.get(), &cfg), SLOSH_OK);
    const int *L = qc.lin_fmt.level_shift, *G = qc.rot_fmt.level_shift;
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> u01(0, 1), ws(-1.4, 1.4);
    const double kTol = 1e-6;
    long rejected = 0, accepted = 0, ceiling = 0;
    double worst_v = 0, worst_a = 0, worst_tilt = 0;
    for (long k = 0; k < 300000; ++k) {
        const bool send = (k % 4000) < 1000 && u01(rng) < 0.05;
        slosh_setpoint sp;
        for (int i = 0; i < 3; ++i) sp.target[i] = ws(rng) * 0.3;
        sp.gamma = (u01(rng) - 0.5) * 6.0;
        sp.lin = {0.2 + 1.5 * u01(rng), 0.5 + 4.0 * u01(rng), 5 + 70 * u01(rng), 0};
        sp.rot = {0.5 + 5 * u01(rng), 2 + 30 * u01(rng), 50 + 500 * u01(rng), 0};
        sp.tilt = u01(rng) < 0.7;
        const double bad = u01(rng);
        bool expect_bad = true, beyond_ceiling = false;
        if (bad < 0.05) sp.target[k % 3] = 2.0 * (k % 2 ? 1 : -1);  // outside the box
        else if (bad < 0.08) sp.lin.acc = -1;
        else if (bad < 0.11) sp.rot.vel = 0;
        else if (bad < 0.14) sp.gamma = 7.0;      // beyond 2 pi
        else if (bad < 0.17) sp.lin.acc = 6.0;    // tilt atan(6/(g-6)) > 0.5
        else if (bad < 0.19) sp.tilt = 3;
        else if (bad < 0.21) sp.lin.snap = -5;
        else if (bad < 0.25) sp.rot.jerk = 900, beyond_ceiling = true;  // ceiling 2 x 400
        else if (bad < 0.28) sp.lin.vel = 2.5, beyond_ceiling = true;   // ceiling 2 x 1
        else expect_bad = false;
        slosh_setpoint_q31 q;
        slosh_qdesign_setpoint(&sp, &qc, &q);
        slosh_ctrl_q31_output o;
        const slosh_status st = slosh_ctrl_q31_step(fq.get(), send ? &q : nullptr, &o);
        if (send) {
            if (expect_bad) {
                ASSERT_LT(st, 0) << "accepted an invalid setpoint at tick " << k;
                ASSERT_TRUE(o.flags & SLOSH_CTRL_REJECTED);
                ++rejected;
                ceiling += beyond_ceiling;
            } else if (st == SLOSH_OK) {
                ++accepted;
            }
            // The state-free checks agree with the float tick's (on the values the fixed tick holds).
            if (!beyond_ceiling) {
                slosh_setpoint d = sp;
                for (int i = 0; i < 3; ++i) d.target[i] = std::ldexp(q.target[i], -L[0]);
                d.gamma = std::ldexp(q.gamma, -G[0]);
                ASSERT_EQ(slosh_ctrl_q31_check_setpoint(fq.get(), &q) == SLOSH_OK,
                          slosh_ctrl_check_setpoint(fd.get(), &d) == SLOSH_OK)
                    << "tick " << k;
            }
        }
        ASSERT_FALSE(o.flags & SLOSH_CTRL_ESTIMATOR_FAULT) << "tick " << k;
        double v2 = 0, a2 = 0;
        for (int i = 0; i < 3; ++i) {
            v2 += std::pow(std::ldexp(o.centre_vel[i], -L[1]), 2);
            a2 += std::pow(std::ldexp(o.centre_acc[i], -L[2]), 2);
        }
        const double vel = std::ldexp(o.lin_active.vel, -L[1]), acc = std::ldexp(o.lin_active.acc, -L[2]);
        const double gv = std::ldexp(o.rot_active.vel, -G[1]), ga = std::ldexp(o.rot_active.acc, -G[2]);
        worst_v = std::max(worst_v, std::sqrt(v2) / vel);
        worst_a = std::max(worst_a, std::sqrt(a2) / acc);
        ASSERT_LE(std::sqrt(v2), vel * (1 + kTol) + std::ldexp(2.0, -L[1])) << "tick " << k;
        ASSERT_LE(std::sqrt(a2), acc * (1 + kTol) + std::ldexp(2.0, -L[2])) << "tick " << k;
        ASSERT_LE(std::fabs(std::ldexp(o.dgamma, -G[1])), gv * (1 + kTol) + std::ldexp(2.0, -G[1])) << "tick " << k;
        ASSERT_LE(std::fabs(std::ldexp(o.ddgamma, -G[2])), ga * (1 + kTol) + std::ldexp(2.0, -G[2])) << "tick " << k;
        const double tilt = static_cast<double>(o.tilt) * kPi / 2147483648.0;
        worst_tilt = std::max(worst_tilt, tilt);
        ASSERT_LE(tilt, cfg.tilt_max + kTol) << "tick " << k;
    }
    std::printf("fixed tick: %ld accepted, %ld rejected (%ld above the ceilings); worst ratio to the active limit: "
                "velocity %.6f, acceleration %.6f; worst tilt %.4f rad (bound %.2f)\n",
                accepted, rejected, ceiling, worst_v, worst_a, worst_tilt, cfg.tilt_max);
    EXPECT_GT(accepted, 500);
    EXPECT_GT(rejected, 250);
    EXPECT_GT(worst_v, 1 - 1e-6);  // the velocity limit is reached (measured 1.000000)
    EXPECT_GT(worst_a, 0.95);      // measured 0.980
    EXPECT_GT(worst_tilt, 0.2);    // compensation was on for part of the run (measured 0.226)
}
