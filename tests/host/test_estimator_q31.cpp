// Fixed-point estimator (slosh_estimator_q31.h) against the double build.
//
// 1. The closed-form PMD / PEN accelerations against the generic double model
//    at random states (checks the algebra independently of the integrator).
// 2. Accuracy bounds of the fixed-point twin on the six paper paths and on
//    every measured validation motion: peak height within 0.05 mm of the
//    double build and the whole eta(t) trace within 0.1 mm.
// 3. Bad input: range, singular states and configuration errors leave the
//    estimator unchanged and return status codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "paper_paths.hpp"
#include "estimate_run.hpp"
#include "slosh/slosh_qdesign.h"
#include "validation.hpp"

using namespace slosh;

namespace {

constexpr double kPeakBound = 0.05e-3;   // [m]
constexpr double kTraceBound = 0.1e-3;   // [m]

slosh_params container_params(double R, double h, int n)
{
    slosh_container c;
    slosh_container_water(&c, R, h);
    slosh_params p;
    EXPECT_GE(slosh_params_compute(&c, n, &p), SLOSH_OK);
    return p;
}

struct Deviation {
    double peak_ref = 0, peak_diff = 0, trace_diff = 0;
};

Deviation compare_traces(const HeightTrace &ref, const HeightTrace &fx, double t_motion_end)
{
    EXPECT_EQ(ref.t.size(), fx.t.size());
    Deviation d;
    double peak_fx = 0;
    for (size_t k = 0; k < std::min(ref.t.size(), fx.t.size()); ++k) {
        if (ref.t[k] <= t_motion_end + 1e-12) {
            d.peak_ref = std::max(d.peak_ref, ref.eta[k]);
            peak_fx = std::max(peak_fx, fx.eta[k]);
        }
        d.trace_diff = std::max(d.trace_diff, std::fabs(ref.eta[k] - fx.eta[k]));
    }
    d.peak_diff = std::fabs(peak_fx - d.peak_ref);
    return d;
}

struct Cfg {
    const char *name;
    slosh_model_kind model;
    slosh_height_formula formula;
};
const Cfg kConfigs[] = {{"PMD N=3", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD},
                        {"PEN-tan", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN},
                        {"PEN-rad", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_RAD},
                        {"PEN-vert", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_VERT},
                        {"PEN-tan-xy", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN_XY},
                        {"PMD-L", SLOSH_MODEL_PMD, SLOSH_HEIGHT_L},
                        {"PMD-NL", SLOSH_MODEL_PMD, SLOSH_HEIGHT_NL},
                        {"PMD-LP", SLOSH_MODEL_PMD, SLOSH_HEIGHT_LP}};

}  // namespace

TEST(EstimatorQ31, ClosedFormAccelerationsMatchTheGenericModel)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (const slosh_model_kind kind : {SLOSH_MODEL_PMD, SLOSH_MODEL_PEN}) {
        slosh_estimator_config cfg{kind, kind == SLOSH_MODEL_PEN ? SLOSH_HEIGHT_PEN_TAN : SLOSH_HEIGHT_PMSD, 0, 1};
        const slosh_qdesign_bounds b{40.0, 8.0, 80.0};
        slosh_estimator_q31_config qc;
        slosh_qdesign_units units;
        ASSERT_EQ(slosh_qdesign_estimator(&p, &cfg, 1e-3, &b, &qc, &units), SLOSH_OK);
        double worst = 0;
        for (int trial = 0; trial < 3000; ++trial) {
            const int n = trial % 3;
            slosh_mode_model mm;
            ASSERT_EQ(slosh_mode_model_init(&mm, &p, n, kind, 0, 1), SLOSH_OK);
            // State within the designed range: PMD up to 0.6 R, PEN up to 0.6 rad, rates up to 1.5 q omega_n.
            const double qs = kind == SLOSH_MODEL_PEN ? 0.6 : 0.6 * p.container.radius;
            const double q[2] = {qs * u(rng), qs * u(rng)};
            const double qd[2] = {1.5 * qs * mm.omega * u(rng), 1.5 * qs * mm.omega * u(rng)};
            slosh_excitation e;
            for (int i = 0; i < 3; ++i) {
                e.f[i] = 20 * u(rng) + (i == 2 ? 9.81 : 0);
                e.w[i] = 4 * u(rng);
                e.dw[i] = 40 * u(rng);
            }
            double qdd[2];
            ASSERT_EQ(slosh_mode_accel(&mm, q, qd, &e, qdd), SLOSH_OK);
            slosh_excitation_q31 eq;
            ASSERT_EQ(slosh_qdesign_excitation(&units, &e, &eq), SLOSH_OK);
            const double qscale = kind == SLOSH_MODEL_PEN ? 1.0 : units.length;
            int32_t qi[2], qdi[2], qddi[2];
            for (int i = 0; i < 2; ++i) {
                ASSERT_EQ(slosh_qdesign_from_real(q[i] / qscale, units.frac_bits, &qi[i]), SLOSH_OK);
                ASSERT_EQ(slosh_qdesign_from_real(qd[i] / qscale * units.time, units.frac_bits, &qdi[i]), SLOSH_OK);
            }
            ASSERT_EQ(slosh_mode_q31_accel(&qc.mode[n], kind, &qc.fmt, qi, qdi, &eq, qddi), SLOSH_OK);
            // Scale of the terms: the largest acceleration in the equation (specific force,
            // centripetal term of the constraint), in the coordinates' units.
            const double fnorm = std::sqrt(e.f[0] * e.f[0] + e.f[1] * e.f[1] + e.f[2] * e.f[2]);
            const double centripetal = kind == SLOSH_MODEL_PEN ? mm.length * (qd[0] * qd[0] + qd[1] * qd[1])
                                                               : (qd[0] * qd[0] + qd[1] * qd[1]) / mm.length;
            const double scale = std::max(std::hypot(qdd[0], qdd[1]),
                                          (fnorm + centripetal) / (kind == SLOSH_MODEL_PEN ? mm.length : 1.0));
            for (int i = 0; i < 2; ++i) {
                const double got = slosh_qdesign_state_to_real(&units, kind, qddi[i], 0) / (units.time * units.time);
                const double err = std::fabs(got - qdd[i]) / scale;
                worst = std::max(worst, err);
            }
        }
        std::printf("%s: worst closed-form acceleration error %.2e of the term scale (F = %d, tau = %.4g s)\n",
                    kind == SLOSH_MODEL_PEN ? "PEN" : "PMD", worst, units.frac_bits, units.time);
        EXPECT_LE(worst, 2e-6);
    }
}

TEST(EstimatorQ31, PaperPathsWithinBoundsOfTheDoubleBuild)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    double worst_peak = 0, worst_trace = 0;
    for (const Cfg &c : kConfigs)
        for (PaperPath path : all_paper_paths()) {
            const double T = paper_path_duration(path);
            const PaperPathMotion motion(path, T);
            EstimateSettings s;
            s.config = {c.model, c.formula, 0.0, 1};
            s.rest = 0.5 * T;
            const Motion m = motion.sample(1000.0, T);
            const HeightTrace ref = estimate_motion(m, p, s);
            s.fixed_point = true;
            const HeightTrace fx = estimate_motion(m, p, s);
            const Deviation d = compare_traces(ref, fx, ref.motion_end);
            std::printf("%-10s %-5s peak %8.4f mm  |peak diff| %.2e mm  max |trace diff| %.2e mm\n", c.name,
                        paper_path_name(path), d.peak_ref * 1e3, d.peak_diff * 1e3, d.trace_diff * 1e3);
            EXPECT_LE(d.peak_diff, kPeakBound) << c.name << " " << paper_path_name(path);
            EXPECT_LE(d.trace_diff, kTraceBound) << c.name << " " << paper_path_name(path);
            worst_peak = std::max(worst_peak, d.peak_diff);
            worst_trace = std::max(worst_trace, d.trace_diff);
        }
    std::printf("paper paths: worst |peak diff| %.3e mm (bound 0.05), worst trace diff %.3e mm (bound 0.1)\n",
                worst_peak * 1e3, worst_trace * 1e3);
    // Regression guard on the peak, about 3 x the measured 1.82e-3 mm (the trace's 1.75e-2 mm is within 6 x of its bound).
    EXPECT_LE(worst_peak, 6e-6);
}

TEST(EstimatorQ31, ValidationMotionsWithinBoundsOfTheDoubleBuild)
{
    const std::vector<std::string> runs = list_validation_runs(std::string(SLOSH_TEST_DATA_DIR) + "/validation");
    ASSERT_EQ(runs.size(), 24u);
    double worst_peak = 0, worst_trace = 0;
    for (const Cfg &c : {kConfigs[0], kConfigs[1]})
        for (const std::string &r : runs) {
            ValidationConfig vc;
            vc.label = c.name;
            vc.n_modes = 3;
            vc.settings.config = {c.model, c.formula, 0.0, 1};
            const ValidationRun ref = validate_run(r, vc);
            vc.settings.fixed_point = true;
            const ValidationRun fx = validate_run(r, vc);
            const Deviation d = compare_traces(ref.trace, fx.trace, ref.duration);
            worst_peak = std::max(worst_peak, d.peak_diff);
            worst_trace = std::max(worst_trace, d.trace_diff);
            EXPECT_LE(d.peak_diff, kPeakBound) << c.name << " " << ref.name;
            EXPECT_LE(d.trace_diff, kTraceBound) << c.name << " " << ref.name;
        }
    std::printf("validation motions (24 runs, PMD N=3 and PEN-tan): worst |peak diff| %.3e mm, worst trace diff %.3e mm\n",
                worst_peak * 1e3, worst_trace * 1e3);
    // Regression guards, about 4 x the measured 2.36e-4 mm (peak) and 1.07e-3 mm (trace).
    EXPECT_LE(worst_peak, 1e-6);
    EXPECT_LE(worst_trace, 4e-6);
}

// The liquid-rotation models (slosh_liquid_q31.h) on the measured motions (the
// SCARA runs turn the container by up to 900 deg): the same bounds as above.
TEST(EstimatorQ31, LiquidRotationWithinBoundsOfTheDoubleBuild)
{
    const std::vector<std::string> runs = list_validation_runs(std::string(SLOSH_TEST_DATA_DIR) + "/validation");
    ASSERT_EQ(runs.size(), 24u);
    const slosh_liquid_config liquids[] = {{SLOSH_LIQUID_VISCOUS, 0.0}, {SLOSH_LIQUID_VISCOUS, 1.5},
                                           {SLOSH_LIQUID_NONE, 0.0}};
    double worst_peak = 0, worst_trace = 0;
    for (const Cfg &c : {kConfigs[0], kConfigs[4]})
        for (const slosh_liquid_config &lc : liquids)
            for (const std::string &r : runs) {
                ValidationConfig vc;
                vc.label = c.name;
                vc.n_modes = 3;
                vc.settings.config = {c.model, c.formula, 0.0, 1};
                vc.settings.liquid = lc;
                const ValidationRun ref = validate_run(r, vc);
                vc.settings.fixed_point = true;
                const ValidationRun fx = validate_run(r, vc);
                const Deviation d = compare_traces(ref.trace, fx.trace, ref.duration);
                worst_peak = std::max(worst_peak, d.peak_diff);
                worst_trace = std::max(worst_trace, d.trace_diff);
                EXPECT_LE(d.peak_diff, kPeakBound) << c.name << " " << ref.name << " " << lc.rotation;
                EXPECT_LE(d.trace_diff, kTraceBound) << c.name << " " << ref.name << " " << lc.rotation;
            }
    std::printf("liquid rotation viscous/none on the 24 motions (PMD N=3, PEN-tan-xy): worst |peak diff| %.3e mm, "
                "worst trace diff %.3e mm\n",
                worst_peak * 1e3, worst_trace * 1e3);
    // Regression guards, about 4 x the measured 4.5e-4 mm (peak) and 8.8e-4 mm (trace).
    EXPECT_LE(worst_peak, 2e-6);
    EXPECT_LE(worst_trace, 4e-6);
}

namespace {
struct Fixture {
    slosh_params p = container_params(0.049, 0.078, 3);
    slosh_estimator_q31_config qc{};
    slosh_qdesign_units units{};
    slosh_excitation_q31 rest{};
    slosh_estimator_q31 est{};
    explicit Fixture(slosh_model_kind kind)
    {
        slosh_estimator_config cfg{kind, kind == SLOSH_MODEL_PEN ? SLOSH_HEIGHT_PEN_TAN : SLOSH_HEIGHT_PMSD, 0, 1};
        const slosh_qdesign_bounds b{30.0, 5.0, 50.0};
        EXPECT_EQ(slosh_qdesign_estimator(&p, &cfg, 1e-3, &b, &qc, &units), SLOSH_OK);
        slosh_excitation e;
        slosh_excitation_rest(&e, 9.81);
        EXPECT_EQ(slosh_qdesign_excitation(&units, &e, &rest), SLOSH_OK);
        EXPECT_EQ(slosh_estimator_q31_init(&est, &qc, &rest), SLOSH_OK);
    }
};
bool same_state(const slosh_estimator_q31 &a, const slosh_estimator_q31 &b)
{
    for (int n = 0; n < SLOSH_MAX_MODES; ++n)
        for (int i = 0; i < 4; ++i)
            if (a.state[n].s[i] != b.state[n].s[i]) return false;
    return a.steps == b.steps;
}
}  // namespace

TEST(EstimatorQ31, DesignRejectsWhatItCannotRepresent)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    slosh_estimator_q31_config qc;
    slosh_qdesign_units u;
    const slosh_qdesign_bounds ok{30.0, 5.0, 50.0};
    slosh_estimator_config cfg{SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 0.5, 2};
    EXPECT_EQ(slosh_qdesign_estimator(&p, &cfg, 1e-3, &ok, &qc, &u), SLOSH_E_UNSUPPORTED);
    cfg = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PEN_TAN, 0, 1};
    EXPECT_EQ(slosh_qdesign_estimator(&p, &cfg, 1e-3, &ok, &qc, &u), SLOSH_E_UNSUPPORTED);
    cfg = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
    EXPECT_EQ(slosh_qdesign_estimator(&p, &cfg, -1e-3, &ok, &qc, &u), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_qdesign_estimator(&p, &cfg, NAN, &ok, &qc, &u), SLOSH_E_NONFINITE);
    const slosh_qdesign_bounds huge{1e9, 5.0, 50.0};
    EXPECT_EQ(slosh_qdesign_estimator(&p, &cfg, 1e-3, &huge, &qc, &u), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_qdesign_estimator(nullptr, &cfg, 1e-3, &ok, &qc, &u), SLOSH_E_NULL);
    int32_t v;
    EXPECT_EQ(slosh_qdesign_from_real(200.0, 23, &v), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_qdesign_from_real(INFINITY, 23, &v), SLOSH_E_NONFINITE);
    EXPECT_EQ(slosh_qdesign_from_real(-1.5, 23, &v), SLOSH_OK);
    EXPECT_EQ(v, -1.5 * (1 << 23));
}

TEST(EstimatorQ31, BadConfigurationAndInputAreRejectedWithoutChange)
{
    Fixture fx(SLOSH_MODEL_PMD);
    slosh_estimator_q31 probe;
    slosh_estimator_q31_config bad = fx.qc;
    bad.fmt.frac_bits = 40;
    EXPECT_EQ(slosh_estimator_q31_init(&probe, &bad, &fx.rest), SLOSH_E_RANGE);
    bad = fx.qc;
    bad.formula = SLOSH_HEIGHT_PEN_RAD;
    EXPECT_EQ(slosh_estimator_q31_init(&probe, &bad, &fx.rest), SLOSH_E_UNSUPPORTED);
    bad = fx.qc;
    bad.model = SLOSH_MODEL_LMSD;
    EXPECT_EQ(slosh_estimator_q31_init(&probe, &bad, &fx.rest), SLOSH_E_UNSUPPORTED);
    bad = fx.qc;
    bad.mode[1].length = 0;
    EXPECT_EQ(slosh_estimator_q31_init(&probe, &bad, &fx.rest), SLOSH_E_RANGE);
    probe.ready = 0;
    EXPECT_EQ(slosh_estimator_q31_step(&probe, &fx.rest), SLOSH_E_STATE);

    // An excitation sample beyond the range limit.
    slosh_excitation_q31 wild = fx.rest;
    wild.f[0] = SLOSH_Q31_RANGE_LIMIT + 1;
    const slosh_estimator_q31 before = fx.est;
    EXPECT_EQ(slosh_estimator_q31_step(&fx.est, &wild), SLOSH_E_RANGE);
    EXPECT_TRUE(same_state(before, fx.est));

    // A sustained push at the range limit drives the state out of range: the
    // failing step reports it and leaves the last good state.
    wild.f[0] = SLOSH_Q31_RANGE_LIMIT;
    slosh_status st = SLOSH_OK;
    int k = 0;
    slosh_estimator_q31 last_good = fx.est;
    for (; k < 100000 && st == SLOSH_OK; ++k) {
        last_good = fx.est;
        st = slosh_estimator_q31_step(&fx.est, &wild);
    }
    EXPECT_EQ(st, SLOSH_E_RANGE) << "after " << k << " steps";
    EXPECT_TRUE(same_state(last_good, fx.est));
    for (int n = 0; n < 3; ++n)
        for (int i = 0; i < 4; ++i) EXPECT_LE(std::abs(fx.est.state[n].s[i]), SLOSH_Q31_RANGE_LIMIT);
    int32_t eta;
    EXPECT_EQ(slosh_estimator_q31_height(&fx.est, &eta, nullptr), SLOSH_OK);
    EXPECT_GE(eta, 0);
}

TEST(EstimatorQ31, HorizontalPendulumIsSingular)
{
    Fixture fx(SLOSH_MODEL_PEN);
    int32_t half_pi;
    ASSERT_EQ(slosh_qdesign_from_real(M_PI / 2, fx.units.frac_bits, &half_pi), SLOSH_OK);
    fx.est.state[0].s[1] = half_pi;
    const slosh_estimator_q31 before = fx.est;
    EXPECT_EQ(slosh_estimator_q31_step(&fx.est, &fx.rest), SLOSH_E_SINGULAR);
    EXPECT_TRUE(same_state(before, fx.est));
    int32_t eta;
    EXPECT_EQ(slosh_estimator_q31_height(&fx.est, &eta, nullptr), SLOSH_E_SINGULAR);
}
