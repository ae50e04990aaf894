// cmd_log.cpp - `slosh log`: an LCM log of a simulation run as CSV tables and
// PNG plots (through slosh-log-export, the node that reads LCM logs).
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "child_process.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "sim_plots.hpp"
#include "smart_six.hpp"
#include "temp_dir.hpp"

namespace slosh {

const char *const kLogHelp =
    "usage: slosh log LOG --out-dir DIR\n"
    "\n"
    "Turns the LCM log of a simulation run (slosh sim writes DIR/run.lcmlog) into CSV\n"
    "tables and PNG plots: DIR/heights.csv|png (the reference plant's sloshing height of\n"
    "every container against the controller's prediction), DIR/tracking.csv|png (the\n"
    "arm's position and orientation tracking error), DIR/joints.csv|png (joint positions\n"
    "against the Smart-Six limits, velocities, saturation flags). Every message is\n"
    "decoded and validated; a log with damaged or invalid messages gives exit code 2\n"
    "and no output.\n";

std::string sim_tool_dir()
{
    std::error_code ec;
    const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("cannot find the tool's own folder");
    return p.parent_path().string();
}

void export_run_tables(OutputTransaction &txn, const std::string &what, const std::string &dir, const std::string &log)
{
    const std::string exe = sim_tool_dir() + "/slosh-log-export";
    if (::access(exe.c_str(), X_OK) != 0) throw std::runtime_error(exe + " missing (build the project)");
    TempDir tmp("slosh_log_");
    const std::string tables = tmp.path();
    for (const char *n : {"heights.csv", "tracking.csv", "joints.csv"}) tmp.file(n);
    ChildProcess p({exe, log, tables}, tmp.file("export.out"));
    if (!p.wait(300)) {
        p.stop();
        throw std::runtime_error("slosh-log-export did not finish");
    }
    if (p.exit_code() == 2 || p.exit_code() == 3)
        throw InputError(log + ": not a usable simulation log: " + p.log_tail(2));
    if (p.exit_code() != 0) throw std::runtime_error("slosh-log-export failed: " + p.log_tail(2));
    std::array<JointRange, 6> lim;
    const robot::SmartSix arm = robot::SmartSix::standard();
    for (size_t j = 0; j < 6; ++j) lim[j] = {arm.limits()[j].lo, arm.limits()[j].hi, arm.limits()[j].vmax};
    write_sim_plots(txn, what, dir, tables, lim);
}

int cmd_log(const std::vector<std::string> &argv)
{
    if (argv.empty() || argv[0].empty() || argv[0][0] == '-') {
        CommandLine help(kLogHelp);
        help.parse(argv);  // --help, or the usage error
        throw UsageError("slosh log needs the LOG file first");
    }
    const std::string log = argv[0];
    CommandLine cl(kLogHelp);
    std::string out_dir;
    cl.required("out-dir", out_dir, "DIR");
    cl.parse(std::vector<std::string>(argv.begin() + 1, argv.end()));
    if (::access(log.c_str(), R_OK) != 0) throw InputError(log + ": cannot read the log");
    OutputTransaction txn;
    txn.input(log);
    txn.folder("--out-dir", out_dir);
    export_run_tables(txn, "--out-dir", out_dir, log);
    txn.commit();
    std::printf("wrote %s/{heights,tracking,joints}.{csv,png}\n", out_dir.c_str());
    return 0;
}

}  // namespace slosh
