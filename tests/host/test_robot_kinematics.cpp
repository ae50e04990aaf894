// Smart-Six kinematics (host_tools/robot/smart_six.hpp) against independent
// references: poses worked out by hand from the DH table, FK of the IK
// solution (every branch), central finite differences of FK for the Jacobian
// and for the tool velocity and acceleration, and limits/reach figures
// constructed from the geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smart_six.hpp"

using namespace slosh::robot;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

Eigen::Matrix3d rot(const Eigen::Vector3d &axis, double angle)
{
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Rotation vector of R (log map), for finite differences of orientations.
Eigen::Vector3d rotvec(const Eigen::Matrix3d &R)
{
    const Eigen::AngleAxisd aa(R);
    return aa.angle() * aa.axis();
}

// Random joints inside the limits, joint 6 within +-pi.
Joints random_joints(const SmartSix &arm, std::mt19937_64 &rng)
{
    Joints q;
    for (int i = 0; i < 6; ++i) {
        const JointLimit &l = arm.limits()[i];
        const double lo = i == 5 ? -kPi : l.lo, hi = i == 5 ? kPi : l.hi;
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    return q;
}

bool well_conditioned(const IkResult &r, double c)
{
    return r.wrist_sin > c && r.elbow_sin > c && r.shoulder_dist > c;
}

SmartSix arm_with_tray()
{
    SmartSix arm = SmartSix::standard();
    Pose tool;
    tool.R = rot({1, 0, 0}, kPi);
    tool.p = Eigen::Vector3d(0.02, -0.01, 0.15);
    arm.set_tool(tool);
    return arm;
}

}  // namespace

// The DH table by hand: at home the upper arm is vertical (0.59 above the
// shoulder at x = a1, z = d1), the elbow offset a3 points up, the forearm d4
// points forward and the flange (d6) down.
TEST(RobotKinematics, HomePoseByHand)
{
    const SmartSix arm = SmartSix::standard();
    const Pose T = arm.forward_flange(SmartSix::home());
    EXPECT_NEAR((T.p - Eigen::Vector3d(0.15 + 0.6471, 0, 0.45 + 0.59 + 0.13 - 0.095)).norm(), 0, 1e-12);
    EXPECT_NEAR((T.R.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-12);
    // Joint 1 by 90 degrees turns it about the vertical; q2 = 90 deg lays the
    // upper arm forward and points the forearm down.
    Joints q = SmartSix::home();
    q[0] = kPi / 2;
    EXPECT_NEAR((arm.forward_flange(q).p - Eigen::Vector3d(0, 0.7971, 1.075)).norm(), 0, 1e-12);
    q = SmartSix::home();
    q[1] = kPi / 2;
    q[4] = 0;  // flange along the forearm: down
    const Pose T2 = arm.forward_flange(q);
    EXPECT_NEAR((T2.p - Eigen::Vector3d(0.15 + 0.59 + 0.13, 0, 0.45 - 0.6471 - 0.095)).norm(), 0, 1e-12);
    const IkResult h = arm.inverse(arm.forward(SmartSix::home()), SmartSix::home());
    EXPECT_EQ(h.status, IkStatus::ok) << h.detail;
}

// FK(IK(FK(q))) = FK(q) at 1000 random well-conditioned poses: position
// within 1e-9 m, orientation within 1e-9 rad; seeded with q (or q perturbed
// by up to 0.05 rad) the nearest branch is q itself, within 1e-8 rad.
TEST(RobotKinematics, InverseOfForwardIsIdentity)
{
    const SmartSix arm = arm_with_tray();
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> pert(-0.05, 0.05);
    int tested = 0;
    while (tested < 1000) {
        const Joints q = random_joints(arm, rng);
        const Pose target = arm.forward(q);
        const IkResult self = arm.inverse(target, q);
        if (!well_conditioned(self, 0.05)) continue;
        ++tested;
        Joints near = q;
        for (double &x : near) x += pert(rng);
        const IkResult r = arm.inverse(target, near);
        ASSERT_EQ(r.status, IkStatus::ok) << r.detail;
        const Pose back = arm.forward(r.q);
        EXPECT_LT(position_error(target, back), 1e-9);
        EXPECT_LT(orientation_error(target, back), 1e-9);
        for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.q[i], q[i], 1e-8) << "joint " << i + 1;
    }
}

// Every branch the enumerator returns reproduces the pose (1e-9 m, 1e-9 rad),
// the branches are distinct, and 4 or 8 exist (the back shoulder branch only
// where the wrist centre is within reach from behind axis 1).
TEST(RobotKinematics, EveryBranchReproducesThePose)
{
    const SmartSix arm = arm_with_tray();
    std::mt19937_64 rng(3);
    int eights = 0;
    for (int n = 0; n < 1000; ++n) {
        const Joints q = random_joints(arm, rng);
        const Pose target = arm.forward(q);
        const IkResult self = arm.inverse(target, q);
        if (!well_conditioned(self, 1e-3)) continue;
        const std::vector<IkResult> all = arm.inverse_all(target, q);
        ASSERT_TRUE(all.size() == 4 || all.size() == 8) << all.size();
        eights += all.size() == 8;
        for (size_t i = 0; i < all.size(); ++i) {
            const Pose back = arm.forward(all[i].q);
            EXPECT_LT(position_error(target, back), 1e-9);
            EXPECT_LT(orientation_error(target, back), 1e-9);
            for (size_t j = 0; j < i; ++j) {
                double d = 0;
                for (int k = 0; k < 6; ++k) d = std::max(d, std::fabs(all[i].q[k] - all[j].q[k]));
                EXPECT_GT(d, 1e-6);
            }
        }
    }
    EXPECT_GT(eights, 0);
}

// A path solved tick by tick (near = previous solution): a 0.5 m line with the
// tray turning 2 pi about the vertical and tilting 30 degrees keeps its
// branch, and no joint moves more than its speed limit allows in a tick
// (joint 6 runs continuously past pi: no wrap).
TEST(RobotKinematics, BranchContinuityAlongAPath)
{
    const SmartSix arm = arm_with_tray();
    Joints q = SmartSix::home();
    q[1] = 20 * kDeg;
    q[2] = -20 * kDeg;
    q[4] = kPi / 2 - 0 * kDeg;
    const Pose start = arm.forward(q);
    const IkResult r0 = arm.inverse(start, q);
    ASSERT_EQ(r0.status, IkStatus::ok);
    const int n = 4000;  // 4 s at 1 kHz
    const double dt = 1e-3;
    const double q6_start = q[5];
    for (int k = 1; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        const double sig = s - std::sin(2 * kPi * s) / (2 * kPi);  // smooth 0 -> 1
        Pose T;
        T.p = start.p + Eigen::Vector3d(0, 0.5 * sig, 0.1 * sig);
        T.R = rot({0, 0, 1}, 2 * kPi * sig) * rot({1, 0, 0}, 30 * kDeg * std::sin(kPi * s)) * start.R;
        const IkResult r = arm.inverse(T, q);
        ASSERT_EQ(r.status, IkStatus::ok) << "tick " << k << ": " << r.detail;
        EXPECT_EQ(r.branch.shoulder, r0.branch.shoulder);
        EXPECT_EQ(r.branch.elbow, r0.branch.elbow);
        EXPECT_EQ(r.branch.wrist, r0.branch.wrist);
        for (int i = 0; i < 6; ++i) EXPECT_LT(std::fabs(r.q[i] - q[i]), arm.limits()[i].vmax * dt) << i;
        q = r.q;
    }
    // The end pose is the start orientation turned by a full turn: solved
    // afresh from the start joints it gives the same joints except joint 6,
    // which the path carried one full turn further.
    Pose end;
    end.p = start.p + Eigen::Vector3d(0, 0.5, 0.1);
    end.R = start.R;
    const IkResult fresh = arm.inverse(end, r0.q);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(q[i], fresh.q[i], 1e-9) << i;
    EXPECT_NEAR(std::fabs(q[5] - fresh.q[5]), 2 * kPi, 1e-9);
    EXPECT_NEAR(fresh.q[5], q6_start, 1.0);
}

// Jacobian against central differences of FK (step 1e-6 rad): linear part
// within 1e-8 m/rad, angular part (log of R(q+h) R(q-h)^T / 2h) within 1e-8.
TEST(RobotKinematics, JacobianMatchesFiniteDifferences)
{
    const SmartSix arm = arm_with_tray();
    std::mt19937_64 rng(11);
    const double h = 1e-6;
    for (int n = 0; n < 200; ++n) {
        const Joints q = random_joints(arm, rng);
        const Eigen::Matrix<double, 6, 6> J = arm.jacobian(q);
        for (int i = 0; i < 6; ++i) {
            Joints qp = q, qm = q;
            qp[i] += h;
            qm[i] -= h;
            const Pose P = arm.forward(qp), M = arm.forward(qm);
            const Eigen::Vector3d v = (P.p - M.p) / (2 * h);
            const Eigen::Vector3d w = rotvec(P.R * M.R.transpose()) / (2 * h);
            EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-8);
            EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-8);
        }
    }
}

// forward_motion along q(t) = q0 + qd t + qdd t^2 / 2 (speeds up to the
// limits, accelerations up to 10 rad/s^2) against central differences at
// t = 0: v from positions (step 1e-6 s, within 1e-8 m/s), a as the second
// difference of positions (step 1e-4 s, within 1e-6 relative), w from the
// rotation (step 1e-6 s, within 1e-8 rad/s), dw as the difference of
// J(q(t)) qd(t) (step 1e-6 s, within 1e-7 rad/s^2).
TEST(RobotKinematics, ForwardMotionMatchesFiniteDifferences)
{
    const SmartSix arm = arm_with_tray();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < 200; ++n) {
        const Joints q0 = random_joints(arm, rng);
        Joints qd, qdd;
        for (int i = 0; i < 6; ++i) {
            qd[i] = arm.limits()[i].vmax * u(rng);
            qdd[i] = 10 * u(rng);
        }
        auto q_at = [&](double t) {
            Joints q;
            for (int i = 0; i < 6; ++i) q[i] = q0[i] + qd[i] * t + 0.5 * qdd[i] * t * t;
            return q;
        };
        auto qd_at = [&](double t) {
            Joints v;
            for (int i = 0; i < 6; ++i) v[i] = qd[i] + qdd[i] * t;
            return v;
        };
        auto twist = [&](double t) {
            const Joints q = q_at(t), v = qd_at(t);
            return (arm.jacobian(q) * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(v.data())).eval();
        };
        const ToolMotion m = arm.forward_motion(q0, qd, qdd);
        EXPECT_LT(position_error(m.pose, arm.forward(q0)), 1e-15);
        double h = 1e-6;
        const Pose P = arm.forward(q_at(h)), M = arm.forward(q_at(-h));
        EXPECT_LT((m.v - (P.p - M.p) / (2 * h)).norm(), 1e-8);
        EXPECT_LT((m.w - rotvec(P.R * M.R.transpose()) / (2 * h)).norm(), 1e-8);
        const Eigen::Matrix<double, 6, 1> tp = twist(h), tm = twist(-h);
        EXPECT_LT((m.dw - (tp.tail<3>() - tm.tail<3>()) / (2 * h)).norm(), 1e-7);
        h = 1e-4;
        const Eigen::Vector3d a =
            (arm.forward(q_at(h)).p - 2 * arm.forward(q0).p + arm.forward(q_at(-h)).p) / (h * h);
        EXPECT_LT((m.a - a).norm(), 1e-6 * std::max(1.0, m.a.norm()));
    }
}

// Margins to the position and speed limits, joint by joint.
TEST(RobotKinematics, LimitMarginsPerJoint)
{
    const SmartSix arm = SmartSix::standard();
    Joints q = SmartSix::home(), qd{};
    LimitReport r = arm.check_limits(q, qd);
    EXPECT_TRUE(r.ok);
    EXPECT_NEAR(r.position_margin[4], 130 * kDeg - kPi / 2, 1e-15);
    EXPECT_NEAR(r.speed_margin[5], 9.599, 1e-15);
    q[1] = 160 * kDeg;   // 5 degrees beyond 155
    qd[2] = -3.0;        // 0.033 rad/s beyond 2.967
    r = arm.check_limits(q, qd);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.worst_position_joint, 1);
    EXPECT_NEAR(r.position_margin[1], -5 * kDeg, 1e-12);
    EXPECT_EQ(r.worst_speed_joint, 2);
    EXPECT_NEAR(r.speed_margin[2], 2.967 - 3.0, 1e-12);
    qd[0] = NAN;
    r = arm.check_limits(q, qd);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.worst_speed_joint, 0);
}

// IK reports: joint limit (which joint, by how much), out of reach (by how
// much, outward and inward), and the three singularities.
TEST(RobotKinematics, InverseReportsLimitsReachAndSingularities)
{
    const SmartSix arm = SmartSix::standard();
    // Joint 5 at 135 degrees: 5 degrees beyond +130 on the nearest branch.
    Joints q = {0.2, 0.3, -0.4, 0.5, 135 * kDeg, 0.1};
    IkResult r = arm.inverse(arm.forward(q), q);
    EXPECT_EQ(r.status, IkStatus::joint_limit);
    EXPECT_EQ(r.limit_joint, 4);
    EXPECT_NEAR(r.limit_excess, 5 * kDeg, 1e-9);
    EXPECT_NE(r.detail.find("joint 5"), std::string::npos) << r.detail;

    // The wrist centre on the shoulder's outer reach sphere plus 0.1 m (flange
    // down, d6 above), in the plane of q1 = 0.3: unreachable by 0.1 m.
    const double a2 = 0.59, L = std::hypot(0.13, 0.6471);
    for (double excess : {0.1, -0.02}) {
        const double reach = excess > 0 ? a2 + L + excess : (L - a2) + excess;  // inner reach L - a2
        const double el = 0.4, q1 = 0.3;
        Pose T;
        T.R = rot({1, 0, 0}, kPi);
        const Eigen::Vector3d dir(std::cos(q1) * std::cos(el), std::sin(q1) * std::cos(el), std::sin(el));
        const Eigen::Vector3d shoulder(0.15 * std::cos(q1), 0.15 * std::sin(q1), 0.45);
        T.p = shoulder + reach * dir - Eigen::Vector3d(0, 0, 0.095);
        r = arm.inverse(T, SmartSix::home());
        if (excess > 0) {
            EXPECT_EQ(r.status, IkStatus::unreachable);
            EXPECT_NEAR(r.reach_excess, excess, 1e-12);
            EXPECT_TRUE(arm.inverse_all(T, SmartSix::home()).empty());
        } else {
            // Inside the inner reach from the front shoulder; the back shoulder
            // still reaches it, so a solution exists.
            EXPECT_NE(r.status, IkStatus::unreachable);
            EXPECT_LT(position_error(arm.forward(r.q), T), 1e-9);
        }
    }

    // Wrist singularity (q5 = 0): joint 4 stays where it was, the pose holds.
    q = {0.1, 0.2, -0.3, 0.7, 0.0, -0.4};
    Joints near = q;
    near[3] = 0.9;
    r = arm.inverse(arm.forward(q), near);
    EXPECT_EQ(r.status, IkStatus::singular);
    EXPECT_EQ(r.singularity, Singularity::wrist);
    EXPECT_NEAR(r.q[3], 0.9, 1e-12);
    EXPECT_LT(position_error(arm.forward(r.q), arm.forward(q)), 1e-9);
    EXPECT_LT(orientation_error(arm.forward(r.q), arm.forward(q)), 1e-9);

    // Elbow singularity: forearm stretched along the upper arm (theta3 = -phi).
    q = {0.1, 0.2, -std::atan2(0.6471, 0.13), 0.3, 1.0, 0.2};
    r = arm.inverse(arm.forward(q), q);
    EXPECT_EQ(r.status, IkStatus::singular);
    EXPECT_EQ(r.singularity, Singularity::elbow);
    EXPECT_NE(r.detail.find("elbow"), std::string::npos);

    // Shoulder singularity: wrist centre on axis 1.
    Pose T;
    T.R = rot({1, 0, 0}, kPi);
    T.p = Eigen::Vector3d(0, 0, 1.1 - 0.095);
    r = arm.inverse(T, SmartSix::home());
    EXPECT_EQ(r.status, IkStatus::singular);
    EXPECT_EQ(r.singularity, Singularity::shoulder);
    EXPECT_NEAR(r.q[0], 0.0, 1e-12);  // joint 1 kept from the seed
    EXPECT_LT(position_error(arm.forward(r.q), T), 1e-9);
}

// Bad input: a NaN in the target, a non-orthonormal rotation, a NaN seed, a
// bad tool pose.
TEST(RobotKinematics, BadInputIsRejected)
{
    SmartSix arm = SmartSix::standard();
    Pose T = arm.forward(SmartSix::home());
    T.p.x() = NAN;
    IkResult r = arm.inverse(T, SmartSix::home());
    EXPECT_EQ(r.status, IkStatus::invalid_input);
    EXPECT_NE(r.detail.find("non-finite"), std::string::npos) << r.detail;
    EXPECT_TRUE(arm.inverse_all(T, SmartSix::home()).empty());
    T = arm.forward(SmartSix::home());
    T.R(0, 0) *= 1.01;
    r = arm.inverse(T, SmartSix::home());
    EXPECT_EQ(r.status, IkStatus::invalid_input);
    EXPECT_NE(r.detail.find("orthonormal"), std::string::npos) << r.detail;
    T.R = -Eigen::Matrix3d::Identity();  // orthonormal but a reflection
    EXPECT_EQ(arm.inverse(T, SmartSix::home()).status, IkStatus::invalid_input);
    Joints near = SmartSix::home();
    near[2] = INFINITY;
    EXPECT_EQ(arm.inverse(arm.forward(SmartSix::home()), near).status, IkStatus::invalid_input);
    Pose bad;
    bad.R(1, 2) = NAN;
    EXPECT_THROW(arm.set_tool(bad), RobotInputError);
    std::array<DhLink, 6> dh = SmartSix::standard().dh();
    dh[1].d = 0.1;
    EXPECT_THROW(SmartSix(dh, arm.limits()), RobotInputError);
}
