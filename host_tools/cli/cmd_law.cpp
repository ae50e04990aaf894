// cmd_law.cpp - `slosh law`: a planned law as C source for the MCU images.
#include <cmath>
#include <cstdio>
#include <memory>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "law_source.hpp"
#include "planner_builtin.hpp"

namespace slosh {

const char *const kLawHelp =
    "usage: slosh law (--plan DIR | --builtin) [--c-source FILE.c] [--c-source-q31 FILE.c]\n"
    "                 [--segment-ticks N]\n"
    "\n"
    "Turns a planned law into the knot table the controller's law player takes (quintic Hermite\n"
    "segments of --segment-ticks ticks through the law's position, velocity and acceleration, as\n"
    "slosh sim --scenario law does) and writes it as C source for the MCU images, each file with the\n"
    "controller configuration the law plays under (the table's dt, rotation centre at the base\n"
    "centre, the law's start as initial position, limits 5 % above the table's Bernstein bounds,\n"
    "workspace and gamma bound widened to hold it):\n"
    "  --c-source FILE      the float images' table and configuration (slosh_builtin_law_f32.h)\n"
    "  --c-source-q31 FILE  the fixed images' twin: the configuration designed by slosh_qdesign_ctrl\n"
    "                       and the table by slosh_qdesign_law (slosh_builtin_law_q31.h)\n"
    "  --plan DIR           the plan of `slosh plan --out-dir DIR` (DIR/plan.json, DIR/law.csv):\n"
    "                       one container at the tray origin\n"
    "  --builtin            the images' built-in plan, solved afresh: the 0.5 m line along x while\n"
    "                       the tray turns 180 deg, R 49 mm, fill 78 mm, eta_lim 20 mm, PMD N = 3,\n"
    "                       k = 1e-4. firmware/generated/slosh_builtin_law_{f32,q31}.c are its files:\n"
    "                       slosh law --builtin --c-source firmware/generated/slosh_builtin_law_f32.c\n"
    "                                 --c-source-q31 firmware/generated/slosh_builtin_law_q31.c\n"
    "The output is deterministic (the same plan gives the same bytes). Without an output option the\n"
    "float source goes to standard output. Prints the table's size and bounds.\n"
    "Bad input (no or a bad plan, a law that does not start and end at rest, a table the player\n"
    "or the fixed formats refuse): exit code 2, no files.\n";

int cmd_law(const std::vector<std::string> &argv)
{
    CommandLine cl(kLawHelp);
    std::string plan_dir, c_file, q31_file;
    bool builtin = false;
    int seg_ticks = 10;
    const CLI::Option *o_plan = cl.text("plan", plan_dir, "DIR");
    cl.flag("builtin", builtin);
    const CLI::Option *o_c = cl.text("c-source", c_file, "FILE.c", "standard output");
    const CLI::Option *o_q = cl.text("c-source-q31", q31_file, "FILE.c", "none");
    cl.integer("segment-ticks", seg_ticks, 1, 256, "N");
    cl.parse(argv);
    if (given(o_plan) == builtin) throw UsageError("give either --plan DIR or --builtin");

    OutputTransaction txn;
    LawPlan lp;
    std::string how;
    if (builtin) {
        const planner::BuiltinLaw b = planner::builtin_law();
        lp.container = b.spec.container;
        lp.table = law_table_from_csv_text(b.law_csv, "the built-in law", seg_ticks);
        how = planner::kBuiltinLawCommand;
        if (seg_ticks != 10) how += " --segment-ticks " + std::to_string(seg_ticks);
    } else {
        check_file_name("--plan", plan_dir);
        txn.input(plan_dir + "/plan.json");
        txn.input(plan_dir + "/law.csv");
        lp = read_law_plan(plan_dir, seg_ticks);
        how = "slosh law --plan " + plan_dir + " --segment-ticks " + std::to_string(seg_ticks);
    }
    const slosh_ctrl_config cfg = law_ctrl_config(lp.table, lp.container);
    std::unique_ptr<LawQ31> q;
    try {
        q = design_law_q31(lp.table, cfg);
    } catch (const std::runtime_error &e) {
        throw InputError(e.what());
    }
    const std::string f32 = law_f32_source(cfg, lp.table, how);
    if (given(o_c)) txn.stream("--c-source", c_file) << f32;
    if (given(o_q)) txn.stream("--c-source-q31", q31_file) << law_q31_source(*q, how);
    if (!given(o_c) && !given(o_q)) std::fputs(f32.c_str(), stdout);
    txn.commit();
    if (given(o_c) || given(o_q)) {
        const LawTable &t = lp.table;
        std::printf("law: %zu knots every %d ticks (%.3f s), start (%.4f, %.4f, %.4f) m, gamma %.4f rad; limits "
                    "%.3f m/s, %.3f m/s^2, %.2f m/s^3, %.3f rad/s, %.3f rad/s^2, %.2f rad/s^3\n",
                    t.knots.size(), t.seg_ticks, static_cast<double>(t.knots.size() - 1) * t.seg_ticks * t.dt,
                    cfg.initial_position[0], cfg.initial_position[1], cfg.initial_position[2], cfg.initial_gamma,
                    cfg.lin.vel, cfg.lin.acc, cfg.lin.jerk, cfg.rot.vel, cfg.rot.acc, cfg.rot.jerk);
    }
    return 0;
}

}  // namespace slosh
