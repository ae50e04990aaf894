// Online planner (slosh_planner.h): order-4 design through the planner, and
// the stage-length rule: a stage that could never be held is refused before
// any length becomes an integer, the longest stage outgrowing the buffer is
// shortened and the move spread out within the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "slosh/slosh_planner.h"

// Order 4 (a snap limit) through the planner: five derivative levels, all
// within their limits, and the snap limit reached.
TEST(Planner, FourthOrderRespectsSnapLimit)
{
    std::vector<double> mem(40000);
    const slosh_planner_config cfg = {3, 4, 1e-3, 0.0, mem.data(), mem.size()};
    const slosh_limits lim = {0.8, 3.0, 30.0, 600.0};
    slosh_planner p;
    const double x0[3] = {0, 0, 0}, goal[3] = {0.3, 0.4, 0};
    ASSERT_EQ(slosh_planner_init(&p, &cfg, x0, &lim), SLOSH_OK);
    ASSERT_EQ(slosh_planner_set_target(&p, goal, &lim), SLOSH_OK);
    EXPECT_EQ(p.n_stages, 4);
    double peak[5] = {0, 0, 0, 0, 0};
    for (int k = 0; k < 3000; ++k) {
        ASSERT_EQ(slosh_planner_step(&p), SLOSH_OK);
        for (int d = 1; d <= 4; ++d)
            peak[d] = std::max(peak[d], std::sqrt(p.fir.out[d][0] * p.fir.out[d][0] + p.fir.out[d][1] * p.fir.out[d][1]));
    }
    EXPECT_LE(peak[1], lim.vel * (1 + 1e-6));
    EXPECT_LE(peak[2], lim.acc * (1 + 1e-6));
    EXPECT_LE(peak[3], lim.jerk * (1 + 1e-6));
    EXPECT_LE(peak[4], lim.snap * (1 + 1e-6));
    EXPECT_GT(peak[4], 0.9 * lim.snap);
    EXPECT_FALSE(slosh_planner_moving(&p));
    const slosh_limits no_snap = {0.8, 3.0, 30.0, 0.0};
    EXPECT_EQ(slosh_planner_check_target(&p, x0, &no_snap), SLOSH_E_RANGE);
}

TEST(Planner, StagesBeyondTheLengthLimitAreRefusedBeforeConversion)
{
    std::vector<double> mem(16384);
    const slosh_planner_config cfg = {3, 3, 1e-3, 0.0, mem.data(), mem.size()};
    const slosh_limits lim = {1.0, 3.0, 40.0, 0.0};
    slosh_planner p;
    const double x0[3] = {0, 0, 0}, goal[3] = {0.3, 0, 0};
    ASSERT_EQ(slosh_planner_init(&p, &cfg, x0, &lim), SLOSH_OK);
    // T1 = 0.3 m / v: 2^30 samples at 1 kHz is v = 0.3 / 1.07e6 = 2.8e-7 m/s.
    for (double v : {1e-9, 1e-7, 1e-300}) {
        const slosh_limits slow = {v, 3.0, 40.0, 0.0};
        EXPECT_EQ(slosh_planner_check_target(&p, goal, &slow), SLOSH_E_RANGE) << v;
        EXPECT_EQ(slosh_planner_set_target(&p, goal, &slow), SLOSH_E_RANGE) << v;
    }
    EXPECT_FALSE(slosh_planner_moving(&p));
    // 1e-6 m/s: 3e8 samples, within the limit; the first stage is shortened
    // to the buffer and the limiter moves at the velocity limit.
    const slosh_limits slow = {1e-6, 3.0, 40.0, 0.0};
    ASSERT_EQ(slosh_planner_set_target(&p, goal, &slow), SLOSH_OK);
    EXPECT_LE(static_cast<size_t>(p.fir.stage[0].len) * 3, mem.size());
    for (int k = 0; k < 2000; ++k) ASSERT_EQ(slosh_planner_step(&p), SLOSH_OK);
    EXPECT_LE(std::fabs(p.fir.out[1][0]), 1e-6 * (1 + 1e-6));
    EXPECT_GT(p.fir.out[0][0], 0.0);
}
