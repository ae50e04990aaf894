// The arm constraint of the planner (robot_constraint.hpp): a plan made with
// the Smart-Six's path-speed limit keeps every joint speed within its limit,
// checked here independently by central differences of the inverse
// kinematics along the planned law (no Jacobian); unreachable paths are
// reported with their s.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "planner.hpp"
#include "robot_constraint.hpp"
#include "smart_six.hpp"

using namespace slosh;
using namespace slosh::planner;

TEST(PlannerRobot, JointSpeedsStayWithinTheLimits)
{
    PlanSpec spec;
    spec.path = Path::line(0.3, {0, 1, 0});
    spec.tray.theta_end = 2 * 3.14159265358979323846;  // joint 6 turns fast
    spec.model = PlanModel::Pmd;
    spec.eta_max = 0.03;
    spec.jerk_weight = 1e-5;
    const Vec3 origin{0.8, 0.0, 0.3};
    const RobotPathCheck arm = smart_six_path(spec, origin);
    ASSERT_TRUE(arm.ok());
    const PlanResult free = plan(spec);
    spec.sdot_limit_s = arm.s;
    spec.sdot_limit = arm.sdot_max;
    const PlanResult r = plan(spec);
    ASSERT_TRUE(r.verified);
    EXPECT_GT(r.t_end, free.t_end * 1.05);  // the limit is active on this path

    robot::SmartSix a = robot::SmartSix::standard();
    robot::Pose tool;
    tool.R = Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitX()).toRotationMatrix();
    a.set_tool(tool);
    const PlanProblem p(spec, r.eta_plan, r.residual_plan, r.steps);
    const double h = 1e-4;
    robot::Joints near = {0.0, 0.3, -1.2, 0.0, 1.2, 0.0};
    auto q_at = [&](double t) {
        const TrayState s = p.tray(r.x.data(), t);
        robot::Pose T;
        T.R = Eigen::AngleAxisd(s.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T.p = Eigen::Vector3d(origin[0] + s.r[0], origin[1] + s.r[1], origin[2] + s.r[2]);
        const robot::IkResult ik = a.inverse(T, near);
        EXPECT_EQ(ik.status, robot::IkStatus::ok) << t;
        return ik.q;
    };
    double worst = 0;
    for (double t = h; t < r.t_end - h; t += 1e-3) {
        const robot::Joints q0 = q_at(t);
        near = q0;
        const robot::Joints qm = q_at(t - h), qp = q_at(t + h);
        for (size_t j = 0; j < 6; ++j)
            worst = std::fmax(worst, std::fabs(qp[j] - qm[j]) / (2 * h) / a.limits()[j].vmax);
    }
    // The limit is imposed on the planning grid (linear between IK samples of the
    // limit curve); between grid points it may be exceeded by a little: 1 %.
    EXPECT_LE(worst, 1.01);
    EXPECT_GT(worst, 0.9);  // and it is the binding constraint
}

TEST(PlannerRobot, UnreachablePathPointsAreReportedWithTheirS)
{
    PlanSpec spec;
    spec.path = Path::line(1.5, {1, 0, 0});  // runs out of the arm's reach
    const RobotPathCheck arm = smart_six_path(spec, {0.8, 0.0, 0.3}, 100);
    ASSERT_FALSE(arm.ok());
    EXPECT_GT(arm.bad_s.front(), 0.0);  // the start is reachable
    EXPECT_DOUBLE_EQ(arm.bad_s.back(), 1.0);
}
