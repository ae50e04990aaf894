// cmd_fixed_config.cpp - `slosh fixed-config`: the fixed-point images' built-in data.
#include <cstdio>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "line_scenario.hpp"

namespace slosh {

const char *const kFixedConfigHelp =
    "usage: slosh fixed-config [--out FILE] [--float-out FILE]\n"
    "\n"
    "Designs the fixed-point tick's configuration for the MCU images' built-in scenario (container\n"
    "R 49 mm, fill 78 mm, the straight line 0.5 m + 180 deg) with slosh_qdesign_ctrl: Q formats\n"
    "of every FIR level from the workspace and twice the configured limits, tilt-law and estimator\n"
    "scalings, all converted with range checks. Writes the C source of\n"
    "firmware/generated/slosh_scenario_q31.c to FILE (default: standard output), and with\n"
    "--float-out the float images' data from the same definition, the C source of\n"
    "firmware/generated/slosh_scenario_f32.c (both files are written together or not at all).\n";

int cmd_fixed_config(const std::vector<std::string> &argv)
{
    CommandLine cl(kFixedConfigHelp);
    std::string out, float_out;
    const CLI::Option *to_file = cl.text("out", out, "FILE", "standard output");
    const CLI::Option *float_file = cl.text("float-out", float_out, "FILE", "none");
    cl.parse(argv);
    const slosh_ctrl_q31_config c = line_scenario_config_q31();
    const std::string src = scenario_q31_source(c, to_setpoint_q31(line_scenario_setpoint(), c));
    OutputTransaction txn;
    if (given(float_file))
        txn.stream("--float-out", float_out) << scenario_f32_source(line_scenario_config(), line_scenario_setpoint());
    if (given(to_file))
        txn.stream("--out", out) << src;
    else
        std::fputs(src.c_str(), stdout);
    txn.commit();
    return 0;
}

}  // namespace slosh
