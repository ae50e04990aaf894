// The controller tick's multirate estimator (slosh_multirate.h and its
// fixed-point twin) against the reference the host tools run: classical RK4 at
// every 1 kHz sample in double precision (slosh_estimator.h).
//
// Accuracy guard: on the six paper paths and the 24 measured motions, for
// PMD N = 3 with every height map and PEN N = 3 with every map, the predicted
// peak height (during the motion) within 0.05 mm of the reference and the
// whole trace (motion and rest, every tick) within 0.1 mm. The fixed-point
// multirate twin is held to the same bounds against the same reference.
// The tilt paper's experiments as the controller tick runs them (its own
// multirate estimators on its commanded motion, in all three compensation
// modes) against RK4 at every tick on the same excitation samples: the same
// bounds. Compensated about the base centre the angular acceleration jumps
// where the jerk-limited profile switches stage, the case that needs k3's and
// k4's samples matched to the whole step. Each run prints its figures;
// regression guards a few times the measured worst case follow the requirement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "commanded_motion.hpp"
#include "estimate_run.hpp"
#include "paper_paths.hpp"
#include "tilt_experiments.hpp"
#include "slosh/slosh_multirate.h"
#include "validation.hpp"

using namespace slosh;

namespace {

constexpr double kPeakBound = 0.05e-3;  // [m]
constexpr double kTraceBound = 0.1e-3;  // [m]

struct Deviation {
    double peak_ref = 0, peak_diff = 0, trace_diff = 0;
};

Deviation compare_traces(const HeightTrace &ref, const HeightTrace &got, double t_motion_end)
{
    EXPECT_EQ(ref.t.size(), got.t.size());
    Deviation d;
    double peak = 0;
    for (size_t k = 0; k < std::min(ref.t.size(), got.t.size()); ++k) {
        if (ref.t[k] <= t_motion_end + 1e-12) {
            d.peak_ref = std::max(d.peak_ref, ref.eta[k]);
            peak = std::max(peak, got.eta[k]);
        }
        d.trace_diff = std::max(d.trace_diff, std::fabs(ref.eta[k] - got.eta[k]));
    }
    d.peak_diff = std::fabs(peak - d.peak_ref);
    return d;
}

struct Cfg {
    const char *name;
    slosh_model_kind model;
    slosh_height_formula formula;
};
const Cfg kConfigs[] = {{"PMD-pmsd", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD}, {"PMD-L", SLOSH_MODEL_PMD, SLOSH_HEIGHT_L},
                        {"PMD-NL", SLOSH_MODEL_PMD, SLOSH_HEIGHT_NL},     {"PMD-LP", SLOSH_MODEL_PMD, SLOSH_HEIGHT_LP},
                        {"PEN-tan", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN}, {"PEN-tan-xy", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN_XY},
                        {"PEN-rad", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_RAD}, {"PEN-vert", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_VERT}};

struct Worst {
    double peak = 0, trace = 0;
    void add(const Deviation &d)
    {
        peak = std::max(peak, d.peak_diff);
        trace = std::max(trace, d.trace_diff);
    }
};

slosh_params container_params(double R, double h, int n)
{
    slosh_container c;
    slosh_container_water(&c, R, h);
    slosh_params p;
    EXPECT_GE(slosh_params_compute(&c, n, &p), SLOSH_OK);
    return p;
}

}  // namespace

TEST(Multirate, PaperPathsWithinBoundsOfRk4AtEverySample)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    Worst dbl, fx;
    for (const Cfg &c : kConfigs)
        for (PaperPath path : all_paper_paths()) {
            const double T = paper_path_duration(path);
            const Motion m = PaperPathMotion(path, T).sample(1000.0, T);
            EstimateSettings s;
            s.config = {c.model, c.formula, 0.0, 1};
            s.rest = 0.5 * T;
            const HeightTrace ref = estimate_motion(m, p, s);
            s.multirate = true;
            const Deviation d = compare_traces(ref, estimate_motion(m, p, s), ref.motion_end);
            s.fixed_point = true;
            const Deviation q = compare_traces(ref, estimate_motion(m, p, s), ref.motion_end);
            std::printf("%-10s %-3s peak %7.2f mm  |peak diff| double %.1e fixed %.1e mm  trace double %.1e fixed %.1e mm\n",
                        c.name, paper_path_name(path), d.peak_ref * 1e3, d.peak_diff * 1e3, q.peak_diff * 1e3,
                        d.trace_diff * 1e3, q.trace_diff * 1e3);
            for (const Deviation *x : {&d, &q}) {
                EXPECT_LE(x->peak_diff, kPeakBound) << c.name << " " << paper_path_name(path);
                EXPECT_LE(x->trace_diff, kTraceBound) << c.name << " " << paper_path_name(path);
            }
            dbl.add(d);
            fx.add(q);
        }
    std::printf("paper paths (48 runs): worst |peak diff| double %.3e mm, fixed %.3e mm (bound 0.05); worst trace "
                "diff double %.3e mm, fixed %.3e mm (bound 0.1)\n",
                dbl.peak * 1e3, fx.peak * 1e3, dbl.trace * 1e3, fx.trace * 1e3);
    // Regression guards, about 5.5 x the measured 1.8e-3 mm (peak) and 1.3 x the 4.6e-2 mm (trace, PMD on Tc).
    EXPECT_LE(std::max(dbl.peak, fx.peak), 1e-5);
    EXPECT_LE(std::max(dbl.trace, fx.trace), 6e-5);
}

// The fixed twin keeps the matched samples as weighted running sums (weights A_j / R^2, B_j / R^2 of
// the step's samples) and the extrapolation as per-step coefficients; the double build forms both from
// the step's sums. With the same schedule at step ratios other than the tick's (4, 8, 12, 16 ticks,
// one phase per mode) the two must agree to the fixed build's rounding: an independent check of the
// weights and coefficients for every ratio the fixed build may be given.
TEST(Multirate, FixedTwinEqualsTheDoubleMultirateAtOtherRatios)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    // Guards 2 x the fixed build's own rounding measured at each ratio (Q23 states in container radii):
    // trace (PMD-L on Tc) in the table below, peak 7.8e-4 mm (guard 1.4 x). Planted errors at ratios
    // above 6: B_1 raised by one (1 / R^2 of a sample, taken back at j = 0 by the fix-up) gives 1.6e-3 mm
    // (peak); 1 / (6R + 1) for the extrapolation's 1 / (6R), 1.7e-2 mm (trace, ratios 12 and 16); one
    // part in R^2 moved from k4's sample 2 to sample 1 only fails ratio 16 (trace 2.3e-3 mm): smaller
    // weight errors at a single sample are below this test. Ratios 10 and 14 are the ones whose weights
    // need the fix-up to sum to 2^26.
    const int ratios[] = {4, 6, 8, 10, 12, 14, 16};
    // measured 1.05e-2, 2.70e-3, 7.72e-3, 5.36e-3, 2.87e-3, 6.51e-3, 9.42e-4 mm
    const double trace_guard[] = {2.2e-5, 5.4e-6, 1.6e-5, 1.1e-5, 6e-6, 1.3e-5, 2e-6};
    double worst_peak = 0, worst_trace = 0;
    for (int r = 0; r < 7; ++r) {
        const int ratio = ratios[r];
        const slosh_multirate_schedule sched = {{ratio, ratio, ratio, ratio, ratio}, {0, 1, 2, 3, 0}, SLOSH_MULTIRATE_RK4};
        double trace = 0;
        for (const Cfg &c : {kConfigs[1], kConfigs[4]})  // PMD-L and PEN-tan
            for (PaperPath path : {PaperPath::Sc, PaperPath::Tc}) {
                const double T = paper_path_duration(path);
                const Motion m = PaperPathMotion(path, T).sample(1000.0, T);
                EstimateSettings s;
                s.config = {c.model, c.formula, 0.0, 1};
                s.rest = 0.5 * T;
                s.multirate = true;
                s.schedule = &sched;
                const HeightTrace dbl = estimate_motion(m, p, s);
                s.fixed_point = true;
                const Deviation d = compare_traces(dbl, estimate_motion(m, p, s), dbl.motion_end);
                std::printf("ratio %2d %-8s %-3s peak %7.2f mm: fixed against double |peak diff| %.1e mm, trace %.1e mm\n",
                            ratio, c.name, paper_path_name(path), d.peak_ref * 1e3, d.peak_diff * 1e3,
                            d.trace_diff * 1e3);
                worst_peak = std::max(worst_peak, d.peak_diff);
                trace = std::max(trace, d.trace_diff);
            }
        std::printf("ratio %2d: worst trace %.2e mm\n", ratio, trace * 1e3);
        EXPECT_LE(trace, trace_guard[r]) << "ratio " << ratio;
        worst_trace = std::max(worst_trace, trace);
    }
    std::printf("fixed twin against the double multirate, ratios 4-16: worst |peak diff| %.3e mm, trace %.3e mm\n",
                worst_peak * 1e3, worst_trace * 1e3);
    EXPECT_LE(worst_peak, 1.1e-6);
}

TEST(Multirate, ValidationMotionsWithinBoundsOfRk4AtEverySample)
{
    const std::vector<std::string> runs = list_validation_runs(std::string(SLOSH_TEST_DATA_DIR) + "/validation");
    ASSERT_EQ(runs.size(), 24u);
    Worst dbl, fx;
    for (const Cfg &c : kConfigs)
        for (const std::string &r : runs) {
            ValidationConfig vc;
            vc.label = c.name;
            vc.n_modes = 3;
            vc.settings.config = {c.model, c.formula, 0.0, 1};
            const ValidationRun ref = validate_run(r, vc);
            vc.settings.multirate = true;
            const ValidationRun mr = validate_run(r, vc);
            vc.settings.fixed_point = true;
            const ValidationRun mq = validate_run(r, vc);
            const Deviation d = compare_traces(ref.trace, mr.trace, ref.duration);
            const Deviation q = compare_traces(ref.trace, mq.trace, ref.duration);
            for (const Deviation *x : {&d, &q}) {
                EXPECT_LE(x->peak_diff, kPeakBound) << c.name << " " << ref.name;
                EXPECT_LE(x->trace_diff, kTraceBound) << c.name << " " << ref.name;
            }
            dbl.add(d);
            fx.add(q);
        }
    std::printf("measured motions (24 runs x 8 configurations): worst |peak diff| double %.3e mm, fixed %.3e mm "
                "(bound 0.05); worst trace diff double %.3e mm, fixed %.3e mm (bound 0.1)\n",
                dbl.peak * 1e3, fx.peak * 1e3, dbl.trace * 1e3, fx.trace * 1e3);
    // Regression guards, about 7 x the measured 2.1e-4 mm (peak) and 4.6 x the 1.7e-3 mm (trace).
    EXPECT_LE(std::max(dbl.peak, fx.peak), 1.5e-6);
    EXPECT_LE(std::max(dbl.trace, fx.trace), 8e-6);
}

TEST(Multirate, TickOnTiltExperimentsWithinBoundsOfRk4AtEverySample)
{
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.078);
    const slosh_params p = container_params(0.049, 0.078, 3);
    slosh_params p1 = p;
    p1.n_modes = 1;
    const slosh_estimator_config pmd{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    const slosh_estimator_config pen{SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0.0, 1};
    Worst worst[3];
    for (const TiltExperiment &x : tilt_paper_experiments())
        for (int mode = 0; mode < 3; ++mode) {
            TiltScenario sc = tilt_experiment_scenario(x, c, static_cast<TiltMode>(mode));
            // The published PMD N = 3 against its RK4 estimator (the calibrated preset's
            // multirate estimator against RK4: Calibration.MultirateTickEstimatorMatchesRk4OnMeasuredRuns).
            sc.cfg.estimator = SLOSH_CTRL_ESTIMATOR_PUBLISHED;
            const CommandedRun run = run_scenario(sc.cfg, sc.setpoints, 1.0);
            ASSERT_TRUE(run.finished && run.rejected == 0) << x.path;
            slosh_excitation e;
            const double zero[3] = {0, 0, 0};
            slosh_excitation_scara(&e, zero, sc.cfg.initial_gamma, 0, 0, c.gravity);
            slosh_estimator ref[2];
            ASSERT_EQ(slosh_estimator_init(&ref[0], &p, &pmd, sc.cfg.dt, &e), SLOSH_OK);
            ASSERT_EQ(slosh_estimator_init(&ref[1], &p1, &pen, sc.cfg.dt, &e), SLOSH_OK);
            double peak_ref[2] = {0, 0}, peak[2] = {0, 0}, trace[2] = {0, 0};
            for (size_t k = 1; k < run.samples.size(); ++k) {  // sample 0 is the state before the first tick
                const slosh_ctrl_output &o = run.samples[k].out;
                double wb[3], dwb[3];
                for (int i = 0; i < 3; ++i) {
                    wb[i] = o.rot[i] * o.omega[0] + o.rot[3 + i] * o.omega[1] + o.rot[6 + i] * o.omega[2];
                    dwb[i] = o.rot[i] * o.domega[0] + o.rot[3 + i] * o.domega[1] + o.rot[6 + i] * o.domega[2];
                }
                ASSERT_EQ(slosh_excitation_from_matrix(&e, o.acceleration, o.rot, wb, dwb, c.gravity), SLOSH_OK);
                const double got[2] = {o.eta_pmd, o.eta_pen};
                for (int j = 0; j < 2; ++j) {
                    double eta;
                    ASSERT_EQ(slosh_estimator_step(&ref[j], &e), SLOSH_OK);
                    ASSERT_EQ(slosh_estimator_height(&ref[j], &eta, nullptr), SLOSH_OK);
                    if (run.samples[k].t <= run.motion_end) {
                        peak_ref[j] = std::max(peak_ref[j], eta);
                        peak[j] = std::max(peak[j], got[j]);
                    }
                    trace[j] = std::max(trace[j], std::fabs(got[j] - eta));
                }
            }
            for (int j = 0; j < 2; ++j) {
                Deviation d;
                d.peak_diff = std::fabs(peak[j] - peak_ref[j]);
                d.trace_diff = trace[j];
                EXPECT_LE(d.peak_diff, kPeakBound) << x.path << " " << x.duration << " mode " << mode;
                EXPECT_LE(d.trace_diff, kTraceBound) << x.path << " " << x.duration << " mode " << mode;
                worst[mode].add(d);
            }
        }
    const char *names[3] = {"NC", "C-pen", "C-base"};
    for (int mode = 0; mode < 3; ++mode)
        std::printf("tilt experiments %-6s (12 x PMD, PEN-tan): worst |peak diff| %.3e mm, worst trace diff %.3e mm\n",
                    names[mode], worst[mode].peak * 1e3, worst[mode].trace * 1e3);
    // Regression guards: about 3 x the measured 6.3e-3 mm (peak) and 1.3 x the 6.1e-2 mm (trace), both C-base.
    for (const Worst &w : worst) {
        EXPECT_LE(w.peak, 2e-5);
        EXPECT_LE(w.trace, 8e-5);
    }
}

TEST(Multirate, ScheduleSharesTheTickEvaluationsEvenly)
{
    // Evaluations per tick of the tick's two estimators (PMD modes 1-3, PEN mode 1), counted from the schedules.
    const int lcm = 12;
    for (int k = 0; k < lcm; ++k) {
        int pmd = 0, pen = 0;
        for (int n = 0; n < 3; ++n) {
            const slosh_multirate_schedule &s = slosh_multirate_tick_pmd;
            pmd += slosh_multirate_action_at(s.ratio[n], (k + s.phase[n]) % s.ratio[n]) != SLOSH_MULTIRATE_IDLE;
        }
        const slosh_multirate_schedule &s = slosh_multirate_tick_pen;
        pen += slosh_multirate_action_at(s.ratio[0], (k + s.phase[0]) % s.ratio[0]) != SLOSH_MULTIRATE_IDLE;
        EXPECT_EQ(pmd + pen, 3) << "tick " << k;
        EXPECT_LE(pen, 1) << "tick " << k;
    }
}

TEST(Multirate, BadInputChangesNothing)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    const slosh_estimator_config cfg{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    slosh_excitation rest;
    slosh_excitation_rest(&rest, 9.81);
    slosh_multirate mr;
    slosh_multirate_schedule bad = slosh_multirate_tick_pmd;
    bad.ratio[1] = 5;
    EXPECT_EQ(slosh_multirate_init(&mr, &p, &cfg, 1e-3, &bad, &rest), SLOSH_E_RANGE);
    bad = slosh_multirate_tick_pmd;
    bad.phase[0] = 6;
    EXPECT_EQ(slosh_multirate_init(&mr, &p, &cfg, 1e-3, &bad, &rest), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_multirate_init(&mr, &p, &cfg, 1e-3, &slosh_multirate_tick_pmd, &rest), SLOSH_OK);
    slosh_excitation e = rest;
    e.f[0] = 2.0;
    for (int k = 0; k < 7; ++k) ASSERT_EQ(slosh_multirate_step(&mr, &e), SLOSH_OK);
    const slosh_multirate before = mr;
    slosh_excitation nan = e;
    nan.w[1] = std::nan("");
    EXPECT_EQ(slosh_multirate_step(&mr, &nan), SLOSH_E_NONFINITE);
    EXPECT_EQ(std::memcmp(&before, &mr, sizeof mr), 0);
    EXPECT_EQ(slosh_multirate_step(nullptr, &e), SLOSH_E_NULL);
    double eta;
    EXPECT_EQ(slosh_multirate_height(&mr, &eta, nullptr), SLOSH_OK);
    EXPECT_GT(eta, 0.0);
}

// The exponential method (SLOSH_MULTIRATE_EXPONENTIAL: exact linear part, the excitation's forcing integrated
// exactly between the samples, the remainder by fourth-order Adams-Bashforth, one evaluation per step), with its
// tick schedules (every mode every 2 ticks): the same guard against the same reference. (Every 4 ticks the
// paper path Tc's trace moves by 1.3 mm and the C-base tilt experiments' by 0.12 mm: not used.)
namespace {

const slosh_multirate_schedule *exponential_schedule(slosh_model_kind model)
{
    return model == SLOSH_MODEL_PEN ? &slosh_multirate_tick_pen_exponential : &slosh_multirate_tick_pmd_exponential;
}

}  // namespace

TEST(MultirateExponential, PaperPathsWithinBoundsOfRk4AtEverySample)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    Worst dbl;
    for (const Cfg &c : kConfigs)
        for (PaperPath path : all_paper_paths()) {
            const double T = paper_path_duration(path);
            const Motion m = PaperPathMotion(path, T).sample(1000.0, T);
            EstimateSettings s;
            s.config = {c.model, c.formula, 0.0, 1};
            s.rest = 0.5 * T;
            const HeightTrace ref = estimate_motion(m, p, s);
            s.multirate = true;
            s.schedule = exponential_schedule(c.model);
            const Deviation d = compare_traces(ref, estimate_motion(m, p, s), ref.motion_end);
            std::printf("%-10s %-3s peak %7.2f mm  exponential |peak diff| double %.1e mm  trace double %.1e mm\n",
                        c.name, paper_path_name(path), d.peak_ref * 1e3, d.peak_diff * 1e3, d.trace_diff * 1e3);
            EXPECT_LE(d.peak_diff, kPeakBound) << c.name << " " << paper_path_name(path);
            EXPECT_LE(d.trace_diff, kTraceBound) << c.name << " " << paper_path_name(path);
            dbl.add(d);
        }
    std::printf("exponential, paper paths (48 runs): worst |peak diff| double %.3e mm (bound 0.05); worst trace diff "
                "double %.3e mm (bound 0.1)\n",
                dbl.peak * 1e3, dbl.trace * 1e3);
}

TEST(MultirateExponential, ValidationMotionsWithinBoundsOfRk4AtEverySample)
{
    const std::vector<std::string> runs = list_validation_runs(std::string(SLOSH_TEST_DATA_DIR) + "/validation");
    ASSERT_EQ(runs.size(), 24u);
    Worst dbl;
    for (const Cfg &c : kConfigs)
        for (const std::string &r : runs) {
            ValidationConfig vc;
            vc.label = c.name;
            vc.n_modes = 3;
            vc.settings.config = {c.model, c.formula, 0.0, 1};
            const ValidationRun ref = validate_run(r, vc);
            vc.settings.multirate = true;
            vc.settings.schedule = exponential_schedule(c.model);
            const ValidationRun mr = validate_run(r, vc);
            const Deviation d = compare_traces(ref.trace, mr.trace, ref.duration);
            EXPECT_LE(d.peak_diff, kPeakBound) << c.name << " " << ref.name;
            EXPECT_LE(d.trace_diff, kTraceBound) << c.name << " " << ref.name;
            dbl.add(d);
        }
    std::printf("exponential, measured motions (24 runs x 8 configurations): worst |peak diff| double %.3e mm "
                "(bound 0.05); worst trace diff double %.3e mm (bound 0.1)\n",
                dbl.peak * 1e3, dbl.trace * 1e3);
}

TEST(MultirateExponential, TickExcitationOfTiltExperimentsWithinBoundsOfRk4AtEverySample)
{
    // The controller tick's commanded excitation samples (as above), fed to the exponential method and to RK4.
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.078);
    const slosh_params p = container_params(0.049, 0.078, 3);
    slosh_params p1 = p;
    p1.n_modes = 1;
    const slosh_estimator_config cfg[2] = {{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1},
                                           {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0.0, 1}};
    Worst worst[3];
    for (const TiltExperiment &x : tilt_paper_experiments())
        for (int mode = 0; mode < 3; ++mode) {
            const TiltScenario sc = tilt_experiment_scenario(x, c, static_cast<TiltMode>(mode));
            const CommandedRun run = run_scenario(sc.cfg, sc.setpoints, 1.0);
            ASSERT_TRUE(run.finished && run.rejected == 0) << x.path;
            slosh_excitation e;
            const double zero[3] = {0, 0, 0};
            slosh_excitation_scara(&e, zero, sc.cfg.initial_gamma, 0, 0, c.gravity);
            slosh_estimator ref[2];
            slosh_multirate mr[2];
            for (int j = 0; j < 2; ++j) {
                const slosh_params &pj = j == 0 ? p : p1;
                ASSERT_EQ(slosh_estimator_init(&ref[j], &pj, &cfg[j], sc.cfg.dt, &e), SLOSH_OK);
                ASSERT_EQ(slosh_multirate_exponential_init(&mr[j], &pj, &cfg[j], sc.cfg.dt,
                                                           exponential_schedule(cfg[j].model), &e),
                          SLOSH_OK);
            }
            double peak_ref[2] = {0, 0}, peak[2] = {0, 0}, trace[2] = {0, 0};
            for (size_t k = 1; k < run.samples.size(); ++k) {
                const slosh_ctrl_output &o = run.samples[k].out;
                double wb[3], dwb[3];
                for (int i = 0; i < 3; ++i) {
                    wb[i] = o.rot[i] * o.omega[0] + o.rot[3 + i] * o.omega[1] + o.rot[6 + i] * o.omega[2];
                    dwb[i] = o.rot[i] * o.domega[0] + o.rot[3 + i] * o.domega[1] + o.rot[6 + i] * o.domega[2];
                }
                ASSERT_EQ(slosh_excitation_from_matrix(&e, o.acceleration, o.rot, wb, dwb, c.gravity), SLOSH_OK);
                for (int j = 0; j < 2; ++j) {
                    double eta, got;
                    ASSERT_EQ(slosh_estimator_step(&ref[j], &e), SLOSH_OK);
                    ASSERT_EQ(slosh_estimator_height(&ref[j], &eta, nullptr), SLOSH_OK);
                    ASSERT_EQ(slosh_multirate_step(&mr[j], &e), SLOSH_OK);
                    ASSERT_EQ(slosh_multirate_height(&mr[j], &got, nullptr), SLOSH_OK);
                    if (run.samples[k].t <= run.motion_end) {
                        peak_ref[j] = std::max(peak_ref[j], eta);
                        peak[j] = std::max(peak[j], got);
                    }
                    trace[j] = std::max(trace[j], std::fabs(got - eta));
                }
            }
            for (int j = 0; j < 2; ++j) {
                Deviation d;
                d.peak_diff = std::fabs(peak[j] - peak_ref[j]);
                d.trace_diff = trace[j];
                EXPECT_LE(d.peak_diff, kPeakBound) << x.path << " " << x.duration << " mode " << mode;
                EXPECT_LE(d.trace_diff, kTraceBound) << x.path << " " << x.duration << " mode " << mode;
                worst[mode].add(d);
            }
        }
    // Compensated about the base centre the angular acceleration jumps where the profile switches stage: its
    // state-dependent terms (slosh_mode_dw_gain, frozen over a step) are integrated with the forcing, not
    // extrapolated with the remainder (with them in the remainder this case moved by 0.48 mm).
    const char *names[3] = {"NC", "C-pen", "C-base"};
    for (int mode = 0; mode < 3; ++mode)
        std::printf("exponential, tilt experiments %-6s (12 x PMD, PEN-tan): worst |peak diff| %.3e mm, worst trace "
                    "diff %.3e mm\n",
                    names[mode], worst[mode].peak * 1e3, worst[mode].trace * 1e3);
}

TEST(MultirateExponential, ScheduleMakesTwoEvaluationsPerTick)
{
    const int lcm = 12;
    for (int k = 0; k < lcm; ++k) {
        int updates = 0;
        for (int n = 0; n < 3; ++n) {
            const slosh_multirate_schedule &s = slosh_multirate_tick_pmd_exponential;
            updates += (k + s.phase[n]) % s.ratio[n] == 0;
        }
        const slosh_multirate_schedule &s = slosh_multirate_tick_pen_exponential;
        updates += (k + s.phase[0]) % s.ratio[0] == 0;
        EXPECT_EQ(updates, 2) << "tick " << k;
    }
    EXPECT_EQ(slosh_multirate_schedule_check(&slosh_multirate_tick_pmd_exponential, 5), SLOSH_OK);
    slosh_multirate_schedule odd = slosh_multirate_tick_pmd_exponential;
    odd.ratio[0] = 5;  // any ratio for this method
    odd.phase[0] = 4;
    EXPECT_EQ(slosh_multirate_schedule_check(&odd, 3), SLOSH_OK);
    odd.method = static_cast<slosh_multirate_method>(7);
    EXPECT_EQ(slosh_multirate_schedule_check(&odd, 3), SLOSH_E_RANGE);
}

TEST(MultirateExponential, DwGainIsTheDerivativeOfTheAcceleration)
{
    // slosh_mode_dw_gain against central differences of slosh_mode_accel in dw (q_dd is affine in dw).
    const slosh_params p = container_params(0.049, 0.078, 3);
    slosh_excitation e;
    const double f[3] = {1.3, -0.7, 9.6}, w[3] = {0.4, -0.9, 1.7}, dw[3] = {2.1, 0.8, -3.3};
    for (int i = 0; i < 3; ++i) e.f[i] = f[i], e.w[i] = w[i], e.dw[i] = dw[i];
    for (slosh_model_kind kind : {SLOSH_MODEL_PMD, SLOSH_MODEL_PEN, SLOSH_MODEL_PMSD, SLOSH_MODEL_LMSD})
        for (int n = 0; n < 3; ++n) {
            slosh_mode_model m;
            ASSERT_EQ(slosh_mode_model_init(&m, &p, n, kind, 0.58, 2), SLOSH_OK);
            const double q[2] = {kind == SLOSH_MODEL_PEN ? 0.3 : 0.012, kind == SLOSH_MODEL_PEN ? -0.2 : -0.008};
            const double qd[2] = {0.4, 0.7};
            double k[2][3];
            slosh_mode_dw_gain(&m, q, k);
            for (int c = 0; c < 3; ++c) {
                slosh_excitation ep = e, em = e;
                ep.dw[c] += 1.0;
                em.dw[c] -= 1.0;
                double ap[2], am[2];
                ASSERT_EQ(slosh_mode_accel(&m, q, qd, &ep, ap), SLOSH_OK);
                ASSERT_EQ(slosh_mode_accel(&m, q, qd, &em, am), SLOSH_OK);
                for (int i = 0; i < 2; ++i)
                    EXPECT_NEAR(k[i][c], 0.5 * (ap[i] - am[i]), 1e-10 * (1 + std::fabs(k[i][c]))) << kind << n << c;
            }
        }
}

TEST(MultirateExponential, ForcingIsTheAccelerationAtTheZeroState)
{
    // slosh_mode_forcing against the general equation of motion (slosh_mode_accel) at q = q_d = 0.
    const slosh_params p = container_params(0.049, 0.078, 3);
    slosh_excitation e;
    const double f[3] = {1.3, -0.7, 9.6}, w[3] = {0.4, -0.9, 1.7}, dw[3] = {2.1, 0.8, -3.3};
    for (int i = 0; i < 3; ++i) e.f[i] = f[i], e.w[i] = w[i], e.dw[i] = dw[i];
    for (slosh_model_kind kind : {SLOSH_MODEL_PMD, SLOSH_MODEL_PEN, SLOSH_MODEL_PMSD, SLOSH_MODEL_LMSD})
        for (int n = 0; n < 3; ++n) {
            slosh_mode_model m;
            ASSERT_EQ(slosh_mode_model_init(&m, &p, n, kind, 0.58, 2), SLOSH_OK);
            const double zero[2] = {0, 0};
            double a[2], g[2];
            ASSERT_EQ(slosh_mode_accel(&m, zero, zero, &e, a), SLOSH_OK);
            slosh_mode_forcing(&m, &e, g);
            for (int i = 0; i < 2; ++i) EXPECT_NEAR(g[i], a[i], 1e-12 * (1 + std::fabs(a[i]))) << kind << " " << n;
        }
}

TEST(MultirateExponential, BadInputChangesNothing)
{
    const slosh_params p = container_params(0.049, 0.078, 3);
    const slosh_estimator_config cfg{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    slosh_excitation rest;
    slosh_excitation_rest(&rest, 9.81);
    slosh_multirate mr;
    // each init takes its own method only
    EXPECT_EQ(slosh_multirate_init(&mr, &p, &cfg, 1e-3, &slosh_multirate_tick_pmd_exponential, &rest),
              SLOSH_E_UNSUPPORTED);
    EXPECT_EQ(slosh_multirate_exponential_init(&mr, &p, &cfg, 1e-3, &slosh_multirate_tick_pmd, &rest),
              SLOSH_E_UNSUPPORTED);
    slosh_multirate_schedule bad = slosh_multirate_tick_pmd_exponential;
    bad.ratio[2] = 17;
    EXPECT_EQ(slosh_multirate_exponential_init(&mr, &p, &cfg, 1e-3, &bad, &rest), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_multirate_exponential_init(&mr, &p, &cfg, 1e-3, &slosh_multirate_tick_pmd_exponential, &rest),
              SLOSH_OK);
    slosh_excitation e = rest;
    e.f[0] = 2.0;
    for (int k = 0; k < 7; ++k) ASSERT_EQ(slosh_multirate_step(&mr, &e), SLOSH_OK);
    const slosh_multirate before = mr;
    slosh_excitation nan = e;
    nan.dw[0] = std::nan("");
    EXPECT_EQ(slosh_multirate_step(&mr, &nan), SLOSH_E_NONFINITE);
    EXPECT_EQ(std::memcmp(&before, &mr, sizeof mr), 0);
    double eta;
    EXPECT_EQ(slosh_multirate_height(&mr, &eta, nullptr), SLOSH_OK);
    EXPECT_GT(eta, 0.0);
    slosh_multirate_linear l;
    EXPECT_EQ(slosh_multirate_linear_design(100.0, 1.0, 1e-3, 0, &l), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_multirate_linear_design(100.0, 1.0, -1e-3, 2, &l), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_multirate_linear_design(std::nan(""), 1.0, 1e-3, 2, &l), SLOSH_E_NONFINITE);
}

TEST(MultirateExponential, LinearConstantsMatchTheDampedOscillator)
{
    // Phi(H) against the closed-form solution of q_dd = -omega^2 q - c q_d; the forcing weights and the
    // remainder's weights against the response to a constant input from rest, z_eq - Phi z_eq.
    const double w2 = 900.0, c = 3.0, dt = 1e-3;
    const double w = std::sqrt(w2), a = 0.5 * c, wd = std::sqrt(w2 - a * a);
    for (int ratio : {1, 2, 6, 16}) {
        slosh_multirate_linear l;
        ASSERT_EQ(slosh_multirate_linear_design(w2, c, dt, ratio, &l), SLOSH_OK);
        const double H = ratio * dt, e = std::exp(-a * H), cs = std::cos(wd * H), sn = std::sin(wd * H);
        const double phi[2][2] = {{e * (cs + a / wd * sn), e * sn / wd}, {-e * w2 / wd * sn, e * (cs - a / wd * sn)}};
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) EXPECT_NEAR(l.phi[i][j], phi[i][j], 1e-12 * (1 + std::fabs(phi[i][j] * w)));
        const double step[2] = {(1.0 - phi[0][0]) / w2, -phi[1][0] / w2};
        for (int i = 0; i < 2; ++i) {
            double sw = 0, sr = 0;
            for (int j = 0; j <= ratio; ++j) sw += l.w[j][i];
            for (int h = 0; h < SLOSH_MULTIRATE_REMAINDER_ORDER; ++h) sr += l.rc[h][i];
            EXPECT_NEAR(sw, step[i], 1e-12 * std::fabs(step[i])) << ratio;
            EXPECT_NEAR(sr, step[i], 1e-12 * std::fabs(step[i])) << ratio;
        }
    }
}
