// planner.cpp - NLopt solves, multi-start and verification (see header).
#include "planner.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <stdexcept>

#include "motion_law.hpp"
#include "planner_verify.hpp"

namespace slosh {
namespace planner {

int grid_steps_for(double t, double step) { return std::clamp(static_cast<int>(std::ceil(t / step)), 60, 2000); }

double grid_sampling_margin(const PlanSpec &spec, double step)
{
    slosh_params p;
    if (slosh_params_compute(&spec.container, 1, &p) < 0) throw std::invalid_argument("container outside the model's ranges");
    return 1.0 - std::cos(0.5 * p.mode[0].omega * step);
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinDuration = 0.02, kMaxDuration = 60.0;
constexpr double kFeasibleTol = 1e-4;  // scaled constraint: 0.01 % of a limit

// Initial laws s(tau), rest to rest (the thesis' s_input candidates, section 3.3.1).
double shape_quintic(double t) { return t * t * t * (10.0 + t * (-15.0 + 6.0 * t)); }
double shape_poly7(double t) { return t * t * t * t * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t))); }
double shape_trapezoid(double t) { return ModifiedTrapezoid(1.0).at(t).s; }
double shape_cycloid(double t) { return t - std::sin(2.0 * kPi * t) / (2.0 * kPi); }

struct Shape {
    const char *name;
    double (*fn)(double);
};
const Shape kShapes[] = {{"poly5", shape_quintic},
                         {"poly7", shape_poly7},
                         {"modified-trapezoid", shape_trapezoid},
                         {"cycloidal", shape_cycloid}};

// Shortest duration at which `shape` meets every planning constraint (to 0.5 %).
double feasible_duration(const PlanSpec &spec, double eta_plan, double res_plan, double (*shape)(double),
                         double step)
{
    auto ok = [&](double T) {
        const PlanProblem p(spec, eta_plan, res_plan, grid_steps_for(T, step));
        const std::vector<double> x = p.fit(shape, T);
        return p.max_constraint(x.data()) <= 0.0;
    };
    double hi = 0.25;
    while (!ok(hi)) {
        hi *= 2.0;
        if (hi > kMaxDuration)
            throw PlanInfeasible("no motion law of up to " + std::to_string(static_cast<int>(kMaxDuration)) +
                                 " s keeps the limits on this path (eta, residual or jerk limit too tight)");
    }
    double lo = hi / 2.0;
    if (hi == 0.25) lo = kMinDuration;
    while (hi - lo > 0.005 * hi) {
        const double mid = 0.5 * (lo + hi);
        (ok(mid) ? hi : lo) = mid;
    }
    return hi;
}

struct Counted {
    const PlanProblem *p;
    int evals = 0;
};

double objective(unsigned, const double *x, double *grad, void *data)
{
    Counted *c = static_cast<Counted *>(data);
    ++c->evals;
    return c->p->cost(x, grad);
}

void mconstraint(unsigned, double *result, unsigned, const double *x, double *grad, void *data)
{
    static_cast<Counted *>(data)->p->constraints(x, result, grad);
}

}  // namespace

const char *solver_result_name(int nlopt_result)
{
    switch (static_cast<nlopt::result>(nlopt_result)) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval";
    case nlopt::FTOL_REACHED: return "ftol";
    case nlopt::XTOL_REACHED: return "xtol";
    case nlopt::MAXEVAL_REACHED: return "maxeval";
    case nlopt::MAXTIME_REACHED: return "maxtime";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff-limited";
    case nlopt::FORCED_STOP: return "forced-stop";
    default: return "failure";
    }
}

namespace {

const char *result_name(nlopt::result r) { return solver_result_name(static_cast<int>(r)); }

// One local solve from x (in: the start, out: the end; if the end is infeasible, the start
// again unless restore_start is false).
StartReport run_from(const PlanProblem &p, const char *name, const SolveOptions &opt, std::vector<double> &x,
                     bool restore_start = true)
{
    StartReport r;
    r.shape = name;
    r.t_start = x[0];
    const unsigned n = static_cast<unsigned>(p.n_params());
    const std::vector<double> x0 = x;
    std::vector<double> lb(n, 0.0), ub(n, 1.0);
    lb[0] = kMinDuration;
    ub[0] = opt.t_end_max > 0 ? std::min(kMaxDuration, opt.t_end_max) : kMaxDuration;
    x[0] = std::min(x[0], ub[0]);
    // A free rotation law's control points: within pi of the turn's range.
    const TraySpec &tray = p.spec().tray;
    for (int j = 0; j < p.n_theta_params(); ++j) {
        lb[static_cast<size_t>(p.theta_index() + j)] = std::min(tray.theta0, tray.theta_end) - kPi;
        ub[static_cast<size_t>(p.theta_index() + j)] = std::max(tray.theta0, tray.theta_end) + kPi;
    }
    Counted data{&p};
    std::unique_ptr<nlopt::opt> o;
    if (opt.algorithm == Algorithm::AuglagLbfgs) {
        o = std::make_unique<nlopt::opt>(nlopt::AUGLAG, n);
        nlopt::opt local(nlopt::LD_LBFGS, n);
        local.set_xtol_rel(opt.xtol_rel);
        local.set_ftol_rel(1e-12);
        local.set_maxeval(opt.max_evals);
        o->set_local_optimizer(local);
    } else {
        o = std::make_unique<nlopt::opt>(opt.algorithm == Algorithm::Slsqp ? nlopt::LD_SLSQP : nlopt::LD_MMA, n);
    }
    o->set_lower_bounds(lb);
    o->set_upper_bounds(ub);
    o->set_min_objective(objective, &data);
    o->add_inequality_mconstraint(mconstraint, &data,
                                  std::vector<double>(static_cast<size_t>(p.n_constraints()), 1e-7));
    o->set_xtol_rel(opt.xtol_rel);
    o->set_maxeval(opt.max_evals);
    const auto t0 = std::chrono::steady_clock::now();
    double f = 0;
    nlopt::result res = nlopt::FAILURE;
    try {
        res = o->optimize(x, f);
        r.status = result_name(res);
    } catch (const nlopt::roundoff_limited &) {
        r.status = "roundoff-limited";
    } catch (const std::exception &e) {
        r.status = std::string("failure: ") + e.what();
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.evaluations = data.evals;
    r.max_violation = p.max_constraint(x.data());
    r.feasible = std::isfinite(r.max_violation) && r.max_violation <= kFeasibleTol;
    if (!r.feasible && restore_start) {  // fall back to the feasible start
        x = x0;
        r.max_violation = p.max_constraint(x.data());
        r.feasible = r.max_violation <= kFeasibleTol;
        r.status += " (infeasible end; start kept)";
    }
    r.t_end = x[0];
    r.cost = p.cost(x.data(), nullptr);
    return r;
}

// SLSQP started on the feasibility boundary (an initial law at its shortest
// feasible duration, a stretched law) often stops after a few tiny steps
// ("xtol") far from the optimum: restarted from its end (a fresh quasi-Newton
// model) while that lowers the cost by more than 0.1 %, up to opt.restarts times.
StartReport run_restarting(const PlanProblem &p, const char *name, const SolveOptions &opt, std::vector<double> &x,
                           int restarts)
{
    StartReport r = run_from(p, name, opt, x);
    for (int k = 0; k < restarts && r.feasible; ++k) {
        std::vector<double> y = x;
        const StartReport q = run_from(p, name, opt, y);
        const bool better = q.feasible && q.cost < r.cost * (1.0 - 1e-3);
        const int evals = r.evaluations + q.evaluations;
        const double seconds = r.seconds + q.seconds;
        if (q.feasible && q.cost < r.cost) {
            const double t_start = r.t_start;
            r = q;
            r.t_start = t_start;
            x = y;
        }
        r.evaluations = evals;
        r.seconds = seconds;
        if (!better) break;
    }
    return r;
}

StartReport run_start(const PlanProblem &p, const Shape &shape, double t_start, const SolveOptions &opt,
                      std::vector<double> &x, int restarts)
{
    x = p.fit(shape.fn, t_start);
    return run_restarting(p, shape.name, opt, x, restarts);
}

}  // namespace

const char *algorithm_name(Algorithm a)
{
    return a == Algorithm::AuglagLbfgs ? "auglag-lbfgs" : (a == Algorithm::Slsqp ? "slsqp" : "mma");
}

namespace {

// A law of an earlier solve made feasible at the current limits: the same
// control points, the duration stretched (heights fall about as 1/stretch^2)
// until every constraint holds; false if no stretch up to 2x does.
bool stretch_feasible(const PlanProblem &p, std::vector<double> &x)
{
    const double t0 = x[0];
    for (double f = 1.0; f <= 2.0; f = 1.0 + 2.0 * std::max(f - 1.0, 5e-4)) {
        x[0] = std::min(kMaxDuration, t0 * f);
        if (p.max_constraint(x.data()) <= 0.0) return true;
    }
    // The residual after the stop oscillates with the duration: feasible windows
    // the doubling steps above miss, in steps of 0.5 %.
    for (double f = 1.005; f <= 2.0; f += 0.005) {
        x[0] = std::min(kMaxDuration, t0 * f);
        if (p.max_constraint(x.data()) <= 0.0) return true;
    }
    x[0] = t0;
    return false;
}

// One solve with the heights constrained at the grid samples to eta_plan (and
// the residual to residual_plan). With `warm` (a law of an earlier solve, on
// `steps` grid steps), that law is the start: SLSQP from it as it is (slightly
// infeasible after a tightening; SLSQP restores feasibility on its way),
// restarted from its end while that is nearly feasible. Only if that ends
// infeasible are the law stretched to feasibility and all initial laws
// started (each from its shortest feasible duration), the best end winning;
// without `warm`, all initial laws.
PlanResult solve_grid(const PlanSpec &spec, double eta_plan, double residual_plan, const SolveOptions &opt,
                      const std::vector<double> *warm = nullptr, int steps = 0, const double *warm_lim = nullptr)
{
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult best;
    best.cost = 1e300;
    std::shared_ptr<const PlanProblem> best_p;
    auto keep = [&](const StartReport &r, const std::vector<double> &x, const std::shared_ptr<const PlanProblem> &p) {
        best.evaluations += r.evaluations;
        if (opt.verbose)
            std::fprintf(stderr, "  start %s on %d steps: t_end %.4f -> %.4f s, cost %.4f, %s, %s (largest scaled violation %.3g), %d evaluations, %.3f s\n",
                         r.shape.c_str(), p->steps(), r.t_start, r.t_end, r.cost, r.status.c_str(),
                         r.feasible ? "feasible" : "infeasible", r.max_violation, r.evaluations, r.seconds);
        if (r.feasible && r.cost < best.cost) {
            best.cost = r.cost;
            best.x = x;
            best_p = p;
        }
        best.starts.push_back(r);
    };
    auto finish = [&]() {
        if (best.x.empty()) throw PlanInfeasible("no start led to a feasible law (limits too tight for the solver)");
        best.control = best_p->control_points(best.x.data());
        best.theta_control = best_p->theta_control(best.x.data());
        best.t_end = best.x[0];
        best.steps = best_p->steps();
        best.eta_plan = eta_plan;
        best.residual_plan = residual_plan;
        best.max_constraint = best_p->max_constraint(best.x.data());
        best.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return best;
    };
    auto large = [&](int n) { return opt.regrid_min_steps >= 0 && n > opt.regrid_min_steps; };
    if (warm && steps > 0) {
        const auto pw = std::make_shared<const PlanProblem>(spec, eta_plan, residual_plan, steps);
        if (static_cast<int>(warm->size()) == pw->n_params()) {
            std::vector<double> x = *warm;
            for (int k = 0; k < 3 && best.x.empty(); ++k) {
                const StartReport r = run_from(*pw, k == 0 ? "previous solve" : "previous solve, restarted", opt, x, false);
                keep(r, x, pw);
                if (!(r.max_violation < opt.warm_restart_violation)) break;
            }
            if (!best.x.empty()) return finish();
            // A warm law that SLSQP leaves nearly feasible (a dense round's small tightening
            // on Path 2's volumes: 5e-4 over, "xtol" from every restart): again from the law
            // 0.2, 0.5 and 1 % longer, fresh starts off the point where it stalls (the
            // stretch to feasibility below can land 15 % longer: the residual oscillates
            // with the duration).
            for (const double f : {1.002, 1.005, 1.01}) {
                if (!(best.starts.back().max_violation < opt.warm_restart_violation)) break;
                x = *warm;
                x[0] = std::min(kMaxDuration, x[0] * f);
                char name[48];
                std::snprintf(name, sizeof name, "previous solve, %.1f %% longer", 100.0 * (f - 1.0));
                const StartReport r = run_from(*pw, name, opt, x, false);
                keep(r, x, pw);
                if (!best.x.empty()) return finish();
            }
            // A long motion whose warm law no longer solves at the new limits (a large
            // tightening): continuation, first at the limits halfway between the warm
            // law's own (warm_lim: its grid limits) and the new ones, then at the new
            // ones from there; cheaper than all initial laws again.
            if (warm_lim && large(steps) && opt.continuation &&
                (std::fabs(warm_lim[0] - eta_plan) > 1e-3 * eta_plan ||
                 std::fabs(warm_lim[1] - residual_plan) > 1e-3 * residual_plan)) {
                const PlanProblem pm(spec, 0.5 * (warm_lim[0] + eta_plan), 0.5 * (warm_lim[1] + residual_plan), steps);
                x = *warm;
                const StartReport a = run_from(pm, "previous solve, halfway", opt, x, false);
                if (a.feasible) {
                    StartReport b = run_from(*pw, "previous solve, from halfway", opt, x, false);
                    b.evaluations += a.evaluations;
                    b.seconds += a.seconds;
                    keep(b, x, pw);
                    if (!best.x.empty()) return finish();
                } else {
                    best.evaluations += a.evaluations;
                }
            }
            x = *warm;
            if (stretch_feasible(*pw, x)) {
                // Long motions: SLSQP started on the feasibility boundary often stalls there;
                // if it does, from a little inside (a longer duration that is still feasible;
                // up to three tries within 15 %). A law that moves from there is the warm
                // law's local optimum at the new limits, and the initial laws are not
                // started again (on Path 2 they took 3.4 s of 5.9). Short motions: one try,
                // beside the initial laws, as before.
                const std::vector<double> xs = x;
                const bool trusted = large(steps) || opt.warm_trusted;
                const int max_tries = trusted ? 3 : 1;
                int tries = 0;
                for (int k = 0; k <= 15 && tries < max_tries; ++k) {
                    x = xs;
                    x[0] = std::min(kMaxDuration, xs[0] * (1.0 + 0.01 * k));
                    if (!(pw->max_constraint(x.data()) <= 0.0)) continue;
                    ++tries;
                    const double t_from = x[0];
                    const StartReport r = run_restarting(*pw, "previous solve, stretched", opt, x, large(steps) ? opt.restarts : 0);
                    keep(r, x, pw);
                    if (trusted && r.feasible && r.t_end < 0.98 * t_from) return finish();
                }
            }
        }
    }
    const size_t n_shapes = opt.multi_start ? sizeof kShapes / sizeof kShapes[0] : 1;
    std::vector<double> t_feas(n_shapes);
    for (size_t i = 0; i < n_shapes; ++i)
        t_feas[i] = feasible_duration(spec, eta_plan, residual_plan, kShapes[i].fn, opt.step_seconds);
    const double t_min = *std::min_element(t_feas.begin(), t_feas.end());
    // Coarse starts, restarts and the regridding for long motions only (a grid of more
    // than opt.regrid_min_steps steps at the starts' duration); shorter ones as before.
    const bool big = large(grid_steps_for(t_min, opt.step_seconds));
    const int restarts = big ? opt.restarts : 0;
    const double start_step =
        big && opt.start_step_factor > 1.0 ? opt.start_step_factor * opt.step_seconds : opt.step_seconds;
    // After a warm law failed on a long motion (a tightening), the optimum is near its
    // duration, not near the initial laws' shortest feasible one (about 15 s for a 5.4 s law
    // on Path 2): the starts' grid is sized from it (their durations unchanged; the
    // regridding below follows).
    const double t_grid = big && warm && steps > 0 && !warm->empty() ? std::min(t_min, 1.1 * (*warm)[0]) : t_min;
    const auto p = std::make_shared<const PlanProblem>(spec, eta_plan, residual_plan, grid_steps_for(t_grid, start_step));
    for (size_t i = 0; i < n_shapes; ++i) {
        std::vector<double> x;
        // The start just above the shortest feasible duration on this grid.
        // or at the shape's own unconstrained optimum (5 k int s_tautautau^2)^(1/6) if that is longer.
        const std::vector<double> xf = p->fit(kShapes[i].fn, 1.0);
        const double t_free = std::pow(5.0 * spec.jerk_weight * p->jerk_integral(xf.data()), 1.0 / 6.0);
        const double best_before = best.cost;
        const StartReport r = run_start(*p, kShapes[i], std::max(t_feas[i] * 1.01, t_free), opt, x, restarts);
        keep(r, x, p);
        // Long motions: two initial laws that end at the same cost (within 0.1 %) have found
        // the optimum the others would (on Path 2 they agree to 1e-4 or stall far above it,
        // at 0.2-0.8 s a start): the rest are not started.
        if (big && opt.agreeing_starts_stop && r.feasible && best_before < 1e300 &&
            std::fabs(r.cost - best_before) <= 1e-3 * best_before)
            break;
    }
    // Stuck inside the limits (no constraint active, so a shorter law is feasible nearby):
    // through the residual's infeasible windows with its limit relaxed, then back to it.
    if (big && !best.x.empty() && opt.residual_relax > 1.0 && best_p->max_constraint(best.x.data()) < -1e-3) {
        const PlanProblem relaxed(spec, eta_plan, residual_plan * opt.residual_relax, best_p->steps());
        std::vector<double> x = best.x;
        const StartReport rr = run_restarting(relaxed, "residual relaxed", opt, x, restarts);
        best.evaluations += rr.evaluations;  // not a candidate: its residual may exceed the limit
        if (opt.verbose)
            std::fprintf(stderr, "  best start inside every limit: residual limit x%.1f, t_end %.4f -> %.4f s, %s, %d evaluations, %.3f s\n",
                         opt.residual_relax, rr.t_start, rr.t_end, rr.status.c_str(), rr.evaluations, rr.seconds);
        std::vector<double> y = x;
        StartReport r = run_from(*best_p, "residual restored", opt, y, false);
        if (!r.feasible) {
            y = x;
            if (stretch_feasible(*best_p, y)) {
                const int before = r.evaluations;
                r = run_restarting(*best_p, "residual restored, stretched", opt, y, restarts);
                r.evaluations += before;
            }
        }
        keep(r, y, best_p);
    }
    if (best.x.empty() || !big || !(opt.regrid_ratio > 0)) return finish();
    // The grid was sized from the initial laws' shortest feasible duration, which
    // may be far above the optimum's (a 9.4 s start for a 5.3 s law on Path 2):
    // steps much shorter than step_seconds (or longer, after coarse starts) at the
    // solution. The best law is then solved again on the grid sized from its own
    // t_end, from that law (the same local optimum, moved by the change of grid).
    const int target = grid_steps_for(best.x[0], opt.step_seconds);
    if (target >= opt.regrid_ratio * best_p->steps() && target <= best_p->steps()) return finish();
    const auto pr = std::make_shared<const PlanProblem>(spec, eta_plan, residual_plan, target);
    std::vector<double> x = best.x;
    PlanResult coarse = best;
    const std::shared_ptr<const PlanProblem> coarse_p = best_p;
    best.cost = 1e300;
    best.x.clear();
    StartReport r = run_from(*pr, "regridded", opt, x, false);
    if (!r.feasible) {
        x = coarse.x;
        if (stretch_feasible(*pr, x)) r = run_restarting(*pr, "regridded, stretched", opt, x, restarts);
    }
    keep(r, x, pr);
    if (best.x.empty()) {  // keep the law of the starting grid
        best.x = coarse.x;
        best.cost = coarse.cost;
        best_p = coarse_p;
    }
    return finish();
}

// skip_dense, if given, is asked after each solve whether the dense rounds can
// be left out (plan(): the nonlinear verification fails anyway, so the law is
// solved again with tightened limits regardless of the dense excess).
PlanResult solve_from(const PlanSpec &spec, double eta_plan, double residual_plan, const SolveOptions &opt,
                      const std::vector<double> *warm, int warm_steps,
                      const std::function<bool(const PlanResult &)> &skip_dense = nullptr,
                      const double *warm_lim = nullptr)
{
    // The grid constrains the heights at its samples only (about 8 ms apart) and
    // integrates with that step: the planning model re-simulated at the dense
    // rate may peak a little higher between them. Each round measures that
    // excess and solves again with the grid limits scaled by it (heights scale
    // about linearly with the grid limit near the optimum), until the dense
    // re-simulation keeps eta_plan and residual_plan.
    double eta_grid = eta_plan * (1.0 - opt.grid_margin), res_grid = residual_plan * (1.0 - opt.grid_margin), seconds = 0;
    int evals = 0;
    const std::vector<int> which = constrained_containers(spec);
    PlanResult prev;
    for (int round = 0;; ++round) {
        PlanResult r;
        // After a dense round the previous law is the start (the same local optimum,
        // moved by the small tightening, on the same grid).
        const double prev_lim[2] = {prev.eta_grid, prev.residual_grid};
        r = round == 0 ? solve_grid(spec, eta_grid, res_grid, opt, warm, warm_steps, warm_lim)
                       : solve_grid(spec, eta_grid, res_grid, opt, &prev.x, prev.steps, prev_lim);
        seconds += r.solve_seconds;
        evals += r.evaluations;
        const PlanProblem p(spec, eta_grid, res_grid, r.steps);
        const PlanProblem::Dense d = p.simulate(r.x.data(), static_cast<int>(std::ceil(r.t_end * opt.verify_rate)));
        double peak = 0, res = 0;
        for (int i : which) {
            const auto &e = d.eta[static_cast<size_t>(i)];
            peak = std::max(peak, *std::max_element(e.begin(), e.end()));
            res = std::max(res, d.residual[static_cast<size_t>(i)]);
        }
        r.eta_plan = eta_plan;
        r.residual_plan = residual_plan;
        r.eta_grid = eta_grid;
        r.residual_grid = res_grid;
        r.dense_peak = peak;
        r.dense_residual = res;
        r.dense_rounds = round;
        r.dense_ok = peak <= eta_plan && res <= residual_plan;
        if (opt.verbose)
            std::fprintf(stderr, "  dense check %d at grid limits %.4f / %.4f mm: peak %.4f, residual %.4f mm (%s)\n", round,
                         eta_grid * 1e3, res_grid * 1e3, peak * 1e3, res * 1e3, r.dense_ok ? "kept" : "over");
        if (r.dense_ok || round >= opt.max_dense_rounds || (skip_dense && skip_dense(r))) {
            r.solve_seconds = seconds;
            r.evaluations = evals;
            return r;
        }
        // The excess measured, and 0.02 % of the limit to spare.
        prev = r;
        if (peak > eta_plan) eta_grid *= (eta_plan / peak) * (1.0 - 2e-4);
        if (res > residual_plan) res_grid *= (residual_plan / res) * (1.0 - 2e-4);
    }
}

}  // namespace

PlanResult solve(const PlanSpec &spec, double eta_plan, double residual_plan, const SolveOptions &opt)
{
    const bool w = !opt.warm_start.empty() && opt.warm_steps > 0;
    return solve_from(spec, eta_plan, residual_plan, opt, w ? &opt.warm_start : nullptr, opt.warm_steps);
}

namespace {

// plan() for a given rotation law, the first solve at the planning limits
// eta_start, res_start (0: the user's).
PlanResult plan_rounds(const PlanSpec &spec, const SolveOptions &opt, double eta_start, double res_start)
{
    const double eta_lim = spec.eta_max, res_lim = spec.residual_fraction * spec.eta_max;
    double eta_plan = eta_start > 0 ? eta_start : eta_lim, res_plan = res_start > 0 ? res_start : res_lim,
           seconds = 0;
    int evals = 0;
    std::vector<double> factors, round_t, round_peak;
    PlanSpec work = spec;
    std::vector<double> warm = opt.warm_start;
    int warm_steps = warm.empty() ? 0 : opt.warm_steps;
    double warm_lim[2] = {0, 0};  // the grid limits the warm law was solved at (0: unknown)
    // Relaxation after a tightening verified: the limits of the last refused
    // round (hi, same planning model) and of the fastest verified one (lo, best).
    bool have_hi = false, relaxing = false;
    double hi_eta = 0, hi_res = 0, lo_eta = 0, lo_res = 0;
    double hi_t = 0;  // t_end of the last refused round (higher limits: about a bound on the bisection)
    int relax_left = 0, relaxations = 0;
    bool last_res_only = false;  // the last tightening lowered the residual limit only
    double last_res = 0;         // the worst verified residual / limit of the last round
    double last_res_step = 0;    // ... and the fraction by which that tightening lowered it
    int capped = 0;              // tightenings max_tightening_step bounded (each allows one more)
    PlanResult best;
    for (int round = 0;; ++round) {
        // After a tightening the last law is the start (solve_grid): the tightening is
        // small, and the local optimum it moves is kept, where all starts again would
        // often land in a slower one. All starts only if that fails.
        // The dense rounds are left out for a law the nonlinear verifier refuses by more
        // than the dense excess (which the dense rounds take off) explains, with 0.5 % to spare.
        auto fails_verification = [&](const PlanResult &g) {
            const PlanProblem pg(work, g.eta_grid, g.residual_grid, g.steps);
            const double fp = g.eta_plan / std::max(g.dense_peak, g.eta_plan);
            const double fr = g.residual_plan / std::max(g.dense_residual, g.residual_plan);
            for (const Verified &c : verify(pg, g.x.data(), opt.verify_rate))
                if (c.peak * fp > 1.005 * eta_lim || c.residual * fr > 1.005 * res_lim) return true;
            return false;
        };
        PlanResult r = solve_from(work, eta_plan, res_plan, opt, warm_steps > 0 ? &warm : nullptr, warm_steps,
                                  fails_verification, warm_lim[0] > 0 ? warm_lim : nullptr);
        r.lp_residual_modes = work.lp_residual_modes;
        if (opt.verbose)
            std::fprintf(stderr, "round %d at planning limits %.3f / %.3f mm (peak / residual): t_end %.4f s, %d evaluations, %.3f s\n",
                         round, eta_plan * 1e3, res_plan * 1e3, r.t_end, r.evaluations, r.solve_seconds);
        seconds += r.solve_seconds;
        evals += r.evaluations;
        const PlanProblem p(work, r.eta_grid, r.residual_grid, r.steps);
        const std::vector<Verified> v = verify(p, r.x.data(), opt.verify_rate);
        const int dense = static_cast<int>(std::ceil(r.t_end * opt.verify_rate));
        const PlanProblem::Dense d = p.simulate(r.x.data(), dense);
        const std::vector<int> which = constrained_containers(spec);
        double worst_peak = 0, worst_res = 0;
        double next_eta = eta_plan, next_res = res_plan;  // tightened limits, if needed
        // A verified residual that a residual-only tightening moved by less than half as
        // much as it moved the residual bound (relative; the nonlinear mode 1 oscillating
        // on, which the bound barely moves): the amplitude rule below, the peak lowered.
        double round_res = 0;
        for (const Verified &c : v) round_res = std::max(round_res, c.residual / res_lim);
        const bool res_stalled = work.model == PlanModel::Lp && opt.warm_tightening && last_res_only &&
                                 round_res > 1.0 && last_res > 0 &&
                                 (last_res - round_res) / last_res < 0.5 * last_res_step;
        r.containers.clear();
        for (int i = 0; i < spec.tray.n_containers; ++i) {
            ContainerReport c;
            c.constrained = std::find(which.begin(), which.end(), i) != which.end();
            c.planned_peak = *std::max_element(d.eta[static_cast<size_t>(i)].begin(), d.eta[static_cast<size_t>(i)].end());
            c.planned_residual = d.residual[static_cast<size_t>(i)];
            c.verified_peak = v[static_cast<size_t>(i)].peak;
            c.verified_residual = v[static_cast<size_t>(i)].residual;
            worst_peak = std::max(worst_peak, c.verified_peak / eta_lim);
            worst_res = std::max(worst_res, c.verified_residual / res_lim);
            // The planning-model figure that would have verified at the limit (heights scale
            // about linearly with the excitation), with 1 % to spare.
            if (c.verified_peak > eta_lim)
                next_eta = std::min(next_eta, std::min(eta_plan, c.planned_peak) * 0.99 * eta_lim / c.verified_peak);
            // The residual the verifier sees also holds modes 2 and 3, which an Lp plan does not
            // model and barely moves: that excess is taken off additively.
            if (c.verified_residual > res_lim) {
                // An Lp law whose residual bound already models modes 2 and 3 and still
                // verifies well above it (by 25 % or more) leaves the nonlinear mode 1
                // oscillating: an amplitude effect, which grows about as the 3.5th power
                // of the height (README), so the planning peak is lowered by
                // (limit / verified)^(1/3.5) instead, the residual bound kept.
                const bool amplitude = (work.model == PlanModel::Lp && work.lp_residual_modes >= 3 &&
                                        c.verified_residual > 1.25 * c.planned_residual && opt.warm_tightening) ||
                                       res_stalled;
                if (amplitude)
                    next_eta = std::min(next_eta, std::min(eta_plan, c.planned_peak) * 0.995 *
                                                      std::pow(res_lim / c.verified_residual, 1.0 / 3.5));
                else
                    next_res = std::min(next_res, std::min(res_plan, c.planned_residual) -
                                                      1.5 * (c.verified_residual - res_lim) - 0.005 * res_lim);
            }
            r.containers.push_back(c);
        }
        r.verified = r.dense_ok && worst_peak <= 1.0 && worst_res <= 1.0;
        if (opt.verbose)
            std::fprintf(stderr, "  verified: worst peak %.3f mm, worst residual %.3f mm (limits %.3f, %.3f)%s%s\n", worst_peak * eta_lim * 1e3,
                         worst_res * res_lim * 1e3, eta_lim * 1e3, res_lim * 1e3, r.dense_ok ? "" : ", dense check failed",
                         r.verified ? ", verified" : "");
        round_t.push_back(r.t_end);
        round_peak.push_back(worst_peak * eta_lim);
        // A tightening overshoots when the residual falls faster than the rule assumes
        // (the 3.5th power of the peak): once a tightened law verifies, bisect the limits
        // between it and the last refused round (same planning model), each solve from the
        // fastest verified law, keeping the fastest verified plan.
        if (relaxing || (r.verified && have_hi && opt.relax_rounds > 0)) {
            if (!relaxing) {
                relaxing = true;
                relax_left = opt.relax_rounds;
            } else {
                ++relaxations;
            }
            bool gained = true;  // the first verified law, or a relaxed one 0.1 % faster
            if (r.verified) {
                lo_eta = eta_plan;
                lo_res = res_plan;
                gained = best.x.empty() || r.t_end < (1.0 - 1e-3) * best.t_end;
                if (best.x.empty() || r.t_end < best.t_end) best = r;
            } else {
                hi_eta = eta_plan;
                hi_res = res_plan;
                hi_t = r.t_end;
            }
            // A relaxation that verifies but gains under 0.1 % ends it: the law is the
            // one the limits halfway up led to, and the rest of the bracket holds little more.
            // Nor is it started or continued where the refused round's t_end, which bounds
            // what a law between them can reach, is within opt.relax_min_gain of the best.
            const bool worth = best.t_end - hi_t > opt.relax_min_gain * best.t_end;
            if (gained && worth && relax_left-- > 0 && (hi_eta > 1.002 * lo_eta || hi_res > 1.002 * lo_res)) {
                eta_plan = 0.5 * (lo_eta + hi_eta);
                res_plan = 0.5 * (lo_res + hi_res);
                warm = best.x;
                warm_steps = best.steps;
                warm_lim[0] = best.eta_grid;
                warm_lim[1] = best.residual_grid;
                factors.push_back(eta_plan / eta_lim);
                continue;
            }
            best.solve_seconds = seconds;
            best.evaluations = evals;
            best.tightenings = round - relaxations;
            best.relaxations = relaxations;
            best.tightening_factors = factors;
            best.round_t_end = round_t;
            best.round_peak = round_peak;
            return best;
        }
        if (r.verified || round >= opt.max_tightenings + std::min(capped, opt.max_tightenings)) {
            r.solve_seconds = seconds;
            r.evaluations = evals;
            r.tightenings = round;
            r.tightening_factors = factors;
            r.round_t_end = round_t;
            r.round_peak = round_peak;
            return r;
        }
        if (worst_res > 1.0 && work.model == PlanModel::Lp && work.lp_residual_modes < 3 && opt.warm_tightening) {
            // The verifier's residual holds modes 2 and 3, which the thesis' Lp residual
            // does not: model them (linearly) in the residual bound from the next round on,
            // at the user's residual limit, starting from the last law.
            work.lp_residual_modes = 3;
            next_res = res_lim;
        } else if (!(next_res > 0.05 * res_lim)) {
            // The additive correction for modes 2 and 3 would leave no residual budget for mode 1:
            // an Lp plan then models them (linearly) in its residual bound and starts again.
            if (work.model == PlanModel::Lp && work.lp_residual_modes < 3) {
                work.lp_residual_modes = 3;
                next_res = res_lim;
            } else {
                char b[320];
                std::snprintf(b, sizeof b,
                              "the residual limit cannot be verified: the nonlinear model's residual stays at "
                              "%.2f mm against %.2f mm%s",
                              worst_res * res_lim * 1e3, res_lim * 1e3,
                              work.model == PlanModel::Lp
                                  ? " (an Lp law cancels the linear mode-1 oscillation at the stop, the nonlinear "
                                    "one keeps oscillating; plan with --model pmd)"
                                  : "");
                throw PlanInfeasible(b);
            }
        }
        // Long motions (regrid_min_steps): a warm start survives a small tightening
        // only, so each round lowers a planning limit by at most opt.max_tightening_step
        // (a smaller step costs one more warm round; a larger one, where the rule
        // overshoots, an infeasible warm start and all initial laws again, 1-2 s on
        // Path 2). Short motions re-solve cheaply and keep the full step.
        const bool long_motion = opt.regrid_min_steps >= 0 && r.steps > opt.regrid_min_steps;
        if (opt.warm_tightening && opt.max_tightening_step > 0 && long_motion) {
            const double lo_e = eta_plan * (1.0 - opt.max_tightening_step), lo_r = res_plan * (1.0 - opt.max_tightening_step);
            if (next_eta < lo_e || next_res < lo_r) ++capped;  // a bounded step: one more round allowed
            next_eta = std::max(next_eta, lo_e);
            next_res = std::max(next_res, lo_r);
        }
        last_res_only = next_eta == eta_plan && next_res < res_plan;
        last_res = round_res;
        last_res_step = res_plan > 0 ? (res_plan - next_res) / res_plan : 0.0;
        // The refused limits, for the relaxation (not across a change of the planning model).
        have_hi = work.lp_residual_modes == r.lp_residual_modes;
        hi_eta = eta_plan;
        hi_res = res_plan;
        hi_t = r.t_end;
        eta_plan = next_eta;
        res_plan = next_res;
        if (opt.warm_tightening) {
            warm = r.x;
            warm_steps = r.steps;
            warm_lim[0] = r.eta_grid;
            warm_lim[1] = r.residual_grid;
        } else {
            warm.clear();
            warm_steps = 0;
        }
        factors.push_back(eta_plan / eta_lim);
    }
}

// plan_rounds, and for an Lp plan the verifier refuses (after max_tightenings, or a
// residual it cannot verify: the nonlinear mode 1 ringing on after the Lp law's stop)
// the PMD model's plan from the last Lp law, if that one verifies.
PlanResult plan_rounds_verified(const PlanSpec &spec, const SolveOptions &opt, double eta_start, double res_start)
{
    PlanResult r;
    std::exception_ptr refusal;  // the Lp plan's PlanInfeasible, rethrown if the PMD plan fails too
    try {
        r = plan_rounds(spec, opt, eta_start, res_start);
    } catch (const PlanInfeasible &) {
        if (spec.model != PlanModel::Lp || !opt.pmd_fallback) throw;
        refusal = std::current_exception();
    }
    const bool refused = static_cast<bool>(refusal);
    r.model = spec.model;
    if ((!refused && r.verified) || spec.model != PlanModel::Lp || !opt.pmd_fallback) return r;
    PlanSpec pmd = spec;
    pmd.model = PlanModel::Pmd;
    SolveOptions o = opt;
    if (!refused) {
        o.warm_start = r.x;
        o.warm_steps = r.steps;
    }
    if (opt.verbose)
        std::fprintf(stderr, "the Lp plan did not verify: planning with the PMD model%s\n",
                     refused ? "" : ", from the last Lp law");
    PlanResult rp;
    try {
        rp = plan_rounds(pmd, o, 0, 0);
    } catch (const PlanInfeasible &) {
        if (refused) std::rethrow_exception(refusal);
        return r;
    }
    if (!rp.verified) {  // neither verified: the Lp outcome, as without the fallback
        if (refused) std::rethrow_exception(refusal);
        r.solve_seconds += rp.solve_seconds;
        r.evaluations += rp.evaluations;
        return r;
    }
    rp.model = PlanModel::Pmd;
    rp.lp_unverified = true;
    rp.lp_t_end = refused ? 0 : r.t_end;
    rp.lp_tightenings = refused ? 0 : r.tightenings;
    rp.solve_seconds += r.solve_seconds;
    rp.evaluations += r.evaluations;
    return rp;
}

}  // namespace

PlanResult plan(const PlanSpec &spec, const SolveOptions &opt)
{
    if (spec.tray.theta_law != ThetaLaw::Free) return plan_rounds_verified(spec, opt, 0, 0);
    // A free rotation law: first the linear law's plan, then the free law from
    // it (its law, theta linear, its planning limits and residual modes: a
    // feasible start that the dense and nonlinear checks already accepted);
    // the free plan is kept if it verifies no slower and at no higher cost (its
    // t_end is bounded by the linear plan's: else SLSQP may trade time for jerk).
    PlanSpec lin = spec;
    lin.tray.theta_law = ThetaLaw::Linear;
    lin.tray.theta_control.clear();
    PlanResult rl = plan_rounds_verified(lin, opt, 0, 0);
    PlanSpec free_spec = spec;
    free_spec.model = rl.model;  // the linear plan's (PMD if the Lp plan did not verify)
    free_spec.lp_residual_modes = std::max(spec.lp_residual_modes, rl.lp_residual_modes);
    const PlanProblem pf(free_spec, rl.eta_grid, rl.residual_grid, rl.steps);
    std::vector<double> x = pf.fit(shape_quintic, 1.0);  // the starting theta(s) (linear unless given)
    for (int j = 0; j < pf.n_law_params(); ++j) x[static_cast<size_t>(j)] = rl.x[static_cast<size_t>(j)];
    SolveOptions of = opt;
    of.warm_start = x;
    of.warm_steps = rl.steps;
    of.t_end_max = rl.t_end;  // the linear plan stays feasible: the free one can only be faster
    PlanResult rf;
    bool ok = false;
    try {
        rf = plan_rounds(free_spec, of, rl.eta_plan, rl.residual_plan);
        ok = rf.verified && rf.t_end <= rl.t_end && rf.cost <= rl.cost;
    } catch (const PlanInfeasible &) {
        ok = false;
    }
    const double lin_seconds = rl.solve_seconds;
    if (ok) {
        rf.model = rl.model;
        rf.lp_unverified = rl.lp_unverified;
        rf.lp_t_end = rl.lp_t_end;
        rf.lp_tightenings = rl.lp_tightenings;
        rf.linear_t_end = rl.t_end;
        rf.linear_cost = rl.cost;
        rf.linear_seconds = lin_seconds;
        rf.solve_seconds += lin_seconds;
        rf.evaluations += rl.evaluations;
        return rf;
    }
    // The linear plan, in the free problem's parameters (theta at the linear law's points).
    PlanSpec greville = free_spec;
    greville.tray.theta_control.clear();
    const PlanProblem pg(greville, rl.eta_grid, rl.residual_grid, rl.steps);
    std::vector<double> xl = pg.fit(shape_quintic, 1.0);
    for (int j = 0; j < pg.n_law_params(); ++j) xl[static_cast<size_t>(j)] = rl.x[static_cast<size_t>(j)];
    rl.x = xl;
    rl.theta_control = pg.theta_control(xl.data());
    rl.theta_kept_linear = true;
    rl.linear_t_end = rl.t_end;
    rl.linear_cost = rl.cost;
    rl.linear_seconds = lin_seconds;
    if (!rf.x.empty()) {
        rl.solve_seconds += rf.solve_seconds;
        rl.evaluations += rf.evaluations;
    }
    return rl;
}

}  // namespace planner
}  // namespace slosh
