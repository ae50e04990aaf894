// planner_volumes.hpp - point-to-point planning through way-volumes and
// waypoints (thesis ch. 4): the path of O' is free, only its ends and some
// volumes it must pass through are given.
//
// The path is a clamped uniform cubic B-spline r(s) = sum_j B_j(s) P_j with
// P_0 = start, P_{n-1} = end and the interior control points free. Way-volume
// j (a sphere of centre c_j and radius rho_j, optionally cut by z_min_j <= z
// <= z_max_j) holds the path point at the path parameter s_j:
//     |r(s_j) - c_j|^2 <= rho_j^2,  z_min_j <= r_z(s_j) <= z_max_j,
// and a waypoint (rho = 0) is r(s_j) = c_j. s_j is assigned: given in the
// file, or by default the chord fraction of c_j along the polygon start, c_1,
// ..., c_n, end. The time at which the path point is reached stays free (the
// law s(t) is optimised), which is what makes way-volumes better than the
// thesis' waypoints at assigned times (its Table 4.6). Optional z bounds for
// the whole path (eq. 4.3i) bound the control points' z (the curve lies in
// their convex hull, so the bound holds everywhere).
//
// The solve is joint: the law on the starting path (least squares through
// the volumes' centres) is solved with all starts, then SLSQP moves the law and
// the path's free control points together, with the volume constraints
// (linear or quadratic in the control points) beside the law's, every
// gradient exact (the forward sensitivities carry the control points:
// PlanProblem's FreePath). An Lp joint law the verifier refuses moves on with
// its path by a joint stage of the PMD model (WayOptions::pmd_stage_peak); a
// refused Lp law on the starting path sends the whole search to the PMD model
// (WayOptions::pmd_from_start). The
// path found is planned by plan() from that law (with the PMD model after such a
// stage) and verified; only if it does not verify is the starting path planned. A
// problem of more than 48 unknowns, or one with a path-speed limit, falls back
// to the nested search (WayOptions::joint false): an outer derivative-free
// search (NLopt COBYLA) over the control points whose objective is the cost of
// the inner law (solve(), the quintic start only); the path found and the
// starting path are both planned and verified, the faster returned.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "planner.hpp"
#include "planner_path.hpp"

namespace slosh {
namespace planner {

struct WayVolume {
    Vec3 centre{};
    double radius = 0;  // rho [m]; 0: a waypoint
    double z_min = -std::numeric_limits<double>::infinity(), z_max = std::numeric_limits<double>::infinity();
    double s = std::numeric_limits<double>::quiet_NaN();  // path parameter; NaN: chord fraction
};

struct WayProblem {
    Vec3 start{}, end{};
    std::vector<WayVolume> volumes;
    double z_min = -std::numeric_limits<double>::infinity(), z_max = std::numeric_limits<double>::infinity();
    int path_points = 0;  // control points of the path; 0: volumes + 4
};

// Files (metres):
//   JSON {"start": [x, y, z], "end": [x, y, z], "z_min": z, "z_max": z,
//         "path_points": n, "volumes": [{"centre": [x, y, z], "radius": rho,
//         "z_min": z, "z_max": z, "s": s}, ...]}  (z bounds, s, path_points optional)
//   CSV  header kind,x,y,z,radius,z_min,z_max,s; one row of kind start, one of
//        end, rows of kind volume (radius > 0) or point (radius 0 or empty),
//        optionally one row of kind bounds (z_min, z_max of the whole path);
//        empty cells: not given.
// Chosen by the extension (.json, else CSV). Errors name the file (InputError).
WayProblem read_way_volumes(const std::string &file);
WayProblem parse_way_volumes_json(const std::string &text, const std::string &name);
WayProblem parse_way_volumes_csv(const std::string &text, const std::string &name);

// The assigned s_j of every volume. PlanInfeasible with the volume named for
// geometry no path meets (z bounds that miss the sphere or each other, a volume
// outside the path's z bounds, s not increasing in (0, 1), start or end out of
// bounds); InputError for bad numbers.
std::vector<double> check_way_problem(const WayProblem &w);

// The least change (minimum norm, per coordinate) of a cubic path's free control
// points (all but the two ends of `control`, clamped uniform knots) that puts each
// volume's path point at s[j] inside it: onto its sphere at 0.99 of the radius if
// outside (a waypoint onto its centre, z into the bounds), the others kept; up to
// three passes. true if the path then meets every volume (to 1 um). The joint search
// uses it on a path SLSQP left a few mm outside its volumes.
bool pull_into_volumes(const WayProblem &w, const std::vector<double> &s, std::vector<Vec3> &control);

struct WayOptions {
    // Joint SLSQP over the law and the path (exact gradients); false, or more
    // than 48 unknowns, or a path-speed limit: the nested COBYLA search below.
    bool joint = true;
    // Joint search on a long motion (SolveOptions::regrid_min_steps at the starting law's
    // duration): it starts on a grid of SolveOptions::start_step_factor times the step
    // and goes on on a grid sized for its point once a feasible point's steps fall below
    // regrid_ratio of the step, or once it ends on steps above step / regrid_ratio (at
    // most regrid_stages times); regrid_ratio 0: one grid, the starting law's.
    double regrid_ratio = 0.7;
    int regrid_stages = 4;
    // Joint search, Lp model: a joint law whose verified peak exceeds pmd_stage_peak
    // times eta_lim, or its residual pmd_stage_residual times the residual limit, is
    // moved on with its path by a joint stage of the PMD model (the verifier's), and
    // that path is planned with the PMD model (PlanResult::lp_unverified); smaller
    // excesses are left to plan()'s Lp tightening on the path found. pmd_stage_peak 0:
    // never. The default, any refusal, was chosen on Path 2's volumes (README): with
    // 1.05 / 1.25 one of nine problems kept the Lp tightening and ended 20 % slower.
    double pmd_stage_peak = 1.0, pmd_stage_residual = 1.0;
    // Joint search, Lp model: the starting path's Lp law is verified first, and if the
    // verifier refuses it by the same thresholds the joint search runs in the PMD model
    // from the start (no Lp stage). On Path 2's nine volume problems every starting law
    // was refused (residual 113-155 % of its limit) and so was every Lp joint law: the
    // PMD search from the start took 200-370 evaluations where the Lp and PMD stages took
    // 370-530 (README). Problems with waypoints (equality constraints) keep the Lp stage
    // first (from the start the PMD search diverged on Path 2's eight waypoints). false:
    // the Lp stage always runs first.
    bool pmd_from_start = true;
    // Every solve of the search (the starting law, the joint stages) and the plan on
    // the path found hold the grid samples this fraction below the planning limits
    // (SolveOptions::grid_margin; the starting path's fallback plan too); -1:
    // the sampling bound 1 - cos(omega_1 dt / 2) of mode 1 on grid steps dt of
    // SolveOptions::step_seconds (the largest peak of an oscillation at omega_1 lies
    // within dt / 2 of a sample). The grid constrains the heights at its samples only;
    // at the limits, the dense re-simulation peaked about 0.1 % higher between them on
    // Path 2's waypoints, and the dense round's re-solve, 0.13 % tighter, found no
    // feasible law near the joint law (a dozen height samples and the residual active
    // on 16 unknowns): the plan then took 1 075 evaluations where, with the margin, it
    // keeps its first solve (README). The residual limit takes the same margin: it is not
    // sampled, but the grid's RK4 steps put it 0.03-0.2 % off the dense rate's on these
    // plans, which the margin covers too (not derived). Other negative values, and margins
    // of 0.5 or more (given or computed), are refused.
    double grid_margin = -1;
    // A joint stage that ends with a scaled violation above this (and not on a regrid
    // stop) is run once more from its end.
    double joint_restart_violation = 0.1;
    int max_outer_evals = 250;
    double initial_step = 0.02;  // [m] outer search's first control-point moves
};

struct WayResult {
    Path path = Path::line(1.0, {1, 0, 0});
    std::vector<Vec3> control;   // the path's control points
    std::vector<double> s;       // the assigned s_j
    std::vector<double> distance;  // |r(s_j) - c_j| of the result [m]
    double initial_cost = 0;     // inner cost on the starting path
    double final_cost = 0;       // ... and on the path found
    int outer_evaluations = 0;
    int joint_restarts = 0;      // joint stages run again from an end far outside the limits
    double outer_seconds = 0;
    bool kept_start = false;     // the starting path verified faster than the one found (nested), or
                                 // the path found did not verify (joint)
    bool joint = false;          // found by the joint path and law solve
    // The refused Lp law verified (the worst container, as fractions of eta_lim and of the
    // residual limit; 0: not checked): the joint law's, or with pmd_from_start the starting
    // path's. pmd_stage: the joint search ended in the PMD model (after an Lp stage, or
    // from the start: pmd_from_start); lp_t_end: that refused Lp law's duration. All
    // four are cleared when the starting path is planned instead (kept_start).
    double lp_peak_ratio = 0, lp_residual_ratio = 0;
    bool pmd_stage = false;
    bool pmd_from_start = false;
    double lp_t_end = 0;
    PlanResult plan;             // the verified plan on the best path
};

WayResult plan_way_volumes(const PlanSpec &spec, const WayProblem &w, const SolveOptions &opt = SolveOptions(),
                           const WayOptions &wopt = WayOptions());

}  // namespace planner
}  // namespace slosh
