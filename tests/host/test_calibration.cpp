// The new validation rows (calibration.hpp) against their committed figures,
// and the properties the calibrated estimator claims.
// 1. Golden: every run's eps and lambda of PMD N=3 vd, PMD N=3 p and the
//    calibrated estimator within 0.01 points of tests/data/validation_golden.json
//    (written by `slosh validate --standard --json`; regenerate it deliberately).
// 2. The fit file (tests/data/calibration_fit.json, written by
//    scripts/fit_calibration.py): the code's constants are its all-data fit,
//    the all-data figures and the pooled held-out figures of the
//    leave-one-family-out cross-validation recompute to within 0.05 points,
//    and the conservative fraction is what the file states; both meet the
//    goal (mean |eps| <= 6 %, mean |lambda| <= 10 %, eps >= -2 % on >= 90 %).
// 3. The rest-decay measurement recovers the damping ratio of a synthetic
//    damped oscillation sampled like the camera (60 frames/s).
// 4. The calibrated estimator's terms against independent references: the
//    static correction makes a steady lateral specific force give the flat
//    tilted surface R |f_perp| / f_z (R tan psi for a tilt), the modal shares
//    2 / (xi_n^2 - 1) over the roots of J1' (found here by bisection) sum to 1,
//    the residual height adds, and the quadratic drag's free decay
//    follows the averaged envelope equation dH/dt = -zeta w H - 8/(3 pi) D w H^2 / R.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "estimate_run.hpp"

#include "calibration.hpp"
#include "json.hpp"
#include "motion_csv.hpp"

using namespace slosh;

namespace {

const std::string kData = std::string(SLOSH_TEST_DATA_DIR) + "/validation";

Json load(const std::string &name)
{
    const std::string path = std::string(SLOSH_TEST_DATA_DIR) + "/" + name;
    return parse_json(read_text_file(path), path);
}

std::string family(const std::string &name)
{
    const bool tilt = name.rfind("Tilt_", 0) == 0;
    const std::string rest = tilt ? name.substr(5) : name;
    return std::string(tilt ? "tilt " : "scara ") + rest.substr(0, rest.find('_'));
}

struct Figures {
    double mean_abs_eps = 0, mean_abs_lambda = 0, conservative = 0;
};

Figures figures(const std::vector<AccuracyIndices> &v)
{
    Figures f;
    for (const auto &i : v) {
        f.mean_abs_eps += std::fabs(i.eps);
        f.mean_abs_lambda += std::fabs(i.lambda);
        f.conservative += i.eps >= -2.0;
    }
    const double n = static_cast<double>(v.size());
    f.mean_abs_eps /= n;
    f.mean_abs_lambda /= n;
    f.conservative /= n;
    return f;
}

CalibratedValues values_of(const Json &c)
{
    CalibratedValues v;
    v.damping_scale = json_number_at(c, "damping_scale");
    v.height_gain = json_number_at(c, "height_gain");
    v.spin_damping = json_number_at(c, "spin_damping");
    v.drag_damping = json_number_at(c, "drag_damping");
    v.residual_height = json_number_at(c, "residual_height");
    return v;
}

ValidationConfig from_fit(const Json &c) { return calibrated_config(json_string_at(c, "structure"), values_of(c)); }

slosh_params container_params(int n_modes)
{
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.08);
    slosh_params p;
    EXPECT_GE(slosh_params_compute(&c, n_modes, &p), 0);  // h/R = 1.63: a warning, not an error
    return p;
}

// A steady motion over [0, T] at 1 kHz: constant acceleration (ax, ay) of a
// SCARA motion, or a constant tilt psi.
Motion steady(RotationKind kind, double ax, double ay, double psi, double T)
{
    Motion m;
    m.kind = kind;
    for (int i = 0; i <= static_cast<int>(T * 1000); ++i) {
        MotionSample s;
        s.t = 1e-3 * i;
        s.acc = {ax, ay, 0.0};
        s.angle = psi;
        m.samples.push_back(s);
    }
    return m;
}

}  // namespace

TEST(Calibration, NewRowsMatchCommittedGoldenIndices)
{
    const Json golden = load("validation_golden.json");
    std::map<std::string, const Json *> by_label;
    for (const Json &c : golden["configs"]) by_label[json_string_at(c, "label")] = &c;
    const std::vector<std::string> runs = list_validation_runs(kData);
    for (const ValidationConfig &cfg : fidelity_validation_configs()) {
        ASSERT_TRUE(by_label.count(cfg.label)) << cfg.label << " missing: regenerate the golden file";
        const Json &gruns = (*by_label[cfg.label])["runs"];
        ASSERT_EQ(gruns.size(), runs.size());
        for (size_t r = 0; r < runs.size(); ++r) {
            const ValidationRun v = validate_run(runs[r], cfg);
            ASSERT_EQ(json_string_at(gruns[r], "name"), v.name);
            EXPECT_NEAR(v.idx.eps, json_number_at(gruns[r], "eps"), 0.01) << cfg.label << " " << v.name;
            EXPECT_NEAR(v.idx.lambda, json_number_at(gruns[r], "lambda"), 0.01) << cfg.label << " " << v.name;
        }
    }
}

TEST(Calibration, ConstantsAndCrossValidationAsStated)
{
    const Json fit = load("calibration_fit.json");
    const Json &all = fit["all_data"];
    const CalibratedConstants &k = calibrated_constants();
    EXPECT_EQ(json_string_at(all["constants"], "structure"), k.structure);
    const CalibratedValues v = values_of(all["constants"]);
    EXPECT_DOUBLE_EQ(v.damping_scale, k.values.damping_scale);
    EXPECT_DOUBLE_EQ(v.height_gain, k.values.height_gain);
    EXPECT_DOUBLE_EQ(v.spin_damping, k.values.spin_damping);
    EXPECT_DOUBLE_EQ(v.drag_damping, k.values.drag_damping);
    EXPECT_DOUBLE_EQ(v.residual_height, k.values.residual_height);
    // At most four fitted constants: eq. 17's damping stays unscaled.
    EXPECT_EQ(k.values.damping_scale, 1.0);

    const std::vector<std::string> runs = list_validation_runs(kData);
    ASSERT_EQ(runs.size(), 24u);
    std::vector<AccuracyIndices> all_idx;
    for (const auto &r : runs) all_idx.push_back(validate_run(r, calibrated_validation_config()).idx);
    const Figures fa = figures(all_idx);
    const Json &sa = all["figures"];
    EXPECT_NEAR(fa.mean_abs_eps, json_number_at(sa, "mean_abs_eps"), 0.05);
    EXPECT_NEAR(fa.mean_abs_lambda, json_number_at(sa, "mean_abs_lambda"), 0.05);
    EXPECT_NEAR(fa.conservative, json_number_at(sa, "conservative_fraction"), 1e-9);

    // Held out: each fold's constants (fitted without its family) on that family's runs.
    std::vector<AccuracyIndices> held;
    int families = 0;
    for (const Json &fold : fit["folds"]) {
        const std::string fam = json_string_at(fold, "held_out");
        const ValidationConfig cfg = from_fit(fold["constants"]);
        ++families;
        for (const auto &r : runs) {
            const std::string name = r.substr(r.find_last_of('/') + 1);
            if (family(name) == fam) held.push_back(validate_run(r, cfg).idx);
        }
    }
    EXPECT_EQ(families, 6);
    ASSERT_EQ(held.size(), runs.size());
    const Figures fh = figures(held);
    const Json &sh = fit["held_out_pooled"];
    std::printf("calibrated: all data mean |eps| %.2f %%, mean |lambda| %.2f %%, eps >= -2 %% on %.0f %%; held out "
                "%.2f %%, %.2f %%, %.0f %%\n",
                fa.mean_abs_eps, fa.mean_abs_lambda, 100 * fa.conservative, fh.mean_abs_eps, fh.mean_abs_lambda,
                100 * fh.conservative);
    EXPECT_NEAR(fh.mean_abs_eps, json_number_at(sh, "mean_abs_eps"), 0.05);
    EXPECT_NEAR(fh.mean_abs_lambda, json_number_at(sh, "mean_abs_lambda"), 0.05);
    EXPECT_NEAR(fh.conservative, json_number_at(sh, "conservative_fraction"), 1e-9);
    // The goal, on all runs and held out: mean |eps| <= 6 %, mean |lambda| <= 10 %,
    // eps >= -2 % on at least 90 % of the runs.
    for (const Figures &f : {fa, fh}) {
        EXPECT_LE(f.mean_abs_eps, 6.0);
        EXPECT_LE(f.mean_abs_lambda, 10.0);
        EXPECT_GE(f.conservative, 0.9);
    }
}

TEST(Calibration, RestDecayOfASyntheticOscillation)
{
    const double omega = 2 * M_PI * 3.3, T = 5.0;
    for (double zeta : {0.002, 0.005, 0.02}) {
        ValidationRun run;
        run.duration = T;
        for (double t = -1.0; t < T + 6.0; t += 1.0 / 60) {
            run.meas_t.push_back(t);
            const double s = std::max(0.0, t - T);
            run.meas_eta.push_back(std::fabs(0.02 * std::exp(-zeta * omega * s) * std::cos(omega * std::sqrt(1 - zeta * zeta) * s)));
        }
        const RestDecay d = measured_rest_decay(run, omega);
        EXPECT_GE(d.windows, 10);
        // a window's sampled maximum is below the true envelope by up to (1 - cos(omega / 120)),
        // 0.7 % at random phases: a bias of a few 1e-4 in zeta over 4 s
        EXPECT_NEAR(d.zeta_measured, zeta, 4e-4) << zeta;
        EXPECT_NEAR(d.log_decrement, 2 * M_PI * d.zeta_measured / std::sqrt(1 - d.zeta_measured * d.zeta_measured), 1e-12);
    }
    ValidationRun quiet;
    quiet.duration = 1.0;
    for (double t = 0; t < 6; t += 1.0 / 60) quiet.meas_t.push_back(t), quiet.meas_eta.push_back(1e-4);
    EXPECT_TRUE(std::isnan(measured_rest_decay(quiet, omega).zeta_measured));
}

TEST(Calibration, StaticCorrectionGivesTheFlatTiltedSurface)
{
    const slosh_params p = container_params(3);
    const double R = p.container.radius, g = p.container.gravity;
    double share = 0;
    for (int n = 0; n < 3; ++n) share += 2.0 / (p.mode[n].xi * p.mode[n].xi - 1.0);
    EstimateSettings s;
    s.rest = 0.0;
    s.damping_scale = 150.0;  // zeta_1 ~ 0.8: settled long before the end
    const double a = 2.0, c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
    const Motion acc = steady(RotationKind::Scara, a * c30, a * s30, 0.0, 4.0);
    const double flat = R * a / g;
    EXPECT_NEAR(estimate_motion(acc, p, s).eta.back(), share * flat, 1e-6 * flat);  // the modes alone
    s.static_correction = true;
    EXPECT_NEAR(estimate_motion(acc, p, s).eta.back(), flat, 1e-6 * flat);
    s.axis_heights = true;  // the wall point on the x axis sees cos 30 deg of it
    EXPECT_NEAR(estimate_motion(acc, p, s).eta.back(), c30 * flat, 1e-6 * flat);
    s.axis_heights = false;
    const double psi = 0.3;
    EXPECT_NEAR(estimate_motion(steady(RotationKind::Tilt, 0, 0, psi, 4.0), p, s).eta.back(), R * std::tan(psi),
                1e-6 * R * std::tan(psi));
    // The residual height adds; at rest the height is the residual itself.
    s.residual_height = 2e-3;
    EXPECT_NEAR(estimate_motion(acc, p, s).eta.back(), flat + 2e-3, 1e-6 * flat);
    for (double e : estimate_motion(steady(RotationKind::Scara, 0, 0, 0, 1.0), p, s).eta) EXPECT_DOUBLE_EQ(e, 2e-3);
    // Only where the correction's map holds.
    s.config = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN_XY, 0.0, 1};
    EXPECT_THROW(estimate_motion(acc, p, s), EstimateError);
}

TEST(Calibration, ModalSharesOfTheStaticHeightSumToOne)
{
    // Roots of J1'(x) = (J0(x) - J2(x)) / 2 by bisection on a fine grid.
    auto d1 = [](double x) { return 0.5 * (std::cyl_bessel_j(0.0, x) - std::cyl_bessel_j(2.0, x)); };
    const int N = 300;
    std::vector<double> xi;
    for (double x = 0.5; static_cast<int>(xi.size()) < N; x += 0.05) {
        double lo = x, hi = x + 0.05;
        if (d1(lo) * d1(hi) > 0) continue;
        for (int k = 0; k < 60; ++k) {
            const double mid = 0.5 * (lo + hi);
            (d1(lo) * d1(mid) <= 0 ? hi : lo) = mid;
        }
        xi.push_back(0.5 * (lo + hi));
    }
    const slosh_params p = container_params(3);
    for (int n = 0; n < 3; ++n) EXPECT_NEAR(xi[n], p.mode[n].xi, 1e-9);
    double sum = 0;
    for (double x : xi) sum += 2.0 / (x * x - 1.0);
    // tail: xi_n ~ (n + 1/4) pi, so sum_{n > N} 2 / xi_n^2 ~ 2 / (pi^2 N)
    EXPECT_NEAR(sum + 2.0 / (M_PI * M_PI * N), 1.0, 2e-5);
}

TEST(Calibration, DragDampingFollowsTheAveragedEnvelope)
{
    const slosh_params p = container_params(1);
    const double R = p.container.radius, w = p.mode[0].omega, z0 = p.mode[0].zeta;
    // A short push along x (0.1 s at 3 m/s^2), then free decay for 3 s.
    Motion m = steady(RotationKind::Scara, 0, 0, 0, 3.1);
    for (auto &s : m.samples)
        if (s.t < 0.1) s.acc = {3.0, 0.0, 0.0};
    for (double D : {0.2, 0.8}) {
        EstimateSettings s;
        s.rest = 0.0;
        s.drag_damping = D;
        const HeightTrace tr = estimate_motion(m, p, s);
        std::vector<std::pair<double, double>> peaks;  // (t, H) after the push
        for (size_t i = 1; i + 1 < tr.t.size(); ++i)
            if (tr.t[i] > 0.2 && tr.eta[i] > tr.eta[i - 1] && tr.eta[i] >= tr.eta[i + 1]) peaks.push_back({tr.t[i], tr.eta[i]});
        ASSERT_GE(peaks.size(), 10u);
        const double a = z0 * w, b = 8.0 / (3.0 * M_PI) * D * w / R;
        const double t0 = peaks[0].first, H0 = peaks[0].second;
        for (const auto &pk : peaks) {
            const double e = std::exp(-a * (pk.first - t0));
            const double H = a * H0 * e / (a + b * H0 * (1.0 - e));
            // the averaging over a cycle misses by at most 0.5 % of H0 here (measured); bound 1.5 %
            EXPECT_NEAR(pk.second, H, 0.015 * H0) << "D " << D << " t " << pk.first;
        }
        EXPECT_LT(peaks.back().second, 0.5 * H0);  // the drag did act
    }
}
