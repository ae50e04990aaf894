// `slosh estimate` on motions that drive the liquid out of every model's
// range: heights stay finite numbers, samples above the fill height (or the
// rim's freeboard with --rim) are flagged in the CSV's out_of_range column,
// on stdout and with a warning on stderr; in-range runs are not flagged.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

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

std::string tmp(const std::string &name)
{
    return ::testing::TempDir() + "/slosh_range_" + std::to_string(static_cast<long>(::getpid())) + "_" + name;
}

CliRun slosh(const std::string &args)
{
    const std::string o = tmp("stdout"), e = tmp("stderr");
    const std::string cmd = std::string(SLOSH_CLI_PATH) + " " + args + " >" + o + " 2>" + e + " </dev/null";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
}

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
