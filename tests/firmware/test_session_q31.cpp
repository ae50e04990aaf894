// Fixed-point link session (slosh_session_q31.h) and the fixed controller's
// stop setpoint (slosh_ctrl_q31_stop_setpoint): the stop is the braking
// target the session used to compute itself, the fixed tick brakes within its
// limits to rest at it, the session's timeout tick is exactly a tick with that
// setpoint, and the counters match the float session's on the same frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "slosh/slosh_qdesign.h"
#include "slosh/slosh_session.h"
#include "slosh/slosh_session_q31.h"

namespace {

// The former session code, from the last output (planned centre and velocity,
// gamma and its rate, active limits): x + v |v| / (2 a) in integers, clamped.
int64_t braking_offset(int64_t num, int32_t acc, int e)
{
    if (acc <= 0) return 0;
    const int64_t den = 2 * (int64_t)acc;
    int64_t q = num / den;
    if (e < 0) return slosh_fx_asr64(q, e < -62 ? 62 : -e);
    if (e > 30) e = 30;
    if (q > ((int64_t)1 << 32) || q < -((int64_t)1 << 32)) return q > 0 ? INT32_MAX : INT32_MIN;
    return q * ((int64_t)1 << e);
}

int32_t clamp(int64_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : (int32_t)v); }

slosh_setpoint_q31 session_braking_target(const slosh_ctrl_q31_config &cfg, const slosh_ctrl_q31_output &o, int tilt)
{
    slosh_setpoint_q31 sp;
    uint64_t v2 = 0;
    for (int i = 0; i < 3; ++i) v2 += (uint64_t)((int64_t)o.centre_vel[i] * o.centre_vel[i]);
    const int64_t speed = slosh_fx_isqrt64(v2);
    const int *L = cfg.lin_fmt.level_shift, *G = cfg.rot_fmt.level_shift;
    for (int i = 0; i < 3; ++i) {
        const int64_t x = o.centre[i] + braking_offset(o.centre_vel[i] * speed, o.lin_active.acc, L[0] + L[2] - 2 * L[1]);
        sp.target[i] = clamp(x, cfg.workspace_min[i], cfg.workspace_max[i]);
    }
    const int64_t w = o.dgamma;
    const int64_t g = o.gamma + braking_offset(w * (w < 0 ? -w : w), o.rot_active.acc, G[0] + G[2] - 2 * G[1]);
    sp.gamma = clamp(g, -cfg.gamma_max, cfg.gamma_max);
    sp.lin = o.lin_active;
    sp.rot = o.rot_active;
    sp.tilt = tilt;
    return sp;
}

bool same_setpoint(const slosh_setpoint_q31 &a, const slosh_setpoint_q31 &b)
{
    auto same_limits = [](const slosh_limits_q31 &x, const slosh_limits_q31 &y) {
        return x.vel == y.vel && x.acc == y.acc && x.jerk == y.jerk && x.snap == y.snap;
    };
    return a.target[0] == b.target[0] && a.target[1] == b.target[1] && a.target[2] == b.target[2] &&
           a.gamma == b.gamma && same_limits(a.lin, b.lin) && same_limits(a.rot, b.rot) && a.tilt == b.tilt;
}

// The output as the link carries it: every word of the fixed tick's output.
bool same_output(const slosh_ctrl_q31_output &a, const slosh_ctrl_q31_output &b)
{
    slosh_link_frame fa, fb;
    slosh_link_q31_put_output(&a, 0, &fa);
    slosh_link_q31_put_output(&b, 0, &fb);
    return fa.len == fb.len && std::memcmp(fa.payload, fb.payload, fa.len) == 0 &&
           std::memcmp(a.centre, b.centre, sizeof a.centre) == 0 &&
           std::memcmp(a.centre_vel, b.centre_vel, sizeof a.centre_vel) == 0 && a.gamma == b.gamma &&
           a.dgamma == b.dgamma;
}

struct Fixed {
    slosh_ctrl_config cfg;
    slosh_ctrl_q31_config qc;
    Fixed()
    {
        slosh_container water;
        slosh_container_water(&water, 0.049, 0.078);
        slosh_ctrl_config_default(&cfg, &water);
        EXPECT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    }
    std::unique_ptr<slosh_ctrl_q31> make() const
    {
        auto c = std::make_unique<slosh_ctrl_q31>();
        EXPECT_EQ(slosh_ctrl_q31_init(c.get(), &qc), SLOSH_OK);
        return c;
    }
};

const slosh_setpoint kMove{{0.9, 0.3, 0.1}, 2.5, {0.8, 2.5, 30, 0}, {3, 10, 100, 0}, 1};

}  // namespace

TEST(SessionQ31, StopSetpointBringsTheFixedTickToRestWithinTheLimits)
{
    const Fixed f;
    slosh_setpoint_q31 move;
    slosh_qdesign_setpoint(&kMove, &f.qc, &move);
    const int *L = f.qc.lin_fmt.level_shift, *G = f.qc.rot_fmt.level_shift;
    for (int stop_at : {1, 60, 200, 450, 700, 900}) {
        SCOPED_TRACE(stop_at);
        auto c = f.make();
        slosh_ctrl_q31_output o;
        ASSERT_EQ(slosh_ctrl_q31_step(c.get(), &move, &o), SLOSH_OK);
        for (int k = 1; k < stop_at; ++k) slosh_ctrl_q31_step(c.get(), nullptr, &o);
        ASSERT_TRUE(o.flags & SLOSH_CTRL_MOVING);
        slosh_setpoint_q31 stop;
        ASSERT_EQ(slosh_ctrl_q31_stop_setpoint(c.get(), &stop), SLOSH_OK);
        EXPECT_TRUE(same_setpoint(stop, session_braking_target(f.qc, o, move.tilt)));
        ASSERT_EQ(slosh_ctrl_q31_step(c.get(), &stop, &o), SLOSH_OK);
        int k = 0;
        for (; k < 6000 && (o.flags & SLOSH_CTRL_MOVING); ++k) {
            slosh_ctrl_q31_step(c.get(), nullptr, &o);
            double v2 = 0, a2 = 0;
            for (int i = 0; i < 3; ++i) {
                v2 += std::pow(std::ldexp(o.centre_vel[i], -L[1]), 2);
                a2 += std::pow(std::ldexp(o.centre_acc[i], -L[2]), 2);
            }
            // Within the active limits to 1e-6 relative plus two LSB (as the fixed tick's property test).
            ASSERT_LE(std::sqrt(v2), kMove.lin.vel * (1 + 1e-6) + std::ldexp(2.0, -L[1])) << "tick " << k;
            ASSERT_LE(std::sqrt(a2), kMove.lin.acc * (1 + 1e-6) + std::ldexp(2.0, -L[2])) << "tick " << k;
            ASSERT_LE(std::fabs(std::ldexp(o.dgamma, -G[1])), kMove.rot.vel * (1 + 1e-6) + std::ldexp(2.0, -G[1]));
            ASSERT_LE(std::fabs(std::ldexp(o.ddgamma, -G[2])), kMove.rot.acc * (1 + 1e-6) + std::ldexp(2.0, -G[2]));
            ASSERT_FALSE(o.flags & (SLOSH_CTRL_REJECTED | SLOSH_CTRL_ESTIMATOR_FAULT));
        }
        EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING) << "did not come to rest";
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(o.centre[i], stop.target[i], 2) << i;
        EXPECT_NEAR(o.gamma, stop.gamma, 2);
    }
    slosh_setpoint_q31 stop;
    EXPECT_EQ(slosh_ctrl_q31_stop_setpoint(nullptr, &stop), SLOSH_E_NULL);
}

// The session and a bare controller in lockstep: the session's ticks are the
// controller's, its timeout tick a tick with slosh_ctrl_q31_stop_setpoint.
TEST(SessionQ31, TimeoutTickIsATickWithTheStopSetpoint)
{
    const Fixed f;
    auto a = f.make(), b = f.make();
    slosh_session_q31 s;
    slosh_session_q31_init(&s, a.get(), 50);
    slosh_setpoint_q31 move;
    slosh_qdesign_setpoint(&kMove, &f.qc, &move);
    slosh_link_frame sp_frame, tick;
    slosh_link_q31_put_setpoint(&move, &sp_frame);
    tick.type = SLOSH_LINK_TICK;
    tick.len = 0;
    slosh_ctrl_q31_output oa, ob;
    ASSERT_EQ(slosh_session_q31_tick(&s, &sp_frame, &oa), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_q31_step(b.get(), &move, &ob), SLOSH_OK);
    ASSERT_TRUE(same_output(oa, ob));
    for (int k = 0; k < 300; ++k) {
        slosh_session_q31_tick(&s, &tick, &oa);
        slosh_ctrl_q31_step(b.get(), nullptr, &ob);
        ASSERT_TRUE(same_output(oa, ob)) << "tick " << k;
    }
    int stopped_at = -1;
    for (int k = 0; k < 3000; ++k) {
        const uint32_t before = s.link.timeouts;
        slosh_session_q31_tick(&s, nullptr, &oa);
        if (s.link.timeouts != before) {
            slosh_setpoint_q31 stop;
            ASSERT_EQ(slosh_ctrl_q31_stop_setpoint(b.get(), &stop), SLOSH_OK);
            ASSERT_EQ(slosh_ctrl_q31_step(b.get(), &stop, &ob), SLOSH_OK);
            stopped_at = k;
        } else {
            slosh_ctrl_q31_step(b.get(), nullptr, &ob);
        }
        ASSERT_TRUE(same_output(oa, ob)) << "tick " << k;
    }
    EXPECT_EQ(stopped_at, 49);
    EXPECT_EQ(s.link.timeouts, 1u);
    EXPECT_FALSE(oa.flags & SLOSH_CTRL_MOVING);
}

// The same frames through both sessions give the same counters and statuses.
TEST(SessionQ31, CountersMatchTheFloatSession)
{
    const Fixed f;
    auto cq = f.make();
    auto cd = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_init(cd.get(), &f.cfg), SLOSH_OK);
    slosh_session_q31 sq;
    slosh_session sd;
    slosh_session_q31_init(&sq, cq.get(), 20);
    slosh_session_init(&sd, cd.get(), 20);
    EXPECT_EQ(sq.link.timeout_ticks, sd.link.timeout_ticks);
    slosh_setpoint bad = kMove;
    bad.target[0] = 2.0;  // outside the workspace: refused by both ticks
    slosh_setpoint_q31 good_q, bad_q;
    slosh_qdesign_setpoint(&kMove, &f.qc, &good_q);
    slosh_qdesign_setpoint(&bad, &f.qc, &bad_q);
    slosh_link_frame fq[4], fd[4];
    slosh_link_q31_put_setpoint(&good_q, &fq[0]);
    slosh_link_put_setpoint(&kMove, &fd[0]);
    slosh_link_q31_put_setpoint(&bad_q, &fq[1]);
    slosh_link_put_setpoint(&bad, &fd[1]);
    fq[2] = fd[2] = fq[0];
    fq[2].len = fd[2].len = 3;  // truncated payload
    fq[3].type = fd[3].type = SLOSH_LINK_TICK;
    fq[3].len = fd[3].len = 0;
    const int script[] = {0, 3, 3, 1, -1, -1, 2, 3, 1, -1};
    for (int k = 0; k < 200; ++k) {
        const int i = k < 10 ? script[k] : (k % 50 == 0 ? 3 : -1);
        slosh_ctrl_q31_output oq;
        slosh_ctrl_output od;
        const slosh_status a = slosh_session_q31_tick(&sq, i < 0 ? nullptr : &fq[i], &oq);
        const slosh_status b = slosh_session_tick(&sd, i < 0 ? nullptr : &fd[i], &od);
        ASSERT_EQ(a, b) << "tick " << k;
        ASSERT_EQ(oq.flags & SLOSH_CTRL_REJECTED, od.flags & SLOSH_CTRL_REJECTED) << "tick " << k;
    }
    EXPECT_EQ(sq.link.rejected_setpoints, 2u);
    EXPECT_EQ(sq.link.bad_frames, 1u);
    EXPECT_GE(sq.link.timeouts, 1u);
    EXPECT_EQ(sq.link.rejected_setpoints, sd.link.rejected_setpoints);
    EXPECT_EQ(sq.link.bad_frames, sd.link.bad_frames);
    EXPECT_EQ(sq.link.timeouts, sd.link.timeouts);
    EXPECT_EQ(sq.link.silent_ticks, sd.link.silent_ticks);
}
