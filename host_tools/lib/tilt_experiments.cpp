// tilt_experiments.cpp - calibration and evaluation of the tilt-paper experiments.
#include "tilt_experiments.hpp"

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>

#include "commanded_motion.hpp"

namespace slosh {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Leg {
    double target[3];
    double gamma;
    long tick;
};

// Planners configured as the controller configures its own (read from a
// controller built on the configuration), on one buffer reused by every run
// of the calibration (thousands of them).
class PlannerFactory {
public:
    explicit PlannerFactory(const slosh_ctrl_config &cfg) : dt_(cfg.dt), mem_(SLOSH_CTRL_LIN_CAPACITY)
    {
        auto ctrl = std::make_unique<slosh_ctrl>();  // large: the FIR buffers live inside
        if (slosh_ctrl_init(ctrl.get(), &cfg) != SLOSH_OK) throw std::runtime_error("controller configuration");
        lin_ = slosh_ctrl_planner(ctrl.get(), 0)->cfg;
        rot_ = slosh_ctrl_planner(ctrl.get(), 1)->cfg;
    }
    // Translation (dim 3, with the 2 pi/omega_1 stage) or rotation (dim 1).
    slosh_planner make(bool rotation, const slosh_limits &lim, const slosh_real *initial)
    {
        slosh_planner_config pc = rotation ? rot_ : lin_;
        pc.memory = mem_.data();
        pc.capacity = mem_.size();
        slosh_planner p;
        if (slosh_planner_init(&p, &pc, initial, &lim) != SLOSH_OK) throw std::runtime_error("planner limits");
        return p;
    }
    double dt() const { return dt_; }

private:
    double dt_;
    std::vector<slosh_real> mem_;
    slosh_planner_config lin_{}, rot_{};
};

// The setpoint sequence of an experiment for given limits. The corner tick
// needs the first leg's designed duration, read from a planner.
std::vector<Leg> legs_of(const std::string &path, PlannerFactory &planners, const slosh_limits &lin)
{
    if (path == "line") return {{{0.5, 0, 0}, kPi, 0}};
    const slosh_real origin[3] = {0, 0, 0}, first[3] = {0.3, 0, 0};
    slosh_planner p = planners.make(false, lin, origin);
    slosh_planner_set_target(&p, first, &lin);
    long len = 0;
    for (int j = 0; j < p.n_stages; ++j) len += p.fir.stage[j].len;
    const long corner = static_cast<long>(0.6 * static_cast<double>(len));
    const double z = (path == "3d") ? 0.25 : 0.0;
    return {{{0.3, 0, 0}, 0, 0}, {{0.3, 0.3, z}, kPi / 2, corner}};
}

// Simulates one planner (dim 3 translation or dim 1 rotation) through the
// legs; returns the duration until rest and the peak of |second derivative|.
void planner_profile(PlannerFactory &planners, const std::vector<Leg> &legs, bool rotation, const slosh_limits &lim,
                     long start_tick, double *duration, double *peak)
{
    const slosh_real zero3[3] = {0, 0, 0};
    slosh_planner p = planners.make(rotation, lim, zero3);
    const int dim = rotation ? 1 : 3;
    *peak = 0;
    *duration = 0;
    size_t next = 0;
    for (long k = 0; k < 200000; ++k) {
        while (next < legs.size() && legs[next].tick == k) {
            slosh_planner_set_target(&p, rotation ? &legs[next].gamma : legs[next].target, &lim);
            ++next;
        }
        slosh_planner_step(&p);
        double a2 = 0;
        for (int i = 0; i < dim; ++i) a2 += p.fir.out[2][i] * p.fir.out[2][i];
        *peak = std::max(*peak, std::sqrt(a2));
        if (next >= legs.size() && !slosh_planner_moving(&p)) {
            *duration = static_cast<double>(k - start_tick) * planners.dt();
            return;
        }
    }
    throw std::runtime_error("planner did not come to rest");
}

// Limits from the velocity limit v and the length D of the acceleration and
// jerk stages (T2 = T3 = D): a = v/D, j = a/D.
slosh_limits limits_of(double v, double D) { return {v, v / D, v / (D * D), 0}; }

using Profile = std::function<void(const slosh_limits &, double *, double *)>;

// Finds limits whose peak |second derivative| is peak_target and whose move
// lasts as close to T as possible: for each length D of the acceleration and
// jerk stages on a grid, bisection on v sets the peak (it grows with v); the D
// whose duration is closest to T wins (acceleration limits above
// max_acc_limit are skipped: the controller's tilt check needs them below g). (With the 2 pi/omega_1 stage in the
// cascade a short move cannot always have both the table's duration and its
// peak; the peak is matched and the duration reported.)
slosh_limits calibrate(const Profile &profile, double T, double peak_target, double max_acc_limit)
{
    slosh_limits best{1, 1, 1, 0};
    double best_err = 1e300;
    for (int i = 1; i <= 30; ++i) {
        const double D = 0.02 * i;
        double lo = 1e-3, hi = 100.0, dur = 0, peak = 0;
        profile(limits_of(hi, D), &dur, &peak);
        if (peak < peak_target) continue;  // unreachable with this D
        for (int it = 0; it < 40; ++it) {
            const double v = std::sqrt(lo * hi);
            profile(limits_of(v, D), &dur, &peak);
            (peak < peak_target ? lo : hi) = v;
        }
        profile(limits_of(hi, D), &dur, &peak);
        if (limits_of(hi, D).acc > max_acc_limit) continue;
        if (std::fabs(dur - T) < best_err) {
            best_err = std::fabs(dur - T);
            best = limits_of(hi, D);
        }
    }
    return best;
}

}  // namespace

std::vector<TiltExperiment> tilt_paper_experiments()
{
    return {
        {"line", 1.36, 3.9, 9.0, 12.1, 2.8},    {"line", 1.54, 2.5, 7.1, 10.6, 1.4},
        {"line", 1.62, 1.7, 6.4, 8.3, 1.1},     {"line", 1.71, 1.5, 5.8, 7.2, 1.6},
        {"planar", 1.93, 3.5, 21.5, 13.5, 4.2}, {"planar", 2.15, 2.7, 16.3, 9.7, 2.4},
        {"planar", 2.33, 2.4, 14.6, 8.4, 1.6},  {"planar", 2.40, 2.2, 13.1, 7.5, 1.6},
        {"3d", 1.93, 3.7, 21.5, 13.6, 3.3},     {"3d", 2.15, 2.8, 16.3, 8.7, 2.6},
        {"3d", 2.33, 2.5, 14.6, 9.8, 2.1},      {"3d", 2.40, 2.3, 13.1, 7.5, 1.9},
    };
}

namespace {

// The calibrated configuration and legs of an experiment (limits in cfg.lin, cfg.rot).
struct Calibrated {
    slosh_ctrl_config cfg;
    std::vector<Leg> legs;
};

Calibrated calibrate_experiment(const TiltExperiment &e, const slosh_container &container)
{
    Calibrated c;
    slosh_ctrl_config &cfg = c.cfg;
    slosh_ctrl_config_default(&cfg, &container);
    // The calibrated acceleration limit can exceed the achieved peak (the
    // 2 pi/omega_1 stage averages it down), so the tilt bound is set wide; the
    // achieved tilt is reported.
    cfg.tilt_max = 1.4;
    PlannerFactory planners(cfg);
    // Translation limits: duration and peak |acc| of the whole path.
    const slosh_limits lin = calibrate(
        [&](const slosh_limits &l, double *d, double *p) { planner_profile(planners, legs_of(e.path, planners, l), false, l, 0, d, p); },
        e.duration, e.table_acc, 0.9 * SLOSH_G0);
    c.legs = legs_of(e.path, planners, lin);
    const long rot_start = c.legs.back().tick;
    const double turn = std::fabs(c.legs.back().gamma);
    slosh_limits rot;
    if (e.path == "line") {
        // The turn spans the whole move and peaks at the table value.
        std::vector<Leg> rot_legs = {c.legs.back()};
        rot = calibrate(
            [&](const slosh_limits &l, double *d, double *p) { planner_profile(planners, rot_legs, true, l, rot_start, d, p); },
            e.duration, e.table_rot, 1e300);
    } else {
        // A concentrated turn at the corner (the tool x axis follows the path
        // tangent): stages T1 = 2D, T2 = T3 = D with peak turn / (T1 T2) = table.
        const double D = std::sqrt(turn / (2 * e.table_rot));
        rot = {turn / (2 * D), e.table_rot, e.table_rot / D, 0};
    }
    cfg.lin = lin;
    cfg.rot = rot;
    return c;
}

TiltScenario scenario_of(const Calibrated &c, TiltMode mode)
{
    TiltScenario s;
    s.cfg = c.cfg;
    s.cfg.centre_at_pendulum = (mode == TiltMode::pendulum);
    s.cfg.centre_height = 0;
    for (const Leg &l : c.legs) {
        const slosh_setpoint sp{{l.target[0], l.target[1], l.target[2]}, l.gamma, c.cfg.lin, c.cfg.rot,
                                mode == TiltMode::off ? 0 : 1};
        s.setpoints.push_back({l.tick, sp});
    }
    return s;
}

}  // namespace

TiltScenario tilt_experiment_scenario(const TiltExperiment &e, const slosh_container &container, TiltMode mode)
{
    return scenario_of(calibrate_experiment(e, container), mode);
}

TiltResult run_tilt_experiment(const TiltExperiment &e, const slosh_container &container)
{
    TiltResult r;
    r.exp = e;
    const Calibrated c = calibrate_experiment(e, container);
    r.lin = c.cfg.lin;
    r.rot = c.cfg.rot;
    for (int mode = 0; mode < 3; ++mode) {
        const TiltScenario sc = scenario_of(c, static_cast<TiltMode>(mode));
        const CommandedRun run = run_scenario(sc.cfg, sc.setpoints, 1.0);
        if (run.rejected)
            throw std::runtime_error("experiment setpoint rejected: " + e.path + ": " + slosh_status_str(run.reject_status));
        if (!run.finished) throw std::runtime_error("experiment did not come to rest within the time limit: " + e.path);
        for (const auto &s : run.samples) {
            const bool during = s.t <= run.motion_end;
            double *pmd = during ? &r.pmd_peak[mode] : &r.pmd_residual[mode];
            double *pen = during ? &r.pen_peak[mode] : &r.pen_residual[mode];
            *pmd = std::max(*pmd, s.out.eta_pmd);
            *pen = std::max(*pen, s.out.eta_pen);
            if (mode == 1) {
                const double *a = s.out.centre_acc;
                r.peak_acc = std::max(r.peak_acc, std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]));
                r.peak_rot = std::max(r.peak_rot, std::fabs(s.out.ddgamma));
                r.max_tilt = std::max(r.max_tilt, s.out.tilt);
            }
        }
        if (mode == 1) r.duration = run.motion_end;
    }
    return r;
}

}  // namespace slosh
