// sim_report.hpp - the outcome of one simulation run (`slosh sim`): what the
// simulator reported, whether the run met its expected outcome, and the
// summary files (summary.json, summary.md) beside its log.
#pragma once

#include <string>

#include "atomic_file.hpp"
#include "json.hpp"
#include "sim_scenario.hpp"

namespace slosh {

struct SimRunInfo {
    SimScenario scenario;
    std::string build;  // float, double, fixed
    bool tilt = true, pivot_at_pendulum = false;
    std::string fault;  // empty, ctrl-freeze@TICK, sim-vanish@TICK
    int sim_exit = -1, ctrl_exit = -1;
    std::string ctrl_log;  // last lines of the controller's output
    Json report;           // the simulator's report.json
};

struct SimOutcome {
    bool ok = false;              // the run met its expected outcome
    bool limits_flagged = false;  // unreachable pose, joint limit or joint speed above its limit
    std::string message;          // why not, or what the fault did
};

SimOutcome sim_outcome(const SimRunInfo &info);
Json sim_summary_json(const SimRunInfo &info, const SimOutcome &o);
std::string sim_summary_text(const SimRunInfo &info, const SimOutcome &o);  // summary.md and stdout

// Stages DIR/summary.json, DIR/summary.md, DIR/scenario.json and DIR/run.lcmlog (copied from log_path).
void write_sim_outputs(OutputTransaction &txn, const std::string &dir, const SimRunInfo &info, const SimOutcome &o,
                       const std::string &log_path, const std::string &scenario_path);

}  // namespace slosh
