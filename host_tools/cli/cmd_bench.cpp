// cmd_bench.cpp - `slosh bench`: estimator throughput on one core.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "paper_paths.hpp"
#include "estimate_run.hpp"
#include "slosh/slosh_ctrl.h"
#include <memory>

#include "motion_law.hpp"
#include "planner.hpp"
#include "planner_problem.hpp"
#include "planner_thesis_paths.hpp"
#include "planner_verify.hpp"
#include "planner_volumes.hpp"

namespace slosh {

const char *const kBenchHelp =
    "usage: slosh bench [--repeat K] [--seconds S]\n"
    "\n"
    "Times the estimator (double build, RK4 at 1 kHz) on the Se path padded with rest to\n"
    "S seconds (default 10), best of K runs (default 20), and prints mode-steps per second\n"
    "and the time for the whole motion for PMD and PEN with N = 1 and 3.\n"
    "Only the estimator loop is timed (excitations are precomputed).\n"
    "Then times the 1 kHz controller tick (translation FIR 3 axes + rotation FIR, tilt law,\n"
    "PMD N = 3 and PEN estimators) and its parts on the straight-line move with a 180 deg turn.\n"
    "\n"
    "--planner instead runs the offline planner's benchmarks (1)-(9) (README, Offline planner);\n"
    "--simd baseline|avx2|auto picks the instruction set of its gradient runs (auto: avx2 where\n"
    "the processor has it; the plans are the same bit for bit, only the solve times differ).\n";

namespace {

// ns per call of fn over `ticks` calls, best of `repeat` runs; `reset` runs untimed before each run.
template <class Reset, class Fn>
double best_ns(int repeat, long ticks, Reset reset, Fn fn)
{
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        reset();
        const auto t0 = std::chrono::steady_clock::now();
        for (long k = 0; k < ticks; ++k) fn(k);
        const auto t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best / static_cast<double>(ticks) * 1e9;
}

void bench_tick(int repeat)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
    slosh_ctrl_config_default(&cfg, &water);
    auto c = std::make_unique<slosh_ctrl>();
    const slosh_setpoint sp = {{0.5, 0, 0}, 3.14159265358979, {1.0, 3.0, 30.0, 0}, {6.0, 20.0, 300.0, 0}, 1};
    const long ticks = 2000;  // the move and some rest
    slosh_ctrl_output out;
    volatile double sink = 0;
    const double full = best_ns(
        repeat, ticks, [&] { slosh_ctrl_init(c.get(), &cfg); },
        [&](long k) {
            slosh_ctrl_step(c.get(), k == 0 ? &sp : nullptr, &out);
            sink = sink + out.eta_pmd;
        });
    // Parts, on the same move.
    const double fir = best_ns(
        repeat, ticks,
        [&] {
            slosh_ctrl_init(c.get(), &cfg);
            slosh_planner_set_target(&c->lin, sp.target, &sp.lin);
            slosh_planner_set_target(&c->rot, &sp.gamma, &sp.rot);
        },
        [&](long) {
            slosh_planner_step(&c->lin);
            slosh_planner_step(&c->rot);
        });
    slosh_tilt t;
    const double acc[3] = {1.2, 0.3, 0.1}, jerk[3] = {5, 1, 0}, snap[3] = {20, 3, 1};
    const double tilt = best_ns(
        repeat, ticks, [] {},
        [&](long k) {
            slosh_tilt_compute(1, acc, jerk, snap, 1e-3 * static_cast<double>(k), 1, 2, SLOSH_G0, 0.6, &t);
            sink = sink + t.rot[0];
        });
    slosh_excitation e;
    const double a3[3] = {1.2, 0.3, 0.1}, w[3] = {0.1, 0.2, 1.0}, dw[3] = {1, 2, 3};
    slosh_excitation_from_matrix(&e, a3, t.rot, w, dw, SLOSH_G0);
    const double pmd = best_ns(
        repeat, ticks, [&] { slosh_ctrl_init(c.get(), &cfg); },
        [&](long) { slosh_multirate_step(&c->pmd, &e); });
    const double pen = best_ns(
        repeat, ticks, [&] { slosh_ctrl_init(c.get(), &cfg); },
        [&](long) { slosh_multirate_step(&c->pen, &e); });
    std::printf("\ncontroller tick (%s build), best of %d runs of %ld ticks:\n", sizeof(slosh_real) == 8 ? "double" : "float",
                repeat, ticks);
    std::printf("  full tick                              %8.1f ns\n", full);
    std::printf("  FIR planners (3 axes + rotation)       %8.1f ns\n", fir);
    std::printf("  tilt law with rates                    %8.1f ns\n", tilt);
    std::printf("  PMD N=3 estimator (multirate tick)     %8.1f ns\n", pmd);
    std::printf("  PEN N=1 estimator (multirate tick)     %8.1f ns\n", pen);
    std::printf("  budget at 1 kHz: %.2f %% of one core\n", full / 1e6 * 100);
}


// The planner's benchmarks (README, "Offline planner"): figures printed, nothing asserted.
void bench_planner()
{
    using namespace planner;
    constexpr double kPi = 3.14159265358979323846;
    auto worst = [](const std::vector<Verified> &v) {
        double w = 0;
        for (const auto &x : v) w = std::max(w, x.peak);
        return w;
    };
    auto trapezoid = [&](const PlanProblem &p, double T) {
        const ModifiedTrapezoid law(T);
        return worst(verify(
            p,
            [&](double t) {
                const LawSample l = law.at(t);
                LawValue v;
                v.s = l.s;
                v.ds = l.ds;
                v.dds = l.dds;
                return v;
            },
            T, 1000.0));
    };
    PlanSpec arch;
    arch.path = Path::arch(0.4, kPi / 2);
    arch.eta_max = 0.030;
    arch.jerk_weight = 1e-3;
    // The thesis' tray problems ((3), (5), (7), (8)): n containers at i_c 150 mm on the
    // semicircle (another path set after), eta_lim 15 mm, the tray turning by `turn`.
    auto thesis_tray = [&](int n, double turn) {
        PlanSpec s = arch;
        s.eta_max = 0.015;
        s.tray.n_containers = n;
        s.tray.spacing = 0.15;
        s.tray.theta_end = turn;
        return s;
    };
    std::printf("gradient runs on the %s kernel (planner_simulation.hpp; (9) compares the two)\n",
                simd_kernel_name(simd_kernel()));
    std::printf("(1) thesis semicircle r = 0.4 m, gamma = 90 deg, R = 49 mm, h = 80 mm, eta_lim 30 mm, Lp, k = 1e-3\n");
    std::printf("    reference (CasADi/IPOPT, N = 150): t_end 1.4187 s, cost 1.6072\n");
    for (Algorithm a : {Algorithm::Slsqp, Algorithm::AuglagLbfgs}) {
        SolveOptions o;
        o.algorithm = a;
        const std::clock_t c0 = std::clock();
        const PlanResult r = solve(arch, arch.eta_max, 0.2 * arch.eta_max, o);
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        std::printf("    %-13s t_end %.4f s  cost %.4f  Lp peak at 1 kHz %.4f mm (grid limit %.4f mm, %d re-solve(s))"
                    "  solve %.3f s (CPU %.3f s)  %d evaluations (4 starts)\n",
                    algorithm_name(a), r.t_end, r.cost, r.dense_peak * 1e3, r.eta_grid * 1e3, r.dense_rounds,
                    r.solve_seconds, cpu, r.evaluations);
    }
    for (PlanModel m : {PlanModel::Lp, PlanModel::Pmd}) {
        PlanSpec s = arch;
        s.model = m;
        const std::clock_t c0 = std::clock();
        const PlanResult r = plan(s);
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        std::printf("    verified plan, %s model: t_end %.4f s, cost %.4f, planning model at 1 kHz %.4f mm, PMD N=3 peak "
                    "%.3f mm, %d tightening(s) to %.1f %%, %.3f s (CPU %.3f s)\n",
                    plan_model_name(m), r.t_end, r.cost, r.containers[0].planned_peak * 1e3,
                    r.containers[0].verified_peak * 1e3, r.tightenings, 100 * r.eta_plan / s.eta_max, r.solve_seconds,
                    cpu);
    }
    std::printf("(2) straight line 0.5 m, k = 1e-4 (reference t_end 1.1833 / 0.9540 / 0.8723 s)\n");
    const double ref[3] = {1.1833, 0.9540, 0.8723};
    int i = 0;
    for (double eta : {0.010, 0.020, 0.030}) {
        PlanSpec s;
        s.path = Path::line(0.5, {1, 0, 0});
        s.eta_max = eta;
        s.jerk_weight = 1e-4;
        const PlanResult r = solve(s, eta, 0.2 * eta, SolveOptions());
        const PlanResult l = plan(s);  // the verified Lp plan
        s.model = PlanModel::Pmd;
        const PlanResult v = plan(s);
        std::printf("    eta_lim %2.0f mm: Lp t_end %.4f s (ref %.4f), cost %.4f, 1 kHz peak %.4f mm, solve %.3f s; verified PMD "
                    "plan t_end %.4f s, 1 kHz %.4f mm, PMD N=3 %.4f mm, %.3f s; verified Lp plan t_end %.4f s "
                    "(planning peak %.2f mm, PMD N=3 %.3f mm, residual %.3f mm), %.3f s\n",
                    eta * 1e3, r.t_end, ref[i++], r.cost, r.dense_peak * 1e3, r.solve_seconds, v.t_end,
                    v.containers[0].planned_peak * 1e3, v.containers[0].verified_peak * 1e3, v.solve_seconds,
                    l.t_end, l.eta_plan * 1e3, l.containers[0].verified_peak * 1e3,
                    l.containers[0].verified_residual * 1e3, l.solve_seconds);
    }
    std::printf("(3) n_c containers, i_c = 150 mm, eta_lim 15 mm, IC and EC constrained, semicircle of (1), Lp, k = 1e-3\n");
    std::printf("    (the thesis' Path 1 is given only as a figure; its Tables 4.1/4.2, assigned path: 1A 2.28/2.45/2.63 s,\n");
    std::printf("    1B 2.87/3.33/3.71 s for 4/6/8 containers, 10-13 s of computation)\n");
    std::printf("(4) reduction of the worst verified peak (PMD N=3, all containers) against the modified trapezoid\n");
    std::printf("    of equal duration\n");
    for (double turn : {kPi, 2 * kPi})
        for (int n : {4, 6, 8}) {
            const PlanSpec s = thesis_tray(n, turn);
            const std::clock_t c0 = std::clock();
            const PlanResult r = plan(s);
            const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
            const PlanProblem p(s, r.eta_plan, r.residual_plan, r.steps);
            double opt = 0;
            for (const auto &c : r.containers) opt = std::max(opt, c.verified_peak);
            const double trap = trapezoid(p, r.t_end);
            std::printf("    theta 0..%s n_c %d: t_end %.3f s, solve %.3f s (CPU %.3f s, %d tightenings) %s; peak %.2f mm vs "
                        "trapezoid %.2f mm (-%.0f %%)\n",
                        turn < 4 ? "pi " : "2pi", n, r.t_end, r.solve_seconds, cpu, r.tightenings,
                        r.verified ? "verified" : "NOT verified", opt * 1e3, trap * 1e3, 100 * (1 - opt / trap));
        }
    std::printf("(5) way-volumes: the semicircle of (1) replaced by its ends and one sphere of rho = 50 mm at its apex\n");
    std::printf("    (s = 0.5), the path free (cubic B-spline, 5 control points, joint SLSQP of law and path);\n");
    std::printf("    eta_lim 15 mm, i_c 150 mm, IC and EC,\n");
    std::printf("    Lp, k = 1e-3 (thesis Tables 4.4/4.5, its Path 1: assigned 2.28/2.45/2.63 and 2.87/3.33/3.71 s,\n");
    std::printf("    volumes 2.15/2.33/2.49 and 2.51/2.93/3.32 s)\n");
    for (double turn : {kPi, 2 * kPi})
        for (int n : {4, 6, 8}) {
            const PlanSpec s = thesis_tray(n, turn);
            WayProblem w;
            w.start = {0, 0, 0};
            w.end = {0.8, 0, 0};
            WayVolume v;
            v.centre = {0.4, 0, 0.4};
            v.radius = 0.05;
            w.volumes.push_back(v);
            try {
                const std::clock_t c0 = std::clock();
                const WayResult r = plan_way_volumes(s, w);
                const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
                double opt = 0;
                for (const auto &c : r.plan.containers) opt = std::max(opt, c.verified_peak);
                // The model of the plan: Lp, or PMD where the verifier refused an Lp law (the
                // starting path's: searched in PMD from the start; or the joint one: a PMD stage
                // after the Lp stage).
                const char *model = r.plan.model == PlanModel::Lp
                                        ? "Lp"
                                        : (r.pmd_from_start ? "PMD (searched from the start)"
                                                            : (r.pmd_stage ? "PMD (after an Lp stage)" : "PMD"));
                std::printf("    theta 0..%s n_c %d: t_end %.3f s, cost %.4f (starting path %.4f), %s plan %s, peak %.2f mm; "
                            "apex point %.1f mm from the centre; %s path search %d evaluations %.2f s, total %.2f s (CPU %.2f s)\n",
                            turn < 4 ? "pi " : "2pi", n, r.plan.t_end, r.plan.cost, r.initial_cost, model,
                            r.plan.verified ? "verified" : "NOT verified", opt * 1e3, r.distance[0] * 1e3,
                            r.joint ? "joint" : "nested", r.outer_evaluations, r.outer_seconds,
                            r.outer_seconds + r.plan.solve_seconds, cpu);
            } catch (const std::exception &e) {
                std::printf("    theta 0..%s n_c %d: %s\n", turn < 4 ? "pi " : "2pi", n, e.what());
            }
        }
    auto wall_since = [](const std::chrono::steady_clock::time_point &t0) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    std::printf("(6) free rotation law theta(s) (cubic B-spline, 6 control points, 4 unknowns), from the linear plan;\n");
    std::printf("    semicircle of (1), 4 containers at i_c 120 mm, theta 0..pi, IC and EC, Lp, k = 1e-3 (thesis Table 3.1,\n");
    std::printf("    its Fig. 3.2 path, theta range not given: u = [s''', theta'''] 2.82 / 2.29 / 2.08 s against\n");
    std::printf("    theta linear in s 3.07 / 2.45 / 2.18 s at eta_lim 10 / 20 / 30 mm)\n");
    for (double eta : {0.010, 0.020, 0.030}) {
        PlanSpec s = arch;
        s.eta_max = eta;
        s.tray.n_containers = 4;
        s.tray.spacing = 0.12;
        s.tray.theta_end = kPi;
        s.tray.theta_law = ThetaLaw::Free;
        const auto w0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        const PlanResult r = plan(s);
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        double opt = 0;
        for (const auto &c : r.containers) opt = std::max(opt, c.verified_peak);
        std::printf("    eta_lim %2.0f mm: theta linear t_end %.4f s, cost %.4f; free t_end %.4f s (%+.1f %%), cost %.4f%s, %s, "
                    "peak %.2f mm; solve %.2f s wall, %.2f s CPU (both plans)\n",
                    eta * 1e3, r.linear_t_end, r.linear_cost, r.t_end, 100 * (r.t_end / r.linear_t_end - 1), r.cost,
                    r.theta_kept_linear ? " (linear kept)" : "", r.verified ? "verified" : "NOT verified", opt * 1e3,
                    wall_since(w0), cpu);
    }
    std::printf("(7) Trajectory 2: the thesis' Path 2 (Fig. 3.11, no coordinates given) reconstructed (README: up 0.3 m,\n");
    std::printf("    seven 0.2 m legs at right angles, down 0.3 m), theta 0..pi, i_c 150 mm, eta_lim 15 mm, IC and EC, Lp,\n");
    std::printf("    k = 1e-3 (thesis Table 4.3, assigned path, Lp optimum not re-verified: 4.73 / 4.87 / 5.01 s in\n");
    std::printf("    89.7 / 71.6 / 129.9 s for 4 / 6 / 8 containers; 6 left out here for time: README)\n");
    const double thesis2[2] = {4.73, 5.01};
    int k2 = 0;
    for (int n : {4, 8}) {
        PlanSpec s = thesis_tray(n, kPi);
        s.path = thesis_path2();
        const auto w0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        const PlanResult r = plan(s);
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        std::printf("    n_c %d: t_end %.3f s (first Lp solve %.3f s; thesis %.2f s), %s after %d tightening(s), solve %.2f s "
                    "wall, %.2f s CPU; verified peaks [mm]:",
                    n, r.t_end, r.round_t_end.empty() ? r.t_end : r.round_t_end[0], thesis2[k2++],
                    r.verified ? "verified" : "NOT verified", r.tightenings, wall_since(w0), cpu);
        for (const auto &c : r.containers) std::printf(" %.2f", c.verified_peak * 1e3);
        std::printf("\n");
    }
    std::printf("(8) Trajectory Points 2 and Volumes 2: from Path 2's start to its end through its eight corners as\n");
    std::printf("    waypoints (radius 0) or spheres of radius 50 mm (thesis_path2_volumes()), the path free (cubic\n");
    std::printf("    B-spline, 12 control points, joint SLSQP of law and path), the tray of (7) (thesis Table 4.6:\n");
    std::printf("    assigned points 4.95 s in 20.2 / 18.5 / 15.3 s, assigned volumes 4.14 s in 26.6 / 15.7 / 18.0 s\n");
    std::printf("    for 4 / 6 / 8 containers; its waypoints are reached at assigned times, here the times are free)\n");
    for (const double radius : {0.0, 0.05})
        for (int n : {4, 6, 8}) {
            const PlanSpec s = thesis_tray(n, kPi);
            const char *kind = radius > 0 ? "volumes" : "points ";
            try {
                const auto w0 = std::chrono::steady_clock::now();
                const std::clock_t c0 = std::clock();
                const WayResult r = plan_way_volumes(s, thesis_path2_volumes(radius));
                const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
                double peak = 0;
                for (const auto &c : r.plan.containers) peak = std::max(peak, c.verified_peak);
                std::printf("    %s n_c %d: t_end %.3f s (%s model), %s, worst verified peak %.2f mm; path search %d "
                            "evaluations, plan %d; solve %.2f s wall, %.2f s CPU\n",
                            kind, n, r.plan.t_end, plan_model_name(r.plan.model),
                            r.plan.verified ? "verified" : "NOT verified", peak * 1e3, r.outer_evaluations,
                            r.plan.evaluations, wall_since(w0), cpu);
            } catch (const std::exception &e) {
                std::printf("    %s n_c %d: %s\n", kind, n, e.what());
            }
        }
    std::printf("(9) the gradient runs' kernels on (8)'s points with 4 containers (the plans compared bit for bit:\n");
    std::printf("    the law's and the path's unknowns, t_end, the evaluations)\n");
    if (!simd_kernel_available(SimdKernel::Avx2)) {
        std::printf("    no AVX2 on this processor or build: the baseline kernel only\n");
        return;
    }
    const SimdKernel in_use = simd_kernel();
    double wall[2] = {0, 0};
    WayResult result[2];
    const SimdKernel kernels[2] = {SimdKernel::Baseline, SimdKernel::Avx2};
    for (int k = 0; k < 2; ++k) {
        set_simd_kernel(kernels[k]);
        const auto w0 = std::chrono::steady_clock::now();
        result[k] = plan_way_volumes(thesis_tray(4, kPi), thesis_path2_volumes(0.0));
        wall[k] = wall_since(w0);
    }
    set_simd_kernel(in_use);
    const WayResult &b = result[0], &a = result[1];
    const int evaluations[2] = {b.outer_evaluations + b.plan.evaluations, a.outer_evaluations + a.plan.evaluations};
    auto same_bits = [](const auto &u, const auto &v) {  // vectors of doubles or of Vec3
        return u.size() == v.size() && (u.empty() || std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0);
    };
    const bool equal = same_bits(b.plan.x, a.plan.x) && same_bits(b.control, a.control) && evaluations[0] == evaluations[1];
    std::printf("    baseline %.2f s, avx2 %.2f s (%.2fx); t_end %.17g / %.17g s, %d / %d evaluations: %s\n", wall[0],
                wall[1], wall[0] / wall[1], b.plan.t_end, a.plan.t_end, evaluations[0], evaluations[1],
                equal ? "the same plan" : "DIFFERENT plans");
}

}  // namespace

int cmd_bench(const std::vector<std::string> &argv)
{
    CommandLine cl(kBenchHelp);
    int repeat = 20;
    double seconds = 10.0;
    cl.integer("repeat", repeat, 1, 100000, "K");
    cl.number("seconds", seconds, "S", true);
    bool planner_bench = false;
    cl.flag("planner", planner_bench);
    std::string simd = "auto";
    cl.text("simd", simd, "KERNEL");
    cl.parse(argv);
    if (simd != "auto" && !planner_bench) throw UsageError("--simd applies to --planner only");
    if (simd != "auto") {
        if (simd != "baseline" && simd != "avx2") throw UsageError("--simd: baseline, avx2 or auto, not '" + simd + "'");
        const planner::SimdKernel k = simd == "avx2" ? planner::SimdKernel::Avx2 : planner::SimdKernel::Baseline;
        if (!planner::simd_kernel_available(k)) throw UsageError("--simd avx2: this processor or build has no AVX2");
        planner::set_simd_kernel(k);
    }
    if (planner_bench) {
        bench_planner();
        return 0;
    }
    const double rate = 1000.0;
    const PaperPathMotion path(PaperPath::Se, 5.0);
    const long n = checked_sample_count(seconds, rate, "--seconds");
    std::vector<slosh_excitation> exc(static_cast<size_t>(n + 1));
    for (long k = 0; k <= n; ++k) motion_excitation(path.kind(), path.at(static_cast<double>(k) / rate), SLOSH_G0, &exc[static_cast<size_t>(k)]);

    struct Case {
        const char *name;
        slosh_model_kind model;
        slosh_height_formula formula;
        int modes;
    };
    const Case cases[] = {{"PMD", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 1},
                          {"PMD", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 3},
                          {"PEN", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 1},
                          {"PEN", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 3}};
    std::printf("estimator throughput, %s build, %.0f s motion at %.0f Hz, best of %d\n",
                sizeof(slosh_real) == 8 ? "double" : "float", seconds, rate, repeat);
    std::printf("%-5s %2s %14s %16s %14s\n", "model", "N", "motion [ms]", "mode-steps/s", "ns/mode-step");
    volatile double sink = 0;
    for (const Case &c : cases) {
        slosh_container ct;
        slosh_container_water(&ct, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
        slosh_params p;
        slosh_params_compute(&ct, c.modes, &p);
        const slosh_estimator_config cfg{c.model, c.formula, 0.0, 1};
        double best = 1e300;
        for (int r = 0; r < repeat; ++r) {
            slosh_estimator est;
            slosh_estimator_init(&est, &p, &cfg, 1.0 / rate, &exc[0]);
            const auto t0 = std::chrono::steady_clock::now();
            double acc = 0;
            for (long k = 1; k <= n; ++k) {
                slosh_estimator_step(&est, &exc[static_cast<size_t>(k)]);
                double eta;
                slosh_estimator_height(&est, &eta, nullptr);
                acc += eta;
            }
            const auto t1 = std::chrono::steady_clock::now();
            sink = sink + acc;
            best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
        }
        const double mode_steps = static_cast<double>(n) * c.modes;
        std::printf("%-5s %2d %14.3f %16.3e %14.1f\n", c.name, c.modes, best * 1e3, mode_steps / best,
                    best / mode_steps * 1e9);
    }
    bench_tick(repeat);
    return 0;
}

}  // namespace slosh
