// The new validation rows (calibration.hpp) against their committed figures,
// and the properties the calibrated estimator claims.
// 1. Golden: every run's eps and lambda of PMD N=3 vd, PMD N=3 p and the
//    calibrated estimator within 0.01 points of tests/data/validation_golden.json
//    (written by `slosh validate --standard --json`; regenerate it deliberately).
// 2. The fit file (tests/data/calibration_fit.json, written by
//    scripts/fit_calibration.py): the code's constants are its all-data fit,
//    the all-data figures and the pooled held-out figures of the
//    leave-one-family-out cross-validation recompute to within 0.05 points,
//    and the conservative fraction is what the file states.
// 3. The rest-decay measurement recovers the damping ratio of a synthetic
//    damped oscillation sampled like the camera (60 frames/s).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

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

ValidationConfig from_fit(const Json &c)
{
    return calibrated_config(json_string_at(c, "structure"), json_number_at(c, "damping_scale"),
                             json_number_at(c, "height_gain"), json_number_at(c, "spin_damping"));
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
    EXPECT_DOUBLE_EQ(json_number_at(all["constants"], "damping_scale"), k.damping_scale);
    EXPECT_DOUBLE_EQ(json_number_at(all["constants"], "height_gain"), k.height_gain);
    EXPECT_DOUBLE_EQ(json_number_at(all["constants"], "spin_damping"), k.spin_damping);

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
