// Motion CSV parsing: the three rotation blocks, the position-only form with
// its differentiation, and every malformed-input case.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "differentiate.hpp"
#include "motion_csv.hpp"
#include "paper_paths.hpp"

using namespace slosh;

namespace {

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
    expect_error(s + "0.002,1e999,0,0,0,0,0,1,2,3,0.1,0.2,0.3\n", "non-finite");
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
