// Golden traces: fresh runs of the tick (double, float, fixed build) on the
// images' built-in scenario and of the estimators (PMD, PMSD, LMSD, PEN) on a
// measured motion, diffed against the traces committed in tests/golden/. A
// behaviour change shows as a diff naming the first differing sample; if it
// is intended, regenerate with scripts/golden.sh and commit the new traces.
//
// Tolerances per numeric type, for other compilers and libm versions (on one
// machine the runs repeat exactly): double |d| <= 1e-15 + 1e-12 |v|; float
// |d| <= 1e-6 + 1e-5 |v| (SI units); fixed point: none (raw integers);
// tick, status and flags: exact in every build.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Trace {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
};

Trace read_trace(const std::string &path)
{
    Trace t;
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << "cannot read " << path;
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::vector<std::string> cells;
        for (std::string c; ls >> c;) cells.push_back(c);
        if (first)
            t.header = cells;
        else
            t.rows.push_back(cells);
        first = false;
    }
    return t;
}

struct Tolerance {
    double abs, rel;
};

bool exact_column(const std::string &name) { return name == "tick" || name == "status" || name == "flags"; }

// Empty string when the traces agree; otherwise the first difference.
std::string diff(const Trace &golden, const Trace &now, Tolerance tol)
{
    std::ostringstream os;
    if (golden.header != now.header) return "the columns differ";
    if (golden.rows.size() != now.rows.size()) {
        os << golden.rows.size() << " golden rows, " << now.rows.size() << " now";
        return os.str();
    }
    for (size_t r = 0; r < golden.rows.size(); ++r) {
        const auto &g = golden.rows[r], &n = now.rows[r];
        if (g.size() != n.size() || g.size() != golden.header.size()) {
            os << "row " << r + 1 << " has " << n.size() << " values, golden " << g.size();
            return os.str();
        }
        for (size_t c = 0; c < g.size(); ++c) {
            const double a = std::strtod(g[c].c_str(), nullptr), b = std::strtod(n[c].c_str(), nullptr);
            const bool exact = exact_column(golden.header[c]) || tol.abs == 0;
            const double allowed = exact ? 0.0 : tol.abs + tol.rel * std::fabs(a);
            if (!(std::fabs(a - b) <= allowed)) {
                os << "first difference at sample " << r + 1 << " (" << golden.header[0] << " " << g[0] << "), column "
                   << golden.header[c] << ": golden " << g[c] << ", now " << n[c] << " (allowed " << allowed << ")";
                return os.str();
            }
        }
    }
    return "";
}

std::string temp_path(const std::string &name)
{
    const char *dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/slosh_golden_" + std::to_string(getpid()) + "_" + name;
}

void check(const std::string &name, const std::string &command_prefix, Tolerance tol)
{
    const std::string out = temp_path(name);
    const std::string cmd = command_prefix + " " + out;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Trace golden = read_trace(std::string(SLOSH_GOLDEN_DIR) + "/" + name);
    const Trace now = read_trace(out);
    std::remove(out.c_str());
    ASSERT_GT(golden.rows.size(), 100u) << name;
    const std::string d = diff(golden, now, tol);
    EXPECT_EQ(d, "") << name << ": " << d << "\n(regenerate with scripts/golden.sh if the change is intended)";
}

constexpr Tolerance kDouble{1e-15, 1e-12}, kFloat{1e-6, 1e-5}, kFixed{0, 0};

}  // namespace

TEST(Golden, TickDoubleBuild) { check("tick_line_f64.txt", SLOSH_GOLDEN_TICK_F64, kDouble); }
TEST(Golden, TickFloatBuild) { check("tick_line_f32.txt", SLOSH_GOLDEN_TICK_F32, kFloat); }
TEST(Golden, TickFixedBuild) { check("tick_line_q31.txt", SLOSH_GOLDEN_TICK_Q31, kFixed); }

TEST(Golden, EstimatorsOnAMeasuredMotion)
{
    const std::string run = std::string(SLOSH_TEST_DATA_DIR) + "/validation/RD_2D_0.3m_6.5s_720deg";
    for (const char *model : {"pmd", "pmsd", "lmsd", "pen"})
        check(std::string("estimator_RD_6.5s_") + model + ".txt",
              std::string(SLOSH_GOLDEN_ESTIMATOR) + " " + model + " " + run, kDouble);
}

// The comparison itself: a change beyond the tolerance is found and named.
TEST(Golden, DiffNamesTheFirstDifferingSample)
{
    Trace a;
    a.header = {"tick", "flags", "eta"};
    a.rows = {{"0", "1", "0.5"}, {"10", "1", "0.25"}};
    Trace b = a;
    EXPECT_EQ(diff(a, b, kDouble), "");
    b.rows[1][2] = "0.2500000000001";  // 1e-13: within 1e-12 relative
    EXPECT_EQ(diff(a, b, kDouble), "");
    b.rows[1][2] = "0.25000001";
    EXPECT_NE(diff(a, b, kDouble).find("sample 2 (tick 10), column eta"), std::string::npos) << diff(a, b, kDouble);
    b = a;
    b.rows[0][1] = "3";
    EXPECT_NE(diff(a, b, kFloat).find("column flags"), std::string::npos);
    b = a;
    b.rows.pop_back();
    EXPECT_NE(diff(a, b, kFloat), "");
}
