// The fixed-step estimator (RK4 at 1 kHz on 1 kHz samples) against an
// adaptive Dormand-Prince reference (rtol 1e-10) that evaluates the paper
// paths exactly at every stage time. Requirement: peak-height error <= 0.5 %;
// regression guards near the measured errors (peak 0.01 %, trace 0.025 mm).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "paper_paths.hpp"
#include "reference_integrator.hpp"
#include "estimate_run.hpp"

using namespace slosh;

namespace {

constexpr size_t kModes = 3;
using S = slosh_test::State<4 * kModes>;

struct Result {
    double peak_ref = 0, peak_fixed = 0, trace_err = 0;
};

Result compare(PaperPath path, slosh_model_kind model, slosh_height_formula formula)
{
    const double T = paper_path_duration(path);
    const PaperPathMotion motion(path, T);
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.078);
    slosh_params p;
    slosh_params_compute(&c, kModes, &p);
    EstimateSettings s;
    s.config = {model, formula, 0.0, 1};
    s.rate_hz = 1000;
    s.rest = 0.5 * T;
    const HeightTrace fixed = estimate_motion(motion.sample(1000.0, T), p, s);

    // Reference: same equations of motion, exact excitation, adaptive steps.
    slosh_estimator est;
    slosh_excitation e0;
    motion_excitation(motion.kind(), motion.at(0), SLOSH_G0, &e0);
    slosh_estimator_init(&est, &p, &s.config, 1e-3, &e0);
    auto rhs = [&](double t, const S &y) {
        slosh_mode_state st[SLOSH_MAX_MODES], ds[SLOSH_MAX_MODES];
        for (size_t n = 0; n < kModes; ++n)
            for (size_t i = 0; i < 4; ++i) st[n].s[i] = y[4 * n + i];
        slosh_excitation e;
        motion_excitation(motion.kind(), t <= T ? motion.at(t) : rest_of(motion.at(T)), SLOSH_G0, &e);
        slosh_estimator_derivative(&est, st, &e, ds);
        S out;
        for (size_t n = 0; n < kModes; ++n)
            for (size_t i = 0; i < 4; ++i) out[4 * n + i] = ds[n].s[i];
        return out;
    };
    Result r;
    size_t k = 0;
    auto sink = [&](double t, const S &y) {
        double eta = 0;
        for (size_t n = 0; n < kModes; ++n) {
            const double q[2] = {y[4 * n], y[4 * n + 1]};
            double e;
            slosh_height_mode(&p, static_cast<int>(n), formula, q, &e);
            if (slosh_height_sums_modes(formula) || n == 0) eta += e;
        }
        EXPECT_NEAR(fixed.t[k], t, 1e-9);
        r.peak_ref = std::max(r.peak_ref, eta);
        r.peak_fixed = std::max(r.peak_fixed, fixed.eta[k]);
        r.trace_err = std::max(r.trace_err, std::fabs(eta - fixed.eta[k]));
        ++k;
    };
    std::vector<double> outputs(fixed.t.begin(), fixed.t.end());
    slosh_test::dopri5<4 * kModes>(rhs, 0.0, S{}, outputs, 1e-10, 1e-13, sink, 2e-3);
    EXPECT_EQ(k, fixed.t.size());
    return r;
}

}  // namespace

TEST(IntegrationAccuracy, FixedStepMatchesAdaptiveReferenceOnPaperPaths)
{
    struct Cfg {
        const char *name;
        slosh_model_kind m;
        slosh_height_formula f;
    };
    const Cfg cfgs[] = {{"PMD", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD}, {"PEN-tan", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN},
                        {"PEN-vert", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_VERT}};
    double worst = 0, worst_trace = 0;
    for (const Cfg &c : cfgs)
        for (PaperPath path : all_paper_paths()) {
            const Result r = compare(path, c.m, c.f);
            const double peak_err = std::fabs(r.peak_fixed - r.peak_ref) / r.peak_ref;
            std::printf("%-8s %s: peak %.4f mm (reference %.4f mm), peak error %.2e %%, max trace error %.2e mm\n",
                        c.name, paper_path_name(path), r.peak_fixed * 1e3, r.peak_ref * 1e3, peak_err * 100,
                        r.trace_err * 1e3);
            EXPECT_LE(peak_err, 0.005) << c.name << " " << paper_path_name(path);
            worst = std::max(worst, peak_err);
            worst_trace = std::max(worst_trace, r.trace_err);
        }
    std::printf("worst peak-height error: %.2e %%, worst trace error %.2e mm\n", worst * 100, worst_trace * 1e3);
    // Regression guards, about 4 x the measured worst: peak 2.52e-3 % (PEN-tan Se), trace 6.03e-3 mm (PMD Sc).
    EXPECT_LE(worst, 1e-4);
    EXPECT_LE(worst_trace, 2.5e-5);
}
