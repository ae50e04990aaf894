// cmd_sim.cpp - `slosh sim`: one run of the LCM simulation (relay, controller
// node, arm simulator), its log, summary and plots.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "atomic_file.hpp"
#include "child_process.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "law_table.hpp"
#include "lcm_relay.hpp"
#include "motion_csv.hpp"
#include "sim_report.hpp"
#include "sim_scenario.hpp"
#include "temp_dir.hpp"
#include "tilt_experiments.hpp"

#include <cmath>

namespace slosh {

const char *const kSimHelp =
    "usage: slosh sim [--scenario line|planar|3d|law --law DIR] [--row 1..4] [--build float|double|fixed] [--tilt on|off]\n"
    "                 [--pivot-at-pendulum] [--containers N --spacing D] [--plant pmsd|pmd|pen]\n"
    "                 [--batch K] [--realtime] [--fault NAME@TICK] --out-dir DIR\n"
    "\n"
    "Runs the simulation as separate processes talking LCM through the relay\n"
    "(java lcm.lcm.TCPService on tcpq://127.0.0.1:PORT, a free port, loopback only):\n"
    "the controller tick of the chosen build (slosh-ctrl-node-BUILD) and the simulated\n"
    "Comau Smart-Six with the tray and the reference liquid plant (slosh-arm-sim: servo\n"
    "dynamics, IK, PMSD N = 5 with an adaptive step at the actual tray motion, every\n"
    "container), in lockstep (the simulator owns the clock). Scenarios: the tilt paper's\n"
    "experiments: line (0.5 m with a 180 deg turn), planar, 3d; --row picks the table row\n"
    "(1 the fastest, default; the fixed build's formats hold line rows 2-4, 3d rows 2-4).\n"
    "--scenario law --law DIR plays a plan of `slosh plan` (DIR/law.csv, DIR/plan.json; one\n"
    "container at the tray origin): the controller's law player runs it from the first tick,\n"
    "uncompensated, and the plant judges it.\n"
    "Writes DIR/run.lcmlog (every message, simulation times), DIR/scenario.json,\n"
    "DIR/summary.json, DIR/summary.md, and DIR/*.csv + plots (as `slosh log`).\n"
    "--render renders the log (slosh-render: DIR/render/ frames, contact sheet, camera.csv)\n"
    "and adds camera_rms_error_m, camera_peak_error_m and frames to the summary.\n"
    "\n"
    "--tilt on compensates about the base centre, with --pivot-at-pendulum about the\n"
    "first-mode pendulum mass. --batch K lets the controller stream K open-loop ticks\n"
    "per step message (the arm state comes back per batch). --realtime paces the ticks\n"
    "to the wall clock (latency figures in the summary). --fault ctrl-freeze@TICK stops\n"
    "the controller process at TICK (the simulator must brake the arm and report it);\n"
    "sim-vanish@TICK ends the simulator at TICK (the controller must brake to rest on its\n"
    "own clock). With a fault the run succeeds when that response happened.\n"
    "--experiments runs the tilt paper's twelve experiments, each uncompensated and\n"
    "compensated about the pendulum mass and about the base, through the simulation and\n"
    "writes DIR/experiments.md|json: the controller's predicted peaks beside the plant's.\n"
    "--relay-as-shipped starts the relay without the project's socket shim (Nagle's\n"
    "algorithm on, all interfaces): for measuring it, inside `unshare -n` only.\n"
    "Every process started is ended by its pid on success, failure and Ctrl-C.\n"
    "exit: 0 run finished (or the fault's response seen), 1 run failed, 2 bad input,\n"
    "      3 run finished with a joint limit, unreachable pose or speed violation flagged\n";

namespace {

std::string read_file(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

namespace {

// The executables of a run, beside the slosh tool.
struct SimPrograms {
    std::string shim, ctrl, sim;
    explicit SimPrograms(const std::string &build, bool shim_on)
    {
        const std::string bin = sim_tool_dir();
        shim = shim_on ? std::filesystem::weakly_canonical(bin + "/../lib/libslosh_relay_shim.so").string() : "";
        ctrl = bin + "/slosh-ctrl-node-" + build;
        sim = bin + "/slosh-arm-sim";
        for (const std::string &p : {shim, ctrl, sim})
            if (!p.empty() && ::access(p.c_str(), R_OK) != 0) throw std::runtime_error("sim: " + p + " missing (build the project)");
    }
};

// One run through the relay: the controller node and the simulator started,
// waited for and ended by pid; the log and scenario left in `dir`.
SimRunInfo run_once(const SimScenario &s, const std::string &build, const std::string &fault, const SimPrograms &prog,
                    const LcmRelay &relay, TempDir &dir, std::string *log_path, std::string *scenario_path)
{
    const std::string scen = dir.file("scenario.json"), report = dir.file("report.json"), log = dir.file("run.lcmlog");
    ::unlink(report.c_str());
    ::unlink(log.c_str());
    write_file_atomic(scen, json_text(sim_scenario_json(s)));
    const size_t at = fault.find('@');
    const std::string fault_name = fault.substr(0, at), fault_tick = at == std::string::npos ? "" : fault.substr(at + 1);
    std::vector<std::string> ctrl_args = {prog.ctrl, "--url", relay.url(), "--start-timeout-s", "30"};
    if (!s.law.empty()) {
        // The law's knot table for the controller (the planner's law.csv as the player's table).
        const std::string table = dir.file("law.bin");
        std::ofstream out(table, std::ios::binary);
        write_law_binary(out, law_table_from_csv(s.law));
        out.close();
        if (!out) throw std::runtime_error("sim: cannot write the law table");
        ctrl_args.insert(ctrl_args.end(), {"--law", table, "--law-tick", "1"});
    }
    ChildProcess ctrl(ctrl_args, dir.file("ctrl.log"));
    std::vector<std::string> sim_args = {prog.sim, "--url", relay.url(), "--scenario", scen, "--report", report, "--log", log};
    if (fault_name == "ctrl-freeze") {
        sim_args.insert(sim_args.end(), {"--freeze-ctrl-pid", std::to_string(ctrl.pid()), "--freeze-at-tick", fault_tick});
    } else if (fault_name == "sim-vanish") {
        sim_args.insert(sim_args.end(), {"--vanish-at-tick", fault_tick});
    }
    ChildProcess sim(sim_args, dir.file("sim.log"));
    const double budget = 60.0 + 20.0 * s.max_seconds;
    if (!sim.wait(budget)) {
        sim.stop();
        throw std::runtime_error("sim: the simulator did not finish within " + std::to_string(static_cast<int>(budget)) + " s");
    }
    // The controller ends by itself: DONE after the finish step, or its braked
    // stop when the simulator vanished (silence + braking: a few seconds).
    if (!ctrl.wait(fault_name == "sim-vanish" ? 60.0 : 10.0)) ctrl.stop();
    if (::access(report.c_str(), R_OK) != 0)
        throw std::runtime_error("sim: the simulator wrote no report (exit " + std::to_string(sim.exit_code()) +
                                 "): " + sim.log_tail(3));
    SimRunInfo info;
    info.scenario = s;
    info.build = build;
    info.tilt = !s.setpoints.empty() && s.setpoints.front().sp.tilt == 1;
    info.pivot_at_pendulum = s.ctrl.centre_at_pendulum == 1;
    info.fault = fault;
    info.sim_exit = sim.exit_code();
    info.ctrl_exit = ctrl.exit_code();
    info.ctrl_log = ctrl.log_tail(4);
    info.report = parse_json(read_file(report), "report.json");
    *log_path = log;
    *scenario_path = scen;
    return info;
}

// --render: the renderer node on the run's log; its figures join the summary
// (camera_rms_error_m, camera_peak_error_m, frames), its files DIR/render/.
void render_run(OutputTransaction &txn, const std::string &out_dir, TempDir &dir, const std::string &log,
                const std::string &scen, SimRunInfo &info)
{
    const std::string exe = sim_tool_dir() + "/slosh-render", rdir = dir.file("render");
    if (::access(exe.c_str(), X_OK) != 0) throw std::runtime_error("sim: " + exe + " missing (build the project)");
    std::filesystem::create_directories(rdir);
    ChildProcess r({exe, "--log", log, "--scenario", scen, "--out-dir", rdir}, dir.file("render.log"));
    if (!r.wait(60.0 + 2.0 * info.scenario.max_seconds * 60.0)) r.stop();
    if (r.exit_code() != 0)
        throw std::runtime_error("sim: the renderer failed (exit " + std::to_string(r.exit_code()) + "): " + r.log_tail(3));
    const Json j = parse_json(read_file(rdir + "/render_summary.json"), "render_summary.json");
    for (const char *k : {"camera_rms_error_m", "camera_peak_error_m", "frames"}) info.report[k] = j.at(k);
    for (const auto &e : std::filesystem::recursive_directory_iterator(rdir)) {
        if (!e.is_regular_file()) continue;
        const std::filesystem::path rel = std::filesystem::relative(e.path(), rdir);
        txn.folder("--out-dir", (std::filesystem::path(out_dir) / "render" / rel.parent_path()).string());
        std::ifstream in(e.path(), std::ios::binary);
        txn.stream("--out-dir", out_dir + "/render/" + rel.string()) << in.rdbuf();
    }
    std::filesystem::remove_all(rdir);
}

double plant_peak(const SimRunInfo &i) { return i.report["containers"][0]["plant_peak_m"].get<double>(); }
double predicted_peak(const SimRunInfo &i) { return i.report["containers"][0]["predicted_peak_m"].get<double>(); }

// The tilt paper's twelve experiments, uncompensated and compensated about the
// pendulum mass and about the base centre, each through the simulation:
// the controller's predicted peak beside the reference plant's.
int run_experiments(const std::string &build, int batch, const std::string &out_dir, const SimPrograms &prog)
{
    OutputTransaction txn;
    txn.folder("--out-dir", out_dir);
    TempDir dir("slosh_sim_");
    LcmRelay relay(prog.shim, dir.file("relay.log"));
    std::string md =
        "| path | T_e [s] | NC predicted / plant [mm] | C-pen predicted / plant [mm] | C-pen plant / NC plant | "
        "C-base predicted / plant [mm] | C-base plant / NC plant | measured NC / C [mm] |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    Json rows = Json::array();
    bool ok = true;
    int row = 0;
    std::string last_path;
    for (const TiltExperiment &e : tilt_paper_experiments()) {
        row = e.path == last_path ? row + 1 : 1;
        last_path = e.path;
        double pred[3], plant[3];
        for (int mode = 0; mode < 3; ++mode) {
            SimScenario s = tilt_paper_sim_scenario(e.path, mode != 0, mode == 1, row);
            s.batch = batch;
            std::string log, scen;
            const SimRunInfo info = run_once(s, build, "", prog, relay, dir, &log, &scen);
            const SimOutcome o = sim_outcome(info);
            if (!o.ok) {
                ok = false;
                std::fprintf(stderr, "slosh sim: %s row %d mode %d: %s\n", e.path.c_str(), row, mode, o.message.c_str());
                pred[mode] = plant[mode] = std::nan("");
                continue;
            }
            pred[mode] = predicted_peak(info);
            plant[mode] = plant_peak(info);
        }
        char b[512];
        std::snprintf(b, sizeof b, "| %s | %.2f | %.2f / %.2f | %.2f / %.2f | %.1f %% | %.2f / %.2f | %.1f %% | %.1f / %.1f |\n",
                      e.path.c_str(), e.duration, 1e3 * pred[0], 1e3 * plant[0], 1e3 * pred[1], 1e3 * plant[1],
                      100 * plant[1] / plant[0], 1e3 * pred[2], 1e3 * plant[2], 100 * plant[2] / plant[0], e.table_eta_nc,
                      e.table_eta_c);
        md += b;
        std::fputs(b, stdout);
        std::fflush(stdout);
        if (std::isfinite(plant[0]) && std::isfinite(plant[1]) && std::isfinite(plant[2]))
            rows.push_back(Json{{"path", e.path},
                                {"duration_s", e.duration},
                                {"predicted_peak_m", {pred[0], pred[1], pred[2]}},
                                {"plant_peak_m", {plant[0], plant[1], plant[2]}}});
    }
    txn.stream("--out-dir", out_dir + "/experiments.md") << md;
    txn.stream("--out-dir", out_dir + "/experiments.json")
        << json_text(Json{{"build", build}, {"modes", {"uncompensated", "pivot at the pendulum", "pivot at the base"}}, {"rows", rows}});
    txn.commit();
    return ok ? 0 : 1;
}

}  // namespace

int cmd_sim(const std::vector<std::string> &argv)
{
    CommandLine cl(kSimHelp);
    std::string scenario_name = "line", build = "float", tilt = "on", out_dir, plant = "pmsd", fault, law_dir;
    bool pivot = false, realtime = false, render = false;
    int containers = 1, batch = 1, row = 1;
    double spacing = 0.15;
    cl.text("scenario", scenario_name, "NAME");
    cl.integer("row", row, 1, 4, "ROW");
    cl.text("law", law_dir, "DIR");
    cl.text("build", build, "BUILD");
    cl.text("tilt", tilt, "on|off");
    cl.flag("pivot-at-pendulum", pivot);
    cl.integer("containers", containers, 1, kSimMaxContainers, "N");
    cl.number("spacing", spacing, "D", false);
    cl.text("plant", plant, "MODEL");
    cl.integer("batch", batch, 1, 100, "K");
    cl.flag("realtime", realtime);
    cl.text("fault", fault, "NAME@TICK");
    bool experiments = false, relay_as_shipped = false;
    cl.flag("experiments", experiments);
    cl.flag("relay-as-shipped", relay_as_shipped);
    cl.flag("render", render);
    cl.required("out-dir", out_dir, "DIR");
    cl.parse(argv);
    if (build != "float" && build != "double" && build != "fixed") throw UsageError("--build must be float, double or fixed");
    if (tilt != "on" && tilt != "off") throw UsageError("--tilt must be on or off");
    if (plant != "pmsd" && plant != "pmd" && plant != "pen") throw UsageError("--plant must be pmsd, pmd or pen");
    if (!(spacing >= 0.0 && spacing <= 1.0)) throw UsageError("--spacing must be in 0..1 m");
    if (scenario_name != "line" && scenario_name != "planar" && scenario_name != "3d" && scenario_name != "law")
        throw UsageError("--scenario must be line, planar, 3d or law");
    if ((scenario_name == "law") != !law_dir.empty()) throw UsageError("--scenario law and --law DIR go together");
    if (pivot && tilt == "off") throw UsageError("--pivot-at-pendulum needs --tilt on");
    std::string fault_name;
    long fault_tick = -1;
    if (!fault.empty()) {
        const size_t at = fault.find('@');
        fault_name = fault.substr(0, at);
        if (at == std::string::npos || (fault_name != "ctrl-freeze" && fault_name != "sim-vanish"))
            throw UsageError("--fault must be ctrl-freeze@TICK or sim-vanish@TICK");
        fault_tick = static_cast<long>(parse_number("fault", fault.substr(at + 1)));
        if (fault_tick < 0 || fault_tick > 10000000) throw UsageError("--fault: TICK must be in 0..1e7");
        fault = fault_name + "@" + std::to_string(fault_tick);
    }

    SimScenario s = scenario_name == "law" ? law_sim_scenario(law_dir) : tilt_paper_sim_scenario(scenario_name, tilt == "on", pivot, row);
    s.containers = containers;
    s.spacing = spacing;
    s.plant_model = plant;
    s.batch = batch;
    s.realtime = realtime;

    const SimPrograms prog(build, !relay_as_shipped);
    if (experiments) return run_experiments(build, batch, out_dir, prog);
    OutputTransaction txn;
    txn.folder("--out-dir", out_dir);
    TempDir dir("slosh_sim_");
    LcmRelay relay(prog.shim, dir.file("relay.log"));
    std::string log, scen;
    SimRunInfo info = run_once(s, build, fault, prog, relay, dir, &log, &scen);
    SimOutcome outcome = sim_outcome(info);
    if (render) render_run(txn, out_dir, dir, log, scen, info);

    write_sim_outputs(txn, out_dir, info, outcome, log, scen);
    if (info.report.value("ticks", 0L) > 0) export_run_tables(txn, "--out-dir", out_dir, log);
    txn.commit();
    std::fputs(sim_summary_text(info, outcome).c_str(), stdout);
    if (!outcome.ok) {
        std::fprintf(stderr, "slosh sim: %s\n", outcome.message.c_str());
        return 1;
    }
    return outcome.limits_flagged ? 3 : 0;
}

}  // namespace slosh
