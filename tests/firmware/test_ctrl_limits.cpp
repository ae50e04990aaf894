// Limits of the controller tick in both builds: setpoints whose FIR stages
// could never be held are refused with a status code before any length is
// converted to an integer (under the sanitizer preset a float-to-int overflow
// aborts the test), and predicted heights above the container's range set
// SLOSH_CTRL_HEIGHT_RANGE in the float and the fixed tick alike.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_qdesign.h"

namespace {

constexpr double kR = 0.049, kH = 0.078;

slosh_ctrl_config paper_config()
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, kR, kH);
    slosh_ctrl_config_default(&cfg, &water);
    return cfg;
}

// Uncompensated: no tilt, so the line move sloshes.
slosh_setpoint line_setpoint(const slosh_ctrl_config &cfg)
{
    return {{0.3, 0.0, 0.0}, 0.0, cfg.lin, cfg.rot, 0};
}

struct RangeRun {
    long flagged_float = 0, flagged_fixed = 0, flag_mismatch = 0;
    double peak_pmd = 0, peak_pen = 0;
};

// The line move in both ticks; counts the ticks flagged HEIGHT_RANGE.
RangeRun run_line(const slosh_ctrl_config &cfg)
{
    RangeRun r;
    slosh_ctrl_q31_config qc;
    EXPECT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    auto fd = std::make_unique<slosh_ctrl>();
    auto fq = std::make_unique<slosh_ctrl_q31>();
    EXPECT_EQ(slosh_ctrl_init(fd.get(), &cfg), SLOSH_OK);
    EXPECT_EQ(slosh_ctrl_q31_init(fq.get(), &qc), SLOSH_OK);
    const slosh_setpoint sp = line_setpoint(cfg);
    slosh_setpoint_q31 spq;
    slosh_qdesign_setpoint(&sp, &qc, &spq);
    for (long k = 0; k < 3000; ++k) {
        slosh_ctrl_output od;
        slosh_ctrl_q31_output oq;
        EXPECT_EQ(slosh_ctrl_step(fd.get(), k == 0 ? &sp : nullptr, &od), SLOSH_OK);
        EXPECT_EQ(slosh_ctrl_q31_step(fq.get(), k == 0 ? &spq : nullptr, &oq), SLOSH_OK);
        const bool a = (od.flags & SLOSH_CTRL_HEIGHT_RANGE) != 0, b = (oq.flags & SLOSH_CTRL_HEIGHT_RANGE) != 0;
        r.flagged_float += a;
        r.flagged_fixed += b;
        r.flag_mismatch += (a != b);
        r.peak_pmd = std::fmax(r.peak_pmd, od.eta_pmd);
        r.peak_pen = std::fmax(r.peak_pen, od.eta_pen);
    }
    return r;
}

}  // namespace

// vel = 1e-9 m/s for 0.3 m is a first stage of 3e8 s (3e11 samples at 1 kHz),
// rot.vel = 1e-12 rad/s for 1 rad is 1e15 samples: far beyond any int and any
// buffer. Both must be refused, leaving the tick at rest where it was.
TEST(CtrlLimits, StagesLongerThanAnyBufferAreRefusedBeforeTheyAreConverted)
{
    const slosh_ctrl_config cfg = paper_config();
    auto c = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
    slosh_ctrl_output o;
    slosh_setpoint slow = line_setpoint(cfg);
    slow.lin.vel = 1e-9;
    EXPECT_EQ(slosh_ctrl_check_setpoint(c.get(), &slow), SLOSH_OK);  // the limits alone are fine
    EXPECT_EQ(slosh_ctrl_step(c.get(), &slow, &o), SLOSH_E_RANGE);
    EXPECT_TRUE(o.flags & SLOSH_CTRL_REJECTED);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
    slosh_setpoint spin = line_setpoint(cfg);
    spin.target[0] = 0.0;
    spin.gamma = 1.0;
    spin.rot.vel = 1e-12;
    EXPECT_EQ(slosh_ctrl_step(c.get(), &spin, &o), SLOSH_E_RANGE);
    // A tiny jerk limit pools all three stages to (h/j)^(1/3): also refused.
    slosh_setpoint jerky = line_setpoint(cfg);
    jerky.lin.jerk = 1e-12;
    EXPECT_EQ(slosh_ctrl_step(c.get(), &jerky, &o), SLOSH_E_RANGE);
    for (int k = 0; k < 10; ++k) slosh_ctrl_step(c.get(), nullptr, &o);
    EXPECT_FALSE(o.flags & SLOSH_CTRL_MOVING);
    EXPECT_EQ(o.centre[0], cfg.initial_position[0]);
    EXPECT_EQ(o.gamma, cfg.initial_gamma);
    // A slow move whose first stage only outgrows the buffer is still taken (shortened).
    slosh_setpoint slowish = line_setpoint(cfg);
    slowish.lin.vel = 0.02;  // T1 = 15 s: 45 000 values, more than the 16 384 of the buffer
    EXPECT_EQ(slosh_ctrl_step(c.get(), &slowish, &o), SLOSH_OK);
    EXPECT_TRUE(o.flags & SLOSH_CTRL_MOVING);
}

TEST(CtrlLimits, FixedTickRefusesTheSameStages)
{
    const slosh_ctrl_config cfg = paper_config();
    slosh_ctrl_q31_config qc;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    auto fq = std::make_unique<slosh_ctrl_q31>();
    ASSERT_EQ(slosh_ctrl_q31_init(fq.get(), &qc), SLOSH_OK);
    const slosh_setpoint line = line_setpoint(cfg);
    slosh_setpoint_q31 spq;
    slosh_qdesign_setpoint(&line, &qc, &spq);
    spq.lin.vel = 1;  // one LSB: 2^-28 m/s, a first stage of 8e10 samples
    slosh_ctrl_q31_output oq;
    EXPECT_EQ(slosh_ctrl_q31_step(fq.get(), &spq, &oq), SLOSH_E_RANGE);
    EXPECT_TRUE(oq.flags & SLOSH_CTRL_REJECTED);
    // The float tick, given the same limit, refuses it too.
    auto fd = std::make_unique<slosh_ctrl>();
    ASSERT_EQ(slosh_ctrl_init(fd.get(), &cfg), SLOSH_OK);
    slosh_setpoint sp = line_setpoint(cfg);
    sp.lin.vel = std::ldexp(1.0, -qc.lin_fmt.level_shift[1]);
    slosh_ctrl_output od;
    EXPECT_EQ(slosh_ctrl_step(fd.get(), &sp, &od), SLOSH_E_RANGE);
}

TEST(CtrlLimits, HeightLimitIsTheFillHeightOrTheFreeboard)
{
    slosh_container c;
    slosh_container_water(&c, kR, kH);
    slosh_params p;
    ASSERT_EQ(slosh_params_compute(&c, 3, &p), SLOSH_OK);
    EXPECT_DOUBLE_EQ(slosh_height_limit(&p, 0.0), kH);         // rim unknown
    EXPECT_DOUBLE_EQ(slosh_height_limit(&p, 0.200), kH);       // 122 mm freeboard: the model range binds
    EXPECT_NEAR(slosh_height_limit(&p, 0.100), 0.022, 1e-15);  // 22 mm freeboard binds
}

// The paper container on an uncompensated 0.3 m line at the default limits,
// no zero-placing stage: with no rim given the prediction stays far below the
// fill height and nothing is flagged; with the rim at half the peak above the
// liquid the prediction crosses the freeboard in both builds.
TEST(CtrlLimits, HeightsAboveTheRangeAreFlaggedInBothBuilds)
{
    slosh_ctrl_config cfg = paper_config();
    cfg.zero_mode_periods = 0;
    const RangeRun free = run_line(cfg);
    EXPECT_GT(free.peak_pmd, 0.001);
    EXPECT_LT(free.peak_pmd, kH);
    EXPECT_EQ(free.flagged_float, 0);
    EXPECT_EQ(free.flagged_fixed, 0);
    cfg.rim_height = kH + 0.5 * std::fmax(free.peak_pmd, free.peak_pen);
    const RangeRun tight = run_line(cfg);
    EXPECT_GT(tight.flagged_float, 0);
    // Quantised heights (within 1e-6 m of the float ones) may cross the limit a tick apart.
    EXPECT_NEAR(tight.flagged_fixed, tight.flagged_float, 2);
    EXPECT_LE(tight.flag_mismatch, 2);
    std::printf("ticks above a freeboard of half the peak: float %ld, fixed %ld (peaks PMD %.2f mm, PEN %.2f mm)\n",
                tight.flagged_float, tight.flagged_fixed, tight.peak_pmd * 1e3, tight.peak_pen * 1e3);
}

TEST(CtrlLimits, RimBelowTheLiquidIsRefused)
{
    slosh_ctrl_config cfg = paper_config();
    auto c = std::make_unique<slosh_ctrl>();
    cfg.rim_height = kH;  // the rim must stand above the liquid
    EXPECT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_E_RANGE);
    cfg.rim_height = -0.1;
    EXPECT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_E_RANGE);
    cfg.rim_height = NAN;
    EXPECT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_E_NONFINITE);
    slosh_ctrl_q31_config qc;
    EXPECT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_E_NONFINITE);
}
