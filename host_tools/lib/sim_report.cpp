// sim_report.cpp - outcome and summary of a simulation run (see header).
#include "sim_report.hpp"

#include <cstdio>
#include <fstream>

namespace slosh {

namespace {

long event(const Json &r, const char *key)
{
    return r.contains("events") && r["events"].contains(key) ? r["events"][key].get<long>() : -1;
}

double num(const Json &o, const char *key) { return o.contains(key) && o[key].is_number() ? o[key].get<double>() : 0.0; }

long fault_tick(const std::string &fault)
{
    const size_t at = fault.find('@');
    return at == std::string::npos ? -1 : std::stol(fault.substr(at + 1));
}

}  // namespace

SimOutcome sim_outcome(const SimRunInfo &info)
{
    SimOutcome o;
    const Json &r = info.report;
    const std::string failure = r.value("failure", std::string());
    o.limits_flagged = event(r, "first_unreachable_tick") >= 0 || event(r, "first_joint_limit_tick") >= 0 ||
                       event(r, "first_speed_over_tick") >= 0;
    if (info.fault.empty()) {
        o.ok = info.sim_exit == 0 && info.ctrl_exit == 0 && failure.empty();
        o.message = o.ok ? "run finished" : "simulator exit " + std::to_string(info.sim_exit) + ", controller exit " +
                                                 std::to_string(info.ctrl_exit) + (failure.empty() ? "" : ": " + failure);
        return o;
    }
    const long tick = fault_tick(info.fault);
    if (info.fault.rfind("ctrl-freeze", 0) == 0) {
        const long silent = event(r, "controller_silent_tick");
        const long stop = event(r, "arm_stop_ticks");
        o.ok = info.sim_exit == 4 && silent >= tick && stop > 0 && stop < 3000;
        o.message = o.ok ? "controller frozen at tick " + std::to_string(tick) + ": reported silent at tick " +
                               std::to_string(silent) + ", arm stopped in " + std::to_string(stop) + " ticks"
                         : "expected the simulator to report the silent controller and stop the arm (simulator exit " +
                               std::to_string(info.sim_exit) + ")";
    } else {
        o.ok = info.sim_exit == 4 && info.ctrl_exit == 4;
        o.message = o.ok ? "simulator gone at tick " + std::to_string(tick) +
                               ": the controller braked to rest on its own clock (" + info.ctrl_log + ")"
                         : "expected the controller to brake to rest and exit 4 (controller exit " +
                               std::to_string(info.ctrl_exit) + ")";
    }
    return o;
}

Json sim_summary_json(const SimRunInfo &info, const SimOutcome &o)
{
    const Json &r = info.report;
    Json j{{"scenario", info.scenario.name},
           {"build", info.build},
           {"tilt", info.tilt},
           {"pivot_at_pendulum", info.pivot_at_pendulum},
           {"containers_on_tray", info.scenario.containers},
           {"spacing_m", info.scenario.spacing},
           {"plant_model", info.scenario.plant_model},
           {"plant_modes", info.scenario.plant_modes},
           {"batch", info.scenario.batch},
           {"realtime", info.scenario.realtime},
           {"fault", info.fault},
           {"ok", o.ok},
           {"limits_flagged", o.limits_flagged},
           {"outcome", o.message},
           {"simulator_exit", info.sim_exit},
           {"controller_exit", info.ctrl_exit}};
    for (auto it = r.begin(); it != r.end(); ++it)
        if (it.key() != "exit_code") j[it.key()] = it.value();
    return j;
}

std::string sim_summary_text(const SimRunInfo &info, const SimOutcome &o)
{
    const Json &r = info.report;
    std::string s;
    char b[512];
    std::snprintf(b, sizeof b,
                  "# slosh sim: %s, %s build, tilt %s%s, %d container(s), plant %s N = %d\n\n"
                  "outcome: %s\n\n"
                  "ticks %ld, %.0f ticks/s (wall %.3f s), batch %d; round trip median %.3f ms, p99 %.3f ms, max %.3f ms\n\n",
                  info.scenario.name.c_str(), info.build.c_str(), info.tilt ? "on" : "off",
                  info.pivot_at_pendulum ? " (pivot at the pendulum mass)" : "", info.scenario.containers,
                  info.scenario.plant_model.c_str(), info.scenario.plant_modes, o.message.c_str(),
                  r.value("ticks", 0L), num(r, "ticks_per_second"), num(r, "wall_seconds"), info.scenario.batch,
                  1e3 * num(r.value("round_trip_s", Json::object()), "median"),
                  1e3 * num(r.value("round_trip_s", Json::object()), "p99"),
                  1e3 * num(r.value("round_trip_s", Json::object()), "max"));
    s += b;
    s += "| container | plant peak [mm] | predicted peak [mm] | predicted - plant [mm] | max |plant - predicted| [mm] | plant residual [mm] |\n"
         "|---:|---:|---:|---:|---:|---:|\n";
    for (const Json &c : r.value("containers", Json::array())) {
        std::snprintf(b, sizeof b, "| %ld | %.3f | %.3f | %+.3f | %.3f | %.3f |\n", c.value("index", 0L),
                      1e3 * num(c, "plant_peak_m"), 1e3 * num(c, "predicted_peak_m"), 1e3 * num(c, "peak_difference_m"),
                      1e3 * num(c, "max_difference_m"), 1e3 * num(c, "plant_residual_m"));
        s += b;
    }
    const Json t = r.value("tracking", Json::object());
    std::snprintf(b, sizeof b, "\ntracking error: max %.3f mm, rms %.3f mm, max %.3f mrad\n",
                  1e3 * num(t, "max_position_m"), 1e3 * num(t, "rms_position_m"), 1e3 * num(t, "max_orientation_rad"));
    s += b;
    const Json m = r.value("joint_margins", Json::object());
    s += "joint margins (min over the run): position [rad]";
    for (const Json &v : m.value("position_rad", Json::array())) {
        std::snprintf(b, sizeof b, " %.3f", v.get<double>());
        s += b;
    }
    s += "; speed [rad/s]";
    for (const Json &v : m.value("speed_rad_s", Json::array())) {
        std::snprintf(b, sizeof b, " %.3f", v.get<double>());
        s += b;
    }
    s += "\n";
    const Json e = r.value("events", Json::object());
    const long un = e.value("first_unreachable_tick", -1L), jl = e.value("first_joint_limit_tick", -1L),
               sp = e.value("first_speed_over_tick", -1L);
    if (un >= 0) s += "FLAGGED: unreachable pose from tick " + std::to_string(un) + " (" + e.value("ik_detail", std::string()) + ")\n";
    if (jl >= 0) s += "FLAGGED: joint " + std::to_string(e.value("joint_limit_joint", 0)) + " beyond its limit from tick " + std::to_string(jl) + "\n";
    if (sp >= 0) {
        std::snprintf(b, sizeof b, "FLAGGED: joint %d commanded at %.3f rad/s, above its speed limit, from tick %ld\n",
                      e.value("speed_over_joint", 0), num(e, "speed_over_value_rad_s"), sp);
        s += b;
    }
    std::snprintf(b, sizeof b, "messages rejected: simulator %ld, controller %ld; controller setpoints refused %ld, command timeouts %ld\n",
                  r.value("messages_rejected", 0L), r.value("controller", Json::object()).value("messages_rejected", 0L),
                  r.value("controller", Json::object()).value("setpoints_rejected", 0L),
                  r.value("controller", Json::object()).value("command_timeouts", 0L));
    s += b;
    return s;
}

void write_sim_outputs(OutputTransaction &txn, const std::string &dir, const SimRunInfo &info, const SimOutcome &o,
                       const std::string &log_path, const std::string &scenario_path)
{
    txn.stream("--out-dir", dir + "/summary.json") << json_text(sim_summary_json(info, o));
    txn.stream("--out-dir", dir + "/summary.md") << sim_summary_text(info, o);
    for (const auto &[from, name] : {std::pair<std::string, std::string>{log_path, "run.lcmlog"}, {scenario_path, "scenario.json"}}) {
        std::ifstream in(from, std::ios::binary);
        if (!in && name == "run.lcmlog") continue;  // a run that failed before its first message
        txn.stream("--out-dir", dir + "/" + name) << in.rdbuf();
    }
}

}  // namespace slosh
