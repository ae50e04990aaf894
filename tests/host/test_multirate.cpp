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
            const TiltScenario sc = tilt_experiment_scenario(x, c, static_cast<TiltMode>(mode));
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
