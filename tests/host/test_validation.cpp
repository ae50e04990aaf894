// Validation against the measured heights in tests/data/validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "json.hpp"
#include "motion_csv.hpp"
#include "validation.hpp"

using namespace slosh;

namespace {
const std::string kData = std::string(SLOSH_TEST_DATA_DIR) + "/validation";
}

// Model eta = a t, measured eta = b: eps = (a T - b)/b 100 and
// lambda = (a (1.125 - 0.5) T^2 - 0.5 b T) / (b T) * 2 * 100, exactly.
TEST(Validation, IndicesOfAnalyticTraces)
{
    const double T = 3.0, a = 0.004, b = 0.01;
    HeightTrace model;
    for (int k = 0; k <= 6000; ++k) {
        model.t.push_back(k * 1e-3);
        model.eta.push_back(a * k * 1e-3);
    }
    std::vector<double> mt, me;
    for (double t = -1.0; t < 7.0; t += 1.0 / 60) {
        mt.push_back(t);
        me.push_back(b);
    }
    const AccuracyIndices idx = accuracy_indices(model, mt, me, T);
    EXPECT_NEAR(idx.eps, (a * T - b) / b * 100, 1e-6);
    EXPECT_NEAR(idx.lambda, (a * 0.625 * T * T - 0.5 * b * T) / (b * T) * 200, 1e-6);
    EXPECT_NEAR(idx.peak_model, a * T, 1e-12);
    EXPECT_NEAR(idx.peak_measured, b, 1e-12);
}

// What the 24 measured runs (h/R = 80/49 = 1.63) show, against the paper's
// h/R = 1.6 tables. Where they agree: more modes give a higher estimate
// (section 7.3.1), and R tan(beta) bounds the x-y formula. Where they depart:
//  - PMD N=3: eps spans -13.15 % (RD_2D_0.3m_6.5s_720deg) to 34.30 %, mean |eps|
//    11.45 %, wider on both sides than the paper's -6.65 ... 24.55 % (Table 9;
//    -15.39 ... 24.55 % over N = 1..3, Table 5);
//  - PEN-tan: eps spans -7.53 % to 34.26 %, mean |eps| 11.39 %, and it does not
//    over-estimate on 5 of the 24 runs (the three RD 720 deg runs,
//    Tilt_RD_2D_0.3m_7.5s_30deg, Tilt_TRD_2D_0.3m_3s_30deg), where the paper
//    finds eps > 0 in all cases (1.20 ... 25.38 %, Table 7; at h/R = 0.6 and 1
//    its Tables 11 and 13 have negative values too).
// The bounds sit about one percentage point outside the measured values, so
// a model change that moves any of them fails here (the golden test below
// pins every run to 0.01).
TEST(Validation, MeasuredDataAgainstThePapersFindings)
{
    const std::vector<std::string> runs = list_validation_runs(kData);
    ASSERT_EQ(runs.size(), 24u);
    const std::vector<ValidationConfig> cfgs = standard_validation_configs();
    ASSERT_EQ(cfgs.size(), 5u);
    std::map<std::string, std::vector<double>> eps;
    for (const auto &c : cfgs)
        for (const auto &r : runs) eps[c.label].push_back(validate_run(r, c).idx.eps);
    double mean_abs_pmd3 = 0, mean_abs_pen = 0;
    double min_pmd3 = 1e9, max_pmd3 = -1e9, min_pen = 1e9, max_pen = -1e9;
    int pen_under = 0;
    for (size_t i = 0; i < runs.size(); ++i) {
        SCOPED_TRACE(runs[i]);
        // More modes, higher estimate (paper, section 7.3.1).
        EXPECT_LE(eps["PMD N=1"][i], eps["PMD N=2"][i]);
        EXPECT_LE(eps["PMD N=2"][i], eps["PMD N=3"][i]);
        // R tan(beta) >= R sqrt(tan^2 phi_y + tan^2 phi_x) pointwise, so its peak is too.
        EXPECT_GE(eps["PEN-tan"][i], eps["PEN-tan-xy"][i] - 1e-9);
        const double pmd3 = eps["PMD N=3"][i], pen = eps["PEN-tan"][i];
        min_pmd3 = std::min(min_pmd3, pmd3);
        max_pmd3 = std::max(max_pmd3, pmd3);
        min_pen = std::min(min_pen, pen);
        max_pen = std::max(max_pen, pen);
        pen_under += pen < 0;
        mean_abs_pmd3 += std::fabs(pmd3) / static_cast<double>(runs.size());
        mean_abs_pen += std::fabs(pen) / static_cast<double>(runs.size());
    }
    std::printf("eps over 24 runs: PMD N=3 %.2f ... %.2f %% (mean |eps| %.2f %%), PEN-tan %.2f ... %.2f %% "
                "(mean |eps| %.2f %%, negative on %d runs)\n",
                min_pmd3, max_pmd3, mean_abs_pmd3, min_pen, max_pen, mean_abs_pen, pen_under);
    EXPECT_GT(min_pmd3, -14.5);  // measured -13.15
    EXPECT_LT(max_pmd3, 35.5);   // measured 34.30
    EXPECT_GT(min_pen, -8.5);    // measured -7.53
    EXPECT_LT(max_pen, 35.5);    // measured 34.26
    EXPECT_NEAR(mean_abs_pmd3, 11.45, 0.5);
    EXPECT_NEAR(mean_abs_pen, 11.39, 0.5);
    EXPECT_EQ(pen_under, 5);  // the paper: none
}

// Regression guard: every run's eps and lambda stay within 0.01 percentage
// points of the committed output of `slosh validate --standard --json`
// (tests/data/validation_golden.json). Regenerate it deliberately when the
// model changes, and say why in the commit.
TEST(Validation, MatchesCommittedGoldenIndices)
{
    const std::string path = std::string(SLOSH_TEST_DATA_DIR) + "/validation_golden.json";
    const slosh::Json golden = parse_json(read_text_file(path), path);
    ASSERT_TRUE(golden.contains("configs"));
    const slosh::Json &configs = golden["configs"];
    const std::vector<ValidationConfig> cfgs = standard_validation_configs();
    // the published configurations come first; the new rows after them are
    // guarded by test_calibration
    ASSERT_GE(configs.size(), cfgs.size());
    const std::vector<std::string> runs = list_validation_runs(kData);
    for (size_t c = 0; c < cfgs.size(); ++c) {
        const slosh::Json &gc = configs[c];
        ASSERT_EQ(json_string_at(gc, "label"), cfgs[c].label);
        ASSERT_TRUE(gc.contains("runs"));
        const slosh::Json &gruns = gc["runs"];
        ASSERT_EQ(gruns.size(), runs.size());
        for (size_t r = 0; r < runs.size(); ++r) {
            const ValidationRun v = validate_run(runs[r], cfgs[c]);
            const slosh::Json &g = gruns[r];
            ASSERT_EQ(json_string_at(g, "name"), v.name);
            EXPECT_NEAR(v.idx.eps, json_number_at(g, "eps"), 0.01) << cfgs[c].label << " " << v.name;
            EXPECT_NEAR(v.idx.lambda, json_number_at(g, "lambda"), 0.01) << cfgs[c].label << " " << v.name;
        }
    }
}

TEST(Validation, BadFoldersAreClearErrors)
{
    EXPECT_THROW(list_validation_runs("/nonexistent"), CsvError);
    EXPECT_THROW(list_validation_runs(std::string(SLOSH_TEST_DATA_DIR) + "/validation/LE_2D_0m_5s_900deg"), CsvError);
}
