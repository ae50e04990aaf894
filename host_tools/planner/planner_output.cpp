// planner_output.cpp - plan files (see header).
#include "planner_output.hpp"

#include <cmath>
#include <cstdio>

#include "estimate_run.hpp"
#include "plot.hpp"
#include "planner_verify.hpp"

namespace slosh {
namespace planner {

void write_law_csv(std::ostream &out, const PlanProblem &p, const double *x, double rate)
{
    out << "t,s,ds,dds,ddds,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n";
    const long n = static_cast<long>(std::ceil(x[0] * rate - 1e-9));
    char buf[512];
    for (long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) / rate;
        const LawValue l = p.law(x, t);
        const TrayState s = p.tray(x, t);
        std::snprintf(buf, sizeof buf,
                      "%.6f,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,"
                      "%.12g\n",
                      t, l.s, l.ds, l.dds, l.ddds, s.r[0], s.r[1], s.r[2], s.v[0], s.v[1], s.v[2], s.a[0], s.a[1],
                      s.a[2], s.theta, s.dtheta, s.ddtheta);
        out << buf;
    }
}

void write_motion_csv(std::ostream &out, const Motion &m)
{
    out << "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n";
    char buf[512];
    for (const MotionSample &s : m.samples) {
        std::snprintf(buf, sizeof buf, "%.6f,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                      s.t, s.pos[0], s.pos[1], s.pos[2], s.vel[0], s.vel[1], s.vel[2], s.acc[0], s.acc[1], s.acc[2],
                      s.angle, s.rate, s.accel);
        out << buf;
    }
}

Json plan_json(const PlanSpec &spec, const SolveOptions &opt, const PlanResult &r)
{
    Json j;
    const double lim = spec.eta_max, res_lim = spec.residual_fraction * spec.eta_max;
    j["t_end"] = json_number(r.t_end, "t_end");
    j["cost"] = json_number(r.cost, "cost");
    j["solve_seconds"] = json_number(r.solve_seconds, "solve_seconds", 4);
    j["iterations"] = r.evaluations;
    j["verified"] = r.verified;
    Json prob;
    prob["path"] = spec.path.describe();
    prob["path_length"] = json_number(spec.path.length(), "path_length");
    prob["model"] = plan_model_name(spec.model);
    if (spec.model == PlanModel::Pmd) prob["pmd_modes"] = spec.pmd_modes;
    prob["radius"] = json_number(spec.container.radius, "radius");
    prob["fill_height"] = json_number(spec.container.fill_height, "fill_height");
    prob["density"] = json_number(spec.container.density, "density");
    prob["kinematic_viscosity"] = json_number(spec.container.kinematic_viscosity, "kinematic_viscosity");
    prob["gravity"] = json_number(spec.container.gravity, "gravity");
    prob["eta_max"] = json_number(lim, "eta_max");
    prob["residual_max"] = json_number(res_lim, "residual_max");
    prob["jerk_weight"] = json_number(spec.jerk_weight, "jerk_weight");
    if (std::isfinite(spec.jerk_max)) prob["jerk_max"] = json_number(spec.jerk_max, "jerk_max");
    prob["containers"] = spec.tray.n_containers;
    prob["spacing"] = json_number(spec.tray.spacing, "spacing");
    prob["tray_offset"] = {json_number(spec.tray.offset_x, "tray_offset"), json_number(spec.tray.offset_y, "tray_offset")};
    prob["theta0"] = json_number(spec.tray.theta0, "theta0");
    prob["theta_end"] = json_number(spec.tray.theta_end, "theta_end");
    prob["theta_law"] = spec.tray.theta_law == ThetaLaw::Free ? "free" : "linear";
    if (spec.tray.theta_law == ThetaLaw::Free) prob["theta_points"] = spec.tray.theta_points;
    prob["constrain"] = constrain_name(spec.constrain);
    prob["law_points"] = spec.law_points;
    j["problem"] = prob;
    Json solver;
    solver["algorithm"] = algorithm_name(opt.algorithm);
    solver["xtol_rel"] = opt.xtol_rel;
    solver["grid_steps"] = r.steps;
    solver["eta_plan"] = json_number(r.eta_plan, "eta_plan");
    solver["residual_plan"] = json_number(r.residual_plan, "residual_plan");
    solver["eta_grid"] = json_number(r.eta_grid, "eta_grid");
    solver["residual_grid"] = json_number(r.residual_grid, "residual_grid");
    solver["dense_peak"] = json_number(r.dense_peak, "dense_peak");
    solver["dense_residual"] = json_number(r.dense_residual, "dense_residual");
    solver["dense_rounds"] = r.dense_rounds;
    if (spec.model == PlanModel::Lp) solver["lp_residual_modes"] = r.lp_residual_modes;
    if (r.lp_unverified) {  // planned with the PMD model after the Lp plan did not verify
        solver["lp_unverified"] = true;
        if (r.lp_t_end > 0) {  // else the Lp plan was refused outright (its residual)
            solver["lp_t_end"] = json_number(r.lp_t_end, "lp_t_end");
            solver["lp_tightenings"] = r.lp_tightenings;
        }
    }
    solver["tightenings"] = r.tightenings;
    solver["relaxations"] = r.relaxations;
    Json f = Json::array();
    for (double v : r.tightening_factors) f.push_back(json_number(v, "tightening_factors"));
    solver["tightening_factors"] = f;
    Json rounds = Json::array();
    for (size_t i = 0; i < r.round_t_end.size(); ++i)
        rounds.push_back({{"t_end", json_number(r.round_t_end[i], "t_end")},
                          {"worst_verified_peak", json_number(r.round_peak[i], "worst_verified_peak")}});
    solver["rounds"] = rounds;
    solver["max_scaled_constraint"] = json_number(r.max_constraint, "max_scaled_constraint");
    Json starts = Json::array();
    for (const StartReport &s : r.starts) {
        Json o;
        o["initial_law"] = s.shape;
        o["t_start"] = json_number(s.t_start, "t_start");
        o["t_end"] = json_number(s.t_end, "t_end");
        o["cost"] = json_number(s.cost, "cost");
        o["evaluations"] = s.evaluations;
        o["seconds"] = json_number(s.seconds, "seconds", 4);
        o["status"] = s.status;
        o["feasible"] = s.feasible;
        starts.push_back(o);
    }
    solver["starts"] = starts;
    j["solver"] = solver;
    if (!r.theta_control.empty()) {
        // theta(s) = sum_j theta_control[j] B_j(s), clamped uniform cubic B-spline [rad].
        Json th, tc = Json::array();
        for (double v : r.theta_control) tc.push_back(json_number(v, "theta_control", 15));
        th["degree"] = 3;
        th["control_points"] = tc;
        if (spec.tray.theta_law == ThetaLaw::Free) {
            th["kept_linear"] = r.theta_kept_linear;
            th["linear_t_end"] = json_number(r.linear_t_end, "linear_t_end");
            th["linear_cost"] = json_number(r.linear_cost, "linear_cost");
            th["linear_solve_seconds"] = json_number(r.linear_seconds, "linear_solve_seconds", 4);
        }
        j["theta_law"] = th;
    }
    Json cs = Json::array();
    for (size_t i = 0; i < r.containers.size(); ++i) {
        const ContainerReport &c = r.containers[i];
        Json o;
        o["container"] = static_cast<int>(i + 1);
        o["constrained"] = c.constrained;
        o["planned_peak"] = json_number(c.planned_peak, "planned_peak");
        o["planned_margin"] = json_number(lim - c.planned_peak, "planned_margin");
        o["planned_residual"] = json_number(c.planned_residual, "planned_residual");
        o["verified_peak"] = json_number(c.verified_peak, "verified_peak");
        o["verified_margin"] = json_number(lim - c.verified_peak, "verified_margin");
        o["verified_residual"] = json_number(c.verified_residual, "verified_residual");
        o["verified_residual_margin"] = json_number(res_lim - c.verified_residual, "verified_residual_margin");
        cs.push_back(o);
    }
    j["containers"] = cs;
    return j;
}

void plot_heights(const std::string &png, const PlanProblem &p, const double *x, double rate)
{
    slosh_params params;
    slosh_params_compute(&p.spec().container, 3, &params);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rate_hz = rate;
    s.rest = std::fmax(1.0, 0.5 * x[0]);
    PlotSpec spec;
    spec.title = "verified heights (PMD N=3), " + p.spec().path.describe();
    spec.xlabel = "t [s]";
    spec.ylabel = "eta [mm]";
    spec.vline = x[0];
    for (int i = 0; i < p.spec().tray.n_containers; ++i) {
        const HeightTrace tr = estimate_motion(container_motion(p, x, i, rate), params, s);
        PlotSeries ser;
        ser.label = "container " + std::to_string(i + 1);
        for (size_t k = 0; k < tr.t.size(); k += 5) {
            ser.x.push_back(tr.t[k]);
            ser.y.push_back(tr.eta[k] * 1e3);
        }
        spec.series.push_back(ser);
    }
    PlotSeries lim;
    lim.label = "eta_lim";
    const double t_last = spec.series.empty() || spec.series[0].x.empty() ? x[0] : spec.series[0].x.back();
    lim.x = {0.0, t_last};
    lim.y = {p.spec().eta_max * 1e3, p.spec().eta_max * 1e3};
    lim.style = "lines dashtype 2";
    spec.series.push_back(lim);
    plot_png(png, spec);
}

}  // namespace planner
}  // namespace slosh
