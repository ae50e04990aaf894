// planner.hpp - the offline time-optimal planner: NLopt on PlanProblem,
// multi-start, and every plan verified by the nonlinear PMD (N = 3, 1 kHz)
// on every container; a plan the verifier finds above eta_lim (or above the
// residual limit) is re-solved with the planning limit tightened by the
// ratio found, starting from the last law (all initial laws only if that
// fails). An Lp plan whose verified residual is too high first models modes
// 2 and 3 in its residual bound; if the verified residual still exceeds that
// bound by 25 % or more (the nonlinear mode 1's amplitude effect), or a
// residual-only tightening left more than half its excess, the planning peak
// is lowered by (limit / verified residual)^(1/3.5). An Lp plan still refused
// after max_tightenings is planned with the PMD model (the verifier's) from its
// last law (SolveOptions::pmd_fallback, PlanResult::lp_unverified).
#pragma once

#include <string>
#include <vector>

#include "input_error.hpp"
#include "planner_problem.hpp"

namespace slosh {
namespace planner {

// Limits no motion law meets (e.g. within 60 s), or a problem the solver
// cannot start: bad input, exit code 2.
struct PlanInfeasible : InputError {
    using InputError::InputError;
};

enum class Algorithm { AuglagLbfgs, Slsqp, Mma };
const char *algorithm_name(Algorithm a);
// NLopt's result code as the reports name it ("xtol", "roundoff-limited", ...).
const char *solver_result_name(int nlopt_result);

struct SolveOptions {
    Algorithm algorithm = Algorithm::Slsqp;  // measured fastest here (README)
    double xtol_rel = 1e-8;
    int max_evals = 3000;
    double step_seconds = 0.008;  // planning grid: steps of about this length at the start duration
    // A cold solve (all initial laws) whose solution's grid, sized from the initial
    // laws' shortest feasible duration, has fewer than regrid_ratio times the
    // steps it has (or more steps: coarse starts) is solved again on the grid sized
    // from its own t_end, from its law; 0: never.
    double regrid_ratio = 0.8;
    // regrid_ratio, start_step_factor and restarts act only where the grid at the
    // initial laws' shortest feasible duration has more than this many steps (long
    // motions, e.g. Path 2; the short ones solve fast as they are); -1: never.
    int regrid_min_steps = 600;
    // plan_way_volumes(): its solves take regrid_min_steps as given (false: -1; the joint
    // search's staging, WayOptions::regrid_ratio, follows regrid_min_steps either way).
    bool regrid_way_volumes = true;
    // The initial laws on a grid of start_step_factor x step_seconds (1: the planning
    // grid), the best of them regridded (regrid_ratio > 0 only).
    double start_step_factor = 2.0;
    // Restarts of SLSQP from its end after a start on the feasibility boundary
    // (initial laws, stretched laws) while the cost falls by more than 0.1 %.
    int restarts = 3;
    // A warm solve ending infeasible is restarted from its end (up to twice) while
    // its largest scaled violation is below this.
    double warm_restart_violation = 1e-2;
    // A long motion's warm solve that ends infeasible (regrid_min_steps): solved
    // first at the limits halfway from the warm law's, then at the new ones.
    bool continuation = true;
    int max_tightenings = 6;
    // plan(), long motions (regrid_min_steps): the largest fraction by which one
    // tightening lowers a planning limit (warm_tightening only); 0: no bound.
    double max_tightening_step = 0.05;
    // After a tightened law verifies: up to this many re-solves bisecting the
    // planning limits between it and the last refused round (the fastest
    // verified plan kept); 0: none.
    int relax_rounds = 3;
    // ... only while the last refused round's t_end (a bound on what the bisection can
    // reach) is more than this fraction below the fastest verified plan's.
    double relax_min_gain = 0.01;
    int max_dense_rounds = 4;  // re-solves until the dense re-simulation keeps the planning limits
    // The grid limits of a solve's first round (heights and residual) start this
    // fraction below its planning limits (the dense rounds tighten from there); 0: at
    // them. plan_way_volumes() sets it (WayOptions::grid_margin).
    double grid_margin = 0;
    bool multi_start = true;  // all initial laws, else the quintic only
    // Long motions (regrid_min_steps): the initial laws stop once one ends within 0.1 %
    // of the cost of an earlier one.
    bool agreeing_starts_stop = true;
    // Long motions (regrid_min_steps): a best initial law that SLSQP left with every
    // constraint more than 0.1 % inside its limit (stuck in a feasible window of the
    // residual constraint, which oscillates with the duration: Trajectory 2, 8
    // containers at 81 mm, all four starts at 8.3-10.2 s where the neighbours plan
    // 5.4 s) is solved again with the residual limit this many times looser, and from
    // there at the real limits (stretched to feasibility if it ends outside); the
    // result is kept if it is cheaper. 0 or 1: never.
    double residual_relax = 2.0;
    double verify_rate = 1000.0;
    // plan(): after a tightening, start from the last law only (all initial laws
    // if that fails); false: all initial laws every round.
    bool warm_tightening = true;
    // plan(): an Lp plan that does not verify is planned again with the PMD model
    // (PlanResult::lp_unverified); false: returned unverified.
    bool pmd_fallback = true;
    // A law to start from instead of the initial laws (x of a PlanResult on
    // warm_steps grid steps, e.g. from a joint path and law solve); empty: none.
    std::vector<double> warm_start;
    int warm_steps = 0;
    // A warm law that no longer solves after a tightening is stretched to feasibility
    // and solved from there; a solve that then moves (t_end down by 2 % or more) is
    // kept without starting the initial laws again, whatever the motion's length (the
    // long motions do so anyway). plan_way_volumes() sets it for the path it found:
    // that path was shaped for the joint law, the initial laws start far from it.
    bool warm_trusted = false;
    // Upper bound on t_end in every solve [s] (0: 60 s): plan() holds a free
    // rotation law to the linear plan's duration this way.
    double t_end_max = 0;
    // Each start and each round on stderr as it ends (slosh plan --verbose).
    bool verbose = false;
};

struct StartReport {
    std::string shape;        // initial law
    double t_start = 0;       // its shortest feasible duration (the starting point)
    double t_end = 0, cost = 0, max_violation = 0;
    int evaluations = 0;
    double seconds = 0;
    std::string status;       // NLopt result
    bool feasible = false;
};

struct ContainerReport {
    bool constrained = false;
    double planned_peak = 0;      // planning model re-simulated at the verification rate [m]
    double planned_residual = 0;  // its residual bound after t_end [m]
    double verified_peak = 0;     // PMD N = 3 at 1 kHz during the motion [m]
    double verified_residual = 0; // ... and after it
};

struct PlanResult {
    std::vector<double> x;  // [t_end, free control points]
    std::vector<double> control;  // all control points of s(tau)
    double t_end = 0, cost = 0;
    double solve_seconds = 0;  // all solves, starts and tightenings
    int evaluations = 0;       // objective evaluations, all solves
    int steps = 0;             // planning grid
    double eta_plan = 0, residual_plan = 0;  // the planning limits of the final solve [m]
    // What the grid samples were held to so that the planning model re-simulated
    // at verify_rate keeps eta_plan and residual_plan (solve()), and what that
    // dense re-simulation gives (worst constrained container) [m].
    double eta_grid = 0, residual_grid = 0;
    double dense_peak = 0, dense_residual = 0;
    int dense_rounds = 0;   // re-solves the dense check asked for
    bool dense_ok = false;  // dense_peak <= eta_plan and dense_residual <= residual_plan
    int tightenings = 0;
    int relaxations = 0;    // re-solves of the relaxation after the tightenings (SolveOptions::relax_rounds)
    int lp_residual_modes = 1;  // modes of the Lp residual bound in the final solve (PlanSpec)
    std::vector<double> tightening_factors;  // eta_plan / eta_lim after each
    std::vector<double> round_t_end, round_peak;  // t_end and worst verified peak [m] of every solve
    std::vector<StartReport> starts;         // of the final solve
    std::vector<ContainerReport> containers;
    double max_constraint = 0;  // largest scaled planning constraint at the solution
    bool verified = false;      // every container within eta_lim and the residual limit
    // The planning model of this plan. An Lp plan the verifier still refuses after
    // SolveOptions::max_tightenings (or whose residual cannot be verified) is planned
    // again with the PMD model, the verifier's, from the last Lp law
    // (SolveOptions::pmd_fallback): lp_unverified, with that Lp plan's t_end and
    // tightenings.
    PlanModel model = PlanModel::Lp;
    bool lp_unverified = false;
    double lp_t_end = 0;
    int lp_tightenings = 0;
    // The rotation law: all control points of theta(s) (free law: the solution;
    // empty: linear in s). A free law is planned from the verified linear plan
    // (its law and theta linear, at its planning limits) and kept only if it
    // verifies no slower (t_end bounded by the linear plan's in its solves) and
    // at no higher cost; else the linear plan is returned (theta_kept_linear).
    std::vector<double> theta_control;
    bool theta_kept_linear = false;
    double linear_t_end = 0, linear_cost = 0, linear_seconds = 0;  // the linear plan (free law only)
};

PlanResult plan(const PlanSpec &spec, const SolveOptions &opt = SolveOptions());

// Grid steps for a law of duration t at steps of about `step` seconds (60..2000).
int grid_steps_for(double t, double step);

// The fraction by which heights sampled every `step` seconds can read below their
// peak for the spec's container: 1 - cos(omega_1 step / 2), omega_1 its first mode
// (a peak of an oscillation at omega_1 lies within step / 2 of a sample). Higher
// modes and the tray's turn are not in it: a bound of the main term, not of all.
double grid_sampling_margin(const PlanSpec &spec, double step);

// One solve at fixed planning limits, kept by the planning model re-simulated at
// opt.verify_rate (no nonlinear verification): used by plan() and the tests.
PlanResult solve(const PlanSpec &spec, double eta_plan, double residual_plan, const SolveOptions &opt);

}  // namespace planner
}  // namespace slosh
