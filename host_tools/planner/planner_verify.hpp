// planner_verify.hpp - the verifier: every container's base-centre motion
// re-simulated by the double firmware estimator (nonlinear PMD, N = 3 modes,
// PMSD height map, RK4 at the given rate), as `slosh estimate --motion` would.
#pragma once

#include <functional>
#include <vector>

#include "motion.hpp"
#include "planner_problem.hpp"

namespace slosh {
namespace planner {

// Container i's motion (Scara: theta about its vertical axis) sampled at
// `rate` from t = 0 to the first sample at or after t_end, which is at rest;
// the tray's rotation from x (PlanProblem::tray: a free rotation law's too).
Motion container_motion(const PlanProblem &p, const double *x, int i, double rate);

// The same for any law s(t) of duration t_end on the problem's path and tray
// (the rotation from the spec: PlanProblem::tray_at).
using LawFn = std::function<LawValue(double t)>;
Motion container_motion(const PlanProblem &p, const LawFn &law, double t_end, int i, double rate);

struct Verified {
    double peak = 0;      // max eta during the motion [m]
    double residual = 0;  // max eta after it [m]
};

// Rest after the motion: max(1 s, t_end/2, four periods of mode 1).
std::vector<Verified> verify(const PlanProblem &p, const double *x, double rate);
std::vector<Verified> verify(const PlanProblem &p, const LawFn &law, double t_end, double rate);

}  // namespace planner
}  // namespace slosh
