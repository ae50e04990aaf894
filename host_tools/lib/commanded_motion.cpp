// commanded_motion.cpp - scenario runner and commanded-motion CSV.
#include "commanded_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace slosh {

CommandedRun run_scenario(const slosh_ctrl_config &cfg, const std::vector<TimedSetpoint> &setpoints, double rest,
                          ClockMode mode, double max_seconds)
{
    auto ctrl = std::make_unique<slosh_ctrl>();
    const slosh_status st = slosh_ctrl_init(ctrl.get(), &cfg);
    if (st != SLOSH_OK) throw std::runtime_error(std::string("controller configuration: ") + slosh_status_str(st));
    CommandedRun run;
    // t = 0: the state before the first tick (at rest at the start); tick k
    // then gives the state at t = (k + 1) dt, as the estimators inside see it.
    CommandedSample s0{};
    slosh_ctrl_rest_output(ctrl.get(), &s0.out);
    run.samples.push_back(s0);
    size_t next = 0;
    long last_issue = 0, rest_ticks = 0;
    for (const auto &s : setpoints) last_issue = std::max(last_issue, s.tick);
    // Tick counts in double first: rest and max_seconds may be far beyond long.
    const double max_ticks_d = std::floor(max_seconds / cfg.dt);
    if (!(max_ticks_d >= 1) || !(max_ticks_d <= 1e10))
        throw std::invalid_argument("run_scenario: max_seconds gives no tick or too many");
    const long max_ticks = static_cast<long>(max_ticks_d);
    const double rest_d = std::ceil(rest / cfg.dt);
    const long rest_needed = rest_d >= 0 ? static_cast<long>(std::min(rest_d, max_ticks_d + 1.0)) : 0;
    run.stats = run_ticks(mode, 1.0 / cfg.dt, max_ticks, [&](long k) {
        const slosh_setpoint *sp = nullptr;
        if (next < setpoints.size() && setpoints[next].tick == k) sp = &setpoints[next++].sp;
        CommandedSample s;
        s.t = static_cast<double>(k + 1) * cfg.dt;
        const slosh_status step = slosh_ctrl_step(ctrl.get(), sp, &s.out);
        if (sp && (step != SLOSH_OK || (s.out.flags & SLOSH_CTRL_REJECTED)) && run.rejected++ == 0)
            run.reject_status = step != SLOSH_OK ? step : SLOSH_E_RANGE;
        const bool moving = (s.out.flags & SLOSH_CTRL_MOVING) != 0;
        if (moving || k <= last_issue) {
            run.motion_end = s.t;
            rest_ticks = 0;
        } else {
            ++rest_ticks;
        }
        run.samples.push_back(s);
        return next < setpoints.size() || moving || rest_ticks < rest_needed;
    });
    run.finished = run.stats.completed;
    return run;
}

void write_commanded_csv(std::ostream &out, const CommandedRun &run)
{
    bool yaw_only = true;
    for (const auto &s : run.samples)
        if (std::fabs(s.out.rot[8] - 1.0) > 1e-12) {
            yaw_only = false;
            break;
        }
    out << "t,x,y,z,vx,vy,vz,ax,ay,az,";
    out << (yaw_only ? "theta,dtheta,ddtheta" : "qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz") << ",eta_pmd,eta_pen\n";
    char buf[512];
    for (const auto &s : run.samples) {
        const slosh_ctrl_output &o = s.out;
        int n = std::snprintf(buf, sizeof buf, "%.6f,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", s.t,
                              o.position[0], o.position[1], o.position[2], o.velocity[0], o.velocity[1], o.velocity[2],
                              o.acceleration[0], o.acceleration[1], o.acceleration[2]);
        if (yaw_only) {
            n += std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ",%.10g,%.10g,%.10g", o.gamma, o.dgamma,
                               o.ddgamma);
        } else {
            double wb[3], dwb[3];  // body-frame rates: R^T omega
            for (int i = 0; i < 3; ++i) {
                wb[i] = o.rot[i] * o.omega[0] + o.rot[3 + i] * o.omega[1] + o.rot[6 + i] * o.omega[2];
                dwb[i] = o.rot[i] * o.domega[0] + o.rot[3 + i] * o.domega[1] + o.rot[6 + i] * o.domega[2];
            }
            n += std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n),
                               ",%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", o.quat[0], o.quat[1],
                               o.quat[2], o.quat[3], wb[0], wb[1], wb[2], dwb[0], dwb[1], dwb[2]);
        }
        std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ",%.9g,%.9g\n", o.eta_pmd, o.eta_pen);
        out << buf;
    }
}

}  // namespace slosh
