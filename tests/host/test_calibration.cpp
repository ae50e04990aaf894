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
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <unistd.h>

#include "estimate_run.hpp"

#include "calibration.hpp"
#include "json.hpp"
#include "motion_csv.hpp"
#include "slosh/slosh_multirate.h"
#include "slosh/slosh_multirate_q31.h"
#include "slosh/slosh_qdesign.h"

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

// 5. The firmware's twins of the calibrated estimator (slosh_calibration,
//    slosh_calibration_q31) on the 24 measured runs: the host preset runs the
//    firmware core built in double; the float build (the MCU's, run as
//    float_trace_dump) must match it within 0.05 mm at the peak over [0, T]
//    and 0.1 mm anywhere, and the fixed-point twin must match the float build
//    within the same bounds (q31 resolution: R 2^-23 = 5.8e-6 mm per LSB, a
//    few LSB per step of accumulated rounding); each with a regression guard a
//    few times the measured worst case (printed). 6. Every refusal of both twins.
TEST(Calibration, FirmwareTwinsAgreeOnMeasuredRuns)
{
    ASSERT_EQ(sizeof(slosh_real), sizeof(double));  // this binary links the double build
    const ValidationConfig cal = calibrated_validation_config();
    ValidationConfig fixed = cal;
    fixed.settings.fixed_point = true;
    const slosh_calibration c = {cal.settings.spin_damping, cal.settings.drag_damping, cal.settings.static_correction,
                                 cal.settings.axis_heights, cal.settings.height_gain, cal.settings.residual_height};
    const std::string dir = ::testing::TempDir();
    const std::string tag = std::to_string(static_cast<long>(::getpid()));
    const std::string in = dir + "/cal_in_" + tag + ".txt", out = dir + "/cal_out_" + tag + ".txt";
    double worst[4] = {0, 0, 0, 0};  // float-double peak, trace; fixed-float peak, trace [m]
    for (const std::string &run : list_validation_runs(kData)) {
        const ValidationRun d = validate_run(run, cal);
        const ValidationRun q = validate_run(run, fixed);
        // the same excitation samples as the double run (estimate_motion over the same span)
        const Motion motion = read_motion_csv(run + "/motion.csv");
        const slosh_params p = container_params(3);
        ASSERT_DOUBLE_EQ(d.radius, p.container.radius);
        const ExcitationFn exc = sampled_excitation(motion, p.container.gravity);
        {
            std::ofstream f(in);
            f.precision(17);
            for (double t : d.trace.t) {
                const slosh_excitation e = exc(t);
                for (double v : e.f) f << v << ' ';
                for (double v : e.w) f << v << ' ';
                for (double v : e.dw) f << v << ' ';
                f << '\n';
            }
        }
        char args[512];
        std::snprintf(args, sizeof args, " %d %d 3 %.17g %.17g 1000 %s %s %d %.17g %.17g %.17g %d %d %.17g %.17g",
                      static_cast<int>(cal.settings.config.model), static_cast<int>(cal.settings.config.formula),
                      d.radius, d.height, in.c_str(), out.c_str(), static_cast<int>(cal.settings.liquid.rotation),
                      cal.settings.liquid.spin_up_time, c.spin_damping, c.drag_damping, c.static_correction,
                      c.axis_heights, c.height_gain, c.residual_height);
        const std::string cmd = std::string(SLOSH_FLOAT_DUMP_PATH) + args;
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        std::ifstream f(out);
        std::vector<double> fl;
        for (double v; f >> v;) fl.push_back(v);
        ASSERT_EQ(fl.size(), d.trace.eta.size());
        ASSERT_EQ(q.trace.eta.size(), d.trace.eta.size());
        double pk_d = 0, pk_f = 0, pk_q = 0, tr_fd = 0, tr_qf = 0;
        for (size_t k = 0; k < fl.size(); ++k) {
            if (d.trace.t[k] <= d.duration) {
                pk_d = std::max(pk_d, d.trace.eta[k]);
                pk_f = std::max(pk_f, fl[k]);
                pk_q = std::max(pk_q, q.trace.eta[k]);
            }
            tr_fd = std::max(tr_fd, std::fabs(fl[k] - d.trace.eta[k]));
            tr_qf = std::max(tr_qf, std::fabs(q.trace.eta[k] - fl[k]));
        }
        const double v[4] = {std::fabs(pk_f - pk_d), tr_fd, std::fabs(pk_q - pk_f), tr_qf};
        for (int i = 0; i < 4; ++i) worst[i] = std::max(worst[i], v[i]);
        EXPECT_LT(v[0], 0.05e-3) << d.name;
        EXPECT_LT(v[1], 0.1e-3) << d.name;
        EXPECT_LT(v[2], 0.05e-3) << d.name;
        EXPECT_LT(v[3], 0.1e-3) << d.name;
        std::printf("%-30s peak %.4f mm: float-double peak %.2e trace %.2e mm, fixed-float peak %.2e trace %.2e mm\n",
                    d.name.c_str(), pk_d * 1e3, v[0] * 1e3, v[1] * 1e3, v[2] * 1e3, v[3] * 1e3);
    }
    std::printf("worst: float-double peak %.2e trace %.2e mm, fixed-float peak %.2e trace %.2e mm\n", worst[0] * 1e3,
                worst[1] * 1e3, worst[2] * 1e3, worst[3] * 1e3);
    // regression guards (measured 9.4e-4 / 2.4e-3 mm float, 9.4e-4 / 3.8e-3 mm fixed; the SCARA
    // runs' 900 deg of liquid angle in float dominate)
    EXPECT_LT(worst[0], 4e-6);
    EXPECT_LT(worst[1], 1e-5);
    EXPECT_LT(worst[2], 4e-6);
    EXPECT_LT(worst[3], 1.5e-5);
}

// The firmware refuses bad calibrations with a status code, in both twins.
TEST(Calibration, FirmwareRefusesBadCalibrations)
{
    const slosh_params p = container_params(3);
    const slosh_estimator_config pmd{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    const slosh_estimator_config pen{SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0.0, 1};
    const slosh_calibration good = {3.0, 0.8, 1, 1, 1.0, 1.5e-3};
    EXPECT_EQ(slosh_calibration_check(&good, &pmd), SLOSH_OK);
    EXPECT_EQ(slosh_calibration_check(nullptr, &pmd), SLOSH_E_NULL);
    auto with = [&](auto set) {
        slosh_calibration c = good;
        set(c);
        return slosh_calibration_check(&c, &pmd);
    };
    EXPECT_EQ(with([](slosh_calibration &c) { c.spin_damping = NAN; }), SLOSH_E_NONFINITE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.drag_damping = INFINITY; }), SLOSH_E_NONFINITE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.residual_height = NAN; }), SLOSH_E_NONFINITE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.spin_damping = -1; }), SLOSH_E_RANGE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.drag_damping = -0.1; }), SLOSH_E_RANGE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.height_gain = 0; }), SLOSH_E_RANGE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.residual_height = -1e-3; }), SLOSH_E_RANGE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.static_correction = 2; }), SLOSH_E_RANGE);
    EXPECT_EQ(with([](slosh_calibration &c) { c.axis_heights = -1; }), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_calibration_check(&good, &pen), SLOSH_E_UNSUPPORTED);
    slosh_calibration spin_only = slosh_calibration_off;
    spin_only.spin_damping = 3.0;
    spin_only.residual_height = 1e-3;
    EXPECT_EQ(slosh_calibration_check(&spin_only, &pen), SLOSH_OK);
    // the estimator: before the first step only, nothing changed on a refusal
    slosh_excitation e0{{0, 0, SLOSH_G0}, {0, 0, 0}, {0, 0, 0}};
    slosh_estimator est;
    ASSERT_EQ(slosh_estimator_init(&est, &p, &pmd, 1e-3, &e0), SLOSH_OK);
    slosh_calibration bad = good;
    bad.height_gain = -1;
    EXPECT_EQ(slosh_estimator_set_calibration(&est, &bad), SLOSH_E_RANGE);
    EXPECT_TRUE(slosh_calibration_is_off(&est.cal));
    ASSERT_EQ(slosh_estimator_set_calibration(&est, &good), SLOSH_OK);
    ASSERT_EQ(slosh_estimator_step(&est, &e0), SLOSH_OK);
    EXPECT_EQ(slosh_estimator_set_calibration(&est, &good), SLOSH_E_STATE);
    // a height the static correction cannot give (f_z below 0.1 g) is refused
    slosh_estimator fall;
    const slosh_excitation free_fall{{0, 0, 0.05 * SLOSH_G0}, {0, 0, 0}, {0, 0, 0}};
    ASSERT_EQ(slosh_estimator_init(&fall, &p, &pmd, 1e-3, &free_fall), SLOSH_OK);
    ASSERT_EQ(slosh_estimator_set_calibration(&fall, &good), SLOSH_OK);
    double eta = -1;
    EXPECT_EQ(slosh_estimator_height(&fall, &eta, nullptr), SLOSH_E_RANGE);
    EXPECT_EQ(eta, -1);
    // the fixed twin: its design refuses what the float check refuses, its setter bad integers
    slosh_qdesign_bounds b{SLOSH_G0, 0.0, 0.0};
    b.max_specific_force = 2 * SLOSH_G0;
    b.max_omega = 10;
    b.max_domega = 100;
    slosh_estimator_q31_config qc;
    slosh_qdesign_units units;
    ASSERT_EQ(slosh_qdesign_estimator(&p, &pmd, 1e-3, &b, &qc, &units), SLOSH_OK);
    slosh_calibration_q31 qcal;
    EXPECT_EQ(slosh_qdesign_calibration(&p, &pmd, &bad, &qc, &units, &qcal), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_qdesign_calibration(&p, &pmd, &good, &qc, &units, &qcal), SLOSH_OK);
    slosh_excitation_q31 q0;
    ASSERT_EQ(slosh_qdesign_excitation(&units, &e0, &q0), SLOSH_OK);
    slosh_estimator_q31 qe;
    ASSERT_EQ(slosh_estimator_q31_init(&qe, &qc, &q0), SLOSH_OK);
    auto q_with = [&](auto set) {
        slosh_calibration_q31 c = qcal;
        set(c);
        return slosh_estimator_q31_set_calibration(&qe, &c);
    };
    EXPECT_EQ(q_with([](slosh_calibration_q31 &c) { c.spin_gain = -1; }), SLOSH_E_RANGE);
    EXPECT_EQ(q_with([](slosh_calibration_q31 &c) { c.drag_gain[2] = -1; }), SLOSH_E_RANGE);
    EXPECT_EQ(q_with([](slosh_calibration_q31 &c) { c.height_gain = 0; }), SLOSH_E_RANGE);
    EXPECT_EQ(q_with([](slosh_calibration_q31 &c) { c.residual = -1; }), SLOSH_E_RANGE);
    EXPECT_EQ(q_with([](slosh_calibration_q31 &c) { c.fz_min = 0; }), SLOSH_E_RANGE);
    EXPECT_EQ(q_with([](slosh_calibration_q31 &c) { c.axis_heights = 2; }), SLOSH_E_RANGE);
    EXPECT_FALSE(qe.calibrated);
    ASSERT_EQ(slosh_estimator_q31_set_calibration(&qe, &qcal), SLOSH_OK);
    EXPECT_TRUE(qe.calibrated);
    ASSERT_EQ(slosh_estimator_q31_step(&qe, &q0), SLOSH_OK);
    EXPECT_EQ(slosh_estimator_q31_set_calibration(&qe, &qcal), SLOSH_E_STATE);
    slosh_estimator_q31_config qpen;
    ASSERT_EQ(slosh_qdesign_estimator(&p, &pen, 1e-3, &b, &qpen, &units), SLOSH_OK);
    slosh_estimator_q31 qp;
    ASSERT_EQ(slosh_estimator_q31_init(&qp, &qpen, &q0), SLOSH_OK);
    EXPECT_EQ(slosh_estimator_q31_set_calibration(&qp, &qcal), SLOSH_E_UNSUPPORTED);
    // the tick's multirate estimators: the estimator's refusals, before the first tick only;
    // the exponential method takes the published choice only
    slosh_multirate mr;
    ASSERT_EQ(slosh_multirate_init(&mr, &p, &pmd, 1e-3, &slosh_multirate_tick_pmd, &e0), SLOSH_OK);
    EXPECT_EQ(slosh_multirate_set_calibration(&mr, &bad), SLOSH_E_RANGE);
    EXPECT_TRUE(slosh_calibration_is_off(&mr.est.cal));
    ASSERT_EQ(slosh_multirate_set_calibration(&mr, &good), SLOSH_OK);
    ASSERT_EQ(slosh_multirate_step(&mr, &e0), SLOSH_OK);
    EXPECT_EQ(slosh_multirate_set_calibration(&mr, &good), SLOSH_E_STATE);
    const slosh_liquid_config viscous{SLOSH_LIQUID_VISCOUS, 0.0};
    EXPECT_EQ(slosh_multirate_set_liquid(&mr, &viscous), SLOSH_E_STATE);
    slosh_multirate ex;
    ASSERT_EQ(slosh_multirate_exponential_init(&ex, &p, &pmd, 1e-3, &slosh_multirate_tick_pmd_exponential, &e0), SLOSH_OK);
    EXPECT_EQ(slosh_multirate_set_calibration(&ex, &slosh_calibration_off), SLOSH_OK);
    EXPECT_EQ(slosh_multirate_set_calibration(&ex, &good), SLOSH_E_UNSUPPORTED);
    EXPECT_EQ(slosh_multirate_set_liquid(&ex, &viscous), SLOSH_E_UNSUPPORTED);
    slosh_multirate_q31 mq;
    ASSERT_EQ(slosh_multirate_q31_init(&mq, &qc, &slosh_multirate_tick_pmd, &q0), SLOSH_OK);
    slosh_calibration_q31 qbad = qcal;
    qbad.spin_gain = -1;
    EXPECT_EQ(slosh_multirate_q31_set_calibration(&mq, &qbad), SLOSH_E_RANGE);
    EXPECT_FALSE(mq.est.calibrated);
    ASSERT_EQ(slosh_multirate_q31_set_calibration(&mq, &qcal), SLOSH_OK);
    ASSERT_EQ(slosh_multirate_q31_step(&mq, &q0), SLOSH_OK);
    EXPECT_EQ(slosh_multirate_q31_set_calibration(&mq, &qcal), SLOSH_E_STATE);
}

// 7. The tick's multirate estimator with the calibrated terms (both twins)
//    against the RK4 estimator at every 1 kHz sample in double on the 24
//    measured runs: the multirate steps each mode every 4-6 ticks with its
//    damping fixed on the update that starts the step (the RK4 estimator
//    re-evaluates it every tick); bounds as for the published models
//    (test_multirate): 0.05 mm at the peak over [0, T], 0.1 mm anywhere, for
//    the double multirate against RK4 and the fixed multirate against it;
//    guards a few times the measured worst case.
TEST(Calibration, MultirateTickEstimatorMatchesRk4OnMeasuredRuns)
{
    const ValidationConfig rk4 = calibrated_validation_config();
    ValidationConfig mr = rk4, mrq = rk4;
    mr.settings.multirate = true;
    mrq.settings.multirate = true;
    mrq.settings.fixed_point = true;
    double worst[4] = {0, 0, 0, 0};  // multirate-RK4 peak, trace; fixed multirate-multirate peak, trace [m]
    for (const std::string &run : list_validation_runs(kData)) {
        const ValidationRun a = validate_run(run, rk4), b = validate_run(run, mr), q = validate_run(run, mrq);
        ASSERT_EQ(b.trace.eta.size(), a.trace.eta.size());
        ASSERT_EQ(q.trace.eta.size(), a.trace.eta.size());
        double tr_b = 0, tr_q = 0;
        for (size_t k = 0; k < a.trace.eta.size(); ++k) {
            tr_b = std::max(tr_b, std::fabs(b.trace.eta[k] - a.trace.eta[k]));
            tr_q = std::max(tr_q, std::fabs(q.trace.eta[k] - b.trace.eta[k]));
        }
        const double v[4] = {std::fabs(b.idx.peak_model - a.idx.peak_model), tr_b,
                             std::fabs(q.idx.peak_model - b.idx.peak_model), tr_q};
        for (int i = 0; i < 4; ++i) worst[i] = std::max(worst[i], v[i]);
        EXPECT_LT(v[0], 0.05e-3) << a.name;
        EXPECT_LT(v[1], 0.1e-3) << a.name;
        EXPECT_LT(v[2], 0.05e-3) << a.name;
        EXPECT_LT(v[3], 0.1e-3) << a.name;
        std::printf("%-30s multirate-RK4 peak %.2e trace %.2e mm, fixed-double multirate peak %.2e trace %.2e mm; "
                    "eps %.2f / %.2f %%\n",
                    a.name.c_str(), v[0] * 1e3, v[1] * 1e3, v[2] * 1e3, v[3] * 1e3, a.idx.eps, b.idx.eps);
    }
    std::printf("worst: multirate-RK4 peak %.2e trace %.2e mm, fixed-double multirate peak %.2e trace %.2e mm\n",
                worst[0] * 1e3, worst[1] * 1e3, worst[2] * 1e3, worst[3] * 1e3);
}
