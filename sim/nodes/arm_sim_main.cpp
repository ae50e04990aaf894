// arm_sim_main.cpp - slosh-arm-sim: the simulated arm, tray and liquid plant as an LCM node.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "arm_sim_node.hpp"
#include "atomic_file.hpp"
#include "motion_csv.hpp"
#include "node_common.h"

namespace {

void usage(FILE *f)
{
    std::fprintf(f,
                 "usage: slosh-arm-sim --url tcpq://127.0.0.1:PORT --scenario FILE --report FILE [--log FILE]\n"
                 "                     [--start-timeout-s S] [--vanish-at-tick N] [--freeze-ctrl-pid PID --freeze-at-tick N]\n"
                 "\n"
                 "The Comau Smart-Six with its tray and the reference liquid plant, owner of the\n"
                 "lockstep clock of a simulation run (started by `slosh sim`). Reads the run's\n"
                 "scenario.json, drives a controller node tick by tick, writes every message to the\n"
                 "LCM log and the run's figures to the report (JSON).\n"
                 "\n"
                 "  --url URL              tcpq://127.0.0.1:PORT (LCM relay) or memq://; never multicast\n"
                 "  --scenario FILE        the run (scenario.json written by slosh sim)\n"
                 "  --report FILE          figures of the run (JSON)\n"
                 "  --log FILE             LCM log of the run (event log format)\n"
                 "  --start-timeout-s S    wait this long for the controller (default 30)\n"
                 "  --vanish-at-tick N     fault injection: stop without finishing at tick N\n"
                 "  --freeze-ctrl-pid PID  fault injection: SIGSTOP this controller process ...\n"
                 "  --freeze-at-tick N     ... at tick N\n"
                 "\n"
                 "exit: 0 run finished, 2 bad arguments or scenario, 3 handshake, 4 controller silent\n"
                 "      (arm braked) or vanished, 5 connection lost, 6 plant or arm failure\n");
}

bool parse_long(const char *s, long lo, long hi, long *out)
{
    char *end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end != '\0' || v < lo || v > hi) return false;
    *out = v;
    return true;
}

}  // namespace

int main(int argc, char **argv)
{
    std::string url, scenario_path, report_path, log_path;
    slosh::sim::SimNodeOptions opt;
    long pid = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "slosh-arm-sim: %s needs a value (or is unknown); see --help\n", a.c_str());
            return 2;
        }
        const char *v = argv[++i];
        long n = 0;
        if (a == "--url") url = v;
        else if (a == "--scenario") scenario_path = v;
        else if (a == "--report") report_path = v;
        else if (a == "--log") log_path = v;
        else if (a == "--start-timeout-s" && parse_long(v, 1, 3600, &n)) opt.start_timeout = static_cast<double>(n);
        else if (a == "--vanish-at-tick" && parse_long(v, 0, 100000000, &n)) opt.vanish_at_tick = n;
        else if (a == "--freeze-at-tick" && parse_long(v, 0, 100000000, &n)) opt.freeze_ctrl_at_tick = n;
        else if (a == "--freeze-ctrl-pid" && parse_long(v, 1, 1L << 30, &pid)) opt.ctrl_pid = static_cast<int>(pid);
        else {
            std::fprintf(stderr, "slosh-arm-sim: bad option or value: %s %s; see --help\n", a.c_str(), v);
            return 2;
        }
    }
    if (scenario_path.empty() || report_path.empty()) {
        std::fprintf(stderr, "slosh-arm-sim: --scenario and --report are required; see --help\n");
        return 2;
    }
    char why[160];
    if (!slosh_node_url_allowed(url.c_str(), why, sizeof why)) {
        std::fprintf(stderr, "slosh-arm-sim: %s\n", why);
        return 2;
    }
    slosh::SimScenario scenario;
    try {
        scenario = slosh::sim_scenario_from_json(slosh::parse_json(slosh::read_text_file(scenario_path), scenario_path),
                                                 scenario_path);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "slosh-arm-sim: %s\n", e.what());
        return 2;
    }
    lcm_t *lcm = slosh_node_lcm_create(url.c_str(), why, sizeof why);
    if (lcm == nullptr) {
        std::fprintf(stderr, "slosh-arm-sim: %s: %s\n", url.c_str(), why);
        return 5;
    }
    lcm_t *log = nullptr;
    if (!log_path.empty()) {
        log = lcm_create(("file://" + log_path + "?mode=w").c_str());
        if (log == nullptr) {
            std::fprintf(stderr, "slosh-arm-sim: cannot write the log %s\n", log_path.c_str());
            lcm_destroy(lcm);
            return 2;
        }
    }
    const slosh::sim::SimReport r = slosh::sim::run_arm_sim(lcm, log, scenario, opt);
    if (log) lcm_destroy(log);
    lcm_destroy(lcm);
    try {
        slosh::write_file_atomic(report_path, slosh::json_text(slosh::sim::sim_report_json(r)));
    } catch (const std::exception &e) {
        std::fprintf(stderr, "slosh-arm-sim: %s\n", e.what());
        return 2;
    }
    if (!r.failure.empty()) std::fprintf(stderr, "slosh-arm-sim: %s\n", r.failure.c_str());
    return r.exit_code;
}
