// sim_scenario.cpp - the simulation run description and its JSON form.
#include "sim_scenario.hpp"

#include <algorithm>
#include <cmath>

#include "law_source.hpp"
#include "law_table.hpp"
#include "motion_csv.hpp"
#include "slosh/slosh_law.h"
#include "tilt_experiments.hpp"

namespace slosh {

namespace {

Json vec(const double *v, int n)
{
    Json a = Json::array();
    for (int i = 0; i < n; ++i) a.push_back(json_number(v[i], "vector", 17));
    return a;
}

Json limits_json(const slosh_limits &l)
{
    return Json{{"vel", json_number(l.vel, "vel", 17)},
                {"acc", json_number(l.acc, "acc", 17)},
                {"jerk", json_number(l.jerk, "jerk", 17)},
                {"snap", json_number(l.snap, "snap", 17)}};
}

const Json &member(const Json &o, const std::string &key, const std::string &name)
{
    if (!o.is_object() || !o.contains(key)) throw InputError(name + ": missing \"" + key + "\"");
    return o.at(key);
}

double number(const Json &o, const std::string &key, const std::string &name)
{
    const Json &v = member(o, key, name);
    if (!v.is_number()) throw InputError(name + ": \"" + key + "\" is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(name + ": \"" + key + "\" is not finite");
    return d;
}

long integer(const Json &o, const std::string &key, const std::string &name, long lo, long hi)
{
    const double d = number(o, key, name);
    if (d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi))
        throw InputError(name + ": \"" + key + "\" must be an integer in " + std::to_string(lo) + ".." +
                         std::to_string(hi));
    return static_cast<long>(d);
}

void read_vec(const Json &o, const std::string &key, const std::string &name, double *out, int n)
{
    const Json &v = member(o, key, name);
    if (!v.is_array() || static_cast<int>(v.size()) != n)
        throw InputError(name + ": \"" + key + "\" must be an array of " + std::to_string(n) + " numbers");
    for (int i = 0; i < n; ++i) {
        if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
            throw InputError(name + ": \"" + key + "\" holds a non-number");
        out[i] = v[i].get<double>();
    }
}

slosh_limits read_limits(const Json &o, const std::string &key, const std::string &name)
{
    const Json &l = member(o, key, name);
    const std::string n = name + ": " + key;
    return {number(l, "vel", n), number(l, "acc", n), number(l, "jerk", n), number(l, "snap", n)};
}

}  // namespace

void centre_workspace(SimScenario &s)
{
    double lo[3], hi[3];
    for (int i = 0; i < 3; ++i) lo[i] = hi[i] = s.ctrl.initial_position[i];
    for (const TimedSetpoint &t : s.setpoints)
        for (int i = 0; i < 3; ++i) {
            lo[i] = std::min(lo[i], t.sp.target[i]);
            hi[i] = std::max(hi[i], t.sp.target[i]);
        }
    for (int i = 0; i < 3; ++i) s.workspace_origin[i] = kSimWorkspaceCentre[i] - 0.5 * (lo[i] + hi[i]);
}

SimScenario tilt_paper_sim_scenario(const std::string &path, bool tilt, bool pivot_at_pendulum, int row)
{
    int seen = 0;
    for (const TiltExperiment &e : tilt_paper_experiments()) {
        if (e.path != path || ++seen != row) continue;
        slosh_container c;
        slosh_container_water(&c, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
        const TiltMode mode = !tilt ? TiltMode::off : pivot_at_pendulum ? TiltMode::pendulum : TiltMode::base;
        const TiltScenario t = tilt_experiment_scenario(e, c, mode);
        SimScenario s;
        s.name = path;
        s.ctrl = t.cfg;
        s.setpoints = t.setpoints;
        centre_workspace(s);
        return s;
    }
    throw InputError("no tilt-paper experiment on path " + path + " row " + std::to_string(row) +
                     " (paths line, planar, 3d; rows 1..4)");
}

SimScenario law_sim_scenario(const std::string &plan_dir)
{
    return law_sim_scenario(plan_dir + "/law.csv", read_plan_container(plan_dir + "/plan.json"));
}

SimScenario law_sim_scenario(const std::string &law_path, const slosh_container &c)
{
    const LawTable t = law_table_from_csv(law_path);
    const std::vector<slosh_law_knot> knots = law_knots(t);
    const slosh_law law = law_view(t, knots);
    slosh_law_bounds b;
    if (slosh_law_check(&law, &b) != SLOSH_OK) throw InputError(law_path + ": not a playable law (discontinuous or out of range)");
    SimScenario s;
    s.name = "law";
    s.law = law_path;
    s.ctrl = law_ctrl_config(t, c);  // the configuration the MCU images' built-in law plays under, too
    // Tick 0: tilt compensation off at rest (the planner plans upright
    // containers); the law starts on tick 1 (the controller node's --law-tick).
    TimedSetpoint tilt_off{};
    tilt_off.tick = 0;
    for (int i = 0; i < 3; ++i) tilt_off.sp.target[i] = s.ctrl.initial_position[i];
    tilt_off.sp.gamma = s.ctrl.initial_gamma;
    tilt_off.sp.lin = s.ctrl.lin;
    tilt_off.sp.rot = s.ctrl.rot;
    tilt_off.sp.tilt = 0;
    s.setpoints.push_back(tilt_off);
    // The box of the law, centred on the arm's reach.
    for (int i = 0; i < 3; ++i) s.workspace_origin[i] = kSimWorkspaceCentre[i] - 0.5 * (b.lo[i] + b.hi[i]);
    return s;
}

std::vector<std::array<double, 3>> sim_container_offsets(const SimScenario &s)
{
    std::vector<std::array<double, 3>> o;
    for (int i = 0; i < s.containers; ++i) o.push_back({i * s.spacing, 0.0, 0.0});
    return o;
}

Json sim_scenario_json(const SimScenario &s)
{
    const slosh_ctrl_config &c = s.ctrl;
    Json ctrl{{"dt", json_number(c.dt, "dt", 17)},
              {"radius", json_number(c.container.radius, "radius", 17)},
              {"fill_height", json_number(c.container.fill_height, "fill_height", 17)},
              {"density", json_number(c.container.density, "density", 17)},
              {"kinematic_viscosity", json_number(c.container.kinematic_viscosity, "kinematic_viscosity", 17)},
              {"gravity", json_number(c.container.gravity, "gravity", 17)},
              {"workspace_min", vec(c.workspace_min, 3)},
              {"workspace_max", vec(c.workspace_max, 3)},
              {"gamma_max", json_number(c.gamma_max, "gamma_max", 17)},
              {"tilt_max", json_number(c.tilt_max, "tilt_max", 17)},
              {"zero_mode_periods", c.zero_mode_periods},
              {"lin_order", c.lin_order},
              {"centre_at_pendulum", c.centre_at_pendulum},
              {"centre_height", json_number(c.centre_height, "centre_height", 17)},
              {"rim_height", json_number(c.rim_height, "rim_height", 17)},
              {"initial_position", vec(c.initial_position, 3)},
              {"initial_gamma", json_number(c.initial_gamma, "initial_gamma", 17)},
              {"lin", limits_json(c.lin)},
              {"rot", limits_json(c.rot)}};
    Json sps = Json::array();
    for (const TimedSetpoint &t : s.setpoints)
        sps.push_back(Json{{"tick", t.tick},
                           {"target", vec(t.sp.target, 3)},
                           {"gamma", json_number(t.sp.gamma, "gamma", 17)},
                           {"lin", limits_json(t.sp.lin)},
                           {"rot", limits_json(t.sp.rot)},
                           {"tilt", t.sp.tilt}});
    return Json{{"name", s.name},
                {"controller", ctrl},
                {"setpoints", sps},
                {"containers", s.containers},
                {"spacing", json_number(s.spacing, "spacing", 17)},
                {"plant_model", s.plant_model},
                {"plant_modes", s.plant_modes},
                {"rest_seconds", json_number(s.rest_seconds, "rest_seconds", 17)},
                {"max_seconds", json_number(s.max_seconds, "max_seconds", 17)},
                {"batch", s.batch},
                {"realtime", s.realtime},
                {"answer_timeout", json_number(s.answer_timeout, "answer_timeout", 17)},
                {"workspace_origin", vec(s.workspace_origin, 3)},
                {"servo_bandwidth_hz", json_number(s.servo_bandwidth_hz, "servo_bandwidth_hz", 17)},
                {"servo_delay_ticks", s.servo_delay_ticks},
                {"servo_accel_time", json_number(s.servo_accel_time, "servo_accel_time", 17)},
                {"law", s.law}};
}

SimScenario sim_scenario_from_json(const Json &j, const std::string &name)
{
    SimScenario s;
    const Json &nm = member(j, "name", name);
    if (!nm.is_string()) throw InputError(name + ": \"name\" is not a string");
    s.name = nm.get<std::string>();
    const Json &c = member(j, "controller", name);
    const std::string cn = name + ": controller";
    slosh_ctrl_config &k = s.ctrl;
    k.dt = number(c, "dt", cn);
    k.container = {number(c, "radius", cn), number(c, "fill_height", cn), number(c, "density", cn),
                   number(c, "kinematic_viscosity", cn), number(c, "gravity", cn)};
    read_vec(c, "workspace_min", cn, k.workspace_min, 3);
    read_vec(c, "workspace_max", cn, k.workspace_max, 3);
    k.gamma_max = number(c, "gamma_max", cn);
    k.tilt_max = number(c, "tilt_max", cn);
    k.zero_mode_periods = static_cast<int>(integer(c, "zero_mode_periods", cn, 0, 10));
    k.lin_order = static_cast<int>(integer(c, "lin_order", cn, 3, 4));
    k.centre_at_pendulum = static_cast<int>(integer(c, "centre_at_pendulum", cn, 0, 1));
    k.centre_height = number(c, "centre_height", cn);
    k.rim_height = number(c, "rim_height", cn);
    read_vec(c, "initial_position", cn, k.initial_position, 3);
    k.initial_gamma = number(c, "initial_gamma", cn);
    k.lin = read_limits(c, "lin", cn);
    k.rot = read_limits(c, "rot", cn);
    if (!(k.dt >= 1e-4 && k.dt <= 0.01)) throw InputError(cn + ": \"dt\" must be in 1e-4..0.01 s");
    const Json &sps = member(j, "setpoints", name);
    if (!sps.is_array() || sps.size() > 100000) throw InputError(name + ": \"setpoints\" must be an array (at most 100000)");
    long last = -1;
    for (size_t i = 0; i < sps.size(); ++i) {
        const std::string sn = name + ": setpoint " + std::to_string(i + 1);
        TimedSetpoint t{};
        t.tick = integer(sps[i], "tick", sn, 0, 100000000);
        if (t.tick <= last) throw InputError(sn + ": ticks must increase");
        last = t.tick;
        read_vec(sps[i], "target", sn, t.sp.target, 3);
        t.sp.gamma = number(sps[i], "gamma", sn);
        t.sp.lin = read_limits(sps[i], "lin", sn);
        t.sp.rot = read_limits(sps[i], "rot", sn);
        t.sp.tilt = static_cast<int>(integer(sps[i], "tilt", sn, 0, 1));
        s.setpoints.push_back(t);
    }
    s.containers = static_cast<int>(integer(j, "containers", name, 1, kSimMaxContainers));
    s.spacing = number(j, "spacing", name);
    if (!(s.spacing >= 0 && s.spacing <= 1.0)) throw InputError(name + ": \"spacing\" must be in 0..1 m");
    const Json &pm = member(j, "plant_model", name);
    if (!pm.is_string()) throw InputError(name + ": \"plant_model\" is not a string");
    s.plant_model = pm.get<std::string>();
    if (s.plant_model != "pmsd" && s.plant_model != "pmd" && s.plant_model != "pen")
        throw InputError(name + ": \"plant_model\" must be pmsd, pmd or pen");
    s.plant_modes = static_cast<int>(integer(j, "plant_modes", name, 1, 5));
    s.rest_seconds = number(j, "rest_seconds", name);
    s.max_seconds = number(j, "max_seconds", name);
    // Up to about two days of simulated time: a HIL soak of 10^8 board ticks (`slosh hil --ticks`)
    // rests and runs that long.
    if (!(s.rest_seconds >= 0 && s.rest_seconds <= kSimMaxSeconds) || !(s.max_seconds > 0 && s.max_seconds <= kSimMaxSeconds))
        throw InputError(name + ": \"rest_seconds\" or \"max_seconds\" out of range (0.." +
                         std::to_string(static_cast<long>(kSimMaxSeconds)) + " s)");
    s.batch = static_cast<int>(integer(j, "batch", name, 1, 100));
    const Json &rt = member(j, "realtime", name);
    if (!rt.is_boolean()) throw InputError(name + ": \"realtime\" is not true or false");
    s.realtime = rt.get<bool>();
    s.answer_timeout = number(j, "answer_timeout", name);
    if (!(s.answer_timeout > 0 && s.answer_timeout <= 60)) throw InputError(name + ": \"answer_timeout\" must be in 0..60 s");
    read_vec(j, "workspace_origin", name, s.workspace_origin, 3);
    s.servo_bandwidth_hz = number(j, "servo_bandwidth_hz", name);
    if (!(s.servo_bandwidth_hz >= 0.5 && s.servo_bandwidth_hz <= 100))
        throw InputError(name + ": \"servo_bandwidth_hz\" must be in 0.5..100");
    s.servo_delay_ticks = static_cast<int>(integer(j, "servo_delay_ticks", name, 0, 50));
    s.servo_accel_time = number(j, "servo_accel_time", name);
    if (!(s.servo_accel_time >= 0.01 && s.servo_accel_time <= 2))
        throw InputError(name + ": \"servo_accel_time\" must be in 0.01..2 s");
    const Json &law = member(j, "law", name);
    if (!law.is_string()) throw InputError(name + ": \"law\" is not a string");
    s.law = law.get<std::string>();
    return s;
}

}  // namespace slosh
