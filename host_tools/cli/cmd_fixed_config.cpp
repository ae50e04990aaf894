// cmd_fixed_config.cpp - `slosh fixed-config`: the fixed-point images' built-in data.
#include <cstdio>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "line_scenario.hpp"

namespace slosh {

const char *const kFixedConfigHelp =
    "usage: slosh fixed-config [--out FILE]\n"
    "\n"
    "Designs the fixed-point tick's configuration for the MCU images' built-in scenario (container\n"
    "R 49 mm, fill 78 mm, the straight line 0.5 m + 180 deg) with slosh_qdesign_ctrl: Q formats\n"
    "of every FIR level from the workspace and twice the configured limits, tilt-law and estimator\n"
    "scalings, all converted with range checks. Writes the C source of\n"
    "firmware/generated/slosh_scenario_q31.c to FILE (default: standard output).\n";

int cmd_fixed_config(const std::vector<std::string> &argv)
{
    CommandLine cl(kFixedConfigHelp);
    std::string out;
    const CLI::Option *to_file = cl.text("out", out, "FILE", "standard output");
    cl.parse(argv);
    const slosh_ctrl_q31_config c = line_scenario_config_q31();
    const std::string src = scenario_q31_source(c, to_setpoint_q31(line_scenario_setpoint(), c));
    if (given(to_file)) {
        AtomicFile f(out, "--out");
        f.stream() << src;
        f.commit();
    } else {
        std::fputs(src.c_str(), stdout);
    }
    return 0;
}

}  // namespace slosh
