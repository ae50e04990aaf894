// Point-to-point planning through way-volumes: the file formats and their
// errors, the feasibility checks, and the nested solve against the assigned
// path it starts from (the free path must be no slower) and against the
// volumes' geometry (recomputed here from the returned control points by an
// independent de Boor evaluation of the cubic B-spline).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimate_run.hpp"
#include "planner_recheck.hpp"
#include "planner_thesis_paths.hpp"
#include "planner_verify.hpp"
#include "planner_volumes.hpp"

using namespace slosh;
using namespace slosh::planner;

namespace {

// de Boor's algorithm for a clamped uniform cubic B-spline (independent of planner_bspline).
Vec3 de_boor(const std::vector<Vec3> &P, double s)
{
    const int p = 3, n = static_cast<int>(P.size());
    std::vector<double> U;
    for (int i = 0; i <= p; ++i) U.push_back(0.0);
    for (int i = 1; i < n - p; ++i) U.push_back(static_cast<double>(i) / (n - p));
    for (int i = 0; i <= p; ++i) U.push_back(1.0);
    int k = p;
    while (k < n - 1 && s >= U[static_cast<size_t>(k + 1)]) ++k;
    std::vector<Vec3> d;
    for (int j = 0; j <= p; ++j) d.push_back(P[static_cast<size_t>(j + k - p)]);
    for (int r = 1; r <= p; ++r)
        for (int j = p; j >= r; --j) {
            const double a = (s - U[static_cast<size_t>(j + k - p)]) /
                             (U[static_cast<size_t>(j + 1 + k - r)] - U[static_cast<size_t>(j + k - p)]);
            for (size_t i = 0; i < 3; ++i)
                d[static_cast<size_t>(j)][i] = (1 - a) * d[static_cast<size_t>(j - 1)][i] + a * d[static_cast<size_t>(j)][i];
        }
    return d[static_cast<size_t>(p)];
}

WayProblem apex_volume(double radius)
{
    // One volume at the top of a 0.8 m vertical semicircle (its centre at s = 0.5).
    WayProblem w;
    w.start = {0, 0, 0};
    w.end = {0.8, 0, 0};
    WayVolume v;
    v.centre = {0.4, 0, 0.4};
    v.radius = radius;
    w.volumes.push_back(v);
    return w;
}

// Trajectory Volumes 2's tray: n containers at 150 mm, theta 0 -> pi, IC and EC at
// 15 mm, k 1e-3.
PlanSpec path2_tray(int n)
{
    PlanSpec spec;
    spec.tray.n_containers = n;
    spec.tray.spacing = 0.15;
    spec.tray.theta_end = 3.14159265358979323846;
    spec.constrain = Constrain::IcEc;
    spec.eta_max = 0.015;
    spec.jerk_weight = 1e-3;
    return spec;
}

// The path found passes every volume (de Boor here, within the radius + 1 um) and
// every container holds under the firmware estimator.
void expect_path2_plan_holds(const PlanSpec &spec, const WayProblem &w, const WayResult &r)
{
    for (size_t j = 0; j < w.volumes.size(); ++j) {
        const Vec3 p = de_boor(r.control, r.s[j]);
        double d2 = 0;
        for (size_t i = 0; i < 3; ++i) d2 += (p[i] - w.volumes[j].centre[i]) * (p[i] - w.volumes[j].centre[i]);
        EXPECT_LE(std::sqrt(d2), w.volumes[j].radius + 1e-6) << "volume " << j + 1;
    }
    PlanSpec on_path = spec;
    on_path.path = r.path;
    on_path.model = r.plan.model;
    expect_every_container_holds(on_path, r.plan);
}

}  // namespace

TEST(PlannerVolumes, FilesParseAndBadFilesAreRefused)
{
    const WayProblem j = parse_way_volumes_json(
        R"({"start": [0,0,0], "end": [1,0,0], "z_max": 0.5,
            "volumes": [{"centre": [0.5,0,0.3], "radius": 0.05, "z_min": 0.28}]})", "w.json");
    ASSERT_EQ(j.volumes.size(), 1u);
    EXPECT_EQ(j.volumes[0].radius, 0.05);
    EXPECT_EQ(j.volumes[0].z_min, 0.28);
    EXPECT_EQ(j.z_max, 0.5);
    EXPECT_TRUE(std::isnan(j.volumes[0].s));
    const WayProblem c = parse_way_volumes_csv("kind,x,y,z,radius,z_min,z_max,s\nstart,0,0,0,,,,\n"
                                               "volume,0.5,0,0.3,0.05,0.28,,\npoint,0.7,0,0.1,,,,\nend,1,0,0,,,,\n",
                                               "w.csv");
    ASSERT_EQ(c.volumes.size(), 2u);
    EXPECT_EQ(c.volumes[0].z_min, 0.28);
    EXPECT_EQ(c.volumes[1].radius, 0.0);
    EXPECT_EQ(c.end[0], 1.0);
    EXPECT_THROW(parse_way_volumes_json("{\"start\": [0,0], \"end\": [1,0,0], \"volumes\": []}", "f"), InputError);
    EXPECT_THROW(parse_way_volumes_json("[1]", "f"), InputError);
    EXPECT_THROW(parse_way_volumes_csv("kind,x,y,z\n", "f"), InputError);
    EXPECT_THROW(parse_way_volumes_csv("kind,x,y,z,radius,z_min,z_max,s\nstart,0,0,0,,,,\n", "f"), InputError);
    EXPECT_THROW(parse_way_volumes_csv("kind,x,y,z,radius,z_min,z_max,s\nstart,0,0,zero,,,,\nend,1,0,0,,,,\n", "f"),
                 InputError);
    EXPECT_THROW(parse_way_volumes_csv("kind,x,y,z,radius,z_min,z_max,s\nstart,0,0,0,,,,\nvolume,1,0,0,,,,\nend,1,0,0,,,,\n", "f"),
                 InputError);  // a volume needs its radius
}

TEST(PlannerVolumes, InfeasibleVolumesAreRefusedWithTheirName)
{
    WayProblem w = apex_volume(0.05);
    EXPECT_NO_THROW(check_way_problem(w));
    w.volumes[0].z_min = 0.46;  // above the sphere's top at 0.45
    try {
        check_way_problem(w);
        FAIL() << "accepted";
    } catch (const PlanInfeasible &e) {
        EXPECT_NE(std::string(e.what()).find("way-volume 1"), std::string::npos) << e.what();
    }
    w = apex_volume(0.05);
    w.z_max = 0.3;  // the path may not rise to the volume
    EXPECT_THROW(check_way_problem(w), PlanInfeasible);
    w = apex_volume(0.05);
    w.volumes[0].s = 1.2;
    EXPECT_THROW(check_way_problem(w), PlanInfeasible);
    w = apex_volume(-0.01);
    EXPECT_THROW(check_way_problem(w), InputError);
    // Default s: the chord fraction (here the apex is equidistant from both ends).
    EXPECT_NEAR(check_way_problem(apex_volume(0.05))[0], 0.5, 1e-12);
}

namespace {

// The free path through a 50 mm volume at the apex against the path through
// its centre the search starts from: the law's cost no higher, the volume met
// (de Boor here), and the plan verified and re-checked by the firmware
// estimator (PMD N = 3, 1 kHz, 2 s of rest). Both searches: the joint SLSQP of
// law and path (which reaches the sphere's surface: the path cuts the corner)
// and the nested COBYLA one; the joint solve (a local optimum in all unknowns
// at once) ends no slower than the nested one (within 0.1 % of the cost).
WayResult check_apex(bool joint)
{
    PlanSpec spec;
    spec.eta_max = 0.03;
    spec.jerk_weight = 1e-3;
    WayOptions wo;
    wo.joint = joint;
    wo.max_outer_evals = 40;
    const WayResult r = plan_way_volumes(spec, apex_volume(0.05), SolveOptions(), wo);
    EXPECT_TRUE(r.plan.verified);
    EXPECT_EQ(r.joint, joint);
    const Vec3 p = de_boor(r.control, r.s[0]);
    const double d = std::sqrt((p[0] - 0.4) * (p[0] - 0.4) + p[1] * p[1] + (p[2] - 0.4) * (p[2] - 0.4));
    EXPECT_LE(d, 0.05 + 1e-6);
    EXPECT_NEAR(d, r.distance[0], 1e-9);
    EXPECT_LE(r.final_cost, r.initial_cost);
    if (joint) {
        EXPECT_FALSE(r.kept_start);
    }
    // The two ends are the given points.
    EXPECT_EQ(r.control.front()[0], 0.0);
    EXPECT_EQ(r.control.back()[0], 0.8);
    PlanSpec final_spec = spec;
    final_spec.path = Path::spline(3, r.control);
    const PlanProblem pp(final_spec, r.plan.eta_plan, r.plan.residual_plan, r.plan.steps);
    slosh_params par;
    EXPECT_GE(slosh_params_compute(&spec.container, 3, &par), 0);
    EstimateSettings es;
    es.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    es.rest = 2.0;
    const TraceSummary sum = summarize(estimate_motion(container_motion(pp, r.plan.x.data(), 0, 1000.0), par, es));
    EXPECT_LE(sum.max_motion, spec.eta_max);
    EXPECT_LE(sum.max_rest, 0.2 * spec.eta_max);
    std::printf("%s: initial cost %.4f, final %.4f (t_end %.4f s), distance %.4f m, %d search evaluations, %.1f s\n",
                joint ? "joint" : "nested", r.initial_cost, r.plan.cost, r.plan.t_end, d, r.outer_evaluations,
                r.outer_seconds);
    return r;
}

}  // namespace

TEST(PlannerVolumes, FreePathThroughAVolumeBeatsItsStartingPath)
{
    const WayResult joint = check_apex(true), nested = check_apex(false);
    EXPECT_LE(joint.plan.cost, nested.plan.cost * 1.001);
}

// A waypoint (radius 0) is an equality of the joint solve: the path passes it
// to 1 um (de Boor here), and the plan verifies.
TEST(PlannerVolumes, JointSolveMeetsAWaypoint)
{
    PlanSpec spec;
    spec.eta_max = 0.03;
    spec.jerk_weight = 1e-3;
    WayProblem w = apex_volume(0.0);
    w.volumes[0].centre = {0.35, 0.05, 0.3};
    const WayResult r = plan_way_volumes(spec, w);
    ASSERT_TRUE(r.plan.verified);
    EXPECT_TRUE(r.joint);
    const Vec3 p = de_boor(r.control, r.s[0]);
    for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(p[i], w.volumes[0].centre[i], 1e-6);
    EXPECT_LE(r.final_cost, r.initial_cost);
}

// A long way-volume motion (the eight volumes on the reconstruction of the thesis'
// Path 2, 4 containers, theta 0 -> pi, 15 mm): the starting path's law takes about
// 9.7 s and the joint search about 3.3 s, so the search runs on grids sized for the
// law as it shortens (WayOptions::regrid_ratio). The plan verifies on every container
// under the firmware estimator, the path passes every volume (de Boor here), the law
// is faster than the starting path's, and the final grid's steps are within
// regrid_ratio of step_seconds at its t_end (the starting law's grid: 2.7 ms).
TEST(PlannerVolumes, LongJointSearchRunsOnGridsSizedForItsLaw)
{
    const PlanSpec spec = path2_tray(4);
    const WayProblem w = thesis_path2_volumes();
    const WayResult r = plan_way_volumes(spec, w);
    ASSERT_TRUE(r.plan.verified);
    ASSERT_TRUE(r.joint);
    EXPECT_FALSE(r.kept_start);
    std::printf("Path 2 volumes, 4 containers: t_end %.4f s on %d steps, starting path cost %.4f, search %d evaluations %.2f s\n",
                r.plan.t_end, r.plan.steps, r.initial_cost, r.outer_evaluations, r.outer_seconds);
    EXPECT_LT(r.plan.cost, r.initial_cost);
    const double step = SolveOptions().step_seconds, ratio = WayOptions().regrid_ratio;
    EXPECT_GE(r.plan.t_end / r.plan.steps, ratio * step);
    EXPECT_LE(r.plan.t_end / r.plan.steps, step / ratio);
    expect_path2_plan_holds(spec, w, r);
}

// Path 2's volumes with 8 containers (Trajectory Volumes 2), both routes to the
// PMD model. With the Lp stage first (pmd_from_start false) the Lp joint law is
// refused by the nonlinear verifier (its residual 57 % over the limit on this
// problem when written), so a PMD stage moves the law and the path on together and
// the path is planned with the PMD model; the plan stays within 5 % of the Lp joint
// law's duration (tightening the Lp law on its path instead ended 18 % slower,
// 3.996 s against 3.39 s). By default the Lp law on the starting path is verified
// first; it is refused too (residual 13 % over), so the search runs in the PMD model
// from the start. Each plan verifies for every container under the firmware
// estimator, says it is a PMD plan after an unverified Lp law, and meets every
// volume; the default's plan is no more than 1 % longer than the staged one's (it
// was 3.6 % shorter when written, in a third of the search's evaluations).
TEST(PlannerVolumes, RefusedLpLawMovesTheSearchToThePmdModel)
{
    PlanSpec spec = path2_tray(8);
    slosh_container_water(&spec.container, 0.049, 0.08);
    const WayProblem w = thesis_path2_volumes();
    WayOptions staged_opt;
    staged_opt.pmd_from_start = false;
    const WayResult staged = plan_way_volumes(spec, w, SolveOptions(), staged_opt);
    const WayResult r = plan_way_volumes(spec, w);
    std::printf("Path 2 volumes, 8 containers: Lp joint law %.4f s verified at %.1f %% / %.1f %% of the limits; "
                "plan %.4f s (%s), search %d evaluations\n",
                staged.lp_t_end, 100 * staged.lp_peak_ratio, 100 * staged.lp_residual_ratio, staged.plan.t_end,
                plan_model_name(staged.plan.model), staged.outer_evaluations);
    std::printf("  from the start: Lp starting law %.4f s verified at %.1f %% / %.1f %%; plan %.4f s (%s), search %d "
                "evaluations\n",
                r.lp_t_end, 100 * r.lp_peak_ratio, 100 * r.lp_residual_ratio, r.plan.t_end, plan_model_name(r.plan.model),
                r.outer_evaluations);
    for (const WayResult *x : {&staged, &r}) {
        ASSERT_TRUE(x->plan.verified);
        ASSERT_TRUE(x->joint);
        EXPECT_FALSE(x->kept_start);
        EXPECT_TRUE(x->pmd_stage);
        EXPECT_GT(std::max(x->lp_peak_ratio, x->lp_residual_ratio), 1.0);
        EXPECT_EQ(x->plan.model, PlanModel::Pmd);
        EXPECT_TRUE(x->plan.lp_unverified);
        EXPECT_DOUBLE_EQ(x->plan.lp_t_end, x->lp_t_end);
        expect_path2_plan_holds(spec, w, *x);
    }
    EXPECT_FALSE(staged.pmd_from_start);
    EXPECT_LT(staged.plan.t_end, 1.05 * staged.lp_t_end);
    EXPECT_TRUE(r.pmd_from_start);
    EXPECT_GT(r.lp_t_end, 1.5 * r.plan.t_end) << "lp_t_end is the starting path's law";
    EXPECT_LE(r.plan.t_end, 1.01 * staged.plan.t_end);
}

// Trajectory Points 2: the eight corners of Path 2 as waypoints (rho 0), 8
// containers. The Lp law on the starting path is refused here too, but waypoints
// keep the Lp stage first (WayOptions::pmd_from_start): from the start, the PMD
// search stepped into laws whose simulation diverges and planned 7.22 s. The plan
// verifies, passes every waypoint within 1 um and every container holds under the
// firmware estimator, and it is no more than 2 % slower than the plan on the
// assigned Path 2 through the same corners (5.327 against 5.387 s when written).
TEST(PlannerVolumes, WaypointsOnPath2KeepTheLpStageFirst)
{
    PlanSpec spec = path2_tray(8);
    slosh_container_water(&spec.container, 0.049, 0.08);
    const WayProblem w = thesis_path2_volumes(0.0);
    const WayResult r = plan_way_volumes(spec, w);
    PlanSpec assigned = spec;
    assigned.path = thesis_path2();
    const PlanResult ra = plan(assigned);
    std::printf("Path 2 waypoints, 8 containers: %.4f s (%s, search %d evaluations); assigned Path 2 %.4f s\n",
                r.plan.t_end, plan_model_name(r.plan.model), r.outer_evaluations, ra.t_end);
    ASSERT_TRUE(r.plan.verified);
    ASSERT_TRUE(ra.verified);
    EXPECT_FALSE(r.pmd_from_start);
    EXPECT_FALSE(r.kept_start);
    expect_path2_plan_holds(spec, w, r);
    EXPECT_LE(r.plan.t_end, 1.02 * ra.t_end);
}

// The grid's sampling margin against its derivation: for the container of Path 2's
// tray (R 49 mm, h 80 mm) omega_1^2 = g xi_11 / R tanh(xi_11 h / R), xi_11 = 1.8412
// (the first root of J_1'), so an oscillation at omega_1 peaking midway between
// samples dt apart reads cos(omega_1 dt / 2) of its peak at both. About 0.29 % at
// 8 ms: more than the dense excesses of Path 2's plans (0.04-0.14 %). Margins other
// than -1 or [0, 0.5), and a computed one of 0.5 or more, are refused.
TEST(PlannerVolumes, GridSamplingMarginIsTheMidwayPeakOfModeOne)
{
    PlanSpec spec = path2_tray(4);
    slosh_container_water(&spec.container, 0.049, 0.08);
    const double g = spec.container.gravity, R = 0.049, h = 0.08, xi = 1.84118378134066;
    const double w1 = std::sqrt(g * xi / R * std::tanh(xi * h / R));
    for (const double dt : {0.002, 0.008, 0.02}) {
        const double m = grid_sampling_margin(spec, dt);
        EXPECT_NEAR(m, 1.0 - std::cos(0.5 * w1 * dt), 1e-4 * m) << "dt " << dt;
    }
    EXPECT_GT(grid_sampling_margin(spec, 0.008), 2e-3);
    EXPECT_LT(grid_sampling_margin(spec, 0.008), 4e-3);
    WayOptions bad;
    for (const double v : {0.5, -0.3, -2.0, std::nan("")}) {
        bad.grid_margin = v;
        EXPECT_THROW(plan_way_volumes(spec, thesis_path2_volumes(), SolveOptions(), bad), InputError) << v;
    }
    SolveOptions coarse;  // 0.2 s steps: omega_1 dt / 2 = 1.9 rad, a margin above 1
    coarse.step_seconds = 0.2;
    EXPECT_THROW(plan_way_volumes(spec, thesis_path2_volumes(), coarse), InputError);
}

// Trajectory Points 2 with 4 containers: the joint search and the plan on the path
// found run with the grid limits the sampling margin below the planning limits, so
// the plan's first solve from the joint law passes the dense check. At the limits
// themselves (grid_margin 0) this problem needs 2 dense rounds (20 evaluations, when
// written); on the command line's container (README) the dense round's re-solve,
// 0.13 % tighter, found no feasible law near the joint law and took 1 075. Here the
// plan keeps its first solve (no dense round, fewer than 100 evaluations), verifies,
// meets every waypoint and every container holds.
TEST(PlannerVolumes, WaypointPlanOnThePathFoundKeepsItsFirstSolve)
{
    PlanSpec spec = path2_tray(4);
    slosh_container_water(&spec.container, 0.049, 0.08);
    const WayProblem w = thesis_path2_volumes(0.0);
    const WayResult r = plan_way_volumes(spec, w);
    std::printf("Path 2 waypoints, 4 containers: %.4f s (%s), search %d evaluations %.2f s, plan %d evaluations "
                "%.3f s, %d dense rounds\n",
                r.plan.t_end, plan_model_name(r.plan.model), r.outer_evaluations, r.outer_seconds, r.plan.evaluations,
                r.plan.solve_seconds, r.plan.dense_rounds);
    ASSERT_TRUE(r.plan.verified);
    EXPECT_FALSE(r.kept_start);
    EXPECT_EQ(r.plan.dense_rounds, 0);
    EXPECT_EQ(r.plan.tightenings, 0);
    EXPECT_LT(r.plan.evaluations, 100);
    expect_path2_plan_holds(spec, w, r);
}

// A joint stage that SLSQP leaves far outside its limits ("xtol" at a scaled violation
// above WayOptions::joint_restart_violation) runs once more from its end. On Path 2's
// waypoints with 6 containers the Lp stage stops 56 % over (when written); restarted,
// it ends feasible, and the PMD stage after it plans 5.277 s where it planned 5.289 s
// from the far end (which it repaired here; on the command line's container, Path 2's
// volumes, 4 containers at 79 mm, a PMD search from the start stopped 76 % over and
// the path found planned 5.40 s instead of 3.21 s). The restarted search plans the
// shorter law, both verify, and every container holds.
TEST(PlannerVolumes, JointStageEndingFarOutsideItsLimitsGoesOnFromItsEnd)
{
    PlanSpec spec = path2_tray(6);
    slosh_container_water(&spec.container, 0.049, 0.08);
    const WayProblem w = thesis_path2_volumes(0.0);
    WayOptions never;
    never.joint_restart_violation = 1e300;
    const WayResult r = plan_way_volumes(spec, w);
    const WayResult r0 = plan_way_volumes(spec, w, SolveOptions(), never);
    std::printf("Path 2 waypoints, 6 containers: %.4f s with %d restart(s), %d evaluations; %.4f s without, %d "
                "evaluations\n",
                r.plan.t_end, r.joint_restarts, r.outer_evaluations, r0.plan.t_end, r0.outer_evaluations);
    EXPECT_GE(r.joint_restarts, 1);
    EXPECT_EQ(r0.joint_restarts, 0);
    for (const WayResult *x : {&r, &r0}) {
        ASSERT_TRUE(x->plan.verified);
        EXPECT_FALSE(x->kept_start);
        expect_path2_plan_holds(spec, w, *x);
    }
    EXPECT_LT(r.plan.t_end, r0.plan.t_end);
}

// pull_into_volumes on the straight path from Path 2's start to its end (12
// control points, every volume missed by 0.1-0.3 m): afterwards the path meets
// every volume (de Boor here, within the radius), the ends are where they were,
// and a path already inside is left unchanged.
TEST(PlannerVolumes, PullIntoVolumesMeetsEveryVolume)
{
    const WayProblem w = thesis_path2_volumes();
    const std::vector<double> s = check_way_problem(w);
    const int np = static_cast<int>(w.volumes.size()) + 4;
    std::vector<Vec3> c(static_cast<size_t>(np));
    for (int k = 0; k < np; ++k)
        for (size_t i = 0; i < 3; ++i) c[static_cast<size_t>(k)][i] = w.start[i] + (w.end[i] - w.start[i]) * k / (np - 1.0);
    auto worst = [&](const std::vector<Vec3> &cc) {
        double out = -1;
        for (size_t j = 0; j < w.volumes.size(); ++j) {
            const Vec3 p = de_boor(cc, s[j]);
            double d2 = 0;
            for (size_t i = 0; i < 3; ++i) d2 += (p[i] - w.volumes[j].centre[i]) * (p[i] - w.volumes[j].centre[i]);
            out = std::max(out, std::sqrt(d2) - w.volumes[j].radius);
        }
        return out;
    };
    ASSERT_GT(worst(c), 0.1);
    ASSERT_TRUE(pull_into_volumes(w, s, c));
    EXPECT_LE(worst(c), 1e-6);
    const std::vector<Vec3> inside = c;
    ASSERT_TRUE(pull_into_volumes(w, s, c));
    for (size_t k = 0; k < c.size(); ++k)
        for (size_t i = 0; i < 3; ++i) EXPECT_EQ(c[k][i], inside[k][i]);
}

// A sphere cut by a z bound above its centre (the reachable cap only): the pulled
// path point lies in the sphere and above the bound (de Boor here). Volumes bunched
// in s beyond what the basis resolves are refused (false), not met by wild control
// points (without the guard: met, with control points 429 m out).
TEST(PlannerVolumes, PullIntoVolumesHonoursZBoundsAndRefusesBunchedVolumes)
{
    WayProblem w = apex_volume(0.1);
    w.volumes[0].centre = {0.5, 0.3, 0.3};
    w.volumes[0].z_min = 0.38;
    const std::vector<double> s = {0.5};
    std::vector<Vec3> c(6);
    for (size_t k = 0; k < c.size(); ++k) c[k] = {0.8 * k / 5.0, 0.0, 0.0};
    ASSERT_TRUE(pull_into_volumes(w, s, c));
    const Vec3 p = de_boor(c, 0.5);
    double d2 = 0;
    for (size_t i = 0; i < 3; ++i) d2 += (p[i] - w.volumes[0].centre[i]) * (p[i] - w.volumes[0].centre[i]);
    EXPECT_LE(std::sqrt(d2), 0.1 + 1e-6);
    EXPECT_GE(p[2], 0.38 - 1e-6);

    WayProblem b;
    b.start = {0, 0, 0};
    b.end = {1, 0, 0};
    std::vector<double> sb;
    for (int j = 0; j < 5; ++j) {  // five volumes 0.04 apart in s, alternately 0.3 m up and down
        WayVolume v;
        v.centre = {0.4 + 0.04 * j, 0.0, j % 2 ? 0.3 : -0.3};
        v.radius = 0.01;
        b.volumes.push_back(v);
        sb.push_back(0.4 + 0.04 * j);
    }
    std::vector<Vec3> cb(9);
    for (size_t k = 0; k < cb.size(); ++k) cb[k] = {k / 8.0, 0.0, 0.0};
    EXPECT_FALSE(pull_into_volumes(b, sb, cb));
}
