// main.cpp - the `slosh` command-line tool.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "input_error.hpp"
#include "text_escape.hpp"

namespace {

const char *const kUsage =
    "usage: slosh <command> [options]    (slosh <command> --help for details)\n"
    "\n"
    "Sloshing-height estimation for open cylindrical containers carried by a robot.\n"
    "commands:\n"
    "  params     equivalent-model parameters of a container (omega_n, l_n, m_n, h_n, zeta_n)\n"
    "  estimate   sloshing height over a motion (paper path or motion CSV) -> CSV and PNG\n"
    "  validate   estimators against measured heights; accuracy indices eps and lambda\n"
    "  bench      estimator throughput\n"
    "  demo       the six paper motions with PMD and PEN-tan: table and plots\n"
    "  online     one move through the 1 kHz controller tick (FIR planner, tilt compensation)\n"
    "  experiments the tilt paper's three experiments, with and without compensation\n"
    "  pil        the Cortex-M4F controller image (float or fixed) in the loop under QEMU\n"
    "  fixed-config the fixed-point images' designed configuration, as C source\n"
    "  sim        the LCM simulation: controller node, simulated Smart-Six arm, reference liquid plant\n"
    "  log        a simulation run's LCM log as CSV tables and plots\n"
    "  render     a simulation run's LCM log rendered (OSMesa), the virtual camera's wall height\n"
    "  plan       offline time-optimal motion law on an assigned path (NLopt), verified by PMD N = 3\n"
    "  law        a planned law (or the built-in one) as C source for the MCU images\n"
    "  hil        the HIL image on a board (or QEMU) with the LCM simulation as its plant, faults injected\n"
    "exit codes: 0 success, 1 runtime failure, 2 bad input\n"
    "outputs: all of a command's files are written together, only if it succeeds; an output that\n"
    "is an input, a folder or a symbolic link (never written through) is refused with exit code 2\n";

}  // namespace

int main(int argc, char **argv)
{
    using namespace slosh;
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const std::string cmd = argv[1];
    const std::vector<std::string> args(argv + 2, argv + argc);
    struct Entry {
        const char *name;
        int (*fn)(const std::vector<std::string> &);
    };
    const Entry entries[] = {{"params", cmd_params},       {"estimate", cmd_estimate}, {"validate", cmd_validate},
                             {"bench", cmd_bench},         {"demo", cmd_demo},         {"online", cmd_online},
                             {"experiments", cmd_experiments}, {"pil", cmd_pil},   {"fixed-config", cmd_fixed_config},
                             {"sim", cmd_sim},             {"log", cmd_log},           {"render", cmd_render}, {"plan", cmd_plan},
                             {"hil", cmd_hil},             {"law", cmd_law}};
    for (const Entry &e : entries) {
        if (cmd != e.name) continue;
        try {
            return e.fn(args);
        } catch (const HelpRequested &h) {
            std::fputs(h.text.c_str(), stdout);
            return 0;
        } catch (const InputError &x) {  // usage, CSV, JSON, estimate and output errors: bad input
            std::fprintf(stderr, "slosh %s: %s\n", e.name, printable(x.what()).c_str());
            return 2;
        } catch (const std::exception &x) {
            std::fprintf(stderr, "slosh %s: error: %s\n", e.name, printable(x.what()).c_str());
            return 1;
        }
    }
    std::fprintf(stderr, "slosh: unknown command '%s' (slosh --help lists them)\n", printable(cmd).c_str());
    return 2;
}
