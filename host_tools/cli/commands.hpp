// commands.hpp - the slosh tool's sub-commands. Each returns the exit code
// (0 success) and throws UsageError / CsvError for bad input (exit 2), or
// HelpRequested for --help (the text goes to standard output, exit 0).
#pragma once

#include <string>
#include <vector>

namespace slosh {

int cmd_params(const std::vector<std::string> &args);
int cmd_estimate(const std::vector<std::string> &args);
int cmd_validate(const std::vector<std::string> &args);
int cmd_bench(const std::vector<std::string> &args);
int cmd_demo(const std::vector<std::string> &args);
int cmd_online(const std::vector<std::string> &args);
int cmd_experiments(const std::vector<std::string> &args);
int cmd_pil(const std::vector<std::string> &args);
int cmd_fixed_config(const std::vector<std::string> &args);
int cmd_sim(const std::vector<std::string> &args);
int cmd_log(const std::vector<std::string> &args);
int cmd_render(const std::vector<std::string> &args);
int cmd_plan(const std::vector<std::string> &args);
int cmd_hil(const std::vector<std::string> &args);
int cmd_law(const std::vector<std::string> &args);

extern const char *const kParamsHelp;
extern const char *const kEstimateHelp;
extern const char *const kValidateHelp;
extern const char *const kBenchHelp;
extern const char *const kDemoHelp;
extern const char *const kOnlineHelp;
extern const char *const kExperimentsHelp;
extern const char *const kPilHelp;
extern const char *const kFixedConfigHelp;
extern const char *const kSimHelp;
extern const char *const kLogHelp;
extern const char *const kRenderHelp;

class OutputTransaction;
// The folder of the slosh executable (and of the node executables beside it).
std::string sim_tool_dir();
// Stages DIR/{heights,tracking,joints}.{csv,png} from a simulation log.
void export_run_tables(OutputTransaction &txn, const std::string &what, const std::string &dir, const std::string &log);
extern const char *const kPlanHelp;
extern const char *const kHilHelp;
extern const char *const kLawHelp;

}  // namespace slosh
