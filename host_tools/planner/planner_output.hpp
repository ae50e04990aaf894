// planner_output.hpp - what a plan leaves behind: the law a controller can
// play (law.csv), each container's base-centre motion in the motion CSV
// format `slosh estimate --motion` reads (container_<i>.csv), the report
// (plan.json) and a plot of the verified heights.
#pragma once

#include <ostream>
#include <string>

#include "json.hpp"
#include "motion.hpp"
#include "planner.hpp"

namespace slosh {
namespace planner {

// t,s,ds,dds,ddds,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta at `rate`
// from 0 to the first sample at or after t_end (at rest): the law and the
// tray pose (O' and its rotation about z), SI units.
void write_law_csv(std::ostream &out, const PlanProblem &p, const double *x, double rate);

// t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta (motion_csv.hpp, Scara block).
void write_motion_csv(std::ostream &out, const Motion &m);

// The report: problem, solver, per-start figures, per-container planned and
// verified peaks with their margins (eta_lim - peak) in metres.
Json plan_json(const PlanSpec &spec, const SolveOptions &opt, const PlanResult &r);

// PNG of the verified heights (PMD N = 3) of every container with the limit.
void plot_heights(const std::string &png, const PlanProblem &p, const double *x, double rate);

}  // namespace planner
}  // namespace slosh
