// The controller tick's estimator preset (slosh_ctrl_estimator): the default
// configuration chooses the calibrated estimator; under it the tick's PMD
// height is, tick for tick, that of a multirate estimator of its own set up
// with the calibrated liquid rotation and terms and fed the samples the tick
// fed its estimator (both twins); under the published preset the tick's
// estimator is the multirate estimator without options. The motion (pose,
// rates) and the PEN height do not depend on the preset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_fx.h"
#include "slosh/slosh_qdesign.h"

namespace {

slosh_ctrl_config water_config()
{
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, &water);
    return cfg;
}

// A move with a rotation, a retarget and a tilt switch at rest: the
// container turns (the spin damping and the liquid's frame act) and
// accelerates laterally (the static correction acts).
slosh_setpoint setpoint_at(long k, bool *send)
{
    slosh_setpoint sp{{0.3, -0.2, 0.05}, 2.5, {0.8, 2.5, 30, 0}, {3.0, 15.0, 300, 0}, 1};
    *send = true;
    if (k == 0) return sp;
    if (k == 900) {
        sp.target[0] = -0.1;
        sp.gamma = -1.0;
        return sp;
    }
    if (k == 3500) {
        sp.target[1] = 0.25;
        sp.tilt = 0;
        return sp;
    }
    *send = false;
    return sp;
}

constexpr long kTicks = 6000;

}  // namespace

TEST(CtrlEstimator, DefaultIsTheCalibratedPreset)
{
    const slosh_ctrl_config cfg = water_config();
    EXPECT_EQ(cfg.estimator, SLOSH_CTRL_ESTIMATOR_CALIBRATED);
    slosh_liquid_config liquid;
    slosh_calibration cal;
    ASSERT_EQ(slosh_ctrl_estimator_terms(SLOSH_CTRL_ESTIMATOR_CALIBRATED, &liquid, &cal), SLOSH_OK);
    EXPECT_EQ(liquid.rotation, SLOSH_LIQUID_VISCOUS);
    EXPECT_EQ(liquid.spin_up_time, 0.0);  // t99 = R^2 / nu
    EXPECT_EQ(0, std::memcmp(&cal, &slosh_calibration_tick, sizeof cal));
    ASSERT_EQ(slosh_ctrl_estimator_terms(SLOSH_CTRL_ESTIMATOR_PUBLISHED, &liquid, &cal), SLOSH_OK);
    EXPECT_EQ(liquid.rotation, SLOSH_LIQUID_CONTAINER);
    EXPECT_TRUE(slosh_calibration_is_off(&cal));
    EXPECT_EQ(slosh_ctrl_estimator_terms(static_cast<slosh_ctrl_estimator>(2), &liquid, &cal), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_ctrl_estimator_terms(SLOSH_CTRL_ESTIMATOR_PUBLISHED, nullptr, &cal), SLOSH_E_NULL);
    // Not a preset: refused by both ticks and the designer.
    slosh_ctrl_config bad = cfg;
    bad.estimator = static_cast<slosh_ctrl_estimator>(2);
    auto c = std::make_unique<slosh_ctrl>();
    EXPECT_EQ(slosh_ctrl_init(c.get(), &bad), SLOSH_E_RANGE);
    slosh_ctrl_q31_config qc;
    EXPECT_EQ(slosh_qdesign_ctrl(&bad, nullptr, nullptr, &qc), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    EXPECT_EQ(qc.estimator, SLOSH_CTRL_ESTIMATOR_CALIBRATED);
    qc.estimator = static_cast<slosh_ctrl_estimator>(-1);
    auto q = std::make_unique<slosh_ctrl_q31>();
    EXPECT_EQ(slosh_ctrl_q31_init(q.get(), &qc), SLOSH_E_RANGE);
}

// The fixed configuration carries the calibration designed for its PMD
// estimator: the unit-free constants checked against slosh_calibration_tick.
TEST(CtrlEstimator, FixedConfigurationCarriesTheDesignedCalibration)
{
    const slosh_ctrl_config cfg = water_config();
    slosh_ctrl_q31_config qc;
    ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
    const int F = qc.pmd.fmt.frac_bits;
    const slosh_calibration &t = slosh_calibration_tick;
    EXPECT_EQ(qc.pmd_liquid.rotation, SLOSH_LIQUID_VISCOUS);
    EXPECT_GT(qc.pmd_liquid.rate, 0);
    EXPECT_EQ(qc.pmd_cal.spin_gain, std::lround(std::ldexp(2.0 * t.spin_damping, F)));
    EXPECT_EQ(qc.pmd_cal.height_gain, std::lround(std::ldexp(t.height_gain, F)));
    EXPECT_EQ(qc.pmd_cal.static_correction, t.static_correction);
    EXPECT_EQ(qc.pmd_cal.axis_heights, t.axis_heights);
    slosh_params p;
    ASSERT_EQ(slosh_params_compute(&cfg.container, 3, &p), SLOSH_OK);
    double share = 1.0;
    for (int n = 0; n < 3; ++n) {
        share -= 2.0 / (p.mode[n].xi * p.mode[n].xi - 1.0);
        const double g = std::ldexp(qc.pmd.mode[n].height_gain, -F);
        EXPECT_NEAR(qc.pmd_cal.drag_gain[n], std::ldexp(2.0 * t.drag_damping * g, F), 1.0) << n;
    }
    EXPECT_NEAR(qc.pmd_cal.static_share, std::ldexp(share, F), 1.0);
    EXPECT_GT(qc.pmd_cal.residual, 0);
    // Published: the container's rotation and every term off.
    slosh_ctrl_config pub = cfg;
    pub.estimator = SLOSH_CTRL_ESTIMATOR_PUBLISHED;
    ASSERT_EQ(slosh_qdesign_ctrl(&pub, nullptr, nullptr, &qc), SLOSH_OK);
    EXPECT_EQ(qc.estimator, SLOSH_CTRL_ESTIMATOR_PUBLISHED);
    EXPECT_EQ(qc.pmd_liquid.rotation, SLOSH_LIQUID_CONTAINER);
    slosh_calibration_q31 off;
    slosh_calibration_q31_off(&off);
    EXPECT_EQ(0, std::memcmp(&qc.pmd_cal, &off, sizeof off));
}

// Float twin (the double build): the tick's PMD height against a multirate
// estimator of its own under each preset, fed the tick's samples.
TEST(CtrlEstimator, TickEstimatorIsTheMultirateEstimatorOfItsPreset)
{
    double peak[2] = {0, 0};
    std::unique_ptr<slosh_ctrl_output[]> outs[2];
    for (int preset = 0; preset < 2; ++preset) {
        slosh_ctrl_config cfg = water_config();
        cfg.estimator = preset ? SLOSH_CTRL_ESTIMATOR_CALIBRATED : SLOSH_CTRL_ESTIMATOR_PUBLISHED;
        auto c = std::make_unique<slosh_ctrl>();
        ASSERT_EQ(slosh_ctrl_init(c.get(), &cfg), SLOSH_OK);
        // The reference: the tick's schedule and configuration, its first sample.
        auto ref = std::make_unique<slosh_multirate>();
        const slosh_estimator_config pmd = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
        ASSERT_EQ(slosh_multirate_init(ref.get(), &c->params, &pmd, cfg.dt, &slosh_multirate_tick_pmd, &c->pmd.est.last),
                  SLOSH_OK);
        if (preset) {
            const slosh_liquid_config viscous = {SLOSH_LIQUID_VISCOUS, 0.0};
            ASSERT_EQ(slosh_multirate_set_liquid(ref.get(), &viscous), SLOSH_OK);
            ASSERT_EQ(slosh_multirate_set_calibration(ref.get(), &slosh_calibration_tick), SLOSH_OK);
        }
        outs[preset].reset(new slosh_ctrl_output[kTicks]);
        long differ = 0;
        for (long k = 0; k < kTicks; ++k) {
            bool send;
            const slosh_setpoint sp = setpoint_at(k, &send);
            slosh_ctrl_output &o = outs[preset][k];
            const slosh_status st = slosh_ctrl_step(c.get(), send ? &sp : nullptr, &o);
            if (send) {
                ASSERT_EQ(st, SLOSH_OK) << k;
            }
            ASSERT_FALSE(o.flags & SLOSH_CTRL_ESTIMATOR_FAULT) << k;
            ASSERT_EQ(slosh_multirate_step(ref.get(), &c->pmd.est.last), SLOSH_OK) << k;
            double eta;
            ASSERT_EQ(slosh_multirate_height(ref.get(), &eta, nullptr), SLOSH_OK);
            differ += eta != o.eta_pmd;
            peak[preset] = std::fmax(peak[preset], o.eta_pmd);
        }
        EXPECT_EQ(differ, 0) << "preset " << preset;
        EXPECT_EQ(c->pmd.est.calibrated, preset);
        EXPECT_EQ(c->pmd.est.liquid.rotation, preset ? SLOSH_LIQUID_VISCOUS : SLOSH_LIQUID_CONTAINER);
    }
    // The same motion under both presets, the PEN height too; the PMD heights differ.
    long motion_differs = 0, pen_differs = 0, pmd_differs = 0;
    for (long k = 0; k < kTicks; ++k) {
        const slosh_ctrl_output &a = outs[0][k], &b = outs[1][k];
        for (int i = 0; i < 3; ++i)
            motion_differs += a.position[i] != b.position[i] || a.acceleration[i] != b.acceleration[i] ||
                              a.omega[i] != b.omega[i] || a.domega[i] != b.domega[i];
        motion_differs += a.flags != b.flags;
        pen_differs += a.eta_pen != b.eta_pen;
        pmd_differs += a.eta_pmd != b.eta_pmd;
    }
    EXPECT_EQ(motion_differs, 0);
    EXPECT_EQ(pen_differs, 0);
    EXPECT_GT(pmd_differs, kTicks / 2);
    std::printf("peak PMD height: published %.3f mm, calibrated %.3f mm\n", peak[0] * 1e3, peak[1] * 1e3);
    EXPECT_GT(peak[0], 5e-3);  // a motion that sloshes
}

// Fixed twin: the same against a slosh_multirate_q31 set up from the designed
// configuration's pmd, pmd_liquid and pmd_cal.
TEST(CtrlEstimator, FixedTickEstimatorIsTheMultirateEstimatorOfItsPreset)
{
    int32_t peak[2] = {0, 0};
    for (int preset = 0; preset < 2; ++preset) {
        slosh_ctrl_config cfg = water_config();
        cfg.estimator = preset ? SLOSH_CTRL_ESTIMATOR_CALIBRATED : SLOSH_CTRL_ESTIMATOR_PUBLISHED;
        slosh_ctrl_q31_config qc;
        ASSERT_EQ(slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &qc), SLOSH_OK);
        auto c = std::make_unique<slosh_ctrl_q31>();
        ASSERT_EQ(slosh_ctrl_q31_init(c.get(), &qc), SLOSH_OK);
        auto ref = std::make_unique<slosh_multirate_q31>();
        ASSERT_EQ(slosh_multirate_q31_init(ref.get(), &qc.pmd, &slosh_multirate_tick_pmd, &c->pmd.est.last), SLOSH_OK);
        if (preset) {
            ASSERT_EQ(slosh_multirate_q31_set_liquid(ref.get(), &qc.pmd_liquid), SLOSH_OK);
            ASSERT_EQ(slosh_multirate_q31_set_calibration(ref.get(), &qc.pmd_cal), SLOSH_OK);
        }
        long differ = 0;
        for (long k = 0; k < kTicks; ++k) {
            bool send;
            const slosh_setpoint sp = setpoint_at(k, &send);
            slosh_setpoint_q31 q;
            slosh_qdesign_setpoint(&sp, &qc, &q);
            slosh_ctrl_q31_output o;
            const slosh_status st = slosh_ctrl_q31_step(c.get(), send ? &q : nullptr, &o);
            if (send) {
                ASSERT_EQ(st, SLOSH_OK) << k;
            }
            ASSERT_FALSE(o.flags & SLOSH_CTRL_ESTIMATOR_FAULT) << k;
            ASSERT_EQ(slosh_multirate_q31_step(ref.get(), &c->pmd.est.last), SLOSH_OK) << k;
            int32_t h;
            ASSERT_EQ(slosh_multirate_q31_height(ref.get(), &h, nullptr), SLOSH_OK);
            differ += slosh_fx_mul(h, qc.pmd_link.eta_mul, qc.pmd_link.eta_shift) != o.eta_pmd;
            if (o.eta_pmd > peak[preset]) peak[preset] = o.eta_pmd;
        }
        EXPECT_EQ(differ, 0) << "preset " << preset;
        EXPECT_EQ(c->pmd.est.calibrated, preset);
        EXPECT_EQ(c->pmd.est.liquid.rotation, preset ? SLOSH_LIQUID_VISCOUS : SLOSH_LIQUID_CONTAINER);
    }
    EXPECT_NE(peak[0], peak[1]);
}
