// Validation against the measured heights in tests/data/validation.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(Validation, MeasuredDataSupportsThePapersFindings)
{
    const std::vector<std::string> runs = list_validation_runs(kData);
    ASSERT_EQ(runs.size(), 24u);
    const std::vector<ValidationConfig> cfgs = standard_validation_configs();
    ASSERT_EQ(cfgs.size(), 5u);
    std::map<std::string, std::vector<double>> eps;
    for (const auto &c : cfgs)
        for (const auto &r : runs) eps[c.label].push_back(validate_run(r, c).idx.eps);
    double mean_abs_pmd3 = 0, mean_abs_pen = 0;
    for (size_t i = 0; i < runs.size(); ++i) {
        SCOPED_TRACE(runs[i]);
        // More modes, higher estimate (paper, section 7.3.1).
        EXPECT_LE(eps["PMD N=1"][i], eps["PMD N=2"][i]);
        EXPECT_LE(eps["PMD N=2"][i], eps["PMD N=3"][i]);
        // R tan(beta) >= R sqrt(tan^2 phi_y + tan^2 phi_x) pointwise, so its peak is too.
        EXPECT_GE(eps["PEN-tan"][i], eps["PEN-tan-xy"][i] - 1e-9);
        // Within the accuracy band the paper reports for these models.
        EXPECT_GT(eps["PMD N=3"][i], -25.0);
        EXPECT_LT(eps["PMD N=3"][i], 40.0);
        mean_abs_pmd3 += std::fabs(eps["PMD N=3"][i]) / static_cast<double>(runs.size());
        mean_abs_pen += std::fabs(eps["PEN-tan"][i]) / static_cast<double>(runs.size());
    }
    EXPECT_LT(mean_abs_pmd3, 15.0);
    EXPECT_LT(mean_abs_pen, 15.0);
}

// Regression guard: every run's eps and lambda stay within 0.01 percentage
// points of the committed output of `slosh validate --standard --json`
// (tests/data/validation_golden.json). Regenerate it deliberately when the
// model changes, and say why in the commit.
TEST(Validation, MatchesCommittedGoldenIndices)
{
    const std::string path = std::string(SLOSH_TEST_DATA_DIR) + "/validation_golden.json";
    const JsonValue golden = parse_json(read_text_file(path), path);
    const JsonValue *configs = golden.find("configs");
    ASSERT_NE(configs, nullptr);
    const std::vector<ValidationConfig> cfgs = standard_validation_configs();
    ASSERT_EQ(configs->array.size(), cfgs.size());
    const std::vector<std::string> runs = list_validation_runs(kData);
    for (size_t c = 0; c < cfgs.size(); ++c) {
        const JsonValue &gc = configs->array[c];
        ASSERT_EQ(gc.string_at("label"), cfgs[c].label);
        const JsonValue *gruns = gc.find("runs");
        ASSERT_NE(gruns, nullptr);
        ASSERT_EQ(gruns->array.size(), runs.size());
        for (size_t r = 0; r < runs.size(); ++r) {
            const ValidationRun v = validate_run(runs[r], cfgs[c]);
            const JsonValue &g = gruns->array[r];
            ASSERT_EQ(g.string_at("name"), v.name);
            EXPECT_NEAR(v.idx.eps, g.number_at("eps"), 0.01) << cfgs[c].label << " " << v.name;
            EXPECT_NEAR(v.idx.lambda, g.number_at("lambda"), 0.01) << cfgs[c].label << " " << v.name;
        }
    }
}

TEST(Validation, BadFoldersAreClearErrors)
{
    EXPECT_THROW(list_validation_runs("/nonexistent"), CsvError);
    EXPECT_THROW(list_validation_runs(std::string(SLOSH_TEST_DATA_DIR) + "/validation/LE_2D_0m_5s_900deg"), CsvError);
}
