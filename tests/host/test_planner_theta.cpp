// The free rotation law theta(s) (TraySpec::theta_law = Free): its exact
// gradients against central differences, the linear law as its feasible
// point (equal constraints and heights), and plans with it: verified on every
// container by the firmware estimator, at rest at both ends, never slower
// than the linear law's plan from the same start. And the thesis' Path 2 as
// reconstructed (Trajectory 2): its geometry and a plan on it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "estimate_run.hpp"
#include "planner_recheck.hpp"
#include "planner.hpp"
#include "planner_bspline.hpp"
#include "planner_problem.hpp"
#include "planner_thesis_paths.hpp"
#include "planner_verify.hpp"

using namespace slosh;
using namespace slosh::planner;

namespace {

constexpr double kPi = 3.14159265358979323846;

double poly7(double t) { return t * t * t * t * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t))); }

PlanSpec turning_tray(PlanModel model, ThetaLaw law)
{
    PlanSpec s;
    s.path = Path::arch(0.4, 60.0 * kPi / 180.0);
    s.model = model;
    s.tray.n_containers = 3;
    s.tray.spacing = 0.15;
    s.tray.offset_x = 0.02;
    s.tray.offset_y = 0.01;
    s.tray.theta0 = 0.3;
    s.tray.theta_end = 0.3 + kPi;
    s.tray.theta_law = law;
    s.tray.theta_points = 7;
    s.constrain = Constrain::IcEc;
    s.jerk_max = 400.0;
    s.law_points = 14;
    return s;
}

void check_theta_gradients(PlanModel model)
{
    const PlanProblem p(turning_tray(model, ThetaLaw::Free), 0.02, 0.004, 120);
    ASSERT_EQ(p.n_theta_params(), 5);
    ASSERT_EQ(p.theta_index() + p.n_theta_params(), p.n_params());
    std::vector<double> x = p.fit(poly7, 1.8);
    for (int i = 1; i < p.n_law_params(); ++i)
        x[static_cast<size_t>(i)] = std::fmin(1.0, std::fmax(0.0, x[static_cast<size_t>(i)] + 0.01 * std::sin(3.0 * i)));
    for (int j = 0; j < p.n_theta_params(); ++j) x[static_cast<size_t>(p.theta_index() + j)] += 0.3 * std::cos(2.0 * j + 1.0);
    const size_t n = x.size(), m = static_cast<size_t>(p.n_constraints());
    std::vector<double> c(m), J(m * n), gc(n);
    p.constraints(x.data(), c.data(), J.data());
    p.cost(x.data(), gc.data());
    // Step 1e-7: the PMD with this fast, wiggled rotation is strongly nonlinear and
    // the central differences' truncation error (~h^2) was measured at 7e-3 for
    // h = 1e-5 and 7e-5 for 1e-6 (relative); round-off at 1e-7 is ~1e-9.
    const double h = 1e-7;
    double worst = 0, worst_theta = 0;
    for (size_t j = 0; j < n; ++j) {
        std::vector<double> xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        std::vector<double> cp(m), cm(m);
        p.constraints(xp.data(), cp.data(), nullptr);
        p.constraints(xm.data(), cm.data(), nullptr);
        for (size_t i = 0; i < m; ++i) {
            const double fd = (cp[i] - cm[i]) / (2 * h);
            const double e = std::fabs(fd - J[i * n + j]) / std::fmax(1.0, std::fabs(fd));
            worst = std::fmax(worst, e);
            if (static_cast<int>(j) >= p.theta_index()) worst_theta = std::fmax(worst_theta, std::fabs(fd));
        }
        if (static_cast<int>(j) >= p.theta_index()) {
            EXPECT_EQ(gc[j], 0.0);  // the cost is the law's only
        }
    }
    EXPECT_LT(worst, 1e-6) << plan_model_name(model);
    EXPECT_GT(worst_theta, 1e-2) << "the heights depend on the rotation law";
}

}  // namespace

TEST(PlannerTheta, LpGradientsMatchFiniteDifferences) { check_theta_gradients(PlanModel::Lp); }
TEST(PlannerTheta, PmdGradientsMatchFiniteDifferences) { check_theta_gradients(PlanModel::Pmd); }

// At its starting point (the control points at the Greville abscissae) the
// free law is the linear one: every constraint and dense height within 1e-12,
// and the tray angle of tray() equals theta0 + s (theta_end - theta0).
TEST(PlannerTheta, TheLinearLawIsTheFreeLawsStart)
{
    for (PlanModel model : {PlanModel::Lp, PlanModel::Pmd}) {
        const PlanProblem pf(turning_tray(model, ThetaLaw::Free), 0.02, 0.004, 120),
            pl(turning_tray(model, ThetaLaw::Linear), 0.02, 0.004, 120);
        const std::vector<double> xf = pf.fit(poly7, 1.8);
        const std::vector<double> xl(xf.begin(), xf.begin() + pl.n_params());
        ASSERT_EQ(pf.n_constraints(), pl.n_constraints());
        std::vector<double> cf(static_cast<size_t>(pf.n_constraints())), cl(cf.size());
        pf.constraints(xf.data(), cf.data(), nullptr);
        pl.constraints(xl.data(), cl.data(), nullptr);
        for (size_t i = 0; i < cf.size(); ++i) ASSERT_NEAR(cf[i], cl[i], 1e-12) << i;
        const PlanProblem::Dense df = pf.simulate(xf.data(), 900), dl = pl.simulate(xl.data(), 900);
        for (size_t i = 0; i < df.eta.size(); ++i)
            for (size_t k = 0; k < df.eta[i].size(); ++k) ASSERT_NEAR(df.eta[i][k], dl.eta[i][k], 1e-12);
        for (double t = 0; t < 1.8; t += 0.1) {
            const TrayState a = pf.tray(xf.data(), t), b = pl.tray(xl.data(), t);
            EXPECT_NEAR(a.theta, b.theta, 1e-12);
            EXPECT_NEAR(a.dtheta, b.dtheta, 1e-11);
            EXPECT_NEAR(a.ddtheta, b.ddtheta, 1e-10);
        }
    }
}

// tray() of a free law against an independent evaluation: theta(s) by de
// Boor's algorithm on the control points, theta_dot and theta_ddot by central
// differences of theta(s(t)) in time.
TEST(PlannerTheta, TrayAngleIsTheSplineOfItsControlPoints)
{
    const PlanProblem p(turning_tray(PlanModel::Lp, ThetaLaw::Free), 0.02, 0.004, 120);
    std::vector<double> x = p.fit(poly7, 1.8);
    for (int j = 0; j < p.n_theta_params(); ++j) x[static_cast<size_t>(p.theta_index() + j)] += 0.4 * std::sin(1.0 + j);
    const std::vector<double> P = p.theta_control(x.data());
    ASSERT_EQ(P.size(), 7u);
    EXPECT_EQ(P.front(), 0.3);
    EXPECT_EQ(P.back(), 0.3 + kPi);
    const std::vector<double> U = clamped_uniform_knots(7, 3);
    auto de_boor = [&](double s) {
        int k = 3;
        while (k + 1 < 7 && s >= U[static_cast<size_t>(k + 1)]) ++k;
        double d[4];
        for (int j = 0; j < 4; ++j) d[j] = P[static_cast<size_t>(j + k - 3)];
        for (int r = 1; r <= 3; ++r)
            for (int j = 3; j >= r; --j) {
                const size_t i = static_cast<size_t>(j + k - 3);
                const double a = (s - U[i]) / (U[i + 4 - static_cast<size_t>(r)] - U[i]);
                d[j] = (1.0 - a) * d[j - 1] + a * d[j];
            }
        return d[3];
    };
    auto theta_t = [&](double t) { return de_boor(p.law(x.data(), t).s); };
    const double h = 1e-4;
    for (double t = 0.05; t < 1.8; t += 0.0913) {
        const TrayState tr = p.tray(x.data(), t);
        EXPECT_NEAR(tr.theta, theta_t(t), 1e-12) << t;
        EXPECT_NEAR(tr.dtheta, (theta_t(t + h) - theta_t(t - h)) / (2 * h), 1e-6) << t;
        EXPECT_NEAR(tr.ddtheta, (theta_t(t + h) - 2 * theta_t(t) + theta_t(t - h)) / (h * h), 2e-3) << t;
    }
    const TrayState a = p.tray(x.data(), 0.0), b = p.tray(x.data(), 1.8);
    EXPECT_EQ(a.theta, 0.3);
    EXPECT_NEAR(b.theta, 0.3 + kPi, 1e-15);
    EXPECT_EQ(a.dtheta, 0.0);
    EXPECT_EQ(b.dtheta, 0.0);
}

// Plans with a free rotation law on the tray problem of the thesis' Trajectory
// 1A conditions (4 containers at i_c 150 mm, theta 0 -> pi, eta_lim 15 mm, IC
// and EC constrained, Lp, k = 1e-3, the semicircle of benchmark 1): the free
// plan is verified, never slower than the linear plan from the same start
// (plan() starts it there), and checked here again by the firmware estimator
// (PMD N = 3, 1 kHz) on every container, from rest to rest with theta at its
// ends.
TEST(PlannerThetaSolve, FreeLawIsVerifiedAndNeverSlowerThanTheLinearOne)
{
    PlanSpec spec;
    spec.path = Path::arch(0.4, kPi / 2);
    spec.tray.n_containers = 4;
    spec.tray.spacing = 0.15;
    spec.tray.theta_end = kPi;
    spec.constrain = Constrain::IcEc;
    spec.eta_max = 0.015;
    spec.jerk_weight = 1e-3;
    const PlanResult lin = plan(spec);
    ASSERT_TRUE(lin.verified);
    spec.tray.theta_law = ThetaLaw::Free;
    const PlanResult r = plan(spec);
    ASSERT_TRUE(r.verified);
    EXPECT_EQ(r.linear_t_end, lin.t_end);  // the same linear plan is its start
    EXPECT_LE(r.t_end, lin.t_end);
    ASSERT_EQ(r.theta_control.size(), 6u);
    const PlanProblem p(spec, r.eta_plan, r.residual_plan, r.steps);
    ASSERT_EQ(static_cast<int>(r.x.size()), p.n_params());
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&spec.container, 3, &par), 0);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rest = 2.0;
    for (int i = 0; i < 4; ++i) {
        const Motion m = container_motion(p, r.x.data(), i, 1000.0);
        EXPECT_EQ(m.samples.front().angle, 0.0);
        EXPECT_NEAR(m.samples.back().angle, kPi, 1e-12);
        EXPECT_EQ(m.samples.back().rate, 0.0);
        EXPECT_EQ(m.samples.back().accel, 0.0);
        const TraceSummary sum = summarize(estimate_motion(m, par, s));
        EXPECT_LE(sum.max_motion, spec.eta_max) << "container " << i + 1;
        EXPECT_LE(sum.max_rest, 0.2 * spec.eta_max) << "container " << i + 1;
    }
    std::printf("linear theta: t_end %.4f s; free theta: t_end %.4f s%s; theta control points:", lin.t_end, r.t_end,
                r.theta_kept_linear ? " (linear kept)" : "");
    for (double v : r.theta_control) std::printf(" %.4f", v);
    std::printf("\n");
}

// The reconstructed Path 2 (planner_thesis_paths.hpp) against its closed form:
// where the clamped knots are uniform (corners 3..6), the segment of control
// points (previous corner, corner, corner, next corner) has its midpoint at
// (A + 46 V + B)/48, about 5.9 mm from the corner V on the inner side, so the
// path turns through a right angle within a few centimetres; it starts and
// ends at the polygon's ends.
TEST(PlannerThesisPath2, CornersOfTheReconstruction)
{
    const std::vector<Vec3> v = thesis_path2_polygon();
    ASSERT_EQ(v.size(), 10u);
    const Path p = thesis_path2();
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(p.at(0).r[i], v.front()[i], 1e-15);
        EXPECT_NEAR(p.at(1).r[i], v.back()[i], 1e-12);
    }
    for (size_t c = 3; c <= 6; ++c) {
        const double s = (2.0 * static_cast<double>(c) - 1.5) / 15.0;  // mid-span of knots (2c-2)/15, (2c-1)/15
        const Vec3 r = p.at(s).r;
        double d = 0;
        for (size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR(r[i], (v[c - 1][i] + 46.0 * v[c][i] + v[c + 1][i]) / 48.0, 1e-12) << "corner " << c;
            d += (r[i] - v[c][i]) * (r[i] - v[c][i]);
        }
        EXPECT_NEAR(std::sqrt(d), 0.2 * std::sqrt(2.0) / 48.0, 1e-12);
    }
    EXPECT_EQ(thesis_path2_volumes().volumes.size(), 8u);
}

// Trajectory 2 (Path 2, theta 0 -> pi) with n containers at i_c 150 mm, eta_lim 15 mm,
// IC and EC constrained, Lp, k = 1e-3.
static PlanSpec trajectory2(int n)
{
    PlanSpec spec;
    spec.path = thesis_path2();
    spec.tray.n_containers = n;
    spec.tray.spacing = 0.15;
    spec.tray.theta_end = kPi;
    spec.constrain = Constrain::IcEc;
    spec.eta_max = 0.015;
    spec.jerk_weight = 1e-3;
    return spec;
}

// Trajectory 2 (Path 2, theta 0 -> pi) with 4 containers at i_c 150 mm,
// eta_lim 15 mm, only IC and EC constrained (the thesis' strategy, section
// 3.4): the plan verifies, and the firmware estimator finds every container,
// the unconstrained middle ones too, within the limits. The thesis' t_end
// (Table 4.3: 4.73 s) is for its own Path 2, whose coordinates it does not
// give, so it is not a reference for this path (README, benchmark 7).
TEST(PlannerThesisPath2, Trajectory2PlanHoldsForEveryContainer)
{
    const PlanSpec spec = trajectory2(4);
    const PlanResult r = plan(spec);
    ASSERT_TRUE(r.verified);
    expect_every_container_holds(spec, r);
}

// The grid sized from the solution (SolveOptions::regrid_ratio, start_step_factor):
// the initial laws' shortest feasible durations on Path 2 (about 9.4 s) are far
// above the optimum's (about 5 s), so the fixed grid ran 4.5 ms steps there.
// The regridded solve lands on steps of step_seconds (within one step) at its
// t_end, keeps the planning limits on the dense re-simulation, and is no slower
// than the solve on the grid sized from the starts (0.1 % allowed).
TEST(PlannerThesisPath2, GridSizedFromTheSolutionNoSlowerThanTheFineGrid)
{
    const PlanSpec spec = trajectory2(4);
    SolveOptions fine;
    fine.regrid_ratio = 0;
    fine.start_step_factor = 1;
    fine.restarts = 0;
    const PlanResult rf = solve(spec, spec.eta_max, 0.2 * spec.eta_max, fine);
    const PlanResult rg = solve(spec, spec.eta_max, 0.2 * spec.eta_max, SolveOptions());
    ASSERT_TRUE(rf.dense_ok);
    ASSERT_TRUE(rg.dense_ok);
    const double step = SolveOptions().step_seconds;
    EXPECT_GT(rf.steps * step, 1.5 * rf.t_end);  // the fine grid: much shorter steps than asked
    EXPECT_NEAR(rg.steps * step, rg.t_end, 2 * step);
    EXPECT_LE(rg.t_end, rf.t_end * 1.001);
    EXPECT_LE(rg.cost, rf.cost * 1.001);
}

TEST(PlannerThesisPath2, AgreeingStartsStopNoSlowerThanEveryStart)
{
    // Long motions stop starting initial laws once two end at one cost (0.1 %): on Path 2
    // with 8 containers the solve is no slower than with every start, and makes fewer.
    const PlanSpec spec = trajectory2(8);
    SolveOptions every;
    every.agreeing_starts_stop = false;
    const PlanResult ra = solve(spec, spec.eta_max, 0.2 * spec.eta_max, every);
    const PlanResult rs = solve(spec, spec.eta_max, 0.2 * spec.eta_max, SolveOptions());
    ASSERT_TRUE(ra.dense_ok);
    ASSERT_TRUE(rs.dense_ok);
    std::printf("Path 2, 8 containers: every start t_end %.4f s (%d evaluations), agreeing stop %.4f s (%d)\n",
                ra.t_end, ra.evaluations, rs.t_end, rs.evaluations);
    EXPECT_LE(rs.t_end, ra.t_end * 1.001);
    EXPECT_LE(rs.cost, ra.cost * 1.001);
    EXPECT_LT(rs.evaluations, ra.evaluations);
}

// Long motions bound each tightening (SolveOptions::max_tightening_step, 5 %): on
// Path 2 with 6 containers the amplitude rule asked for 10 % in one round (14.3 ->
// 12.8 mm), the warm law then ended infeasible and all initial laws were started
// again. Bounded, every round lowers the planning peak by at most 5 %, the plan
// verifies on every container under the firmware estimator (PMD N = 3 at 1 kHz),
// and it is within 2 % of the unbounded plan's t_end.
TEST(PlannerThesisPath2, TighteningStepsAreBoundedOnLongMotions)
{
    const PlanSpec spec = trajectory2(6);
    SolveOptions unbounded;
    unbounded.max_tightening_step = 0;
    const PlanResult ru = plan(spec, unbounded);
    const PlanResult r = plan(spec);
    ASSERT_TRUE(ru.verified);
    ASSERT_TRUE(r.verified);
    std::printf("Path 2, 6 containers: bounded steps t_end %.4f s (%d evaluations), unbounded %.4f s (%d)\n", r.t_end,
                r.evaluations, ru.t_end, ru.evaluations);
    double before = 1.0;
    for (double f : r.tightening_factors) {
        EXPECT_GE(f, before * (1.0 - 0.05) - 1e-12);
        before = f;
    }
    EXPECT_LE(r.t_end, 1.02 * ru.t_end);
    expect_every_container_holds(spec, r);
}

// A long motion whose initial laws all stall inside the limits: Trajectory 2 with 8
// containers at a fill of 81 mm, where every start ended at 8.3-10.2 s with every
// constraint at least 4.4 % inside its limit (SLSQP in a feasible window of the
// residual, which oscillates with the duration; the plan then took 8.285 s). The
// best start is solved again with the residual limit relaxed, then at the real one
// (SolveOptions::residual_relax): the first Lp solve ends on a limit, as a
// time-optimal law must (some constraint within 0.1 % of its limit), keeps the
// limits on the dense re-simulation, and is within 3 % of the first solve at the
// neighbouring fill of 80.5 mm.
TEST(PlannerThesisPath2, StartsStuckInsideTheLimitsGoOnThroughARelaxedResidual)
{
    PlanSpec spec = trajectory2(8);
    slosh_container_water(&spec.container, 0.049, 0.081);
    PlanSpec near = spec;
    slosh_container_water(&near.container, 0.049, 0.0805);
    const PlanResult r = solve(spec, spec.eta_max, 0.2 * spec.eta_max, SolveOptions());
    const PlanResult rn = solve(near, near.eta_max, 0.2 * near.eta_max, SolveOptions());
    ASSERT_TRUE(r.dense_ok);
    ASSERT_TRUE(rn.dense_ok);
    std::printf("Path 2, 8 containers: fill 81 mm t_end %.4f s (largest scaled constraint %.2g, %d evaluations), "
                "80.5 mm %.4f s\n",
                r.t_end, r.max_constraint, r.evaluations, rn.t_end);
    EXPECT_GE(r.max_constraint, -1e-3);
    EXPECT_NEAR(r.t_end, rn.t_end, 0.03 * rn.t_end);
}
