// robot_constraint.cpp - Smart-Six limits along an assigned path (see header).
#include "robot_constraint.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

#include "smart_six.hpp"

namespace slosh {
namespace planner {
namespace {

robot::SmartSix arm()
{
    robot::SmartSix a = robot::SmartSix::standard();
    robot::Pose tool;  // tray frame: z opposite to the flange's
    tool.R = Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitX()).toRotationMatrix();
    a.set_tool(tool);
    return a;
}

robot::Pose target(const Vec3 &origin, const Vec3 &r, double theta)
{
    robot::Pose p;
    p.R = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.p = Eigen::Vector3d(origin[0] + r[0], origin[1] + r[1], origin[2] + r[2]);
    return p;
}

// A start configuration of the usual pick-and-place posture: elbow up, flange down.
robot::Joints start_near() { return {0.0, 0.3, -1.2, 0.0, 1.2, 0.0}; }

}  // namespace

RobotPathCheck smart_six_path(const PlanSpec &spec, const Vec3 &origin, int samples)
{
    const robot::SmartSix a = arm();
    const double dth = spec.tray.theta_end - spec.tray.theta0;
    RobotPathCheck out;
    out.min_position_margin = 1e300;
    robot::Joints near = start_near();
    for (int k = 0; k <= samples; ++k) {
        const double s = static_cast<double>(k) / samples;
        const PathPoint pp = spec.path.at(s);
        const robot::IkResult ik = a.inverse(target(origin, pp.r, spec.tray.theta0 + s * dth), near);
        out.s.push_back(s);
        if (ik.status != robot::IkStatus::ok) {
            out.bad_s.push_back(s);
            out.bad_what.push_back(robot::ik_status_name(ik.status));
            out.sdot_max.push_back(0.0);
            continue;
        }
        near = ik.q;
        const robot::LimitReport lr = a.check_limits(ik.q, robot::Joints{});
        for (double m : lr.position_margin) out.min_position_margin = std::fmin(out.min_position_margin, m);
        Eigen::Matrix<double, 6, 1> tw;
        tw << pp.d1[0], pp.d1[1], pp.d1[2], 0.0, 0.0, dth;
        const Eigen::Matrix<double, 6, 1> dq = a.jacobian(ik.q).partialPivLu().solve(tw);
        double lim = 1e300;
        for (int j = 0; j < 6; ++j)
            if (std::fabs(dq(j)) > 0) lim = std::fmin(lim, a.limits()[static_cast<size_t>(j)].vmax / std::fabs(dq(j)));
        out.sdot_max.push_back(lim);
    }
    return out;
}

RobotSpeedCheck smart_six_speeds(const PlanProblem &p, const double *x, const Vec3 &origin, double rate)
{
    const robot::SmartSix a = arm();
    RobotSpeedCheck out;
    robot::Joints near = start_near();
    const long n = static_cast<long>(std::ceil(x[0] * rate));
    for (long k = 0; k <= n; ++k) {
        const TrayState t = p.tray(x, static_cast<double>(k) / rate);
        const robot::IkResult ik = a.inverse(target(origin, t.r, t.theta), near);
        if (ik.status != robot::IkStatus::ok) {
            out.worst_ratio = INFINITY;
            return out;
        }
        near = ik.q;
        Eigen::Matrix<double, 6, 1> tw;
        tw << t.v[0], t.v[1], t.v[2], 0.0, 0.0, t.dtheta;
        const Eigen::Matrix<double, 6, 1> dq = a.jacobian(ik.q).partialPivLu().solve(tw);
        for (int j = 0; j < 6; ++j) {
            const double r = std::fabs(dq(j)) / a.limits()[static_cast<size_t>(j)].vmax;
            if (r > out.worst_ratio) {
                out.worst_ratio = r;
                out.worst_joint = j;
            }
        }
    }
    return out;
}

}  // namespace planner
}  // namespace slosh
