// smart_six.cpp - forward kinematics, Jacobian, tool motion and limits of the
// Smart-Six (see header for the convention).
#include "smart_six.hpp"

#include <cmath>
#include <cstdio>

namespace slosh::robot {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha).
Pose dh_transform(const DhLink &l, double theta)
{
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(l.alpha), sa = std::sin(l.alpha);
    Pose T;
    T.R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
    T.p << l.a * ct, l.a * st, l.d;
    return T;
}

}  // namespace

Pose compose(const Pose &a, const Pose &b)
{
    Pose c;
    c.R = a.R * b.R;
    c.p = a.R * b.p + a.p;
    return c;
}

Pose inverse(const Pose &a)
{
    Pose c;
    c.R = a.R.transpose();
    c.p = -(c.R * a.p);
    return c;
}

double orientation_error(const Pose &a, const Pose &b)
{
    const Eigen::Matrix3d E = a.R.transpose() * b.R;
    // Robust angle: sin from the skew part, cos from the trace.
    const Eigen::Vector3d s(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
    return std::atan2(0.5 * s.norm(), 0.5 * (E.trace() - 1.0));
}

double position_error(const Pose &a, const Pose &b) { return (b.p - a.p).norm(); }

std::string pose_problem(const Pose &pose, double tol)
{
    if (!pose.R.allFinite() || !pose.p.allFinite()) return "pose has a non-finite element";
    const double orth = (pose.R.transpose() * pose.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = pose.R.determinant();
    if (orth > tol || std::fabs(det - 1.0) > tol) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "rotation is not orthonormal: max |R^T R - I| = %.3g, det R = %.9g (tolerance %.3g)", orth,
                      det, tol);
        return buf;
    }
    return "";
}

const char *ik_status_name(IkStatus s)
{
    switch (s) {
    case IkStatus::ok: return "ok";
    case IkStatus::unreachable: return "unreachable";
    case IkStatus::singular: return "singular";
    case IkStatus::joint_limit: return "joint_limit";
    case IkStatus::invalid_input: return "invalid_input";
    }
    return "?";
}

const char *singularity_name(Singularity s)
{
    switch (s) {
    case Singularity::none: return "none";
    case Singularity::wrist: return "wrist";
    case Singularity::elbow: return "elbow";
    case Singularity::shoulder: return "shoulder";
    }
    return "?";
}

SmartSix SmartSix::standard()
{
    const double h = kPi / 2;
    const std::array<DhLink, 6> dh{{{0.15, 0.45, -h, 0},
                                    {0.59, 0.0, 0.0, -h},
                                    {0.13, 0.0, -h, 0},
                                    {0.0, 0.6471, h, 0},
                                    {0.0, 0.0, -h, 0},
                                    {0.0, 0.095, 0.0, 0}}};
    const std::array<JointLimit, 6> lim{{{-170 * kDeg, 170 * kDeg, 2.443},
                                         {-85 * kDeg, 155 * kDeg, 2.793},
                                         {-230 * kDeg, 50 * kDeg, 2.967},
                                         {-210 * kDeg, 210 * kDeg, 7.854},
                                         {-130 * kDeg, 130 * kDeg, 6.545},
                                         {-2700 * kDeg, 2700 * kDeg, 9.599}}};
    return SmartSix(dh, lim);
}

Joints SmartSix::home() { return {0, 0, 0, 0, kPi / 2, 0}; }

SmartSix::SmartSix(const std::array<DhLink, 6> &dh, const std::array<JointLimit, 6> &limits)
    : dh_(dh), limits_(limits)
{
    const double h = kPi / 2, eps = 1e-12;
    const double alpha[6] = {-h, 0, -h, h, -h, 0};
    for (int i = 0; i < 6; ++i) {
        const DhLink &l = dh[i];
        if (!std::isfinite(l.a) || !std::isfinite(l.d) || !std::isfinite(l.alpha) || !std::isfinite(l.offset))
            throw RobotInputError("DH link " + std::to_string(i + 1) + " has a non-finite parameter");
        if (std::fabs(l.alpha - alpha[i]) > eps)
            throw RobotInputError("DH link " + std::to_string(i + 1) +
                                  ": alpha differs from the Smart-Six structure (closed-form IK)");
        const JointLimit &j = limits[i];
        if (!std::isfinite(j.lo) || !std::isfinite(j.hi) || !std::isfinite(j.vmax) || !(j.lo < j.hi) ||
            !(j.vmax > 0))
            throw RobotInputError("joint " + std::to_string(i + 1) + ": limits must be finite, lo < hi, vmax > 0");
    }
    if (dh[1].d != 0 || dh[2].d != 0 || dh[4].d != 0 || dh[3].a != 0 || dh[4].a != 0 || dh[5].a != 0)
        throw RobotInputError("DH: d2, d3, d5, a4, a5, a6 must be 0 (spherical wrist, planar arm)");
    if (!(dh[1].a > 0) || !(dh[3].d > 0 || dh[2].a > 0))
        throw RobotInputError("DH: a2 and the forearm (a3, d4) must have positive length");
    link_L_ = std::hypot(dh[2].a, dh[3].d);
    link_phi_ = std::atan2(dh[3].d, dh[2].a);
}

void SmartSix::set_tool(const Pose &flange_to_tool)
{
    const std::string why = pose_problem(flange_to_tool);
    if (!why.empty()) throw RobotInputError("tool pose: " + why);
    tool_ = flange_to_tool;
}

void SmartSix::frames(const Joints &q, std::array<Pose, 7> &T) const
{
    T[0] = Pose{};
    for (int i = 0; i < 6; ++i) T[i + 1] = compose(T[i], dh_transform(dh_[i], q[i] + dh_[i].offset));
}

Pose SmartSix::forward_flange(const Joints &q) const
{
    std::array<Pose, 7> T;
    frames(q, T);
    return T[6];
}

Pose SmartSix::forward(const Joints &q) const { return compose(forward_flange(q), tool_); }

Eigen::Matrix<double, 6, 6> SmartSix::jacobian(const Joints &q) const
{
    std::array<Pose, 7> T;
    frames(q, T);
    const Eigen::Vector3d pt = compose(T[6], tool_).p;
    Eigen::Matrix<double, 6, 6> J;
    for (int i = 0; i < 6; ++i) {
        const Eigen::Vector3d z = T[i].R.col(2);
        J.block<3, 1>(0, i) = z.cross(pt - T[i].p);
        J.block<3, 1>(3, i) = z;
    }
    return J;
}

ToolMotion SmartSix::forward_motion(const Joints &q, const Joints &qd, const Joints &qdd) const
{
    std::array<Pose, 7> T;
    frames(q, T);
    // Joint i turns link i about axis z_{i-1} through o_{i-1}; o_{i-1} belongs to
    // link i-1 and lies on that axis, so v_i = v_{i-1} + w_i x (o_i - o_{i-1}).
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = w, v = w, a = w;
    for (int i = 0; i < 6; ++i) {
        const Eigen::Vector3d z = T[i].R.col(2);
        const Eigen::Vector3d wj = qd[i] * z;
        dw = dw + qdd[i] * z + w.cross(wj);
        w = w + wj;
        const Eigen::Vector3d r = T[i + 1].p - T[i].p;
        a = a + dw.cross(r) + w.cross(w.cross(r));
        v = v + w.cross(r);
    }
    ToolMotion m;
    m.pose = compose(T[6], tool_);
    const Eigen::Vector3d r = m.pose.p - T[6].p;
    m.v = v + w.cross(r);
    m.a = a + dw.cross(r) + w.cross(w.cross(r));
    m.w = w;
    m.dw = dw;
    return m;
}

LimitReport SmartSix::check_limits(const Joints &q, const Joints &qd) const
{
    LimitReport r;
    for (int i = 0; i < 6; ++i) {
        const JointLimit &l = limits_[i];
        r.position_margin[i] = std::isfinite(q[i]) ? std::min(q[i] - l.lo, l.hi - q[i]) : -INFINITY;
        r.speed_margin[i] = std::isfinite(qd[i]) ? l.vmax - std::fabs(qd[i]) : -INFINITY;
        if (r.position_margin[i] < r.position_margin[r.worst_position_joint]) r.worst_position_joint = i;
        if (r.speed_margin[i] < r.speed_margin[r.worst_speed_joint]) r.worst_speed_joint = i;
        if (!(r.position_margin[i] >= 0) || !(r.speed_margin[i] >= 0)) r.ok = false;
    }
    return r;
}

}  // namespace slosh::robot
