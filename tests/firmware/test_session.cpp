// Link session: frames to ticks, rejected frames counted, and the command
// timeout that brings the container to rest within its limits.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "slosh/slosh_session.h"

namespace {
double norm3(const double *v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// A controller with the default configuration and a session on it.
struct SessionTest : ::testing::Test {
    slosh_ctrl_config cfg;
    std::unique_ptr<slosh_ctrl> c = std::make_unique<slosh_ctrl>();
    slosh_session s;
    void start(unsigned long timeout_ticks)
    {
        slosh_container water;
        slosh_container_water(&water, 0.049, 0.078);
        slosh_ctrl_config_default(&cfg, &water);
        ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
        slosh_session_init(&s, c.get(), timeout_ticks);
    }
};
}  // namespace

TEST_F(SessionTest, SilentHostStopsTheMoveSmoothly)
{
    start(100);
    const slosh_setpoint sp{{0.8, 0, 0}, 1.0, {0.6, 2.0, 20, 0}, {3, 10, 100, 0}, 1};
    slosh_link_frame f;
    slosh_link_put_setpoint(&sp, &f);
    slosh_ctrl_output o;
    ASSERT_EQ(slosh_session_tick(&s, &f, &o), SLOSH_OK);
    slosh_link_frame tick;
    tick.type = SLOSH_LINK_TICK;
    tick.len = 0;
    for (int k = 0; k < 400; ++k) slosh_session_tick(&s, &tick, &o);  // the host keeps ticking
    ASSERT_TRUE(o.flags & SLOSH_CTRL_MOVING);
    const double x_at_silence = o.centre[0];
    EXPECT_LT(x_at_silence, 0.5);
    // The host falls silent mid-move: 99 more ticks toward the target, then the stop.
    double prev_v[3] = {o.centre_vel[0], o.centre_vel[1], o.centre_vel[2]};
    int k = 0;
    for (; k < 5000; ++k) {
        slosh_session_tick(&s, nullptr, &o);
        double dv[3];
        for (int i = 0; i < 3; ++i) dv[i] = o.centre_vel[i] - prev_v[i], prev_v[i] = o.centre_vel[i];
        ASSERT_LE(norm3(o.centre_vel), 0.6 * (1 + 1e-6));
        ASSERT_LE(norm3(o.centre_acc), 2.0 * (1 + 1e-6));
        ASSERT_LE(norm3(dv), 2.0e-3 * (1 + 1e-6));
        ASSERT_TRUE(std::isfinite(o.position[0]) && std::isfinite(o.eta_pmd));
        if (k == 98) {
            EXPECT_EQ(s.link.timeouts, 0u);
        }
        if (!(o.flags & SLOSH_CTRL_MOVING)) break;
    }
    EXPECT_EQ(s.link.timeouts, 1u);
    EXPECT_LT(k, 3000) << "did not come to rest";
    EXPECT_LT(o.centre[0], 0.8 - 0.05) << "stopped short of the old target";
    EXPECT_GT(o.centre[0], x_at_silence);
    // A valid frame ends the stop; the next setpoint is followed again.
    slosh_setpoint sp2 = sp;
    sp2.target[0] = 0.2;
    slosh_link_put_setpoint(&sp2, &f);
    ASSERT_EQ(slosh_session_tick(&s, &f, &o), SLOSH_OK);
    for (int j = 0; j < 6000; ++j) slosh_session_tick(&s, &tick, &o);
    EXPECT_NEAR(o.centre[0], 0.2, 1e-7);  // the link carries single precision
}

TEST_F(SessionTest, BadFramesAndRejectedSetpointsAreCounted)
{
    start(0);
    EXPECT_EQ(s.link.timeout_ticks, 100u);  // default
    slosh_setpoint sp{{NAN, 0, 0}, 0, cfg.lin, cfg.rot, 1};
    slosh_link_frame f;
    slosh_link_put_setpoint(&sp, &f);
    slosh_ctrl_output o;
    EXPECT_EQ(slosh_session_tick(&s, &f, &o), SLOSH_E_NONFINITE);
    EXPECT_EQ(s.link.rejected_setpoints, 1u);
    f.type = SLOSH_LINK_OUTPUT;
    slosh_session_tick(&s, &f, &o);
    f.type = SLOSH_LINK_SETPOINT;
    f.len = 10;
    slosh_session_tick(&s, &f, &o);
    EXPECT_EQ(s.link.bad_frames, 2u);
    EXPECT_TRUE(std::isfinite(o.position[0]));
}

// The session and a bare controller in lockstep: the session's ticks are the
// controller's, and its timeout tick is a tick with slosh_ctrl_stop_setpoint.
TEST_F(SessionTest, TimeoutTickIsATickWithTheStopSetpoint)
{
    start(50);
    auto b = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_init(b.get(), &cfg), SLOSH_OK);
    const slosh_setpoint sp{{0.8, 0.2, 0}, 1.0, {0.6, 2.0, 20, 0}, {3, 10, 100, 0}, 1};
    slosh_link_frame f;
    slosh_link_put_setpoint(&sp, &f);
    slosh_setpoint wire;  // the setpoint as the link carries it (single precision)
    ASSERT_EQ(slosh_link_get_setpoint(&f, &wire), SLOSH_OK);
    auto same = [](const slosh_ctrl_output &x, const slosh_ctrl_output &y) {
        for (int i = 0; i < 3; ++i)
            if (x.position[i] != y.position[i] || x.centre[i] != y.centre[i] || x.centre_vel[i] != y.centre_vel[i])
                return false;
        return x.gamma == y.gamma && x.dgamma == y.dgamma && x.eta_pmd == y.eta_pmd && x.eta_pen == y.eta_pen &&
               x.flags == y.flags;
    };
    slosh_ctrl_output oa, ob;
    ASSERT_EQ(slosh_session_tick(&s, &f, &oa), SLOSH_OK);
    ASSERT_EQ(slosh_ctrl_step(b.get(), &wire, &ob), SLOSH_OK);
    ASSERT_TRUE(same(oa, ob));
    int stopped_at = -1;
    for (int k = 0; k < 3000; ++k) {
        const uint32_t before = s.link.timeouts;
        slosh_session_tick(&s, k < 300 ? &f : nullptr, &oa);  // the same setpoint again, then silence
        if (s.link.timeouts != before) {
            slosh_setpoint stop;
            ASSERT_EQ(slosh_ctrl_stop_setpoint(b.get(), &stop), SLOSH_OK);
            ASSERT_EQ(slosh_ctrl_step(b.get(), &stop, &ob), SLOSH_OK);
            stopped_at = k;
        } else {
            slosh_ctrl_step(b.get(), k < 300 ? &wire : nullptr, &ob);
        }
        ASSERT_TRUE(same(oa, ob)) << "tick " << k;
    }
    EXPECT_EQ(stopped_at, 349);
    EXPECT_EQ(s.link.timeouts, 1u);
    EXPECT_FALSE(oa.flags & SLOSH_CTRL_MOVING);
}
