// test_msg_check.cpp - the nodes' URL rules and the content checks of
// received messages (sim/nodes/node_common.h, msg_check.h), against
// hand-made messages: a valid one passes, each corruption is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "msg_check.h"
#include "node_common.h"
#include "slosh/slosh_ctrl_flags.h"

namespace {

TEST(NodeUrl, OnlyLoopbackTcpqMemqAndFiles)
{
    char why[160];
    EXPECT_TRUE(slosh_node_url_allowed("tcpq://127.0.0.1:7700", why, sizeof why));
    EXPECT_TRUE(slosh_node_url_allowed("memq://", why, sizeof why));
    EXPECT_TRUE(slosh_node_url_allowed("file:///tmp/run.lcmlog?mode=w", why, sizeof why));
    for (const char *bad : {"", "udpm://239.255.76.67:7667?ttl=0", "tcpq://localhost:7700", "tcpq://0.0.0.0:7700",
                            "tcpq://127.0.0.1:0", "tcpq://127.0.0.1:70000", "tcpq://127.0.0.1:77x", "tcpq://127.0.0.1:",
                            "file://", "mpudpm://"}) {
        EXPECT_FALSE(slosh_node_url_allowed(bad, why, sizeof why)) << bad;
        EXPECT_GT(std::strlen(why), 10u) << bad;
    }
    EXPECT_FALSE(slosh_node_url_allowed(nullptr, why, sizeof why));
    EXPECT_EQ(slosh_node_lcm_create("udpm://239.255.76.67:7667", why, sizeof why), nullptr);
}

slosh_ctrl_output_t valid_output()
{
    slosh_ctrl_output_t m;
    std::memset(&m, 0, sizeof m);
    m.tick = 12;
    m.utime = 12000;
    m.quat[0] = 1;
    m.n_containers = 1;
    m.position[0] = 0.3;
    m.eta_pmd = m.eta_predicted[0] = 0.01;
    m.flags = SLOSH_CTRL_MOVING | SLOSH_CTRL_LAW;
    return m;
}

TEST(MsgCheck, ControllerOutput)
{
    const slosh_ctrl_output_t ok = valid_output();
    EXPECT_EQ(slosh_msg_check_ctrl_output(&ok), nullptr);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto refused = [](slosh_ctrl_output_t m) { return slosh_msg_check_ctrl_output(&m) != nullptr; };
    slosh_ctrl_output_t m = ok;
    m.velocity[1] = nan;
    EXPECT_TRUE(refused(m));
    m = ok;
    m.eta_predicted[7] = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(refused(m));
    m = ok;
    m.quat[0] = 0.9;  // not unit
    EXPECT_TRUE(refused(m));
    m = ok;
    m.flags = 1 << 20;  // no such flag
    EXPECT_TRUE(refused(m));
    m = ok;
    m.n_containers = 9;
    EXPECT_TRUE(refused(m));
    m = ok;
    m.tick = -1;
    EXPECT_TRUE(refused(m));
    m = ok;
    m.position[2] = 1e3;  // far outside any arm
    EXPECT_TRUE(refused(m));
}

TEST(MsgCheck, BatchTicksMustBeConsecutive)
{
    static slosh_ctrl_output_batch_t b;
    std::memset(&b, 0, sizeof b);
    b.tick = 12;
    b.utime = 12000;
    b.count = 3;
    for (int i = 0; i < 100; ++i) {
        b.out[i] = valid_output();
        b.out[i].tick = 12 + i;
    }
    EXPECT_EQ(slosh_msg_check_ctrl_output_batch(&b), nullptr);
    b.out[1].tick = 14;
    EXPECT_NE(slosh_msg_check_ctrl_output_batch(&b), nullptr);
    b.out[1].tick = 13;
    b.count = 101;
    EXPECT_NE(slosh_msg_check_ctrl_output_batch(&b), nullptr);
}

TEST(MsgCheck, SetpointStepAndTime)
{
    slosh_setpoint_t s;
    std::memset(&s, 0, sizeof s);
    s.tick = 5;
    s.utime = 5000;
    s.lin = {0.5, 1.0, 10.0, 0.0};
    s.rot = {1.0, 2.0, 20.0, 0.0};
    s.tilt = 1;
    EXPECT_EQ(slosh_msg_check_setpoint(&s), nullptr);
    s.lin.acc = 0;
    EXPECT_NE(slosh_msg_check_setpoint(&s), nullptr);
    s.lin.acc = 1;
    s.tilt = 2;
    EXPECT_NE(slosh_msg_check_setpoint(&s), nullptr);
    slosh_step_t st{5000, 5, 1, 1, 0};
    EXPECT_EQ(slosh_msg_check_step(&st), nullptr);
    st.count = 0;
    EXPECT_NE(slosh_msg_check_step(&st), nullptr);
    st.count = 1;
    st.run_id = 0;
    EXPECT_NE(slosh_msg_check_step(&st), nullptr);
    EXPECT_TRUE(slosh_msg_time_consistent(5000, 5, 1e-3));
    EXPECT_FALSE(slosh_msg_time_consistent(5001, 5, 1e-3));
}

}  // namespace
