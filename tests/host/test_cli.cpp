// End-to-end tests of the `slosh` command-line tool: outputs, and exit code 2
// with a message and no output file for every kind of bad input.
#include <gtest/gtest.h>

#include <png.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct CliRun {
    int code;
    std::string out, err;
};

std::string slurp(const std::string &p)
{
    std::ifstream f(p);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

bool exists(const std::string &p) { return static_cast<bool>(std::ifstream(p)); }

// Unique per process: CTest runs the tests of this file in parallel.
std::string tmp(const std::string &name)
{
    return ::testing::TempDir() + "/slosh_cli_" + std::to_string(static_cast<long>(::getpid())) + "_" + name;
}

CliRun slosh(const std::string &args)
{
    const std::string o = tmp("stdout"), e = tmp("stderr");
    const std::string cmd = std::string(SLOSH_CLI_PATH) + " " + args + " >" + o + " 2>" + e + " </dev/null";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
}

void write(const std::string &path, const std::string &text)
{
    std::ofstream(path) << text;
}

// Decodes a PNG; returns false if it is not one.
bool read_png(const std::string &path, int *w, int *h, int *distinct_rows)
{
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        std::fclose(f);
        return false;
    }
    png_init_io(png, f);
    png_read_png(png, info, PNG_TRANSFORM_STRIP_16 | PNG_TRANSFORM_PACKING | PNG_TRANSFORM_EXPAND, nullptr);
    *w = static_cast<int>(png_get_image_width(png, info));
    *h = static_cast<int>(png_get_image_height(png, info));
    png_bytepp rows = png_get_rows(png, info);
    const size_t bytes = png_get_rowbytes(png, info);
    int distinct = 0;
    for (int y = 1; y < *h; ++y)
        if (std::memcmp(rows[y], rows[y - 1], bytes) != 0) ++distinct;
    *distinct_rows = distinct;
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return true;
}

const std::string kHeader = "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n";

}  // namespace

TEST(Cli, HelpAndParams)
{
    CliRun r = slosh("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("estimate"), std::string::npos);
    r = slosh("estimate --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("--height-formula"), std::string::npos);
    r = slosh("params --radius 0.049 --height 0.049");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("18.7189"), std::string::npos) << r.out;
    r = slosh("params --json --modes 5");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("\"n\": 5"), std::string::npos);
    r = slosh("frobnicate");
    EXPECT_EQ(r.code, 2);
    r = slosh("");
    EXPECT_EQ(r.code, 2);
}

TEST(Cli, EstimateWritesCsvPlotAndSummary)
{
    const std::string csv = tmp("se.csv"), png = tmp("se.png");
    std::remove(csv.c_str());
    std::remove(png.c_str());
    const CliRun r = slosh("estimate --path Sg --modes 3 --out " + csv + " --plot " + png);
    ASSERT_EQ(r.code, 0) << r.err;
    std::istringstream in(slurp(csv));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "t,eta,eta_1,eta_2,eta_3,out_of_range");
    size_t rows = 0;
    double peak = 0;
    while (std::getline(in, line)) {
        ++rows;
        double t, eta, e1, e2, e3;
        ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &eta, &e1, &e2, &e3), 5) << line;
        EXPECT_NEAR(eta, e1 + e2 + e3, 1e-9);
        if (t <= 2.8) peak = std::max(peak, eta);
    }
    EXPECT_EQ(rows, 4201u);  // 1.5 T at 1 kHz, both ends
    char expect[64];
    std::snprintf(expect, sizeof expect, "max eta during motion: %.2f mm", peak * 1e3);
    EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
    int w = 0, h = 0, distinct = 0;
    ASSERT_TRUE(read_png(png, &w, &h, &distinct));
    EXPECT_EQ(w, 1100);
    EXPECT_EQ(h, 500);
    EXPECT_GT(distinct, 50);  // a drawn plot, not a blank image
    EXPECT_FALSE(exists(csv + ".tmp"));
}

TEST(Cli, EstimateFromMotionFileAndFormulas)
{
    // A short tilt move written as a position-only file.
    std::ostringstream os;
    os << "t,x,y,z,psi\n";
    for (int k = 0; k <= 1000; ++k) {
        const double t = k * 1e-3, s = 0.5 - 0.5 * std::cos(M_PI * t);
        os << t << "," << 0.2 * s << ",0,0," << 0.3 * s << "\n";
    }
    const std::string mf = tmp("tilt.csv"), out = tmp("tilt_eta.csv");
    write(mf, os.str());
    for (const char *f : {"pen-tan", "pen-tan-xy", "pen-rad", "pen-vert"}) {
        const CliRun r = slosh("estimate --motion " + mf + " --model pen --height-formula " + f + " --out " + out);
        EXPECT_EQ(r.code, 0) << f << ": " << r.err;
        EXPECT_NE(r.out.find("differentiated"), std::string::npos);
    }
    for (const char *f : {"pmsd", "l", "nl", "lp"}) {
        const CliRun r = slosh("estimate --motion " + mf + " --model pmsd --alpha 0.5 --w 3 --height-formula " +
                            std::string(f) + " --modes 2 --out " + out);
        EXPECT_EQ(r.code, 0) << f << ": " << r.err;
    }
    const CliRun r = slosh("estimate --path Te --model lmsd --rate 2000 --rest 0.2 --out " + out);
    EXPECT_EQ(r.code, 0) << r.err;
    const CliRun warn = slosh("estimate --path Sg --radius 0.05 --height 0.1 --out " + out);
    EXPECT_EQ(warn.code, 0);
    EXPECT_NE(warn.err.find("validated range"), std::string::npos) << warn.err;
}

TEST(Cli, BadInputExitsWithCode2AndNoOutput)
{
    const std::string out = tmp("bad_out.csv");
    const std::string good = tmp("good_motion.csv");
    write(good, kHeader + "0,0,0,0,0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0,0,0,0,0\n");
    const std::vector<std::pair<std::string, std::string>> bad_files = {
        {"missing", "t,x,y,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n0,0,0,0,0,0,0,0,0,0,0,0\n"},
        {"duplicate", "t,x,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n0,0,0,0,0,0,0,0,0,0,0,0,0,0\n"},
        {"nonfinite", kHeader + "0,0,0,0,0,0,0,0,0,0,0,0,0\n0.001,0,nan,0,0,0,0,0,0,0,0,0,0\n"},
        {"time", kHeader + "0,0,0,0,0,0,0,0,0,0,0,0,0\n0,0,0,0,0,0,0,0,0,0,0,0,0\n"},
        {"two_blocks", "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta,psi,dpsi,ddpsi\n"
                       "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n"},
        {"ragged", kHeader + "0,0,0,0,0,0,0,0,0,0,0,0,0\n0.001,0,0,0\n"},
    };
    std::vector<std::string> cases = {
        "estimate --path Se --radius -0.05 --out " + out,
        "estimate --path Se --radius nan --out " + out,
        "estimate --path Se --height 0 --out " + out,
        "estimate --path Se --height inf --out " + out,
        "estimate --path Se --radius 0.05 --height 0.01 --out " + out,  // h/R = 0.2
        "estimate --path Se --radius 0.05 --height 0.2 --out " + out,   // h/R = 4
        "estimate --path Se --modes 0 --out " + out,
        "estimate --path Se --modes 6 --out " + out,
        "estimate --path Se --modes two --out " + out,
        "estimate --path Se --model foo --out " + out,
        "estimate --path Se --height-formula bar --out " + out,
        "estimate --path Se --model pen --height-formula pmsd --out " + out,
        "estimate --path Se --model pmd --height-formula pen-tan --out " + out,
        "estimate --path Se --model pmd --alpha 0.5 --out " + out,
        "estimate --path Se --model pmsd --alpha -1 --out " + out,
        "estimate --path Se --rate 0 --out " + out,
        "estimate --path Se --rate -1000 --out " + out,
        "estimate --path Se --duration -1 --out " + out,
        "estimate --path Se --duration 0 --out " + out,
        "estimate --path Se --rest -0.5 --out " + out,
        "estimate --path Xy --out " + out,
        "estimate --path Se",
        "estimate --out " + out,
        "estimate --path Se --motion " + good + " --out " + out,
        "estimate --path Se --out " + out + " --unknown 3",
        "estimate --motion /nonexistent.csv --out " + out,
        "estimate --motion " + good + " --duration 3 --out " + out,
        "params --radius 0",
        "validate --data /nonexistent",
        "validate",
    };
    for (const auto &f : bad_files) {
        const std::string p = tmp("bad_" + f.first + ".csv");
        write(p, f.second);
        cases.push_back("estimate --motion " + p + " --out " + out);
    }
    for (const auto &c : cases) {
        std::remove(out.c_str());
        const CliRun r = slosh(c);
        EXPECT_EQ(r.code, 2) << c << "\nstderr: " << r.err;
        EXPECT_FALSE(r.err.empty()) << c;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one-line message expected for: " << c << "\n" << r.err;
        EXPECT_FALSE(exists(out)) << "output written despite the error: " << c;
    }
    // An existing output file survives a failed run untouched.
    write(out, "previous contents\n");
    EXPECT_EQ(slosh("estimate --motion " + tmp("bad_nonfinite.csv") + " --out " + out).code, 2);
    EXPECT_EQ(slurp(out), "previous contents\n");
}

TEST(Cli, ValidateWritesJson)
{
    const std::string js = tmp("validation.json");
    std::remove(js.c_str());
    const CliRun r = slosh(std::string("validate --data ") + SLOSH_TEST_DATA_DIR + "/validation --modes 1 --json " + js);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("summary over 24 runs"), std::string::npos);
    EXPECT_NE(slurp(js).find("\"runs\""), std::string::npos);
}

// --realtime runs the tick against the wall clock and reports the misses it
// counted; how many depends on the machine's load, so only the report is checked.
TEST(Cli, OnlineRealtimeReportsWallClockMisses)
{
    const std::string out = tmp("online_rt.csv");
    const CliRun r = slosh("online --to 0.2,0,0 --realtime --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const size_t at = r.out.find("wall clock at 1000 Hz: ");
    ASSERT_NE(at, std::string::npos) << r.out;
    long misses = -1;
    const size_t m = r.out.find("deadline misses ", at);
    ASSERT_NE(m, std::string::npos) << r.out;
    misses = std::stol(r.out.substr(m + 16));
    std::printf("realtime run: %ld deadline misses\n", misses);
    EXPECT_GE(misses, 0);
}

TEST(Cli, OnlineWritesCommandedMotionThatEstimatesAgain)
{
    const std::string out = tmp("online.csv"), png = tmp("online.png"), eta = tmp("online_eta.csv");
    std::remove(out.c_str());
    CliRun r = slosh("online --to 0.5,0,0 --rotate 180 --pivot-at-pendulum --out " + out + " --plot " + png);
    ASSERT_EQ(r.code, 0) << r.err;
    // The default run is on the simulated clock, where no deadline is timed: it says
    // so instead of counting misses (the miss path is tested in test_ctrl_runner).
    EXPECT_NE(r.out.find("simulated clock at 1000 Hz"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("no deadlines (simulated clock"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("deadline misses"), std::string::npos) << r.out;
    EXPECT_NE(slurp(out).find("qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz,eta_pmd,eta_pen"), std::string::npos);
    int w, h, distinct;
    EXPECT_TRUE(read_png(png, &w, &h, &distinct));
    // The written motion through `slosh estimate --preset calibrated` gives the tick's own PMD
    // prediction (the tick's default estimator).
    r = slosh("estimate --motion " + out + " --rest 0 --preset calibrated --out " + eta);
    ASSERT_EQ(r.code, 0) << r.err;
    std::istringstream a(slurp(out)), b(slurp(eta));
    std::string la, lb;
    std::getline(a, la);
    std::getline(b, lb);
    // Row 0 is the state before the first tick (heights 0; the calibrated
    // estimator's height at rest is its residual c).
    std::getline(a, la);
    std::getline(b, lb);
    double worst = 0;
    while (std::getline(a, la) && std::getline(b, lb)) {
        const double eta_tick = std::stod(la.substr(la.rfind(',', la.rfind(',') - 1) + 1));
        const double eta_est = std::stod(lb.substr(lb.find(',') + 1));
        worst = std::max(worst, std::fabs(eta_tick - eta_est));
    }
    // The tick predicts with its multirate estimator, the offline run with RK4 at
    // every sample: within the multirate accuracy guard (0.1 mm over a trace,
    // test_multirate), here 3.8 um measured (calibrated; 6.3 um published); guarded at 2e-5 m.
    EXPECT_LT(worst, 2e-5) << "tick and offline estimate differ";
    // Without tilt the motion is a pure yaw: SCARA block.
    r = slosh("online --to 0.2,0.1,0 --rotate 45 --tilt off --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(slurp(out).find("theta,dtheta,ddtheta,eta_pmd,eta_pen"), std::string::npos);
}

TEST(Cli, OnlineBadInput)
{
    const std::string out = tmp("online_bad.csv");
    for (const std::string c : {"--to 0.5,0", "--to 0.5,0,0,1", "--to nan,0,0", "--to 5,0,0", "--to 0.5,0,0 --rotate 400",
                                "--to 0.5,0,0 --vmax 0", "--to 0.5,0,0 --amax -1", "--to 0.5,0,0 --amax 9",
                                "--to 0.5,0,0 --tilt maybe", "--to 0.5,0,0 --jmax inf", "--to 0.5,0,0 --zero-stages 9",
                                "--to 0.5,0,0 --from 3,0,0", "--rotate 10"}) {
        std::remove(out.c_str());
        const CliRun r = slosh("online " + c + " --out " + out);
        EXPECT_EQ(r.code, 2) << c << "\n" << r.err;
        EXPECT_FALSE(r.err.empty()) << c;
        EXPECT_FALSE(exists(out)) << c;
    }
}

TEST(Cli, EstimateFixedPointFollowsTheDoubleEstimator)
{
    // The fixed-point twin on a paper path: every eta sample within 0.1 mm of the double run.
    const std::string a = tmp("te_double.csv"), b = tmp("te_fixed.csv");
    ASSERT_EQ(slosh("estimate --path Te --model pen --out " + a).code, 0);
    const CliRun r = slosh("estimate --path Te --model pen --fixed-point --out " + b);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(fixed point)"), std::string::npos) << r.out;
    std::istringstream ia(slurp(a)), ib(slurp(b));
    std::string la, lb;
    std::getline(ia, la);
    std::getline(ib, lb);
    EXPECT_EQ(la, lb);
    size_t rows = 0;
    double worst = 0;
    while (std::getline(ia, la) && std::getline(ib, lb)) {
        double ta, ea, tb, eb;
        ASSERT_EQ(std::sscanf(la.c_str(), "%lf,%lf", &ta, &ea), 2);
        ASSERT_EQ(std::sscanf(lb.c_str(), "%lf,%lf", &tb, &eb), 2);
        EXPECT_DOUBLE_EQ(ta, tb);
        worst = std::max(worst, std::fabs(ea - eb));
        ++rows;
    }
    EXPECT_GT(rows, 1000u);
    EXPECT_LE(worst, 0.1e-3);
    const CliRun bad = slosh("estimate --path Te --model lmsd --fixed-point --out " + tmp("bad.csv"));
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--fixed-point"), std::string::npos);
    EXPECT_FALSE(exists(tmp("bad.csv")));
}

// `slosh fixed-config` writes exactly the committed generated data of both builds.
TEST(Cli, FixedConfigWritesTheCommittedScenarioData)
{
    const std::string q = tmp("scenario_q31.c"), f = tmp("scenario_f32.c");
    std::remove(q.c_str());
    std::remove(f.c_str());
    const CliRun r = slosh("fixed-config --out " + q + " --float-out " + f);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string generated = std::string(SLOSH_TEST_DATA_DIR) + "/../../firmware/generated/";
    EXPECT_EQ(slurp(q), slurp(generated + "slosh_scenario_q31.c"));
    EXPECT_EQ(slurp(f), slurp(generated + "slosh_scenario_f32.c"));
    EXPECT_FALSE(slurp(f).empty());
    std::remove(q.c_str());
    std::remove(f.c_str());
}

// Estimates of motions that drive the liquid out of every model's range:
// heights stay finite numbers, samples above the fill height (or the rim's
// freeboard with --rim) are flagged in the CSV's out_of_range column, on
// stdout and with a warning on stderr; in-range runs are not flagged.
namespace {

// A 2 s SCARA motion at rest but for one sample of ax = a at t = 0.5 s.
std::string spike_motion(double a)
{
    std::ostringstream os;
    os << "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n";
    for (int k = 0; k <= 2000; ++k) os << k * 1e-3 << ",0,0,0,0,0,0," << (k == 500 ? a : 0.0) << ",0,0,0,0,0\n";
    return os.str();
}

struct Column {
    long rows = 0, flagged = 0;
    bool all_finite = true;
    double max_eta = 0;
};

// Reads t,eta,...,out_of_range; checks the flag against the height and the limit.
Column read_trace(const std::string &path, double limit)
{
    Column c;
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);
    EXPECT_NE(line.find(",out_of_range"), std::string::npos) << line;
    while (std::getline(f, line)) {
        const double eta = std::strtod(line.c_str() + line.find(',') + 1, nullptr);
        const int flag = line.back() - '0';
        ++c.rows;
        c.flagged += flag;
        if (!std::isfinite(eta)) c.all_finite = false;
        c.max_eta = std::fmax(c.max_eta, eta);
        EXPECT_EQ(flag, eta > limit ? 1 : 0) << line;
    }
    return c;
}

}  // namespace

TEST(CliHeightRange, AbsurdExcitationIsFlaggedNotPassedOn)
{
    const std::string motion = tmp("spike.csv"), out = tmp("spike_eta.csv");
    for (double a : {1e6, 1e200}) {
        std::ofstream(motion) << spike_motion(a);
        for (const char *model : {"pmd", "pmsd", "lmsd", "pen"}) {
            const CliRun r = slosh("estimate --motion " + motion + " --model " + model + " --out " + out);
            if (r.code == 2) {  // refused: a message, no output
                EXPECT_NE(r.err.find("slosh estimate:"), std::string::npos) << r.err;
                EXPECT_FALSE(std::ifstream(out).good());
                continue;
            }
            ASSERT_EQ(r.code, 0) << model << " a = " << a << ": " << r.err;
            EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
            EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
            const Column c = read_trace(out, 0.078);
            EXPECT_TRUE(c.all_finite) << model;
            EXPECT_GT(c.flagged, 0) << model << " a = " << a << ": max eta " << c.max_eta;
            EXPECT_NE(r.out.find("out of range:"), std::string::npos) << r.out;
            EXPECT_NE(r.err.find("warning: the predicted height exceeds 78.00 mm (the fill height)"), std::string::npos)
                << r.err;
            std::remove(out.c_str());
        }
    }
    std::remove(motion.c_str());
}

TEST(CliHeightRange, RimFlagsHeightsAboveTheFreeboard)
{
    const std::string out = tmp("sg.csv");
    // Sg peaks at 24.6 mm (PMD N = 3): within the fill height, above a 10 mm freeboard.
    CliRun r = slosh("estimate --path Sg --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    Column c = read_trace(out, 0.078);
    EXPECT_EQ(c.flagged, 0);
    EXPECT_GT(c.max_eta, 0.010);
    r = slosh("estimate --path Sg --rim 0.088 --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    c = read_trace(out, 0.010 + 1e-12);
    EXPECT_GT(c.flagged, 0);
    EXPECT_NE(r.err.find("the rim's freeboard"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("spill"), std::string::npos) << r.err;
    std::remove(out.c_str());
    for (const char *bad : {"--rim 0.078", "--rim 0.05", "--rim -1", "--rim nan"}) {
        r = slosh(std::string("estimate --path Sg ") + bad + " --out " + out);
        EXPECT_EQ(r.code, 2) << bad;
        EXPECT_FALSE(std::ifstream(out).good()) << bad;
    }
}

TEST(CliHeightRange, ContainersOutsideThePhysicalRangesAreRefused)
{
    const std::string out = tmp("bad.csv");
    for (const char *bad : {"--gravity 1e-300", "--gravity 1e300", "--radius 1e-300 --height 1e-300",
                            "--radius 1e300 --height 1e300", "--density 1", "--viscosity 10"}) {
        const CliRun r = slosh(std::string("estimate --path Sg ") + bad + " --out " + out);
        EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
        EXPECT_FALSE(std::ifstream(out).good()) << bad;
        const CliRun q = slosh(std::string("params ") + bad + " --json");
        EXPECT_EQ(q.code, 2) << bad << ": " << q.out << q.err;
        EXPECT_EQ(q.out.find("inf"), std::string::npos) << q.out;
    }
}
