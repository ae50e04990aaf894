// Motion CSV parsing: the three rotation blocks, the position-only form with
// its differentiation, and every malformed-input case.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "differentiate.hpp"
#include "limits.hpp"
#include "motion_csv.hpp"
#include "paper_paths.hpp"

using namespace slosh;

namespace {

// A string literal with its embedded NUL bytes.
template <size_t N>
std::string bytes(const char (&s)[N])
{
    return std::string(s, N - 1);
}

void expect_error(const std::string &text, const std::string &fragment)
{
    try {
        parse_motion_csv(text, "m.csv");
        ADD_FAILURE() << "accepted:\n" << text;
    } catch (const CsvError &e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

const char *kScara =
    "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n"
    "0,0,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n"
    "0.001,1e-3,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n";

}  // namespace

TEST(MotionCsv, ParsesEachRotationBlock)
{
    Motion m = parse_motion_csv(kScara, "a");
    EXPECT_EQ(m.kind, RotationKind::Scara);
    ASSERT_EQ(m.samples.size(), 2u);
    EXPECT_EQ(m.samples[1].pos[0], 1e-3);
    EXPECT_EQ(m.samples[0].acc[2], 3.0);
    EXPECT_EQ(m.samples[0].accel, 0.3);

    // Columns in another order, CRLF line ends, an extra annotation column.
    m = parse_motion_csv("psi,dpsi,ddpsi,t,x,y,z,vx,vy,vz,ax,ay,az,note\r\n"
                         "0.5,1,2,0,0,0,0,0,0,0,0,0,0,7\r\n"
                         "0.6,1,2,0.01,0,0,0,0,0,0,0,0,0,7\r\n",
                         "b");
    EXPECT_EQ(m.kind, RotationKind::Tilt);
    EXPECT_EQ(m.samples[1].angle, 0.6);

    m = parse_motion_csv("t,x,y,z,vx,vy,vz,ax,ay,az,qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz\n"
                         "0,0,0,0,0,0,0,0,0,0,1,0,0,0,0.1,0.2,0.3,0,0,0\n"
                         "1,0,0,0,0,0,0,0,0,0,0.7071067812,0.7071067812,0,0,0.1,0.2,0.3,0,0,0\n",
                         "c");
    EXPECT_EQ(m.kind, RotationKind::Pose);
    EXPECT_NEAR(m.samples[1].quat[1], std::sqrt(0.5), 1e-9);
    EXPECT_EQ(m.samples[0].w[2], 0.3);
}

TEST(MotionCsv, RejectsMalformedInput)
{
    expect_error("", "empty file");
    expect_error("t,x,y,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n0,0,0,0,0,0,0,0,0,0,0,0\n", "missing column 'z'");
    expect_error("t,x,y,z,vx,vy,vz,ax,ay,az\n0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,0\n", "no rotation block");
    expect_error("t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta\n0,0,0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,0,0,0\n",
                 "missing column 'ddtheta'");
    expect_error("t,x,y,z,vx,vy,vz,ax,ay,theta,dtheta,ddtheta\n0,0,0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,0,0,0\n",
                 "missing column 'az'");
    expect_error("t,x,y,z,x,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n", "duplicated column 'x'");
    expect_error("t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta,psi,dpsi,ddpsi\n0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n",
                 "more than one rotation block");
    expect_error("t,x,y,z,theta,psi\n0,0,0,0,0,0\n", "more than one rotation block");
    std::string s = kScara;
    expect_error(s + "0.002,nan,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "non-finite");
    expect_error(s + "0.002,inf,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "non-finite");
    expect_error(s + "0.002,1e999,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "column 'x': out of range '1e999'");
    expect_error(s + "0.002,-1e999,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "out of range");
    expect_error(s + "0.002,abc,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "not a number");
    expect_error(s + "0.002,,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "not a number");
    expect_error(s + "0.002,0,0,0,0,0,0,1,2,3,0.1,0.2\n", "expected 13 fields, found 12");
    expect_error(s + "0.001,0,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "m.csv:4: time not strictly increasing");
    expect_error(s + "0.0005,0,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "time not strictly increasing");
    expect_error("t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n0,0,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "at least 2");
    expect_error("t,x,y,z,vx,vy,vz,ax,ay,az,qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz\n"
                 "0,0,0,0,0,0,0,0,0,0,2,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0\n",
                 "not unit length");
    EXPECT_THROW(read_motion_csv("/nonexistent/motion.csv"), CsvError);
}

// Position-only files: derivatives by local cubic least squares must match
// the analytic ones of a paper path (samples at 1 kHz, 25 ms half-window).
TEST(MotionCsv, PositionOnlyFormIsDifferentiated)
{
    const PaperPathMotion path(PaperPath::Sg, 2.8);
    std::ostringstream os;
    os.precision(17);
    os << "t,x,y,z,theta\n";
    for (int k = 0; k <= 2800; ++k) {
        const MotionSample s = path.at(k * 1e-3);
        os << s.t << "," << s.pos[0] << "," << s.pos[1] << "," << s.pos[2] << "," << s.angle << "\n";
    }
    bool diff = false;
    const Motion m = parse_motion_csv(os.str(), "pos", MotionCsvOptions(), &diff);
    EXPECT_TRUE(diff);
    double acc_err = 0, acc_max = 0, vel_err = 0;
    for (size_t k = 0; k < m.samples.size(); ++k) {
        const MotionSample ref = path.at(m.samples[k].t);
        for (int i = 0; i < 3; ++i) {
            vel_err = std::max(vel_err, std::fabs(m.samples[k].vel[i] - ref.vel[i]));
            acc_err = std::max(acc_err, std::fabs(m.samples[k].acc[i] - ref.acc[i]));
            acc_max = std::max(acc_max, std::fabs(ref.acc[i]));
        }
        EXPECT_NEAR(m.samples[k].accel, ref.accel, 0.02 * 3.2);
    }
    std::printf("position-only differentiation: max velocity error %.2e m/s, max acceleration error %.3f m/s^2 "
                "(%.2f %% of peak)\n", vel_err, acc_err, 100 * acc_err / acc_max);
    EXPECT_LT(vel_err, 1e-4);
    EXPECT_LT(acc_err, 0.02 * acc_max);
}

TEST(Differentiate, ExactForCubicsOnNonUniformGrid)
{
    std::vector<double> t, x, d1, d2;
    double tt = 0;
    for (int i = 0; i < 200; ++i) {
        t.push_back(tt);
        x.push_back(2 - tt + 3 * tt * tt - 0.5 * tt * tt * tt);
        tt += 0.01 + 0.005 * std::sin(i);
    }
    differentiate(t, x, 0.05, &d1, &d2);
    for (size_t i = 0; i < t.size(); ++i) {
        EXPECT_NEAR(d1[i], -1 + 6 * t[i] - 1.5 * t[i] * t[i], 1e-8);
        EXPECT_NEAR(d2[i], 6 - 3 * t[i], 1e-6);
    }
}

// Bytes the strict reader must not misread: a NUL inside a field, a UTF-8
// byte-order mark, subnormal and out-of-range numbers.
TEST(MotionCsv, NulBomAndNumberRange)
{
    const std::string s = kScara;
    expect_error(s + bytes("0.002,1\0" "5,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n"), "not a number: '1\\x005'");
    expect_error(s + bytes("0.002,\0,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n"), "not a number: '\\x00'");
    expect_error(bytes("t,x,y,z\0,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n"), "missing column 'z'");
    expect_error(s + "0.002,\x1b[2J,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "not a number: '\\x1b[2J'");

    // A leading byte-order mark is skipped; one anywhere else is not a BOM.
    Motion m = parse_motion_csv("\xEF\xBB\xBF" + s, "bom");
    EXPECT_EQ(m.samples.size(), 2u);
    expect_error("\xEF\xBB\xBF\xEF\xBB\xBF" + s, "missing column 't'");
    expect_error(s + "\xEF\xBB\xBF" "0.002,0,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "not a number");
    const CsvTable tab = parse_numeric_csv("\xEF\xBB\xBFt,eta\n0,1\n", "measured");
    EXPECT_EQ(tab.column("t"), 0);

    // Subnormals are finite numbers and are read as such; values below the
    // smallest subnormal round to zero; beyond the largest double is an error.
    m = parse_motion_csv(s + "0.002,4.9406564584124654e-324,-2.2e-310,1e-400,0,0,0,1,2,3,0.1,0.2,0.3\n", "sub");
    ASSERT_EQ(m.samples.size(), 3u);
    EXPECT_EQ(m.samples[2].pos[0], 4.9406564584124654e-324);
    EXPECT_GT(m.samples[2].pos[0], 0.0);
    EXPECT_EQ(m.samples[2].pos[1], -2.2e-310);
    EXPECT_EQ(m.samples[2].pos[2], 0.0);
    expect_error(s + "0.002,1.8e308,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "out of range");
    expect_error(s + "0.002,nan,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "column 'x': non-finite value 'nan'");
}

// The position-only form fits a cubic over every window: the samples inside
// one window are bounded so that a huge --smooth-window cannot take hours.
TEST(MotionCsv, SmoothingWindowSampleCountIsBounded)
{
    std::ostringstream os;
    os << "t,x,y,z,theta\n";
    const size_t n = kMaxSmoothSamples + 10;
    for (size_t k = 0; k < n; ++k) os << static_cast<double>(k) * 1e-3 << ",0,0,0,0\n";
    MotionCsvOptions wide;
    wide.smooth_half_width = 1e9;
    try {
        parse_motion_csv(os.str(), "pos", wide);
        ADD_FAILURE() << "accepted";
    } catch (const CsvError &e) {
        EXPECT_NE(std::string(e.what()).find("--smooth-window"), std::string::npos) << e.what();
    }
    MotionCsvOptions narrow;  // 51 samples per window
    EXPECT_EQ(parse_motion_csv(os.str(), "pos", narrow).samples.size(), n);
}

// Only regular files are read, and at most kMaxInputBytes of them.
TEST(MotionCsv, ReadsOnlyBoundedRegularFiles)
{
    namespace fs = std::filesystem;
    const std::string d = ::testing::TempDir() + "/slosh_csv_files_" + std::to_string(static_cast<long>(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    auto message = [](const std::string &path) {
        try {
            read_text_file(path);
        } catch (const CsvError &e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(message(d).find("is a directory"), std::string::npos) << message(d);
    EXPECT_NE(message("/dev/zero").find("not a regular file"), std::string::npos) << message("/dev/zero");
    ASSERT_EQ(::mkfifo((d + "/fifo").c_str(), 0600), 0);
    EXPECT_NE(message(d + "/fifo").find("not a regular file"), std::string::npos);
    EXPECT_NE(message(d + "/missing.csv").find("cannot open"), std::string::npos);
    const std::string big = d + "/big.csv";
    std::ofstream(big) << "t,x\n";
    fs::resize_file(big, kMaxInputBytes + 1);
    EXPECT_NE(message(big).find("too large"), std::string::npos) << message(big);
    fs::resize_file(big, 1000);
    EXPECT_EQ(read_text_file(big).size(), 1000u);
    fs::remove_all(d);
}
