// smart_six_ik.cpp - closed-form inverse kinematics of the Smart-Six.
//
// The wrist centre p_w = p_flange - d6 z_flange depends on joints 1-3 only.
// theta1 points the arm plane at it (or away from it: the back branch). In
// frame 1 the wrist centre lies in the x1-y1 plane at
//   X = a2 c2 + L cos(theta2 + theta3 + phi),  Y = a2 s2 + L sin(theta2 + theta3 + phi),
// with the forearm (a3 along x3, d4 along z3) folded into one link of length
// L = hypot(a3, d4) at angle phi = atan2(d4, a3): a planar two-link arm with
// two elbow solutions. The wrist rotation R36 = R03^T R_flange equals
// Rz(theta4) Ry(-theta5) Rz(theta6) (alpha4 = pi/2, alpha5 = -pi/2), a ZYZ
// Euler set with two solutions (theta5 and -theta5).
#include <cmath>
#include <cstdio>

#include "smart_six.hpp"

namespace slosh::robot {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;

Eigen::Matrix3d dh_rotation(const DhLink &l, double theta)
{
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(l.alpha), sa = std::sin(l.alpha);
    Eigen::Matrix3d R;
    R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
    return R;
}

bool finite_joints(const Joints &q)
{
    for (double x : q)
        if (!std::isfinite(x)) return false;
    return true;
}

}  // namespace

double SmartSix::wrap_near(int joint, double x, double near) const
{
    const JointLimit &l = limits_[joint];
    double k = std::round((near - x) / kTwoPi);
    const double k_lo = std::ceil((l.lo - x) / kTwoPi), k_hi = std::floor((l.hi - x) / kTwoPi);
    if (k_lo <= k_hi) k = std::min(std::max(k, k_lo), k_hi);
    return x + kTwoPi * k;
}

void SmartSix::classify(IkResult &r) const
{
    r.singularity = Singularity::none;
    if (r.shoulder_dist < sing_tol_.shoulder_dist)
        r.singularity = Singularity::shoulder;
    else if (r.elbow_sin < sing_tol_.elbow_sin)
        r.singularity = Singularity::elbow;
    else if (r.wrist_sin < sing_tol_.wrist_sin)
        r.singularity = Singularity::wrist;
    r.limit_joint = -1;
    r.limit_excess = 0;
    for (int i = 0; i < 6; ++i) {
        const double ex = std::max(limits_[i].lo - r.q[i], r.q[i] - limits_[i].hi);
        if (ex > r.limit_excess) {
            r.limit_excess = ex;
            r.limit_joint = i;
        }
    }
    char buf[200];
    if (r.limit_joint >= 0) {
        r.status = IkStatus::joint_limit;
        const JointLimit &l = limits_[r.limit_joint];
        std::snprintf(buf, sizeof buf, "joint %d at %.6f rad is %.6g rad beyond its limit [%.6f, %.6f]",
                      r.limit_joint + 1, r.q[r.limit_joint], r.limit_excess, l.lo, l.hi);
        r.detail = buf;
    } else if (r.singularity != Singularity::none) {
        r.status = IkStatus::singular;
        std::snprintf(buf, sizeof buf, "%s singularity (|sin q5| = %.3g, elbow |sin| = %.3g, axis-1 distance %.3g m)",
                      singularity_name(r.singularity), r.wrist_sin, r.elbow_sin, r.shoulder_dist);
        r.detail = buf;
    } else {
        r.status = IkStatus::ok;
        r.detail.clear();
    }
}

std::vector<IkResult> SmartSix::inverse_all(const Pose &target, const Joints &near) const
{
    std::vector<IkResult> out;
    if (!pose_problem(target).empty() || !finite_joints(near)) return out;
    const DhLink *dh = dh_.data();
    const Eigen::Matrix3d Rf = target.R * tool_.R.transpose();
    const Eigen::Vector3d pf = target.p - Rf * tool_.p;
    const Eigen::Vector3d pw = pf - dh[5].d * Rf.col(2);
    const double rho = std::hypot(pw.x(), pw.y());
    const double a2 = dh[1].a, L = link_L_;

    const double th1_front = rho < sing_tol_.shoulder_dist ? near[0] + dh[0].offset : std::atan2(pw.y(), pw.x());
    for (int s = 1; s >= -1; s -= 2) {
        const double th1 = s > 0 ? th1_front : th1_front + kPi;
        const Eigen::Matrix3d R01 = dh_rotation(dh[0], th1);
        const Eigen::Vector3d o1(dh[0].a * std::cos(th1), dh[0].a * std::sin(th1), dh[0].d);
        const Eigen::Vector3d p1 = R01.transpose() * (pw - o1);
        const double X = p1.x(), Y = p1.y();
        double D = (X * X + Y * Y - a2 * a2 - L * L) / (2 * a2 * L);
        // Rounding can push an exactly stretched or folded elbow past |D| = 1:
        // within 1e-12 (a reach error below 1e-12 m) it counts as reached.
        if (!(std::fabs(D) <= 1.0 + 1e-12)) continue;
        D = std::min(1.0, std::max(-1.0, D));
        for (int e = 1; e >= -1; e -= 2) {
            const double sb = e * std::sqrt(std::max(0.0, 1 - D * D));
            const double beta = std::atan2(sb, D);
            const double th3 = beta - link_phi_;
            const double th2 = std::atan2(Y, X) - std::atan2(L * sb, a2 + L * D);
            const Eigen::Matrix3d R03 = R01 * dh_rotation(dh[1], th2) * dh_rotation(dh[2], th3);
            const Eigen::Matrix3d W = R03.transpose() * Rf;
            const double s5 = std::hypot(W(0, 2), W(1, 2));
            for (int w = 1; w >= -1; w -= 2) {
                double th4, th5, th6;
                th5 = std::atan2(w * s5, W(2, 2));
                if (s5 >= sing_tol_.wrist_sin) {
                    th4 = std::atan2(-w * W(1, 2), -w * W(0, 2));
                    th6 = std::atan2(-w * W(2, 1), w * W(2, 0));
                } else {
                    // Axes 4 and 6 (anti)aligned: only their sum (difference) is
                    // determined; keep joint 4 where it was.
                    th4 = near[3] + dh[3].offset;
                    if (W(2, 2) > 0)
                        th6 = std::atan2(W(1, 0), W(0, 0)) - th4;
                    else
                        th6 = th4 - std::atan2(-W(1, 0), W(1, 1));
                }
                const double th[6] = {th1, th2, th3, th4, th5, th6};
                IkResult r;
                for (int i = 0; i < 6; ++i) r.q[i] = wrap_near(i, th[i] - dh[i].offset, near[i]);
                r.branch = IkBranch{s, e, w};
                r.wrist_sin = std::fabs(std::sin(th5));
                r.elbow_sin = std::fabs(sb);
                r.shoulder_dist = rho;
                classify(r);
                out.push_back(r);
            }
        }
    }
    return out;
}

IkResult SmartSix::inverse(const Pose &target, const Joints &near) const
{
    IkResult best;
    best.q = near;
    const std::string why = pose_problem(target);
    if (!why.empty() || !finite_joints(near)) {
        best.status = IkStatus::invalid_input;
        best.detail = why.empty() ? "seed joints (near) not finite" : "target " + why;
        return best;
    }
    const std::vector<IkResult> all = inverse_all(target, near);
    if (all.empty()) {
        // Out of reach on every branch: report the front branch's distance.
        const Eigen::Matrix3d Rf = target.R * tool_.R.transpose();
        const Eigen::Vector3d pw = target.p - Rf * tool_.p - dh_[5].d * Rf.col(2);
        const double rho = std::hypot(pw.x(), pw.y());
        const double X = rho - dh_[0].a, Y = pw.z() - dh_[0].d;
        const double r = std::hypot(X, Y), a2 = dh_[1].a, L = link_L_;
        best.status = IkStatus::unreachable;
        best.shoulder_dist = rho;
        best.reach_excess = r > a2 + L ? r - (a2 + L) : std::fabs(a2 - L) - r;
        char buf[160];
        std::snprintf(buf, sizeof buf, "wrist centre %.6g m %s reach (shoulder distance %.6g m, reach %.6g...%.6g m)",
                      best.reach_excess, r > a2 + L ? "beyond the outer" : "inside the inner", r,
                      std::fabs(a2 - L), a2 + L);
        best.detail = buf;
        return best;
    }
    double best_d = INFINITY;
    for (const IkResult &r : all) {
        double d = 0;
        for (int i = 0; i < 6; ++i) {
            const double x = (r.q[i] - near[i]) / limits_[i].vmax;
            d += x * x;
        }
        if (d < best_d) {
            best_d = d;
            best = r;
        }
    }
    return best;
}

}  // namespace slosh::robot
