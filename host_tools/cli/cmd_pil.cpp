// cmd_pil.cpp - `slosh pil`: the controller image in the loop under QEMU.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "law_source.hpp"
#include "line_scenario.hpp"
#include "motion_csv.hpp"
#include "pil_bridge.hpp"
#include "planner_builtin.hpp"
#include "slosh/slosh_link_codec_q31.h"

namespace slosh {

const char *const kPilHelp =
    "usage: slosh pil [--build float|fixed] [--elf IMAGE] [--qemu qemu-system-arm] [--scenario line|stop|law]\n"
    "                 [--ticks N] [--plan-tolerance M] [--corrupt-every K] [--repeat-every K]\n"
    "                 [--silence-from T --silence-ticks N] [--tolerance M] [--timeout S] [--out pil.csv]\n"
    "\n"
    "Runs a Cortex-M4F PIL image under qemu-system-arm -M mps2-an386 (-icount shift=0,sleep=off,\n"
    "semihosting) in lockstep: one 80-byte slot per tick over a FIFO (a SETPOINT or TICK frame),\n"
    "one OUTPUT frame back. The same slots go through the host build of the parser, link session\n"
    "and tick. --build float (image build/arm-m4f/slosh_pil.elf): the host reference is the double\n"
    "build, and the run matches when positions and heights agree within --tolerance metres (default\n"
    "5e-6) and quaternion components within 4x that. --build fixed (build/arm-m4f/slosh_pil_q31.elf):\n"
    "the host reference is the fixed-point build with the same designed configuration, and the run\n"
    "matches only when every OUTPUT frame is bit-identical. Scenarios: line (0.5 m, 180 deg,\n"
    "compensated about the pendulum mass), stop (the same, with the host silent from tick 300 so\n"
    "the firmware's 100 ms command timeout brakes the move), law (the image's built-in planned law,\n"
    "firmware/generated/slosh_builtin_law_*.c, started with the semihosting argument \"law\": its own\n"
    "configuration, a tick-0 setpoint at rest with tilt compensation off, the law played from\n"
    "tick 1; the built-in plan is solved afresh on the host, and the run also needs the played\n"
    "rotation centre and gamma at every tick within --plan-tolerance (m, rad; default 1e-6) of the\n"
    "plan's law.csv, the law flag on the same ticks as the host build and the law played to rest).\n"
    "Faults: --corrupt-every K flips a\n"
    "byte in every K-th frame, --repeat-every K repeats a sequence number, --silence-* sends\n"
    "all-zero slots. --out writes the firmware's commanded motion with eta_pmd, eta_pen.\n"
    "Every wait on QEMU (opening the link, each tick's answer, its exit) gives up after --timeout\n"
    "seconds (default 10) or as soon as QEMU exits; QEMU is then killed and the temporary folder\n"
    "(under $TMPDIR, default /tmp) removed, as on SIGINT/SIGTERM.\n"
    "Exit code 0 only on a match; 2 for a missing or invalid image (checked before QEMU starts)\n"
    "or bad options; 1 if QEMU cannot start, exits early or does not answer in time.\n";

namespace {

struct Diff {
    double pos = 0, quat = 0, eta = 0;
};

Diff compare(const std::vector<CommandedSample> &x, const std::vector<CommandedSample> &y)
{
    Diff d;
    for (size_t k = 0; k < x.size() && k < y.size(); ++k) {
        const slosh_ctrl_output &a = x[k].out, &b = y[k].out;
        for (int i = 0; i < 3; ++i) d.pos = std::max(d.pos, std::fabs(a.position[i] - b.position[i]));
        double qp = 0, qm = 0;
        for (int i = 0; i < 4; ++i) {
            qp = std::max(qp, std::fabs(a.quat[i] - b.quat[i]));
            qm = std::max(qm, std::fabs(a.quat[i] + b.quat[i]));
        }
        d.quat = std::max(d.quat, std::min(qp, qm));
        d.eta = std::max(d.eta, std::max(std::fabs(a.eta_pmd - b.eta_pmd), std::fabs(a.eta_pen - b.eta_pen)));
    }
    return d;
}

struct PlanDiff {
    double pos = 0, gamma = 0, vel = 0, eta_peak = 0, tilt = 0;  // tilt: |(q_x, q_y)|, 0 when upright
    long law_ticks = 0, host_law_ticks = 0;
    bool at_rest = false;
};

// The played rotation centre and gamma against the plan's law.csv: the law
// starts before tick kPilLawTick, whose output is law time dt (row 1); after
// the last row the plan rests there. The OUTPUT frame carries the base centre,
// which is the rotation centre in the law's configuration (d = 0), and the
// quaternion, which is Rz(gamma) with tilt compensation off.
PlanDiff compare_with_plan(const std::vector<CommandedSample> &x, const std::vector<CommandedSample> &host,
                           const CsvTable &plan)
{
    PlanDiff d;
    const char *names[8] = {"x", "y", "z", "theta", "vx", "vy", "vz", nullptr};
    int c[7];
    for (int i = 0; i < 7; ++i)
        if ((c[i] = plan.column(names[i])) < 0) throw std::runtime_error("pil: the plan has no column " + std::string(names[i]));
    for (size_t k = static_cast<size_t>(kPilLawTick); k < x.size(); ++k) {
        const slosh_ctrl_output &o = x[k].out;
        const std::vector<double> &r = plan.rows[std::min(k - static_cast<size_t>(kPilLawTick) + 1, plan.rows.size() - 1)];
        for (int i = 0; i < 3; ++i) {
            d.pos = std::max(d.pos, std::fabs(o.position[i] - r[static_cast<size_t>(c[i])]));
            d.vel = std::max(d.vel, std::fabs(o.velocity[i] - r[static_cast<size_t>(c[4 + i])]));
        }
        const double gamma = 2 * std::atan2(static_cast<double>(o.quat[3]), static_cast<double>(o.quat[0]));
        d.gamma = std::max(d.gamma, std::fabs(std::remainder(gamma - r[static_cast<size_t>(c[3])], 2 * M_PI)));
        d.tilt = std::max(d.tilt, std::hypot(static_cast<double>(o.quat[1]), static_cast<double>(o.quat[2])));
    }
    for (const CommandedSample &s : x) {
        d.law_ticks += (s.out.flags & SLOSH_CTRL_LAW) != 0;
        d.eta_peak = std::max(d.eta_peak, static_cast<double>(s.out.eta_pmd));
    }
    for (const CommandedSample &s : host) d.host_law_ticks += (s.out.flags & SLOSH_CTRL_LAW) != 0;
    d.at_rest = !x.empty() && (x.back().out.flags & (SLOSH_CTRL_MOVING | SLOSH_CTRL_LAW)) == 0;
    return d;
}

bool same_frame(const slosh_link_frame &a, const slosh_link_frame &b)
{
    return a.type == b.type && a.len == b.len && std::memcmp(a.payload, b.payload, a.len) == 0;
}

}  // namespace

int cmd_pil(const std::vector<std::string> &argv)
{
    CommandLine cl(kPilHelp);
    std::string build = "float", elf, qemu = "qemu-system-arm", scenario = "line", out;
    PilFaults faults;
    int ticks = 2500, silence_from = -1, silence_ticks = 0;  // silence: the scenario's unless given
    double tol = 5e-6, timeout = 10.0, plan_tol = 1e-6;  // tol: positions and heights [m]
    cl.text("build", build, "float|fixed");
    cl.text("elf", elf, "IMAGE", "build/arm-m4f/slosh_pil.elf, slosh_pil_q31.elf for --build fixed");
    cl.text("qemu", qemu, "PROGRAM");
    cl.text("scenario", scenario, "line|stop|law");
    cl.integer("ticks", ticks, 1, 10000000, "N");
    cl.integer("corrupt-every", faults.corrupt_every, 0, 1000000, "K", "0 (never)");
    cl.integer("repeat-every", faults.repeat_every, 0, 1000000, "K", "0 (never)");
    const CLI::Option *has_silence_from =
        cl.integer("silence-from", silence_from, -1, 100000000, "T", "-1 (never); 300 for --scenario stop");
    const CLI::Option *has_silence_ticks =
        cl.integer("silence-ticks", silence_ticks, 0, 100000000, "N", "0; 100000 for --scenario stop");
    cl.number("tolerance", tol, "M", true);
    const CLI::Option *o_ptol = cl.number("plan-tolerance", plan_tol, "M", true);
    cl.number("timeout", timeout, "S", true);
    cl.text("out", out, "FILE");
    cl.parse(argv);
    if (build != "float" && build != "fixed") throw UsageError("--build: float or fixed");
    const bool fixed = build == "fixed";
    if (scenario != "line" && scenario != "stop" && scenario != "law") throw UsageError("--scenario: line, stop or law");
    const bool law = scenario == "law";
    if (given(o_ptol) && !law) throw UsageError("--plan-tolerance goes with --scenario law");
    faults.silence_from = given(has_silence_from) ? silence_from : scenario == "stop" ? 300 : -1;
    faults.silence_ticks = given(has_silence_ticks) ? silence_ticks : scenario == "stop" ? 100000 : 0;
    const double qtol = 4 * tol;  // quaternion components
    if (timeout > 86400) throw UsageError("--timeout: at most 86400 s");
    if (elf.empty()) elf = fixed ? "build/arm-m4f/slosh_pil_q31.elf" : "build/arm-m4f/slosh_pil.elf";
    check_file_name("--elf", elf);
    const std::string problem = pil_image_problem(elf);
    if (!problem.empty())
        throw UsageError("--elf: " + elf + ": " + problem +
                         " (the images build with cmake --preset arm-m4f && cmake --build --preset arm-m4f)");
    check_file_name("--qemu", qemu);
    OutputTransaction txn;
    txn.input(elf);
    std::ostream *csv = out.empty() ? nullptr : &txn.stream("--out", out);

    // The images carry the line scenario's configuration built in (firmware/mcu/scenario.h),
    // and the PIL images their built-in law with its configuration (scenario_law.h).
    slosh_ctrl_config cfg;
    slosh_ctrl_q31_config qcfg;
    slosh_setpoint first;
    planner::BuiltinLaw plan;
    LawTable table;
    std::vector<slosh_law_knot> knots;
    std::unique_ptr<LawQ31> qlaw;
    slosh_law flaw{};
    if (law) {
        plan = planner::builtin_law();
        table = law_table_from_csv_text(plan.law_csv, "the built-in law");
        cfg = law_ctrl_config(table, plan.spec.container);
        qlaw = design_law_q31(table, cfg);
        qcfg = qlaw->cfg;
        knots = law_knots(table);
        flaw = law_view(table, knots);
        first = law_rest_setpoint(cfg);
    } else {
        cfg = line_scenario_config();
        qcfg = line_scenario_config_q31();
        first = line_scenario_setpoint();
    }
    TimedFrame sp{0, {}};
    if (fixed) {
        const slosh_setpoint_q31 q = to_setpoint_q31(first, qcfg);
        slosh_link_q31_put_setpoint(&q, &sp.frame);
    } else {
        slosh_link_put_setpoint(&first, &sp.frame);
    }
    const std::vector<std::vector<uint8_t>> slots = build_pil_slots({sp}, ticks, faults);
    const PilRun pil = run_pil(qemu, elf, slots, timeout, law ? std::vector<std::string>{"law"} : std::vector<std::string>{});
    const std::vector<slosh_link_frame> host =
        fixed ? run_host_mirror_q31(qcfg, slots, law ? &qlaw->law : nullptr)
              : run_host_mirror(cfg, slots, law ? &flaw : nullptr);
    const std::vector<CommandedSample> pil_s = fixed ? decode_outputs_q31(pil.replies, qcfg) : decode_outputs(pil.replies);
    const std::vector<CommandedSample> host_s = fixed ? decode_outputs_q31(host, qcfg) : decode_outputs(host);
    const Diff d = compare(pil_s, host_s);
    long differing = 0;
    for (size_t k = 0; k < host.size() && k < pil.replies.size(); ++k) differing += !same_frame(host[k], pil.replies[k]);
    const bool complete = pil.exit_code == 0 && pil.replies.size() == host.size();
    bool match = complete && (fixed ? differing == 0 : (d.pos <= tol && d.quat <= qtol && d.eta <= tol));
    PlanDiff pd;
    if (law) {
        pd = compare_with_plan(pil_s, host_s, parse_numeric_csv(plan.law_csv, "the built-in law"));
        const bool played = pil.firmware_report.find("law=played") != std::string::npos;
        match = match && played && pd.law_ticks > 0 && pd.law_ticks == pd.host_law_ticks && pd.at_rest &&
                pd.pos <= plan_tol && pd.gamma <= plan_tol && pd.tilt <= plan_tol;
    }
    if (csv) {
        CommandedRun run;
        run.samples = pil_s;
        write_commanded_csv(*csv, run);
        txn.commit();
    }
    std::printf("firmware: %s (exit code %d)\n", pil.firmware_report.c_str(), pil.exit_code);
    if (fixed)
        std::printf("PIL (fixed point, Cortex-M4F) vs host build (fixed point) over %zu ticks: %ld of %zu output frames "
                    "differ (position %.2e m, quaternion %.2e, height %.2e m): %s\n",
                    pil.replies.size(), differing, host.size(), d.pos, d.quat, d.eta,
                    match ? "bit-identical, match" : "MISMATCH");
    else
        std::printf("PIL (float, Cortex-M4F) vs host build (double) over %zu ticks: position %.2e m, quaternion %.2e, "
                    "height %.2e m (tolerances %.1e m, %.1e): %s\n",
                    pil.replies.size(), d.pos, d.quat, d.eta, tol, qtol, match ? "match" : "MISMATCH");
    if (law)
        std::printf("law played from tick %ld: %ld ticks with the law flag (host build %ld), %s at the end; against "
                    "the plan (t_end %.4f s): rotation centre %.2e m, gamma %.2e rad, centre velocity %.2e m/s "
                    "(tolerance %.1e); peak eta PMD %.3f mm (plan verified %.3f mm, limit %.1f mm): %s\n",
                    kPilLawTick, pd.law_ticks, pd.host_law_ticks, pd.at_rest ? "at rest" : "NOT at rest",
                    plan.result.t_end, pd.pos, pd.gamma, pd.vel, plan_tol, pd.eta_peak * 1e3,
                    plan.result.containers.empty() ? 0.0 : plan.result.containers[0].verified_peak * 1e3,
                    plan.spec.eta_max * 1e3, match ? "match" : "MISMATCH");
    return match ? 0 : 1;
}

}  // namespace slosh
