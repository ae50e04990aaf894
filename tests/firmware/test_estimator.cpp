// Estimator object: initialisation checks, status codes, and the rule that a
// failed step leaves the state untouched and never stores NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "slosh/slosh_estimator.h"

namespace {

struct Fixture : ::testing::Test {
    slosh_params p;
    slosh_estimator_config cfg;
    slosh_excitation rest;
    void SetUp() override
    {
        slosh_container c;
        slosh_container_water(&c, 0.049, 0.078);
        slosh_params_compute(&c, 3, &p);
        cfg = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
        slosh_excitation_rest(&rest, SLOSH_G0);
    }
};

}  // namespace

TEST_F(Fixture, InitRejectsBadArguments)
{
    slosh_estimator est;
    std::memset(&est, 0, sizeof est);
    EXPECT_EQ(slosh_estimator_init(nullptr, &p, &cfg, 1e-3, &rest), SLOSH_E_NULL);
    EXPECT_EQ(slosh_estimator_init(&est, &p, &cfg, 0.0, &rest), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_estimator_init(&est, &p, &cfg, -1e-3, &rest), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_estimator_init(&est, &p, &cfg, NAN, &rest), SLOSH_E_NONFINITE);
    slosh_excitation bad = rest;
    bad.w[1] = INFINITY;
    EXPECT_EQ(slosh_estimator_init(&est, &p, &cfg, 1e-3, &bad), SLOSH_E_NONFINITE);
    slosh_estimator_config c2 = cfg;
    c2.formula = SLOSH_HEIGHT_PEN_TAN;
    EXPECT_EQ(slosh_estimator_init(&est, &p, &c2, 1e-3, &rest), SLOSH_E_UNSUPPORTED);
    c2 = cfg;
    c2.model = static_cast<slosh_model_kind>(9);
    EXPECT_EQ(slosh_estimator_init(&est, &p, &c2, 1e-3, &rest), SLOSH_E_UNSUPPORTED);
    c2 = cfg;
    c2.model = SLOSH_MODEL_PMSD;
    c2.spring_alpha = -1;
    EXPECT_EQ(slosh_estimator_init(&est, &p, &c2, 1e-3, &rest), SLOSH_E_RANGE);
    c2.spring_alpha = 0.5;
    c2.spring_order = 0;
    EXPECT_EQ(slosh_estimator_init(&est, &p, &c2, 1e-3, &rest), SLOSH_E_RANGE);
    EXPECT_EQ(est.ready, 0);  // nothing was initialised by the failures
    double eta;
    EXPECT_EQ(slosh_estimator_step(&est, &rest), SLOSH_E_STATE);
    EXPECT_EQ(slosh_estimator_height(&est, &eta, nullptr), SLOSH_E_STATE);
}

TEST_F(Fixture, NonFiniteExcitationIsRejectedWithoutSideEffects)
{
    slosh_estimator est;
    ASSERT_EQ(slosh_estimator_init(&est, &p, &cfg, 1e-3, &rest), SLOSH_OK);
    const double acc[3] = {3, -2, 1};
    slosh_excitation e;
    slosh_excitation_scara(&e, acc, 0.3, 1, 2, SLOSH_G0);
    for (int k = 0; k < 100; ++k) ASSERT_EQ(slosh_estimator_step(&est, &e), SLOSH_OK);
    const slosh_estimator before = est;
    for (int i = 0; i < 9; ++i) {
        slosh_excitation bad = e;
        double *fields[3] = {bad.f, bad.w, bad.dw};
        fields[i / 3][i % 3] = (i % 2) ? NAN : -INFINITY;
        EXPECT_EQ(slosh_estimator_step(&est, &bad), SLOSH_E_NONFINITE);
        EXPECT_EQ(std::memcmp(&before, &est, sizeof est), 0) << "field " << i;
    }
    EXPECT_EQ(slosh_estimator_step(&est, nullptr), SLOSH_E_NULL);
    const double nan_acc[3] = {NAN, 0, 0};
    EXPECT_EQ(slosh_excitation_scara(&e, nan_acc, 0, 0, 0, SLOSH_G0), SLOSH_E_NONFINITE);
    EXPECT_EQ(slosh_excitation_tilt(&e, acc, NAN, 0, 0, SLOSH_G0), SLOSH_E_NONFINITE);
}

// An absurd excitation drives the pendulum past 90 deg: the step reports it and
// keeps the last valid state; nothing non-finite is ever stored.
TEST_F(Fixture, DivergingPendulumStopsAtLastValidState)
{
    cfg.model = SLOSH_MODEL_PEN;
    cfg.formula = SLOSH_HEIGHT_PEN_TAN;
    slosh_estimator est;
    ASSERT_EQ(slosh_estimator_init(&est, &p, &cfg, 1e-3, &rest), SLOSH_OK);
    const double acc[3] = {0, 400, -9.80665};  // free fall plus a violent sideways push
    slosh_excitation e;
    slosh_excitation_scara(&e, acc, 0, 40, 0, SLOSH_G0);
    slosh_status st = SLOSH_OK;
    int k = 0;
    for (; k < 5000 && st == SLOSH_OK; ++k) {
        const slosh_estimator before = est;
        st = slosh_estimator_step(&est, &e);
        if (st != SLOSH_OK) {
            EXPECT_EQ(std::memcmp(&before, &est, sizeof est), 0);
        }
        for (int n = 0; n < 3; ++n)
            for (int i = 0; i < 4; ++i) ASSERT_TRUE(std::isfinite(est.state[n].s[i]));
    }
    EXPECT_LT(st, 0) << "expected the pendulum to leave its valid region";
}

TEST_F(Fixture, HeightsPerModeAndTotal)
{
    slosh_estimator est;
    ASSERT_EQ(slosh_estimator_init(&est, &p, &cfg, 1e-3, &rest), SLOSH_OK);
    est.state[0].s[0] = 0.003;
    est.state[1].s[1] = 0.001;
    est.state[2].s[0] = -0.0005;
    double eta, m[SLOSH_MAX_MODES];
    ASSERT_EQ(slosh_estimator_height(&est, &eta, m), SLOSH_OK);
    EXPECT_NEAR(eta, m[0] + m[1] + m[2], 1e-15);
    est.config.formula = SLOSH_HEIGHT_NL;  // single-mode map
    ASSERT_EQ(slosh_estimator_height(&est, &eta, m), SLOSH_OK);
    EXPECT_NEAR(eta, m[0], 1e-15);
    est.config.formula = SLOSH_HEIGHT_LP;
    est.last.w[2] = 5;
    ASSERT_EQ(slosh_estimator_height(&est, &eta, m), SLOSH_OK);
    EXPECT_NEAR(eta, m[0] + 0.049 * 0.049 * 25 / (4 * SLOSH_G0), 1e-15);
}

// One absurd excitation sample (up to 1e200 m/s^2, or a spin of 1e160 rad/s)
// through every model and map: a
// step either refuses the sample or keeps a finite state, and a height is a
// finite number or a status, never an infinity.
TEST_F(Fixture, AbsurdExcitationNeverYieldsANonFiniteHeight)
{
    const slosh_model_kind models[] = {SLOSH_MODEL_PMSD, SLOSH_MODEL_PMD, SLOSH_MODEL_LMSD, SLOSH_MODEL_PEN};
    const slosh_height_formula all[] = {SLOSH_HEIGHT_PMSD,    SLOSH_HEIGHT_NL,      SLOSH_HEIGHT_L,
                                        SLOSH_HEIGHT_LP,      SLOSH_HEIGHT_PEN_TAN, SLOSH_HEIGHT_PEN_TAN_XY,
                                        SLOSH_HEIGHT_PEN_RAD, SLOSH_HEIGHT_PEN_VERT};
    int refused_heights = 0, huge_heights = 0;
    for (slosh_model_kind m : models)
        for (slosh_height_formula f : all) {
            if (slosh_height_check(m, f) != SLOSH_OK) continue;
            const double cases[][2] = {{1e6, 0}, {1e30, 0}, {1e200, 0}, {0, 1e160}};  // (a, dtheta)
            for (const auto &ca : cases) {
                const double a = ca[0];
                slosh_estimator_config c = cfg;
                c.model = m;
                c.formula = f;
                c.spring_alpha = (m == SLOSH_MODEL_PMSD) ? 0.58 : 0.0;
                c.spring_order = (m == SLOSH_MODEL_PMSD) ? 2 : 1;
                slosh_estimator est;
                ASSERT_EQ(slosh_estimator_init(&est, &p, &c, 1e-3, &rest), SLOSH_OK);
                const double acc[3] = {a, 0, 0};
                slosh_excitation e;
                slosh_excitation_scara(&e, acc, 0, ca[1], 0, SLOSH_G0);
                for (int k = 0; k < 3; ++k) {
                    const slosh_status st = slosh_estimator_step(&est, k == 0 ? &e : &rest);
                    if (st != SLOSH_OK) break;
                    double eta = -42, modes[SLOSH_MAX_MODES];
                    const slosh_status hs = slosh_estimator_height(&est, &eta, modes);
                    if (hs == SLOSH_OK) {
                        ASSERT_TRUE(std::isfinite(eta)) << "model " << m << " formula " << f << " a = " << a;
                        if (eta > 1e150) ++huge_heights;
                    } else {
                        ASSERT_EQ(eta, -42);
                        ++refused_heights;
                    }
                }
            }
        }
    // LMSD at 1e200 m/s^2 reaches x ~ 1e194 in one step: its root no longer
    // overflows (it used to give inf), the height is finite and absurd, for
    // the caller to flag against slosh_height_limit.
    EXPECT_GT(huge_heights, 0);
    std::printf("absurd excitation: %d finite heights above 1e150 m, %d refused\n", huge_heights, refused_heights);
}
