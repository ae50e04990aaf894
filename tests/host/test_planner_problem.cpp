// The planner's program against independent references: its gradients
// against central finite differences, the Lp model against a tight
// Dormand-Prince integration of thesis eqs. 2.44/2.45 written out here, the
// PMD model against the firmware estimator, the unconstrained optimum
// against its closed form, and the path derivatives against differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "estimate_run.hpp"
#include "planner_recheck.hpp"
#include "planner.hpp"
#include "planner_path.hpp"
#include "planner_problem.hpp"
#include "planner_verify.hpp"
#include "reference_integrator.hpp"

using namespace slosh;
using namespace slosh::planner;

namespace {

constexpr double kPi = 3.14159265358979323846;

double poly7(double t) { return t * t * t * t * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t))); }

PlanSpec turning_arch(PlanModel model)
{
    PlanSpec s;
    s.path = Path::arch(0.4, 60.0 * kPi / 180.0);
    s.model = model;
    s.tray.n_containers = 3;
    s.tray.spacing = 0.15;
    s.tray.offset_x = 0.02;
    s.tray.offset_y = 0.01;
    s.tray.theta_end = kPi;
    s.constrain = Constrain::IcEc;
    s.jerk_max = 400.0;
    s.law_points = 14;
    return s;
}

// A law that is not a polynomial: the poly7 fit with a wiggle on the free points.
std::vector<double> wiggled(const PlanProblem &p, double T)
{
    std::vector<double> x = p.fit(poly7, T);
    for (size_t i = 1; i < x.size(); ++i) x[i] = std::fmin(1.0, std::fmax(0.0, x[i] + 0.01 * std::sin(3.0 * i)));
    return x;
}

// A cubic path for the joint problem: 6 control points, an arch-like polygon.
FreePath free_arch()
{
    FreePath f;
    f.degree = 3;
    f.control = {{0, 0, 0}, {0.05, 0.02, 0.25}, {0.3, 0.05, 0.45}, {0.55, -0.03, 0.42}, {0.75, 0, 0.2}, {0.8, 0, 0}};
    return f;
}

void check_gradients(PlanModel model, int lp_residual_modes = 1, const FreePath *free_path = nullptr)
{
    PlanSpec spec = turning_arch(model);
    spec.lp_residual_modes = lp_residual_modes;
    const PlanProblem p(spec, 0.02, 0.004, 120, free_path);
    std::vector<double> x = wiggled(p, 1.8);
    if (free_path) {  // wiggled() moved the path's points too; put them back (a smooth path) and move them a little
        x = p.fit(poly7, 1.8);
        for (int i = 1; i < p.n_law_params(); ++i) x[static_cast<size_t>(i)] = std::fmin(1.0, std::fmax(0.0, x[static_cast<size_t>(i)] + 0.01 * std::sin(3.0 * i)));
        for (int k = 0; k < p.n_path_params(); ++k) x[static_cast<size_t>(p.n_law_params() + k)] += 0.01 * std::cos(2.0 * k);
    }
    const size_t n = x.size(), m = static_cast<size_t>(p.n_constraints());
    std::vector<double> c(m), J(m * n), gc(n);
    p.constraints(x.data(), c.data(), J.data());
    p.cost(x.data(), gc.data());
    // Central differences, step 1e-6 in every parameter (T ~ 1.8 s, control points in [0, 1]):
    // truncation ~1e-12 and round-off ~1e-10 on order-one constraint values.
    const double h = 1e-6;
    double worst = 0;
    for (size_t j = 0; j < n; ++j) {
        std::vector<double> xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        std::vector<double> cp(m), cm(m);
        p.constraints(xp.data(), cp.data(), nullptr);
        p.constraints(xm.data(), cm.data(), nullptr);
        for (size_t i = 0; i < m; ++i) {
            const double fd = (cp[i] - cm[i]) / (2 * h);
            worst = std::fmax(worst, std::fabs(fd - J[i * n + j]) / std::fmax(1.0, std::fabs(fd)));
        }
        // The cost is a quadratic in the control points over T^5: central differences are
        // exact up to round-off, which the large jerk Gram entries make ~1e-9; step 1e-4.
        std::vector<double> xcp = x, xcm = x;
        xcp[j] += 1e-4;
        xcm[j] -= 1e-4;
        const double fdc = (p.cost(xcp.data(), nullptr) - p.cost(xcm.data(), nullptr)) / 2e-4;
        EXPECT_NEAR(gc[j], fdc, 1e-7 * std::fmax(1.0, std::fabs(fdc))) << "cost, parameter " << j;
    }
    EXPECT_LT(worst, 1e-6) << plan_model_name(model);
}

}  // namespace

TEST(PlannerProblem, LpGradientsMatchFiniteDifferences) { check_gradients(PlanModel::Lp); }
TEST(PlannerProblem, PmdGradientsMatchFiniteDifferences) { check_gradients(PlanModel::Pmd); }
TEST(PlannerProblem, LpWithResidualModesGradientsMatchFiniteDifferences) { check_gradients(PlanModel::Lp, 3); }
// The joint path and law problem: the gradients in the path's control points as well.
TEST(PlannerProblem, FreePathGradientsMatchFiniteDifferences)
{
    const FreePath f = free_arch();
    ASSERT_EQ(PlanProblem(turning_arch(PlanModel::Lp), 0.02, 0.004, 120, &f).n_path_params(), 12);
    check_gradients(PlanModel::Lp, 1, &f);
    check_gradients(PlanModel::Pmd, 1, &f);
}

// The AVX2 instance of the gradient runs (planner_simulation_avx2.cpp) against the
// baseline one: the same constraints and gradients bit for bit, for every Dual<N> size
// the dispatch picks (8, 16, 24, 32, 48), both models, assigned and free paths, a free
// rotation law, a speed limit along the path. (FreePathGradientsMatchFiniteDifferences and the tests above check the
// default kernel against differences; this one ties the other to it.)
TEST(PlannerProblem, Avx2GradientKernelEqualsTheBaselineBitForBit)
{
    if (!simd_kernel_available(SimdKernel::Avx2)) GTEST_SKIP() << "no AVX2 on this processor or build";
    struct KernelRestore {
        SimdKernel k = simd_kernel();
        ~KernelRestore() { set_simd_kernel(k); }
    } restore;
    FreePath wide = free_arch();  // 8 control points: 18 path unknowns
    wide.control.insert(wide.control.begin() + 3, {{0.42, 0.04, 0.47}, {0.47, 0.0, 0.46}});
    struct Case {
        PlanModel model;
        int law_points;
        const FreePath *path;
        bool free_theta;
        bool sdot_limit = false;  // a joint-speed table (the robot's ds/dt limit)
    };
    const FreePath arch = free_arch();
    const Case cases[] = {{PlanModel::Lp, 8, nullptr, false},  {PlanModel::Pmd, 14, nullptr, false},
                          {PlanModel::Pmd, 14, &arch, false},  {PlanModel::Lp, 14, &arch, true},
                          {PlanModel::Pmd, 20, &arch, true},   {PlanModel::Pmd, 26, &wide, false},
                          {PlanModel::Lp, 26, &wide, true},    {PlanModel::Pmd, 14, &arch, false, true}};
    std::vector<int> sizes;  // the Dual<N> of each case (PlanProblem::constraints' choice)
    for (const Case &cs : cases) {
        PlanSpec spec = turning_arch(cs.model);
        spec.law_points = cs.law_points;
        if (cs.free_theta) spec.tray.theta_law = ThetaLaw::Free;
        if (cs.sdot_limit) {
            spec.sdot_limit_s = {0.0, 0.3, 0.7, 1.0};
            spec.sdot_limit = {0.9, 0.6, 0.7, 1.1};
        }
        const PlanProblem p(spec, 0.02, 0.004, 120, cs.path);
        const int np = p.n_params();
        sizes.push_back(np <= 8 ? 8 : (np <= 16 ? 16 : (np <= 24 ? 24 : (np <= 32 ? 32 : 48))));
        std::vector<double> x = p.fit(poly7, 1.8);
        for (size_t i = 1; i < x.size(); ++i) x[i] += 0.004 * std::sin(3.0 * static_cast<double>(i));
        const size_t m = static_cast<size_t>(p.n_constraints()), n = static_cast<size_t>(np);
        std::vector<double> cb(m), Jb(m * n), ca(m), Ja(m * n);
        set_simd_kernel(SimdKernel::Baseline);
        p.constraints(x.data(), cb.data(), Jb.data());
        set_simd_kernel(SimdKernel::Avx2);
        p.constraints(x.data(), ca.data(), Ja.data());
        size_t differ = 0;
        for (size_t i = 0; i < m; ++i) differ += std::memcmp(&ca[i], &cb[i], sizeof(double)) != 0;
        for (size_t i = 0; i < m * n; ++i) differ += std::memcmp(&Ja[i], &Jb[i], sizeof(double)) != 0;
        EXPECT_EQ(differ, 0u) << plan_model_name(cs.model) << ", " << np << " unknowns";
        double norm = 0;  // not a trivially zero Jacobian
        for (double v : Ja) norm = std::fmax(norm, std::fabs(v));
        EXPECT_GT(norm, 0.1);
    }
    std::sort(sizes.begin(), sizes.end());
    sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
    EXPECT_EQ(sizes, (std::vector<int>{8, 16, 24, 32, 48}));
}

// The free path evaluated from x equals the assigned spline path through the
// same control points (Path::spline, its own basis evaluation): every
// constraint and every dense height within 1e-12.
TEST(PlannerProblem, FreePathEqualsTheAssignedSplineThroughItsPoints)
{
    const FreePath f = free_arch();
    PlanSpec a = turning_arch(PlanModel::Pmd);
    a.jerk_max = std::numeric_limits<double>::infinity();
    PlanSpec b = a;
    b.path = Path::spline(3, f.control);
    const PlanProblem pa(a, 0.02, 0.004, 120, &f), pb(b, 0.02, 0.004, 120);
    const std::vector<double> xa = pa.fit(poly7, 1.8);
    const std::vector<double> xb(xa.begin(), xa.begin() + pb.n_params());
    ASSERT_EQ(pa.n_constraints(), pb.n_constraints());
    std::vector<double> ca(static_cast<size_t>(pa.n_constraints())), cb(ca.size());
    pa.constraints(xa.data(), ca.data(), nullptr);
    pb.constraints(xb.data(), cb.data(), nullptr);
    for (size_t i = 0; i < ca.size(); ++i) ASSERT_NEAR(ca[i], cb[i], 1e-12) << i;
    const PlanProblem::Dense da = pa.simulate(xa.data(), 900), db = pb.simulate(xb.data(), 900);
    for (size_t i = 0; i < da.eta.size(); ++i)
        for (size_t k = 0; k < da.eta[i].size(); ++k) ASSERT_NEAR(da.eta[i][k], db.eta[i][k], 1e-12);
    EXPECT_EQ(pa.path_control(xa.data())[2], f.control[2]);
}

// Lp with modes 2 and 3 in the residual: the heights during the motion are the
// thesis' L_p ones unchanged (mode 1 only), and the residual bound grows by
// the higher modes' share (it cannot shrink: every term is a non-negative radius).
TEST(PlannerProblem, LpResidualModesLeaveTheHeightsAlone)
{
    PlanSpec a = turning_arch(PlanModel::Lp), b = a;
    b.lp_residual_modes = 3;
    const PlanProblem pa(a, 0.02, 0.004, 120), pb(b, 0.02, 0.004, 120);
    const std::vector<double> x = wiggled(pa, 1.8);
    const PlanProblem::Dense da = pa.simulate(x.data(), 1800), db = pb.simulate(x.data(), 1800);
    for (size_t i = 0; i < da.eta.size(); ++i) {
        for (size_t k = 0; k < da.eta[i].size(); ++k) ASSERT_EQ(da.eta[i][k], db.eta[i][k]);
        EXPECT_GT(db.residual[i], da.residual[i]);
    }
}

// The 0.5 m line at eta_lim 30 mm, k = 1e-4 (benchmark 2): an Lp law ends
// with the linear mode-1 oscillation cancelled, but at these amplitudes the
// nonlinear PMD keeps oscillating after the stop (residual about 13 mm against
// the 6 mm limit, and bounding modes 2 and 3 in the Lp residual hardly changes
// that). plan() lowers the Lp planning peak by (limit / verified)^(1/3.5) until
// the residual verifies; with the tightening restarted from all initial laws
// and no peak scaling (warm_tightening false) it refuses the Lp plan and names
// the PMD model, or, with SolveOptions::pmd_fallback, plans with the PMD model
// instead. The Lp plan and the PMD plans are checked here again by
// the firmware estimator (PMD N = 3, 1 kHz, 2 s of rest).
TEST(PlannerSolve, LpResidualOnTheLineAt30mmNeedsALowerPlanningPeak)
{
    PlanSpec spec;
    spec.path = Path::line(0.5, {1, 0, 0});
    spec.eta_max = 0.030;
    spec.jerk_weight = 1e-4;
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&spec.container, 3, &par), 0);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rest = 2.0;
    auto recheck = [&](const PlanSpec &sp, const PlanResult &r) {
        const PlanProblem p(sp, r.eta_plan, r.residual_plan, r.steps);
        const TraceSummary sum = summarize(estimate_motion(container_motion(p, r.x.data(), 0, 1000.0), par, s));
        EXPECT_LE(sum.max_motion, sp.eta_max);
        EXPECT_LE(sum.max_rest, 0.2 * sp.eta_max);
    };
    SolveOptions cold;
    cold.warm_tightening = false;
    cold.pmd_fallback = false;
    try {
        plan(spec, cold);
        FAIL() << "the Lp plan verified";
    } catch (const PlanInfeasible &e) {
        EXPECT_NE(std::string(e.what()).find("--model pmd"), std::string::npos) << e.what();
    }
    // With the PMD fallback (the default) that refusal is planned with the PMD model.
    cold.pmd_fallback = true;
    const PlanResult fb = plan(spec, cold);
    ASSERT_TRUE(fb.verified);
    EXPECT_EQ(fb.model, PlanModel::Pmd);
    EXPECT_TRUE(fb.lp_unverified);
    PlanSpec fb_spec = spec;
    fb_spec.model = PlanModel::Pmd;
    recheck(fb_spec, fb);
    const PlanResult lp = plan(spec);
    ASSERT_TRUE(lp.verified);
    EXPECT_LT(lp.eta_plan, 0.9 * spec.eta_max);  // the planning peak was lowered
    recheck(spec, lp);
    spec.model = PlanModel::Pmd;
    const PlanResult r = plan(spec);
    ASSERT_TRUE(r.verified);
    recheck(spec, r);
    std::printf("Lp plan t_end %.4f s (planning peak %.2f mm), PMD plan %.4f s\n", lp.t_end, lp.eta_plan * 1e3, r.t_end);
}

TEST(PlannerPath, DerivativesMatchDifferences)
{
    std::vector<Path> paths = {Path::line(0.5, {1, 2, 0.5}), Path::arch(0.4, 0.7),
                               Path::spline(4, {{0, 0, 0}, {0.1, 0, 0.1}, {0.3, 0.2, 0.2}, {0.5, 0.1, 0.1},
                                                {0.6, 0.3, 0}, {0.8, 0.3, 0}})};
    const double h = 1e-5;
    for (const Path &p : paths)
        for (double s : {0.1, 0.37, 0.63, 0.81}) {  // away from the spline's knot at 0.5
            const PathPoint a = p.at(s), lo = p.at(s - h), hi = p.at(s + h);
            for (size_t i = 0; i < 3; ++i) {
                EXPECT_NEAR(a.d1[i], (hi.r[i] - lo.r[i]) / (2 * h), 1e-6) << p.describe();
                EXPECT_NEAR(a.d2[i], (hi.d1[i] - lo.d1[i]) / (2 * h), 1e-5) << p.describe();
                EXPECT_NEAR(a.d3[i], (hi.d2[i] - lo.d2[i]) / (2 * h), 1e-4) << p.describe();
            }
        }
    // The thesis' semicircle: ends on the x axis at 2r, top at r e2.
    const Path arch = Path::arch(0.4, kPi / 2);
    EXPECT_NEAR(arch.at(1.0).r[0], 0.8, 1e-12);
    EXPECT_NEAR(arch.at(0.5).r[2], 0.4, 1e-12);
    EXPECT_NEAR(arch.length(), kPi * 0.4, 1e-9);
}

TEST(PlannerPath, DegenerateSplinesAreRefused)
{
    EXPECT_THROW(Path::spline(4, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}), PathError);
    EXPECT_THROW(Path::spline(4, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}), PathError);  // r'(0) = 0
    EXPECT_THROW(Path::spline(4, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), PathError);                        // too few
    EXPECT_THROW(Path::spline(2, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), PathError);                        // degree
    EXPECT_THROW(Path::spline(3, {{0, 0, 0}, {1, 0, NAN}, {2, 0, 0}, {3, 0, 0}}), PathError);
    EXPECT_THROW(Path::line(0.0, {1, 0, 0}), PathError);
    EXPECT_THROW(Path::line(1.0, {0, 0, 0}), PathError);
    EXPECT_THROW(parse_spline_json("{\"degree\": 3, \"control_points\": [[0,0,0],[1,0]]}", "f.json"), InputError);
    EXPECT_NO_THROW(parse_spline_json("{\"degree\": 3, \"control_points\": [[0,0,0],[1,0,0],[2,1,0],[3,1,0]]}", "f"));
}

// Lp (eqs. 2.44/2.45) integrated here by Dormand-Prince at 1e-12 from the law
// and the path alone: container kinematics written out (eqs. 2.41-2.43).
TEST(PlannerProblem, LpModelMatchesAnIndependentIntegration)
{
    const PlanSpec spec = turning_arch(PlanModel::Lp);
    const PlanProblem p(spec, 0.02, 0.004, 120);
    const std::vector<double> x = wiggled(p, 1.8);
    const double T = x[0];
    const int steps = 1800;
    const PlanProblem::Dense d = p.simulate(x.data(), steps);
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&spec.container, 1, &par), 0);
    const double w = par.mode[0].omega, z = par.mode[0].zeta, g = spec.container.gravity, R = spec.container.radius;
    const double kmap = 4.0 * spec.container.fill_height * par.mode[0].mass / (par.liquid_mass * R);
    const std::vector<double> offs = container_offsets(spec.tray);
    for (int i = 0; i < spec.tray.n_containers; ++i) {
        auto acc = [&](double t, double &theta_dot) {
            const LawValue l = p.law(x.data(), t);
            const PathPoint q = spec.path.at(l.s);
            const double dth = spec.tray.theta_end - spec.tray.theta0;
            const double th = spec.tray.theta0 + l.s * dth, om = l.ds * dth, al = l.dds * dth;
            theta_dot = om;
            // d_i in the world frame; alpha x d + omega x (omega x d) with both along z.
            const double dx = std::cos(th) * offs[static_cast<size_t>(i)] - std::sin(th) * spec.tray.offset_y;
            const double dy = std::sin(th) * offs[static_cast<size_t>(i)] + std::cos(th) * spec.tray.offset_y;
            std::array<double, 3> a;
            for (size_t k = 0; k < 3; ++k) a[k] = q.d2[k] * l.ds * l.ds + q.d1[k] * l.dds;
            a[0] += -al * dy - om * om * dx;
            a[1] += al * dx - om * om * dy;
            return a;
        };
        std::function<slosh_test::State<4>(double, const slosh_test::State<4> &)> f =
            [&](double t, const slosh_test::State<4> &y) {
                double om;
                const auto a = acc(t, om);
                return slosh_test::State<4>{y[2], y[3], -w * w * y[0] - 2 * z * w * y[2] - a[0] - w * w / g * y[0] * a[2],
                                            -w * w * y[1] - 2 * z * w * y[3] - a[1] - w * w / g * y[1] * a[2]};
            };
        std::vector<double> outs;
        for (int k = 1; k <= steps; ++k) outs.push_back(T * k / steps);
        double worst = 0, peak = 0;
        int k = 0;
        slosh_test::dopri5<4>(f, 0.0, {0, 0, 0, 0}, outs, 1e-12, 1e-14, [&](double t, const slosh_test::State<4> &y) {
            double om;
            acc(t, om);
            const double eta = kmap * std::sqrt(y[0] * y[0] + y[1] * y[1]) + R * R * om * om / (4 * g);
            ++k;
            worst = std::fmax(worst, std::fabs(eta - d.eta[static_cast<size_t>(i)][static_cast<size_t>(k)]));
            peak = std::fmax(peak, eta);
        });
        EXPECT_GT(peak, 1e-3);
        // The planner smooths |q| at 0 by 1e-7 m (times the map's 1.81) and RK4 at 1 kHz adds
        // less than 1e-8 m: 2.5e-7 m in all.
        EXPECT_LT(worst, 2.5e-7) << "container " << i + 1;
    }
}

// The PMD planning model and the firmware estimator (slosh_mode, slosh_estimator)
// on the same container motion at 1 kHz: the estimator interpolates the
// excitation linearly between samples, the planner evaluates it exactly, so
// they agree to the O(dt^2) interpolation error, stated as 0.2 % of the peak.
TEST(PlannerProblem, PmdModelMatchesTheFirmwareEstimator)
{
    PlanSpec spec = turning_arch(PlanModel::Pmd);
    spec.pmd_modes = 3;
    const PlanProblem p(spec, 0.02, 0.004, 120);
    const std::vector<double> x = wiggled(p, 1.8);
    const int steps = static_cast<int>(std::round(x[0] * 1000));
    std::vector<double> xs = x;
    xs[0] = steps / 1000.0;  // on the estimator's 1 kHz grid
    const PlanProblem::Dense d = p.simulate(xs.data(), steps);
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&spec.container, 3, &par), 0);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rest = 0.0;
    for (int i = 0; i < spec.tray.n_containers; ++i) {
        const HeightTrace tr = estimate_motion(container_motion(p, xs.data(), i, 1000.0), par, s);
        double peak = 0, worst = 0;
        for (int k = 0; k <= steps; ++k) {
            peak = std::fmax(peak, tr.eta[static_cast<size_t>(k)]);
            worst = std::fmax(worst, std::fabs(tr.eta[static_cast<size_t>(k)] - d.eta[static_cast<size_t>(i)][static_cast<size_t>(k)]));
        }
        EXPECT_GT(peak, 1e-3);
        EXPECT_LT(worst, 2e-3 * peak) << "container " << i + 1;
    }
}

// Without active height, residual or jerk limits the program is
// min_T T + k int s'''^2 dtau / T^5 over rest-to-rest laws: the minimum-jerk
// quintic 10 tau^3 - 15 tau^4 + 6 tau^5 (int s'''^2 = 720), T* = (3600 k)^(1/6),
// cost 1.2 T*. The degree-5 law spline holds the quintic exactly.
TEST(PlannerSolve, UnconstrainedOptimumIsTheMinimumJerkQuintic)
{
    for (Algorithm a : {Algorithm::Slsqp, Algorithm::AuglagLbfgs}) {
        PlanSpec spec;
        spec.path = Path::line(0.01, {1, 0, 0});  // heights far below the limits
        spec.jerk_weight = 1e-3;
        spec.eta_max = 0.05;
        SolveOptions opt;
        opt.algorithm = a;
        opt.xtol_rel = 1e-10;
        const PlanResult r = solve(spec, spec.eta_max, 0.2 * spec.eta_max, opt);
        const double Ts = std::pow(3600.0 * spec.jerk_weight, 1.0 / 6.0);
        EXPECT_NEAR(r.t_end, Ts, 1e-5 * Ts) << algorithm_name(a);
        EXPECT_NEAR(r.cost, 1.2 * Ts, 1e-8) << algorithm_name(a);
        const PlanProblem p(spec, spec.eta_max, 0.2 * spec.eta_max, r.steps);
        for (double tau = 0.05; tau < 1; tau += 0.05) {
            const double q = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
            EXPECT_NEAR(p.law(r.x.data(), tau * r.t_end).s, q, 2e-5) << algorithm_name(a) << " tau " << tau;
        }
    }
}

// Every plan plan() returns is checked here again by the nonlinear verifier
// (PMD N = 3, 1 kHz, the firmware estimator) on every container.
TEST(PlannerSolve, ReturnedPlansHoldUnderTheNonlinearVerifier)
{
    for (PlanModel model : {PlanModel::Lp, PlanModel::Pmd}) {
        PlanSpec spec;
        spec.path = Path::line(0.4, {1, 1, 0});
        spec.model = model;
        spec.tray.n_containers = 3;
        spec.tray.theta_end = kPi / 2;
        spec.constrain = Constrain::All;
        spec.eta_max = 0.015;
        spec.jerk_weight = 1e-3;
        const PlanResult r = plan(spec);
        ASSERT_TRUE(r.verified);
        SCOPED_TRACE(plan_model_name(model));
        expect_every_container_holds(spec, r);
        const PlanProblem p(spec, r.eta_plan, r.residual_plan, r.steps);
        for (int i = 0; i < 3; ++i) {  // each motion ends at rest
            const Motion m = container_motion(p, r.x.data(), i, 1000.0);
            EXPECT_EQ(m.samples.back().vel[0], 0.0);
            EXPECT_EQ(m.samples.back().acc[0], 0.0);
        }
    }
}

// The thesis' semicircle benchmark (Lp, k = 1e-3, eta_lim 30 mm): the grid
// constrains the heights every ~8 ms only, so the returned law is re-simulated
// here at 4 kHz (4x the planner's own dense check, so peaks between its 1 ms
// samples count too). The 4 kHz RK4 solution is within 2.5e-7 m of the tight
// Dormand-Prince reference (LpModelMatchesAnIndependentIntegration), the
// tolerance granted.
TEST(PlannerSolve, DenseResimulationKeepsTheLimit)
{
    PlanSpec spec;
    spec.path = Path::arch(0.4, kPi / 2);
    spec.eta_max = 0.030;
    spec.jerk_weight = 1e-3;
    const PlanResult r = solve(spec, spec.eta_max, 0.2 * spec.eta_max, SolveOptions());
    ASSERT_TRUE(r.dense_ok);
    const PlanProblem p(spec, spec.eta_max, 0.2 * spec.eta_max, r.steps);
    const PlanProblem::Dense d = p.simulate(r.x.data(), static_cast<int>(std::ceil(r.t_end * 4000)));
    const double peak = *std::max_element(d.eta[0].begin(), d.eta[0].end());
    EXPECT_LE(peak, spec.eta_max + 2.5e-7);
    EXPECT_LE(d.residual[0], 0.2 * spec.eta_max + 2.5e-7);
    // The limit is active: the optimum sits on it, not far below.
    EXPECT_GT(peak, 0.999 * spec.eta_max);
    // And plan() returns the same guarantee for its planning limit.
    const PlanResult v = plan(spec);
    ASSERT_TRUE(v.verified);
    const PlanProblem q(spec, v.eta_plan, v.residual_plan, v.steps);
    const PlanProblem::Dense e = q.simulate(v.x.data(), static_cast<int>(std::ceil(v.t_end * 4000)));
    EXPECT_LE(*std::max_element(e.eta[0].begin(), e.eta[0].end()), v.eta_plan + 2.5e-7);
}

// The relaxation after the tightenings (SolveOptions::relax_rounds): on the
// tray row where the amplitude rule overshot (semicircle, 8 containers at
// i_c 150 mm, theta 0 -> 2 pi, eta_lim 15 mm, IC and EC, Lp, k = 1e-3: the
// tightened law verified at 3.818 s with residuals of 2.3 mm against 3 mm),
// the relaxed plan is verified, re-checked here by the firmware estimator on
// every container, and faster than the plan without relaxation.
TEST(PlannerSolve, RelaxationAfterTighteningIsFasterAndVerified)
{
    PlanSpec spec;
    spec.path = Path::arch(0.4, kPi / 2);
    spec.tray.n_containers = 8;
    spec.tray.spacing = 0.15;
    spec.tray.theta_end = 2 * kPi;
    spec.eta_max = 0.015;
    spec.jerk_weight = 1e-3;
    SolveOptions none;
    none.relax_rounds = 0;
    const PlanResult r0 = plan(spec, none);
    const PlanResult r = plan(spec);
    ASSERT_TRUE(r0.verified);
    ASSERT_TRUE(r.verified);
    EXPECT_EQ(r0.relaxations, 0);
    EXPECT_GT(r.relaxations, 0);
    EXPECT_LT(r.t_end, r0.t_end);
    expect_every_container_holds(spec, r);
}

// The piecewise polynomial basis (SplineBasisTable) against the Cox-de Boor
// derivatives of bspline_basis at the same points, for clamped uniform and
// non-uniform knots of degrees 3..7: values and the first three derivatives
// to 1e-9 of the derivative's scale (N^(k) ~ (n / degree)^k), on a grid and at
// every knot.
TEST(PlannerPath, BasisTableEqualsCoxDeBoor)
{
    for (int degree = 3; degree <= 7; ++degree)
        for (int uniform = 0; uniform < 2; ++uniform) {
            const int n = degree + 9;
            std::vector<double> knots = clamped_uniform_knots(n, degree);
            if (!uniform)  // interior knots moved off the uniform grid (still increasing)
                for (int i = degree + 1; i < n; ++i) knots[static_cast<size_t>(i)] += 0.3 / (n - degree) * std::sin(1.7 * i);
            const SplineBasisTable table(knots, degree, n);
            std::vector<std::vector<double>> ref;
            SplineBasisTable::Rows rows;
            std::vector<double> xs;
            for (int q = 0; q <= 400; ++q) xs.push_back(q / 400.0);
            xs.insert(xs.end(), knots.begin(), knots.end());  // exactly at every knot too
            for (const double x : xs) {
                const int span = bspline_span(knots, degree, n, x);
                bspline_basis(knots, degree, span, x, 3, ref);
                ASSERT_EQ(table.eval(x, rows), span) << x;
                double scale = 1.0;
                for (size_t k = 0; k < 4; ++k, scale *= static_cast<double>(n) / degree * 4.0)
                    for (int j = 0; j <= degree; ++j)
                        EXPECT_NEAR(rows[k][static_cast<size_t>(j)], ref[k][static_cast<size_t>(j)], 1e-9 * scale)
                            << "degree " << degree << " x " << x << " derivative " << k;
            }
        }
}
