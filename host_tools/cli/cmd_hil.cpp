// cmd_hil.cpp - `slosh hil`: the HIL image on a board (or under QEMU) in the
// controller's place, the LCM simulation (arm + plant) as its plant, faults
// injected on the host side of the link; summary, log and the run's verdict.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "atomic_file.hpp"
#include "child_process.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "json.hpp"
#include "law_source.hpp"
#include "lcm_relay.hpp"
#include "line_scenario.hpp"
#include "motion_csv.hpp"
#include "pil_bridge.hpp"
#include "planner_builtin.hpp"
#include "sim_scenario.hpp"
#include "target_link.hpp"
#include "temp_dir.hpp"

namespace slosh {

const char *const kHilHelp =
    "usage: slosh hil (--port DEV [--baud B] | --qemu [--qemu-shift N]) [--build float|fixed]\n"
    "                 [--scenario line|planar|law [--law DIR]]\n"
    "                 [--ticks N] [--fault NAME[,NAME...]] [--plan-tolerance M] [--elf IMAGE] --out-dir DIR\n"
    "\n"
    "Hardware in the loop: the HIL image (firmware/mcu/hil_main.c: the controller tick on the\n"
    "board's own 1 kHz SysTick, the framed link over UART0, a watchdog) talks to slosh-hil-bridge\n"
    "over a serial link; the bridge plays the controller towards slosh-arm-sim (Smart-Six arm, tray,\n"
    "reference liquid plant) through the LCM relay, and the board's outputs pace the simulation.\n"
    "--port DEV opens a serial device in raw mode (8N1, --baud, default 921600); --qemu runs the\n"
    "image under qemu-system-arm -M mps2-an386 with its UART on a loopback TCP port; its clock is\n"
    "instruction-counted (-icount shift=N: 2^N ns per instruction, --qemu-shift, default 4, i.e.\n"
    "62.5 million instructions per second, about a 72 MHz Cortex-M3/M4) and aligned to the wall\n"
    "clock (align=on, sleep=on), so a tick overruns only when its own instructions do not fit the\n"
    "millisecond. The bridge first asks the board for its status: silence or another HIL protocol\n"
    "version is refused (exit 2). Scenarios: line (the built-in 0.5 m line with a 180 deg turn, back and\n"
    "forth) and planar (a 0.25 m square), repeated to fill --ticks (default 60000) board ticks, and law\n"
    "(the image's built-in planned law, firmware/generated/slosh_builtin_law_*.c, planned afresh as\n"
    "`slosh pil --scenario law` does: the bridge sends LAW_START before the simulation steps, and the\n"
    "board re-initialises in the law's configuration; the simulator starts the arm at the law's start\n"
    "pose, a tick-0 setpoint turns tilt compensation off, and the bridge has the law started at plant\n"
    "tick 100 or just after. The verdict adds the played law against the plan: every OUTPUT sample\n"
    "(every 10th board tick) from the law's start, rotation centre and gamma within --plan-tolerance\n"
    "(m, rad; default 1e-6) of the plan's row, the law flag on the plan's ticks, the board at rest\n"
    "at the end (the board checks the table at boot and starts it within a tick, so the law's start\n"
    "is held to the same deadline as every tick). No --fault with law; DIR/law.csv). With --law DIR\n"
    "the law is a `slosh plan` folder's (one container at the tray origin) instead: the bridge loads it\n"
    "and the configuration it plays under into the board over the link first (LAW_LOAD frames; the\n"
    "board checks the table a segment per tick and re-initialises in it), then plays it as above; a\n"
    "plan the board refuses (an image above 24 KiB, about 370 knots or 3.7 s; a configuration it\n"
    "rejects) is bad input (exit 2). The board's own overruns until the load ends are the configuration's,\n"
    "reported under \"law\"/\"load\" in summary.json and not counted against the run.\n"
    "--fault injects, one after another from tick 700: corrupt, drop, duplicate, reorder, delay,\n"
    "freeze, cut, host-restart, board-reset (each with its expected response: see the README).\n"
    "Writes DIR/summary.json (ticks, deadline_overruns, missed_periods, frames_bad, timeouts, stopped_within_limits,\n"
    "round-trip latency, tick rate, every counter against its expected value), DIR/run.lcmlog,\n"
    "DIR/scenario.json, DIR/bridge.json and DIR/sim.json.\n"
    "exit: 0 the run met its expected outcome, 1 it did not (or failed), 2 bad input\n";

namespace {

const std::set<std::string> kFaults = {"corrupt", "drop",   "duplicate",    "reorder",    "delay",
                                       "freeze",  "cut",    "host-restart", "board-reset"};
const std::set<std::string> kOutageFaults = {"cut", "host-restart", "board-reset"};

std::string exe_dir()
{
    std::error_code ec;
    const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("hil: cannot find the tool's own folder");
    return p.parent_path().string();
}

std::string slurp(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// Plant tick at or after which the bridge has the board start its law.
constexpr long kHilLawTick = 100;

// The built-in law, or the law of the `slosh plan` folder `plan_dir`, as a
// run (law.csv written to `law_path`, the law's configuration and start pose,
// tilt compensation off at tick 0), resting until the board has run `ticks`
// ticks.
SimScenario hil_law_scenario(const std::string &law_path, long ticks, const std::string &plan_dir)
{
    std::string csv;
    slosh_container container;
    if (plan_dir.empty()) {
        const planner::BuiltinLaw plan = planner::builtin_law();
        csv = plan.law_csv;
        container = plan.spec.container;
    } else {
        container = read_plan_container(plan_dir + "/plan.json");
        csv = read_text_file(plan_dir + "/law.csv");
    }
    write_file_atomic(law_path, csv);
    SimScenario s = law_sim_scenario(law_path, container);
    const long law_ticks = static_cast<long>(parse_numeric_csv(csv, law_path).rows.size());
    s.batch = 10;
    s.rest_seconds = std::max(1.0, static_cast<double>(ticks - kHilLawTick - law_ticks) * 1e-3 + 0.2);
    s.max_seconds = static_cast<double>(ticks) * 1e-3 + 30;
    s.answer_timeout = 2.0;
    return s;
}

// The board's built-in configuration, its setpoints repeated over `ticks`.
SimScenario hil_scenario(const std::string &name, long ticks)
{
    SimScenario s;
    s.name = name;
    s.ctrl = line_scenario_config();
    const slosh_setpoint line = line_scenario_setpoint();
    std::vector<slosh_setpoint> legs;
    slosh_setpoint home = line;
    for (int i = 0; i < 3; ++i) home.target[i] = s.ctrl.initial_position[i];
    home.gamma = s.ctrl.initial_gamma;
    if (name == "line") {
        legs = {line, home};
    } else {
        const double d = 0.25, corner[4][2] = {{d, 0}, {d, d}, {0, d}, {0, 0}};
        for (const auto &c : corner) {
            slosh_setpoint p = home;
            p.target[0] += c[0];
            p.target[1] += c[1];
            legs.push_back(p);
        }
    }
    const long period = 3000;
    for (long t = 0, i = 0; t + 3000 <= ticks; t += period, ++i) s.setpoints.push_back({t, legs[static_cast<size_t>(i) % legs.size()]});
    if (s.setpoints.empty()) s.setpoints.push_back({0, legs[0]});
    s.batch = 10;
    // Rest until the board has run `ticks` ticks (a move takes about 2 s).
    s.rest_seconds = std::max(1.5, static_cast<double>(ticks - s.setpoints.back().tick) * 1e-3 - 1.0);
    s.max_seconds = static_cast<double>(ticks) * 1e-3 + 30;
    s.answer_timeout = 2.0;
    centre_workspace(s);
    return s;
}

}  // namespace

int cmd_hil(const std::vector<std::string> &argv)
{
    CommandLine cl(kHilHelp);
    std::string port, build = "float", scenario = "line", faults, out_dir, elf, law_dir;
    double plan_tol = 1e-6;
    int baud = 921600;
    int ticks = 60000;
    bool qemu = false;
    int qemu_shift = 4;
    cl.text("port", port, "DEV");
    cl.integer("baud", baud, 1, 100000000, "B");
    cl.flag("qemu", qemu);
    cl.integer("qemu-shift", qemu_shift, 1, 8, "N");
    cl.text("build", build, "BUILD");
    cl.text("scenario", scenario, "NAME");
    cl.text("law", law_dir, "DIR");
    cl.integer("ticks", ticks, 1000, 100000000, "N");
    cl.text("fault", faults, "NAME[,NAME...]");
    cl.text("elf", elf, "IMAGE");
    const CLI::Option *o_ptol = cl.number("plan-tolerance", plan_tol, "M", true);
    cl.required("out-dir", out_dir, "DIR");
    cl.parse(argv);
    if (qemu == !port.empty()) throw UsageError("give exactly one of --port DEV and --qemu");
    if (build != "float" && build != "fixed") throw UsageError("--build must be float or fixed");
    if (scenario != "line" && scenario != "planar" && scenario != "law") throw UsageError("--scenario must be line, planar or law");
    const bool law = scenario == "law";
    if (law && !faults.empty()) throw UsageError("--fault goes with --scenario line or planar");
    if (given(o_ptol) && !law) throw UsageError("--plan-tolerance goes with --scenario law");
    if (!law_dir.empty() && !law) throw UsageError("--law goes with --scenario law");
    if (!law_dir.empty()) check_file_name("--law", law_dir);
    if (serial_speed(baud) == 0) throw UsageError("--baud " + std::to_string(baud) + " is not a serial rate (9600 ... 4000000, e.g. 115200, 921600)");
    std::vector<std::string> fault_list;
    bool outage = false;
    {
        std::stringstream ss(faults);
        std::string f;
        while (std::getline(ss, f, ',')) {
            if (kFaults.count(f) == 0)
                throw UsageError("--fault: unknown fault '" + f + "' (corrupt, drop, duplicate, reorder, delay, freeze, cut, host-restart, board-reset)");
            fault_list.push_back(f);
            outage = outage || kOutageFaults.count(f) > 0;
        }
        if (!faults.empty() && faults.back() == ',') throw UsageError("--fault: empty element");
    }
    if (!port.empty()) {
        check_file_name("--port", port);
        std::unique_ptr<TargetLink> probe = open_serial_link(port, baud);  // InputError: exit 2
    }
    if (qemu) {
        if (elf.empty()) elf = build == "fixed" ? "build/arm-m4f/slosh_hil_q31.elf" : "build/arm-m4f/slosh_hil.elf";
        check_file_name("--elf", elf);
        const std::string problem = pil_image_problem(elf);
        if (!problem.empty()) throw UsageError("--elf: " + elf + ": " + problem + " (build the arm-m4f preset)");
    }
    if (fault_list.size() * 2500 + 3000 > static_cast<size_t>(ticks))
        throw UsageError("--ticks: " + std::to_string(fault_list.size()) + " faults need at least " +
                         std::to_string(fault_list.size() * 2500 + 3000) + " ticks");

    OutputTransaction txn;
    txn.folder("--out-dir", out_dir);
    TempDir dir("slosh_hil_");
    const SimScenario s = law ? hil_law_scenario(dir.file("law.csv"), ticks, law_dir) : hil_scenario(scenario, ticks);
    const std::string scen = dir.file("scenario.json"), sim_report = dir.file("sim.json"), bridge_report = dir.file("bridge.json"),
                      log = dir.file("run.lcmlog");
    write_file_atomic(scen, json_text(sim_scenario_json(s)));
    const std::string bin = exe_dir();
    const std::string shim = std::filesystem::weakly_canonical(bin + "/../lib/libslosh_relay_shim.so").string();
    const std::string bridge_exe = bin + "/slosh-hil-bridge", sim_exe = bin + "/slosh-arm-sim";
    for (const std::string &p : {shim, bridge_exe, sim_exe})
        if (::access(p.c_str(), R_OK) != 0) throw std::runtime_error("hil: " + p + " missing (build the project)");

    std::unique_ptr<ChildProcess> board;
    std::string link = port;
    if (qemu) {
        const int p = free_loopback_port();
        link = "tcp:" + std::to_string(p);
        board = std::make_unique<ChildProcess>(
            std::vector<std::string>{"qemu-system-arm", "-M", "mps2-an386", "-icount", "shift=" + std::to_string(qemu_shift) + ",align=on,sleep=on", "-display", "none", "-monitor", "none", "-serial",
                                     "tcp:127.0.0.1:" + std::to_string(p) + ",server=on,wait=on,nodelay=on", "-kernel",
                                     std::filesystem::absolute(elf).string()},
            dir.file("qemu.log"));
    }
    LcmRelay relay(shim, dir.file("relay.log"));
    std::vector<std::string> bargs = {bridge_exe, "--url", relay.url(), "--port", link, "--baud", std::to_string(baud), "--build", build,
                                      "--ticks", std::to_string(ticks), "--report", bridge_report};
    if (!fault_list.empty()) bargs.insert(bargs.end(), {"--faults", faults});
    if (law) {
        char tol[32];
        std::snprintf(tol, sizeof tol, "%.17g", plan_tol);
        bargs.insert(bargs.end(), {"--law-scenario", scen, "--law-source", law_dir.empty() ? "builtin" : "load", "--law-tick",
                                   std::to_string(kHilLawTick), "--plan-tolerance", tol});
    }
    ChildProcess bridge(bargs, dir.file("bridge.log"));
    ChildProcess sim({sim_exe, "--url", relay.url(), "--scenario", scen, "--report", sim_report, "--log", log}, dir.file("sim.log"));
    const double budget = 90.0 + 3.0 * static_cast<double>(ticks) * 1e-3;
    if (!bridge.wait(budget)) bridge.stop();
    if (!sim.wait(outage ? 10.0 : 30.0)) sim.stop();
    if (board) board->stop(0.5);

    if (::access(bridge_report.c_str(), R_OK) != 0 && bridge.exit_code() == 2)
        throw InputError("hil: " + bridge.log_tail(1));  // the board refused: no such board, another protocol
    if (::access(bridge_report.c_str(), R_OK) != 0)
        throw std::runtime_error("hil: the bridge wrote no report (exit " + std::to_string(bridge.exit_code()) + "): " + bridge.log_tail(4));
    const Json br = parse_json(slurp(bridge_report), "bridge.json");
    Json sr = Json::object();
    if (::access(sim_report.c_str(), R_OK) == 0) sr = parse_json(slurp(sim_report), "sim.json");

    // The verdict.
    std::vector<std::string> why;
    if (bridge.exit_code() != 0) why.push_back("the bridge exited with " + std::to_string(bridge.exit_code()) + ": " + br.value("failure", std::string()));
    for (const Json &e : br.at("expected_counters"))
        if (!e.at("ok").get<bool>())
            why.push_back(e.at("counter").get<std::string>() + ": expected " + std::to_string(e.at("expected").get<long>()) + ", seen " +
                          std::to_string(e.at("seen").get<long>()));
    const Json &lim = br.at("limits");
    const bool within = lim.at("violations").get<long>() == 0 && lim.at("non_finite").get<long>() == 0 &&
                        br.at("stops").get<long>() == br.at("stops_at_rest").get<long>();
    if (!within) why.push_back("not stopped within the limits: " + json_text(lim));
    if (br.at("final_moving").get<bool>()) why.push_back("the board was still moving at the end (no clean resume)");
    const long board_ticks = br.at("ticks").get<long>(), plant_ticks = br.at("plant_ticks").get<long>();
    if ((outage ? board_ticks : plant_ticks) < ticks)
        why.push_back("only " + std::to_string(outage ? board_ticks : plant_ticks) + " ticks of " + std::to_string(ticks));
    const int sim_code = sim.exit_code();
    if (outage) {
        if (sim_code != 4 || !sr.contains("events") || sr["events"].value("controller_silent_tick", -1L) < 0)
            why.push_back("the simulator should have braked the arm for a silent controller (exit 4), exit " + std::to_string(sim_code));
    } else if (sim_code != 0) {
        why.push_back("the simulator exited with " + std::to_string(sim_code) + ": " + sim.log_tail(2));
    }
    if (law) {
        const Json &pl = br.at("law");
        if (!pl.at("ok").get<bool>()) why.push_back("the played law against the plan: " + json_text(pl));
    }
    const bool ok = why.empty();
    Json summary{{"ticks", board_ticks},
                 {"deadline_overruns", br.at("deadline_overruns")},
                 {"missed_periods", br.at("missed_periods")},
                 {"frames_bad", br.at("frames_bad")},
                 {"frames_good", br.at("frames_good")},
                 {"timeouts", br.at("timeouts")},
                 {"stopped_within_limits", within},
                 {"round_trip_s", br.at("round_trip_s")},
                 {"tick_rate_hz", br.at("tick_rate_hz")},
                 {"worst_tick_us", br.at("worst_tick_us")},
                 {"timing", br.at("timing")},
                 {"build", build},
                 {"scenario", scenario},
                 {"transport", qemu ? "qemu tcp serial, -icount shift=" + std::to_string(qemu_shift) : port + " at " + std::to_string(baud) + " baud"},
                 {"faults", fault_list},
                 {"expected_counters", br.at("expected_counters")},
                 {"fault_trials", br.at("fault_trials")},
                 {"failed_trials", [&] {
                      Json a = Json::array();
                      for (const Json &t : br.at("trials"))
                          if (!t.at("ok").get<bool>()) a.push_back(t);
                      return a;
                  }()},
                 {"bad_frame_events", br.at("bad_frame_events")},
                 {"board", br.at("board")},
                 {"boots", br.at("boots")},
                 {"plant_ticks", br.at("plant_ticks")},
                 {"sim_exit", sim_code},
                 {"ok", ok},
                 {"problems", why}};
    if (law) summary["law"] = br.at("law");
    txn.stream("--out-dir", out_dir + "/summary.json") << json_text(summary);
    for (const auto &[from, name] : {std::pair<std::string, std::string>{log, "run.lcmlog"}, {scen, "scenario.json"},
                                     {bridge_report, "bridge.json"}, {sim_report, "sim.json"},
                                     {dir.file("law.csv"), "law.csv"}}) {
        std::ifstream in(from, std::ios::binary);
        if (!in) continue;
        txn.stream("--out-dir", out_dir + "/" + name) << in.rdbuf();
    }
    txn.commit();
    const Json &rt = br.at("round_trip_s");
    std::string fault_text = faults.empty() ? "none" : faults;
    if (fault_list.size() > 9) {  // a soak's list: counted by name
        std::map<std::string, int> n;
        for (const std::string &f : fault_list) ++n[f];
        fault_text.clear();
        for (const auto &[name, k] : n) fault_text += (fault_text.empty() ? "" : ", ") + std::to_string(k) + " " + name;
    }
    std::printf("| build | faults | ticks | tick rate [Hz] | overruns | missed periods | worst tick [us] | RTT median / p99 / max [ms] | frames good / bad | timeouts | within limits | outcome |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---|---|---:|---|---|\n");
    std::printf("| %s | %s | %ld | %.1f | %ld | %ld | %.0f | %.2f / %.2f / %.2f | %ld / %ld | %ld | %s | %s |\n", build.c_str(),
                fault_text.c_str(), board_ticks, br.at("tick_rate_hz").get<double>(),
                br.at("deadline_overruns").get<long>(), br.at("missed_periods").get<long>(), br.at("worst_tick_us").get<double>(), 1e3 * rt.at("median").get<double>(),
                1e3 * rt.at("p99").get<double>(), 1e3 * rt.at("max").get<double>(), br.at("frames_good").get<long>(),
                br.at("frames_bad").get<long>(), br.at("timeouts").get<long>(), within ? "yes" : "no", ok ? "ok" : "FAILED");
    {
        const Json &tm = br.at("timing");
        std::printf("\nreceive: at most %ld bytes in a period (budget %ld), %ld periods paced; own overruns %ld (%ld in "
                    "configuration steps)",
                    tm.at("rx_bytes_per_period_worst").get<long>(), tm.at("rx_budget_per_period").get<long>(),
                    tm.at("rx_paced_periods").get<long>(), tm.at("own_overruns").get<long>(),
                    tm.at("configuration_own_overruns").get<long>());
        const char *sep = ":";
        for (const Json &r : tm.at("own_overrun_records")) {
            std::printf("%s boot %ld tick %ld (%ld bytes, began %.0f us late)", sep, r.at("boot").get<long>(), r.at("tick").get<long>(),
                        r.at("rx_bytes").get<long>(), r.at("late_us").get<double>());
            sep = ",";
        }
        std::printf("\n");
    }
    if (law) {
        const Json &pl = br.at("law");
        std::printf("\nlaw started before board tick %ld: %ld OUTPUT samples against the plan, max |position - plan| %.3g m "
                    "(tolerance %.3g), max |gamma - plan| %.3g rad; %ld samples with the law flag (plan %ld)\n",
                    pl.at("start_tick").get<long>(), pl.at("samples").get<long>(), pl.at("max_position_error").get<double>(),
                    plan_tol, pl.at("max_gamma_error").get<double>(), pl.at("law_flag_samples").get<long>(),
                    pl.at("plan_flag_samples").get<long>());
    }
    if (!br.at("fault_trials").empty()) {
        std::printf("\n| fault | trials | with the expected stop, resume and boot |\n|---|---:|---:|\n");
        for (const Json &t : br.at("fault_trials"))
            std::printf("| %s | %ld | %ld |\n", t.at("fault").get<std::string>().c_str(), t.at("trials").get<long>(),
                        t.at("as_expected").get<long>());
        for (const Json &t : br.at("trials"))
            if (!t.at("ok").get<bool>())
                std::printf("trial %ld (%s from board tick %ld): %ld stops, %ld resumes, %ld boots, %ld timeouts, %ld bad frames\n",
                            t.at("index").get<long>(), t.at("fault").get<std::string>().c_str(), t.at("board_tick").get<long>(),
                            t.at("stops").get<long>(), t.at("resumes").get<long>(), t.at("boots").get<long>(),
                            t.at("timeouts").get<long>(), t.at("frames_bad").get<long>());
    }
    if (br.at("frames_bad").get<long>() > 0) {
        std::printf("\nbad frames seen in %ld statuses:", br.at("bad_frame_events_seen").get<long>());
        const char *sep = "";
        for (const Json &e : br.at("bad_frame_events")) {
            std::printf("%s boot %ld tick %ld (crc %ld, truncated %ld, oversized %ld, type %ld, repeated %ld, out of order %ld; %s)", sep,
                        e.at("boot").get<long>(), e.at("tick").get<long>(), e.at("bad_crc").get<long>(), e.at("truncated").get<long>(),
                        e.at("oversized").get<long>(), e.at("bad_type").get<long>(), e.at("repeated").get<long>(),
                        e.at("out_of_order").get<long>(),
                        e.at("fault").get<std::string>().empty() ? "no fault" : e.at("fault").get<std::string>().c_str());
            sep = ",";
        }
        std::printf("\n");
    }
    for (const std::string &w : why) std::fprintf(stderr, "slosh hil: %s\n", w.c_str());
    return ok ? 0 : 1;
}

}  // namespace slosh
