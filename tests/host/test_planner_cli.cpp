// `slosh plan` end to end: a plan's files (the container motions read back
// by the motion-CSV reader and re-estimated within the limit, the law ending
// at rest), and bad input refused with exit code 2 and no output at all.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "estimate_run.hpp"
#include "json.hpp"
#include "motion_csv.hpp"
#include "planner_path.hpp"

namespace fs = std::filesystem;
using namespace slosh;

namespace {

const std::string &dir()
{
    static const std::string d = [] {
        std::string t = ::testing::TempDir() + "/slosh_planner_cli_" + std::to_string(static_cast<long>(::getpid()));
        fs::remove_all(t);
        fs::create_directories(t);
        return t;
    }();
    return d;
}

// Runs the tool (no shell) with stdout and stderr to files; returns the exit code.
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

std::string slurp(const std::string &p)
{
    std::ifstream f(p);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

}  // namespace

TEST(PlannerCli, PlanFilesAreCompleteAndVerifiable)
{
    const std::string out = dir() + "/plan";
    ASSERT_EQ(run({"plan", "--path", "line", "--length", "0.4", "--direction", "1,1,0", "--containers", "2",
                   "--spacing", "0.12", "--theta-end-deg", "90", "--eta-max", "0.02", "--radius", "0.049",
                   "--height", "0.08", "--out-dir", out}),
              0)
        << slurp(dir() + "/stderr");
    const Json j = parse_json(slurp(out + "/plan.json"), "plan.json");
    const double t_end = json_number_at(j, "t_end");
    EXPECT_TRUE(j["verified"].get<bool>());
    ASSERT_EQ(j["containers"].size(), 2u);
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.08);
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&c, 3, &par), 0);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rest = 2.0;
    for (int i = 1; i <= 2; ++i) {
        bool diff = true;
        const Motion m = read_motion_csv(out + "/container_" + std::to_string(i) + ".csv", MotionCsvOptions(), &diff);
        EXPECT_FALSE(diff);  // the full form, with velocities and accelerations
        EXPECT_GE(m.samples.back().t, t_end);
        EXPECT_NEAR(m.samples[1].t - m.samples[0].t, 1e-3, 1e-9);
        EXPECT_EQ(m.samples.back().vel[1], 0.0);
        const TraceSummary sum = summarize(estimate_motion(m, par, s));
        // The CSV's 12 significant digits move the estimate by far less than 1 nm.
        EXPECT_LE(sum.max_motion, 0.02 + 1e-9) << "container " << i;
        const double verified = json_number_at(j["containers"][static_cast<size_t>(i - 1)], "verified_peak");
        EXPECT_NEAR(sum.max_motion, verified, 1e-7) << "container " << i;
    }
    const CsvTable law = parse_numeric_csv(slurp(out + "/law.csv"), "law.csv");
    ASSERT_GE(law.column("ddds"), 0);
    ASSERT_GE(law.column("theta"), 0);
    const auto &last = law.rows.back();
    EXPECT_DOUBLE_EQ(last[static_cast<size_t>(law.column("s"))], 1.0);
    EXPECT_DOUBLE_EQ(last[static_cast<size_t>(law.column("ds"))], 0.0);
    EXPECT_NEAR(last[static_cast<size_t>(law.column("theta"))], 3.14159265358979 / 2, 1e-9);
}

TEST(PlannerCli, BadInputExitsWithTwoAndWritesNothing)
{
    const std::string flat = dir() + "/flat.json", bad = dir() + "/bad.json";
    std::ofstream(flat) << "{\"degree\": 4, \"control_points\": [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]]}";
    std::ofstream(bad) << "{\"degree\": 4, \"control_points\": [[0,0,0],[1,0]]}";
    const std::vector<std::string> base = {"plan", "--radius", "0.049", "--height", "0.08"};
    const std::vector<std::vector<std::string>> cases = {
        {"--path", "line", "--eta-max", "0"},
        {"--path", "line", "--eta-max", "nan"},
        {"--path", "line", "--eta-max", "inf"},
        {"--path", "line", "--eta-max", "0.5"},                        // above the fill height
        {"--path", "line", "--eta-max", "0.02", "--length", "-1"},
        {"--path", "line", "--eta-max", "0.02", "--direction", "0,0,0"},
        {"--path", "line", "--eta-max", "0.02", "--jerk-max", "1e-6"},  // no law within 60 s
        {"--path", "arch", "--eta-max", "0.02", "--length", "0.3"},
        {"--path", "circle", "--eta-max", "0.02"},
        {"--path", "bspline", "--eta-max", "0.02", "--bspline", flat},
        {"--path", "bspline", "--eta-max", "0.02", "--bspline", bad},
        {"--path", "bspline", "--eta-max", "0.02", "--bspline", dir() + "/missing.json"},
        {"--path", "line", "--eta-max", "0.02", "--model", "pen"},
        {"--path", "line", "--eta-max", "0.02", "--constrain", "middle"},
        {"--path", "line", "--eta-max", "0.02", "--containers", "0"},
        {"--path", "line", "--eta-max", "0.02", "--theta-law", "spin"},
        {"--path", "line", "--eta-max", "0.02", "--theta-law", "free", "--theta-points", "3"},
        {"--path", "line", "--eta-max", "0.02", "--theta-law", "free", "--theta-points", "nan"},
        {"--path", "line", "--eta-max", "0.02", "--theta-points", "6"},  // only with a free law
        {"--path", "line", "--eta-max", "0.02", "--theta-law", "free", "--robot", "smart-six"},
    };
    int n = 0;
    for (const auto &c : cases) {
        const std::string out = dir() + "/bad_" + std::to_string(n++);
        std::vector<std::string> args = base;
        args.insert(args.end(), c.begin(), c.end());
        args.push_back("--out-dir");
        args.push_back(out);
        EXPECT_EQ(run(args), 2) << c[1] << " " << c.back() << ": " << slurp(dir() + "/stderr");
        EXPECT_FALSE(fs::exists(out)) << c[1] << " " << c.back();
    }
}

// Way-volume files: bad files and geometry no path meets exit with 2, write
// nothing, and say which volume; a good file plans, writes path.json, and the
// path found passes within the sphere (checked here on the written control
// points by the spline reader).
TEST(PlannerCli, WayVolumeFiles)
{
    const std::string good = dir() + "/wv.csv", high = dir() + "/wv_high.json", junk = dir() + "/wv_junk.csv";
    std::ofstream(good) << "kind,x,y,z,radius,z_min,z_max,s\nstart,0,0,0,,,,\nvolume,0.2,0,0.15,0.05,,,\n"
                           "end,0.4,0,0,,,,\n";
    std::ofstream(high) << R"({"start": [0,0,0], "end": [0.4,0,0],
                              "volumes": [{"centre": [0.2,0,0.15], "radius": 0.05, "z_min": 0.25}]})";
    std::ofstream(junk) << "kind,x,y,z,radius,z_min,z_max,s\nstart,0,0,0,,,,\nvolume,0.2,0,up,0.05,,,\nend,0.4,0,0,,,,\n";
    const std::vector<std::string> base = {"plan", "--radius", "0.049", "--height", "0.08", "--eta-max", "0.02",
                                           "--path", "way-volumes"};
    int n = 0;
    for (const std::string &f : {high, junk, dir() + "/wv_missing.json"}) {
        const std::string out = dir() + "/wv_bad_" + std::to_string(n++);
        std::vector<std::string> args = base;
        args.insert(args.end(), {"--way-volumes", f, "--out-dir", out});
        EXPECT_EQ(run(args), 2) << f << ": " << slurp(dir() + "/stderr");
        EXPECT_FALSE(fs::exists(out)) << f;
    }
    {
        std::vector<std::string> args = base;
        args.insert(args.end(), {"--way-volumes", high, "--out-dir", dir() + "/wv_bad_msg"});
        run(args);
        EXPECT_NE(slurp(dir() + "/stderr").find("way-volume 1"), std::string::npos) << slurp(dir() + "/stderr");
    }
    const std::string out = dir() + "/wv_ok";
    std::vector<std::string> args = base;
    args.insert(args.end(), {"--way-volumes", good, "--out-dir", out});
    ASSERT_EQ(run(args), 0) << slurp(dir() + "/stderr");
    const Json path = parse_json(slurp(out + "/path.json"), "path.json");
    const Json plan = parse_json(slurp(out + "/plan.json"), "plan.json");
    const double s = plan["way_volumes"]["volumes"][0]["s"].get<double>();
    EXPECT_NEAR(s, 0.5, 1e-12);  // chord fraction of a centre equidistant from both ends
    const planner::Vec3 r = planner::parse_spline_json(slurp(out + "/path.json"), "path.json").at(s).r;
    const double d = std::sqrt((r[0] - 0.2) * (r[0] - 0.2) + r[1] * r[1] + (r[2] - 0.15) * (r[2] - 0.15));
    EXPECT_LE(d, 0.05 + 1e-6);
    EXPECT_NEAR(d, plan["way_volumes"]["volumes"][0]["distance"].get<double>(), 1e-6);
    EXPECT_EQ(path["control_points"].size(), 5u);
    EXPECT_TRUE(fs::exists(out + "/law.csv"));
    EXPECT_EQ(plan["way_volumes"]["path_search"].get<std::string>(), "joint");
    EXPECT_TRUE(plan["verified"].get<bool>());
    // Non-finite numbers in a way-volume file: exit 2, nothing written.
    const std::string nan_file = dir() + "/wv_nan.json";
    std::ofstream(nan_file) << R"({"start": [0,0,0], "end": [0.4,0,0],
                                  "volumes": [{"centre": [0.2,0,0.15], "radius": 1e999}]})";
    std::vector<std::string> bad = base;
    bad.insert(bad.end(), {"--way-volumes", nan_file, "--out-dir", dir() + "/wv_nan"});
    EXPECT_EQ(run(bad), 2) << slurp(dir() + "/stderr");
    EXPECT_FALSE(fs::exists(dir() + "/wv_nan"));
}

// A free rotation law end to end: plan.json reports it (its control points,
// the linear plan it started from, no slower), the law file's theta is the
// spline of those points (de Boor here) at the law's s, from theta0 to
// theta_end at rest, and the container CSVs re-estimate within the limit.
TEST(PlannerCli, FreeRotationLaw)
{
    const std::string out = dir() + "/free_theta";
    ASSERT_EQ(run({"plan", "--path", "line", "--length", "0.4", "--direction", "1,1,0", "--containers", "3",
                   "--spacing", "0.12", "--theta-end-deg", "180", "--theta-law", "free", "--theta-points", "5",
                   "--eta-max", "0.02", "--radius", "0.049", "--height", "0.08", "--out-dir", out}),
              0)
        << slurp(dir() + "/stderr");
    const Json j = parse_json(slurp(out + "/plan.json"), "plan.json");
    EXPECT_TRUE(j["verified"].get<bool>());
    EXPECT_EQ(j["problem"]["theta_law"].get<std::string>(), "free");
    const Json &th = j["theta_law"];
    ASSERT_EQ(th["control_points"].size(), 5u);
    std::vector<double> P;
    for (const auto &v : th["control_points"]) P.push_back(v.get<double>());
    EXPECT_EQ(P.front(), 0.0);
    EXPECT_NEAR(P.back(), 3.14159265358979, 1e-12);  // written with 15 digits
    EXPECT_LE(json_number_at(j, "t_end"), json_number_at(th, "linear_t_end"));
    // de Boor on the clamped uniform cubic knots 0 0 0 0 0.5 1 1 1 1.
    const std::vector<double> U = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
    auto theta_of = [&](double s) {
        const int k = s < 0.5 ? 3 : 4;
        double d[4];
        for (int m = 0; m < 4; ++m) d[m] = P[static_cast<size_t>(m + k - 3)];
        for (int r = 1; r <= 3; ++r)
            for (int m = 3; m >= r; --m) {
                const size_t i = static_cast<size_t>(m + k - 3);
                const double a = (s - U[i]) / (U[i + 4 - static_cast<size_t>(r)] - U[i]);
                d[m] = (1.0 - a) * d[m - 1] + a * d[m];
            }
        return d[3];
    };
    const CsvTable law = parse_numeric_csv(slurp(out + "/law.csv"), "law.csv");
    const size_t cs = static_cast<size_t>(law.column("s")), ct = static_cast<size_t>(law.column("theta")),
                 cw = static_cast<size_t>(law.column("dtheta"));
    for (const auto &row : law.rows) EXPECT_NEAR(row[ct], theta_of(row[cs]), 1e-9) << "s " << row[cs];
    EXPECT_NEAR(law.rows.back()[ct], 3.14159265358979, 1e-9);
    EXPECT_DOUBLE_EQ(law.rows.back()[cw], 0.0);
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.08);
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&c, 3, &par), 0);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rest = 2.0;
    for (int i = 1; i <= 3; ++i) {
        const Motion m = read_motion_csv(out + "/container_" + std::to_string(i) + ".csv", MotionCsvOptions(), nullptr);
        const TraceSummary sum = summarize(estimate_motion(m, par, s));
        EXPECT_LE(sum.max_motion, 0.02 + 1e-9) << "container " << i;
        EXPECT_LE(sum.max_rest, 0.004 + 1e-9) << "container " << i;
    }
}
