// test_sim_e2e.cpp - the LCM simulation end to end: `slosh sim` starts the
// relay, a controller node and the simulator inside a fresh network namespace
// (unshare -n, loopback only), and the summary's figures are checked against
// the independent plant; two runs give the same decoded message sequence; the
// fault runs give their documented responses.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

std::vector<std::string> &roots()
{
    static std::vector<std::string> r;
    return r;
}

// A private folder for one test's runs, removed after the suite.
std::string out_root()
{
    char tmpl[] = "/tmp/slosh_sim_e2e_XXXXXX";
    const char *d = ::mkdtemp(tmpl);
    if (d == nullptr) throw std::runtime_error("mkdtemp");
    roots().push_back(d);
    return d;
}

// Runs `slosh sim ARGS --out-dir DIR` in a new network namespace; returns the exit code.
int run_sim(const std::string &args, const std::string &dir)
{
    const std::string cmd = "unshare -n sh -c 'ip link set lo up && exec \"" SLOSH_CLI_PATH "\" sim " + args +
                            " --out-dir \"" + dir + "\"' > \"" + dir + ".out\" 2>&1";
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

nlohmann::json summary(const std::string &dir)
{
    std::ifstream f(dir + "/summary.json");
    std::stringstream s;
    s << f.rdbuf();
    return nlohmann::json::parse(s.str());
}

std::string text_of(const std::string &path)
{
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The (channel, payload) sequence of an LCM event log (format: sync 0xEDA1DA01,
// event number, timestamp, channel length, data length, channel, data; all
// big-endian). Receive times are left out: they are not part of a message.
std::vector<std::pair<std::string, std::string>> decoded_events(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::vector<std::pair<std::string, std::string>> ev;
    auto be = [&](int n) {
        uint64_t v = 0;
        for (int i = 0; i < n; ++i) v = (v << 8) | static_cast<uint8_t>(f.get());
        return v;
    };
    while (f.peek() != EOF) {
        if (be(4) != 0xEDA1DA01u) break;
        be(8);
        be(8);
        const uint64_t cl = be(4), dl = be(4);
        std::string ch(cl, '\0'), data(dl, '\0');
        f.read(&ch[0], static_cast<std::streamsize>(cl));
        f.read(&data[0], static_cast<std::streamsize>(dl));
        if (!f) break;
        ev.emplace_back(ch, data);
    }
    return ev;
}

class SimE2e : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        if (std::system("unshare -n true > /dev/null 2>&1") != 0) GTEST_SKIP() << "unshare -n is not available (needs root)";
        if (::access("/usr/share/java/lcm.jar", R_OK) != 0) GTEST_SKIP() << "liblcm-java missing";
    }
    static void TearDownTestSuite()
    {
        for (const std::string &r : roots()) std::filesystem::remove_all(r);
        roots().clear();
    }
};

// The tilt paper's straight line (0.5 m, 180 deg) judged by the plant, not by
// the controller's own prediction: compensated about the pendulum mass, the
// plant's peak is at most 10 % of the uncompensated plant peak (the paper's
// measured ratio is 2.8 / 12.1 = 23 %; the prediction gives 2.3 %).
TEST_F(SimE2e, LineCompensationJudgedByThePlant)
{
    const std::string root = out_root();
    ASSERT_EQ(run_sim("--scenario line --build float --tilt off", root + "/nc"), 0) << text_of(root + "/nc.out");
    ASSERT_EQ(run_sim("--scenario line --build float --tilt on --pivot-at-pendulum", root + "/c"), 0) << text_of(root + "/c.out");
    const auto nc = summary(root + "/nc"), c = summary(root + "/c");
    const double plant_nc = nc["containers"][0]["plant_peak_m"], plant_c = c["containers"][0]["plant_peak_m"];
    const double pred_nc = nc["containers"][0]["predicted_peak_m"];
    EXPECT_GT(plant_nc, 0.015);  // the uncompensated move sloshes (prediction ~25 mm)
    EXPECT_LE(plant_c, 0.10 * plant_nc) << plant_c << " vs " << plant_nc;
    // The plant (PMSD N = 5, adaptive step, actual arm motion) and the float
    // controller's PMD N = 3 on the commanded motion agree to 1 mm at the
    // peak of the uncompensated move (measured 0.06 mm).
    EXPECT_NEAR(plant_nc, pred_nc, 1e-3);
    EXPECT_GT(nc["ticks"].get<long>(), 2000);
    EXPECT_GT(nc["ticks_per_second"].get<double>(), 0);
    // The arm follows: tracking error below 10 mm, no event flagged.
    EXPECT_LT(nc["tracking"]["max_position_m"].get<double>(), 0.010);
    EXPECT_EQ(nc["events"]["first_unreachable_tick"].get<long>(), -1);
    EXPECT_EQ(nc["events"]["first_speed_over_tick"].get<long>(), -1);
    EXPECT_EQ(nc["messages_rejected"].get<long>(), 0);
}

// Two runs of the same scenario give the same decoded message sequence.
TEST_F(SimE2e, TwoRunsGiveTheSameMessages)
{
    const std::string root = out_root();
    ASSERT_EQ(run_sim("--scenario line --build double --containers 2 --spacing 0.12", root + "/a"), 0) << text_of(root + "/a.out");
    ASSERT_EQ(run_sim("--scenario line --build double --containers 2 --spacing 0.12", root + "/b"), 0) << text_of(root + "/b.out");
    const auto a = decoded_events(root + "/a/run.lcmlog"), b = decoded_events(root + "/b/run.lcmlog");
    ASSERT_GT(a.size(), 10000u);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].first, b[i].first) << "event " << i;
        ASSERT_EQ(a[i].second, b[i].second) << "event " << i << " on " << a[i].first;
    }
    const auto s = summary(root + "/a");
    ASSERT_EQ(s["containers"].size(), 2u);
    EXPECT_GT(s["containers"][1]["plant_peak_m"].get<double>(), 0);
    EXPECT_GT(s["containers"][1]["predicted_peak_m"].get<double>(), 0);
}

// A frozen controller (SIGSTOP at tick 600, mid-move): the simulator reports
// it and brakes the arm; a vanished simulator: the controller's session times
// out into its braked stop and the node exits 4. `slosh sim` exits 0 when the
// documented response happened.
TEST_F(SimE2e, FaultsGetTheirResponses)
{
    const std::string root = out_root();
    ASSERT_EQ(run_sim("--scenario line --fault ctrl-freeze@600", root + "/f"), 0) << text_of(root + "/f.out");
    const auto f = summary(root + "/f");
    EXPECT_EQ(f["events"]["controller_silent_tick"].get<long>(), 600);
    EXPECT_GT(f["events"]["arm_stop_ticks"].get<long>(), 0);
    ASSERT_EQ(run_sim("--scenario line --fault sim-vanish@600", root + "/v"), 0) << text_of(root + "/v.out");
    EXPECT_EQ(summary(root + "/v")["controller_exit"].get<int>(), 4);
}

// `slosh log` on a run's log: the tables hold every tick; a damaged or
// foreign log is refused with exit code 2 and no output.
TEST_F(SimE2e, LogTablesAndDamagedLogs)
{
    const std::string root = out_root();
    ASSERT_EQ(run_sim("--scenario line --build double --containers 2", root + "/r"), 0) << text_of(root + "/r.out");
    auto run_log = [&](const std::string &log, const std::string &dir) {
        const std::string cmd = "\"" SLOSH_CLI_PATH "\" log \"" + log + "\" --out-dir \"" + dir + "\" > \"" + dir + ".out\" 2>&1";
        const int st = std::system(cmd.c_str());
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    };
    ASSERT_EQ(run_log(root + "/r/run.lcmlog", root + "/t"), 0) << text_of(root + "/t.out");
    const std::string heights = text_of(root + "/t/heights.csv");
    const long ticks = summary(root + "/r")["ticks"].get<long>();
    const long rows = static_cast<long>(std::count(heights.begin(), heights.end(), '\n')) - 1;
    EXPECT_EQ(rows, ticks + 1);  // states at ticks 0..ticks
    EXPECT_EQ(heights.substr(0, heights.find('\n')), "t,plant_eta_1,predicted_eta_1,plant_eta_2,predicted_eta_2");
    EXPECT_EQ(text_of(root + "/t/joints.csv"), text_of(root + "/r/joints.csv"));  // the same tables as slosh sim wrote
    // Cut in the middle of an event, and a file that is no log at all.
    const std::string full = text_of(root + "/r/run.lcmlog");
    std::ofstream(root + "/cut.lcmlog", std::ios::binary) << full.substr(0, full.size() / 2 + 7);
    std::ofstream(root + "/junk.lcmlog", std::ios::binary) << "this is not an LCM log\n";
    EXPECT_EQ(run_log(root + "/cut.lcmlog", root + "/c"), 2);
    EXPECT_EQ(run_log(root + "/junk.lcmlog", root + "/j"), 2);
    EXPECT_NE(::access((root + "/c/heights.csv").c_str(), F_OK), 0);
    EXPECT_NE(::access((root + "/j/heights.csv").c_str(), F_OK), 0);
}

// A planned law (slosh plan) played by the controller's law player in the
// simulation: the commanded rotation centre follows the plan's law.csv to
// 1 um (float build), the controller's prediction (the tick's default, the
// calibrated estimator) equals `slosh estimate --preset calibrated` on the
// plan's law.csv (the same model on the same motion, RK4 in double) to
// 0.05 mm, and the plant (PMSD N = 5 at the actual arm motion) stays within
// 1.5 mm of it. (The planner's own verification is the published PMD N = 3.)
TEST_F(SimE2e, PlannedLawPlayedAndJudged)
{
    const std::string root = out_root();
    const std::string plan = "\"" SLOSH_CLI_PATH "\" plan --path line --length 0.3 --radius 0.049 --height 0.078 "
                             "--eta-max 0.02 --model pmd --jerk-weight 1e-4 --out-dir \"" + root + "/plan\" > \"" + root + "/plan.out\" 2>&1";
    ASSERT_EQ(std::system(plan.c_str()), 0) << text_of(root + "/plan.out");
    ASSERT_EQ(run_sim("--scenario law --law \"" + root + "/plan\" --build float", root + "/s"), 0) << text_of(root + "/s.out");
    const auto s = summary(root + "/s");
    std::ifstream pj(root + "/plan/plan.json");
    const auto p = nlohmann::json::parse(pj);
    const double verified = p["containers"][0]["verified_peak"].get<double>();
    const double predicted = s["containers"][0]["predicted_peak_m"].get<double>();
    const double plant = s["containers"][0]["plant_peak_m"].get<double>();
    const std::string est = "\"" SLOSH_CLI_PATH "\" estimate --motion \"" + root + "/plan/law.csv\" --radius 0.049 "
                            "--height 0.078 --preset calibrated --out \"" + root + "/est.csv\" > \"" + root + "/est.out\" 2>&1";
    ASSERT_EQ(std::system(est.c_str()), 0) << text_of(root + "/est.out");
    const std::string est_out = text_of(root + "/est.out");
    const size_t at = est_out.find("max eta during motion:");
    ASSERT_NE(at, std::string::npos) << est_out;
    const double calibrated = 1e-3 * std::stod(est_out.substr(at + 22));  // printed in mm, 0.01 mm
    EXPECT_NEAR(predicted, calibrated, 5e-5);
    EXPECT_GT(verified, 0);
    EXPECT_NEAR(plant, predicted, 1.5e-3);
    // The law's samples (law.csv row k at t = k dt) against the commanded centre of tick k.
    std::vector<double> law_x;
    {
        std::ifstream f(root + "/plan/law.csv");
        std::string line;
        std::getline(f, line);
        while (std::getline(f, line)) law_x.push_back(std::stod(line.substr(line.find(',', line.find(',', line.find(',', line.find(',', line.find(',') + 1) + 1) + 1) + 1) + 1)));
    }
    ASSERT_GT(law_x.size(), 500u);
    double worst = 0;
    long compared = 0;
    for (const auto &e : decoded_events(root + "/s/run.lcmlog")) {
        if (e.first != "SLOSH_CTRL_OUTPUT") continue;
        auto be = [&](size_t off) {
            uint64_t v = 0;
            for (size_t i = 0; i < 8; ++i) v = (v << 8) | static_cast<uint8_t>(e.second[off + i]);
            return v;
        };
        const long tick = static_cast<long>(be(16));
        const uint64_t bits = be(24 + 19 * 8);  // centre[0]: after position, velocity, acceleration (3 each), quat (4), omega, domega (3 each)
        double x;
        std::memcpy(&x, &bits, sizeof x);
        if (tick >= 1 && tick < static_cast<long>(law_x.size())) {
            worst = std::max(worst, std::fabs(x - law_x[static_cast<size_t>(tick)]));
            ++compared;
        }
    }
    EXPECT_GT(compared, 500);
    EXPECT_LT(worst, 1e-6) << "worst |centre - law| " << worst << " m over " << compared << " ticks";
}

TEST_F(SimE2e, BadInputIsRefused)
{
    const std::string root = out_root();
    EXPECT_EQ(run_sim("--scenario moon", root + "/x"), 2);
    EXPECT_EQ(run_sim("--containers 9", root + "/y"), 2);
    EXPECT_EQ(run_sim("--fault ctrl-freeze@-3", root + "/z"), 2);
    EXPECT_NE(::access((root + "/x/summary.json").c_str(), F_OK), 0);
}

}  // namespace
