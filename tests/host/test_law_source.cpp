// The MCU images' built-in planned law (firmware/generated/slosh_builtin_law_*.c,
// `slosh law`): the committed sources equal a fresh generation from the
// built-in plan, the tables compiled from them (into this test) equal the
// law_table conversion of the plan's law.csv and its fixed-point design, the
// double and fixed ticks play them along the plan, and bad plans are refused.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "law_source.hpp"
#include "line_scenario.hpp"
#include "motion_csv.hpp"
#include "planner_builtin.hpp"
#include "slosh/slosh_builtin_law_f32.h"
#include "slosh/slosh_builtin_law_q31.h"

namespace fs = std::filesystem;
using namespace slosh;

namespace {

// The built-in plan, solved once for all tests.
struct Fresh {
    planner::BuiltinLaw plan;
    LawTable table;
    slosh_ctrl_config cfg;
    std::unique_ptr<LawQ31> q;
};

const Fresh &fresh()
{
    static const Fresh f = [] {
        Fresh r;
        r.plan = planner::builtin_law();
        r.table = law_table_from_csv_text(r.plan.law_csv, "the built-in law");
        r.cfg = law_ctrl_config(r.table, r.plan.spec.container);
        r.q = design_law_q31(r.table, r.cfg);
        return r;
    }();
    return f;
}

std::string slurp(const std::string &p)
{
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

const std::string &dir()
{
    static const std::string d = [] {
        std::string t = ::testing::TempDir() + "/slosh_law_source_" + std::to_string(static_cast<long>(::getpid()));
        fs::remove_all(t);
        fs::create_directories(t);
        return t;
    }();
    return d;
}

// Runs the tool (no shell), stdout and stderr to files; returns the exit code.
int run(const std::vector<std::string> &args)
{
    const pid_t pid = fork();
    if (pid == 0) {
        const std::string out = dir() + "/stdout", err = dir() + "/stderr";
        if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(127);
        std::vector<char *> v;
        std::string exe = SLOSH_CLI_PATH;
        v.push_back(exe.data());
        std::vector<std::string> copy = args;
        for (auto &a : copy) v.push_back(a.data());
        v.push_back(nullptr);
        execv(exe.c_str(), v.data());
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A plan folder: plan.json's problem and the built-in law.csv (or `law`).
std::string plan_dir(const std::string &name, const std::string &problem, const std::string *law = nullptr)
{
    const std::string d = dir() + "/" + name;
    fs::create_directories(d);
    std::ofstream(d + "/plan.json") << "{\"problem\": " << problem << "}\n";
    std::ofstream(d + "/law.csv") << (law ? *law : fresh().plan.law_csv);
    return d;
}

const char *const kOneContainer = "{\"containers\": 1, \"tray_offset\": [0, 0], \"radius\": 0.049, \"fill_height\": 0.078}";

}  // namespace

// The same plan gives the same bytes (the solver is deterministic).
TEST(LawSource, GenerationIsDeterministic)
{
    const planner::BuiltinLaw again = planner::builtin_law();
    EXPECT_EQ(again.law_csv, fresh().plan.law_csv);
    const LawTable t = law_table_from_csv_text(again.law_csv, "again");
    const slosh_ctrl_config c = law_ctrl_config(t, again.spec.container);
    EXPECT_EQ(law_f32_source(c, t, "x"), law_f32_source(fresh().cfg, fresh().table, "x"));
    EXPECT_EQ(law_q31_source(*design_law_q31(t, c), "x"), law_q31_source(*fresh().q, "x"));
}

TEST(LawSource, CommittedFilesAreAFreshGeneration)
{
    const std::string how = planner::kBuiltinLawCommand;
    EXPECT_EQ(slurp(std::string(SLOSH_GENERATED_DIR) + "/slosh_builtin_law_f32.c"),
              law_f32_source(fresh().cfg, fresh().table, how))
        << "regenerate: " << how;
    EXPECT_EQ(slurp(std::string(SLOSH_GENERATED_DIR) + "/slosh_builtin_law_q31.c"), law_q31_source(*fresh().q, how))
        << "regenerate: " << how;
}

// The float source compiled here (double build: SLOSH_R literals exact) holds
// the law_table conversion of the plan's law.csv value for value.
TEST(LawSource, CompiledFloatTableIsTheConversion)
{
    const LawTable &t = fresh().table;
    const slosh_law &l = slosh_builtin_law_f32;
    ASSERT_EQ(static_cast<size_t>(l.n_seg) + 1, t.knots.size());
    EXPECT_EQ(l.seg_sub, t.seg_ticks << SLOSH_LAW_SUB_BITS);
    EXPECT_EQ(l.dt, t.dt);
    for (size_t k = 0; k < t.knots.size(); ++k)
        for (size_t i = 0; i < 4; ++i) {
            EXPECT_EQ(l.knots[k].p[i], t.knots[k][i]) << k;
            EXPECT_EQ(l.knots[k].v[i], t.knots[k][4 + i]) << k;
            EXPECT_EQ(l.knots[k].a[i], t.knots[k][8 + i]) << k;
            EXPECT_EQ(l.knots[k].d[i], t.knots[k][12 + i]) << k;
        }
    EXPECT_EQ(ctrl_config_f32_fields(slosh_builtin_law_f32_config), ctrl_config_f32_fields(fresh().cfg));
    EXPECT_EQ(slosh_law_check(&l, nullptr), SLOSH_OK);
    // The law.csv rows at the knots (independent of the conversion's arithmetic).
    const CsvTable csv = parse_numeric_csv(fresh().plan.law_csv, "law");
    const int cx = csv.column("x"), cth = csv.column("theta");
    for (size_t k = 0; k < t.knots.size(); ++k) {
        const size_t row = std::min(k * static_cast<size_t>(t.seg_ticks), csv.rows.size() - 1);
        EXPECT_EQ(l.knots[k].p[0], csv.rows[row][static_cast<size_t>(cx)]);
        EXPECT_EQ(l.knots[k].p[3], csv.rows[row][static_cast<size_t>(cth)]);
    }
}

// The fixed source compiled here is slosh_qdesign_law's design of that table
// for slosh_qdesign_ctrl's configuration, field for field.
TEST(LawSource, CompiledFixedTableIsTheDesign)
{
    const slosh_law_q31 &a = slosh_builtin_law_q31, &b = fresh().q->law;
    ASSERT_EQ(a.n_seg, b.n_seg);
    EXPECT_EQ(a.seg_sub, b.seg_sub);
    EXPECT_EQ(0, std::memcmp(a.lin_shift, b.lin_shift, sizeof a.lin_shift));
    EXPECT_EQ(0, std::memcmp(a.rot_shift, b.rot_shift, sizeof a.rot_shift));
    EXPECT_EQ(0, std::memcmp(a.hv_mul, b.hv_mul, sizeof a.hv_mul));
    EXPECT_EQ(0, std::memcmp(a.hha_mul, b.hha_mul, sizeof a.hha_mul));
    EXPECT_EQ(0, std::memcmp(a.hv_shift, b.hv_shift, sizeof a.hv_shift));
    EXPECT_EQ(0, std::memcmp(a.hha_shift, b.hha_shift, sizeof a.hha_shift));
    EXPECT_EQ(0, std::memcmp(a.out_mul, b.out_mul, sizeof a.out_mul));
    EXPECT_EQ(0, std::memcmp(a.out_shift, b.out_shift, sizeof a.out_shift));
    EXPECT_EQ(a.brake_ticks, b.brake_ticks);
    EXPECT_EQ(a.brake_rho, b.brake_rho);
    EXPECT_EQ(0, std::memcmp(&a.brake_lin, &b.brake_lin, sizeof a.brake_lin));
    EXPECT_EQ(0, std::memcmp(&a.brake_rot, &b.brake_rot, sizeof a.brake_rot));
    for (int32_t k = 0; k <= a.n_seg; ++k) {
        for (int i = 0; i < 4; ++i) {
            EXPECT_EQ(a.knots[k].p[i], b.knots[k].p[i]) << k;
            EXPECT_EQ(a.knots[k].v[i], b.knots[k].v[i]) << k;
            EXPECT_EQ(a.knots[k].a[i], b.knots[k].a[i]) << k;
        }
    }
    EXPECT_EQ(ctrl_config_q31_fields(slosh_builtin_law_q31_config), ctrl_config_q31_fields(fresh().q->cfg));
    EXPECT_EQ(slosh_law_q31_check(&a, slosh_builtin_law_q31_config.lin_fmt.level_shift,
                                  slosh_builtin_law_q31_config.rot_fmt.level_shift, nullptr),
              SLOSH_OK);
}

// The double and the fixed tick, on the compiled data, play the law along
// the plan: at every tick the rotation centre and gamma are within 1 um /
// 1 urad of the plan's law.csv (the requirement of the PIL run), and the law
// ends at rest. The double tick's worst error is the Hermite interpolation
// between 10 ms knots plus law.csv's 12 digits; the fixed tick adds its level-0
// quantisation (2^-27 m).
TEST(LawSource, TicksPlayTheCompiledLawAlongThePlan)
{
    const CsvTable csv = parse_numeric_csv(fresh().plan.law_csv, "law");
    const size_t cx = static_cast<size_t>(csv.column("x")), cth = static_cast<size_t>(csv.column("theta"));
    const long ticks = static_cast<long>(csv.rows.size()) + 200;
    double worst_f = 0, worst_q = 0, worst_fx = 0;
    long at = 0;
    {
        auto c = std::make_unique<slosh_ctrl>();
        ASSERT_EQ(slosh_ctrl_init(c.get(), &slosh_builtin_law_f32_config), SLOSH_OK);
        const slosh_setpoint rest = law_rest_setpoint(slosh_builtin_law_f32_config);
        slosh_ctrl_output o;
        ASSERT_EQ(slosh_ctrl_step(c.get(), &rest, &o), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_play_law(c.get(), &slosh_builtin_law_f32), SLOSH_OK);
        for (long k = 1; k < ticks; ++k) {
            slosh_ctrl_step(c.get(), nullptr, &o);
            const auto &r = csv.rows[std::min(static_cast<size_t>(k), csv.rows.size() - 1)];
            for (size_t i = 0; i < 3; ++i) worst_fx = std::max(worst_fx, std::fabs(o.centre[i] - r[cx + i]));
            if (std::fabs(o.gamma - r[cth]) > worst_f) at = k;
            worst_f = std::max(worst_f, std::fabs(o.gamma - r[cth]));
        }
        EXPECT_EQ(o.flags & (SLOSH_CTRL_LAW | SLOSH_CTRL_MOVING), 0u);
    }
    {
        const slosh_ctrl_q31_config &qc = slosh_builtin_law_q31_config;
        auto c = std::make_unique<slosh_ctrl_q31>();
        ASSERT_EQ(slosh_ctrl_q31_init(c.get(), &qc), SLOSH_OK);
        slosh_setpoint_q31 rest;
        const slosh_setpoint fr = law_rest_setpoint(fresh().cfg);
        slosh_qdesign_setpoint(&fr, &qc, &rest);
        slosh_ctrl_q31_output q;
        ASSERT_EQ(slosh_ctrl_q31_step(c.get(), &rest, &q), SLOSH_OK);
        ASSERT_EQ(slosh_ctrl_q31_play_law(c.get(), &slosh_builtin_law_q31), SLOSH_OK);
        for (long k = 1; k < ticks; ++k) {
            slosh_ctrl_q31_step(c.get(), nullptr, &q);
            slosh_ctrl_output o;
            slosh_qdesign_output_to_real(&qc, &q, &o);
            const auto &r = csv.rows[std::min(static_cast<size_t>(k), csv.rows.size() - 1)];
            for (size_t i = 0; i < 3; ++i) worst_q = std::max(worst_q, std::fabs(o.centre[i] - r[cx + i]));
            worst_q = std::max(worst_q, std::fabs(o.gamma - r[cth]));
        }
        EXPECT_EQ(q.flags & (SLOSH_CTRL_LAW | SLOSH_CTRL_MOVING), 0u);
    }
    std::printf("played against the plan: double tick %.3e m, %.3e rad (tick %ld), fixed tick %.3e (m or rad)\n", worst_fx, worst_f, at, worst_q);
    EXPECT_LE(worst_f, 1e-6);
    EXPECT_LE(worst_fx, 1e-6);
    EXPECT_LE(worst_q, 1e-6);
}

// `slosh law --plan DIR` writes what the library generates for that plan.
TEST(LawSourceCli, FromAPlanFolder)
{
    const std::string d = plan_dir("ok", kOneContainer), out = dir() + "/ok.c", outq = dir() + "/ok_q31.c";
    ASSERT_EQ(run({"law", "--plan", d, "--c-source", out, "--c-source-q31", outq}), 0) << slurp(dir() + "/stderr");
    const std::string how = "slosh law --plan " + d + " --segment-ticks 10";
    EXPECT_EQ(slurp(out), law_f32_source(fresh().cfg, fresh().table, how));
    EXPECT_EQ(slurp(outq), law_q31_source(*fresh().q, how));
}

TEST(LawSourceCli, BadInputIsRefusedWithoutOutput)
{
    const std::string out = dir() + "/bad.c";
    const std::string ok = plan_dir("ok2", kOneContainer);
    EXPECT_EQ(run({"law", "--c-source", out}), 2);                                  // no plan
    EXPECT_EQ(run({"law", "--plan", ok, "--builtin", "--c-source", out}), 2);       // both
    EXPECT_EQ(run({"law", "--plan", dir() + "/absent", "--c-source", out}), 2);     // no folder
    EXPECT_EQ(run({"law", "--plan", ok, "--segment-ticks", "0", "--c-source", out}), 2);
    const std::string two = plan_dir(
        "two", "{\"containers\": 2, \"tray_offset\": [0, 0], \"radius\": 0.049, \"fill_height\": 0.078}");
    EXPECT_EQ(run({"law", "--plan", two, "--c-source", out}), 2);
    const std::string off = plan_dir(
        "off", "{\"containers\": 1, \"tray_offset\": [0.1, 0], \"radius\": 0.049, \"fill_height\": 0.078}");
    EXPECT_EQ(run({"law", "--plan", off, "--c-source", out}), 2);
    // A law cut off mid-motion does not end at rest.
    const std::string &csv = fresh().plan.law_csv;
    size_t cut = 0;
    for (int n = 0; n < 400; ++n) cut = csv.find('\n', cut) + 1;
    const std::string part = csv.substr(0, cut);
    const std::string cutd = plan_dir("cut", kOneContainer, &part);
    EXPECT_EQ(run({"law", "--plan", cutd, "--c-source", out}), 2);
    EXPECT_NE(slurp(dir() + "/stderr").find("rest"), std::string::npos) << slurp(dir() + "/stderr");
    EXPECT_FALSE(fs::exists(out));
}

// The container a plan was made for: the liquid and gravity it records, water
// and g0 for a plan that records none, and a refusal of non-positive ones.
TEST(LawSource, PlanContainerKeepsTheLiquid)
{
    const std::string water = plan_dir("water", kOneContainer);
    const slosh_container w = read_plan_container(water + "/plan.json");
    EXPECT_EQ(w.radius, 0.049);
    EXPECT_EQ(w.density, SLOSH_WATER_DENSITY);
    EXPECT_EQ(w.kinematic_viscosity, SLOSH_WATER_KINEMATIC_VISCOSITY);
    EXPECT_EQ(w.gravity, SLOSH_G0);
    const std::string oil = plan_dir("oil", "{\"containers\": 1, \"tray_offset\": [0, 0], \"radius\": 0.049, "
                                            "\"fill_height\": 0.078, \"density\": 870, \"kinematic_viscosity\": 4e-5, "
                                            "\"gravity\": 9.79}");
    const slosh_container o = read_plan_container(oil + "/plan.json");
    EXPECT_EQ(o.density, 870.0);
    EXPECT_EQ(o.kinematic_viscosity, 4e-5);
    EXPECT_EQ(o.gravity, 9.79);
    EXPECT_EQ(read_law_plan(oil).container.kinematic_viscosity, 4e-5);
    const std::string bad = plan_dir("nodensity", "{\"containers\": 1, \"tray_offset\": [0, 0], \"radius\": 0.049, "
                                                  "\"fill_height\": 0.078, \"density\": -1}");
    EXPECT_THROW(read_plan_container(bad + "/plan.json"), InputError);
}

// A plan folder's name cannot end the generated file's header comment early.
TEST(LawSource, CommandInTheHeaderStaysInTheComment)
{
    const std::string src = law_f32_source(fresh().cfg, fresh().table, "slosh law --plan a*/b\n*/x");
    const size_t open = src.find("/*"), close = src.find("*/");
    ASSERT_NE(close, std::string::npos);
    EXPECT_EQ(src.find("*/", open + 2), close);
    EXPECT_NE(src.substr(open, close - open).find("a* /b"), std::string::npos);
    EXPECT_EQ(src.find('\n', src.find("slosh law --plan")), close + 2);  // the command on one line
}
