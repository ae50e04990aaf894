// robot_constraint.hpp - the arm's limits on an assigned path (thesis section
// 5.2.1, eqs. 5.3h/5.3i), kept apart from the liquid constraints.
//
// The tool frame is the tray frame: origin O', z up, turned by theta about z;
// the flange faces down (tool = flange * Rx(pi)), and the path's origin sits
// at `origin` in the robot base frame. Because the path is assigned, the joint
// path q(s) is fixed: it is solved once by inverse kinematics on a dense grid
// in s (each solve near the previous one, so one branch is followed), which
// checks the position limits and reachability once. Joint speeds are then
// qd = q'(s) sdot with q'(s) = J(q)^-1 [r'(s); theta'(s) e_z], so the speed
// limits |qd_j| <= vmax_j become one limit on the path speed,
// sdot <= sdot_max(s) = min_j vmax_j / |q'_j(s)|, a table the planner
// constrains at every grid step (PlanSpec::sdot_limit).
#pragma once

#include <string>
#include <vector>

#include "planner_problem.hpp"

namespace slosh {
namespace planner {

struct RobotPathCheck {
    std::vector<double> s;          // grid in s
    std::vector<double> sdot_max;   // path-speed limit there [1/s]
    std::vector<double> bad_s;      // unreachable, singular or beyond a joint position limit
    std::vector<std::string> bad_what;
    double min_position_margin = 0;  // rad, smallest over joints and grid
    bool ok() const { return bad_s.empty(); }
};

// The Smart-Six of DESIGN.md section 5 on `spec`'s path and tray rotation.
RobotPathCheck smart_six_path(const PlanSpec &spec, const Vec3 &origin, int samples = 400);

// Largest |qd_j|/vmax_j over the planned law at `rate` (IK at every sample,
// joint speeds by J^-1 [v; w]); worst_joint 0-based.
struct RobotSpeedCheck {
    double worst_ratio = 0;
    int worst_joint = 0;
};
RobotSpeedCheck smart_six_speeds(const PlanProblem &p, const double *x, const Vec3 &origin, double rate);

}  // namespace planner
}  // namespace slosh
