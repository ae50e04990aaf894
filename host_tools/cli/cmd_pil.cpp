// cmd_pil.cpp - `slosh pil`: the controller image in the loop under QEMU.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "line_scenario.hpp"
#include "pil_bridge.hpp"
#include "slosh/slosh_link_codec_q31.h"

namespace slosh {

const char *const kPilHelp =
    "usage: slosh pil [--build float|fixed] [--elf IMAGE] [--qemu qemu-system-arm] [--scenario line|stop]\n"
    "                 [--ticks N] [--corrupt-every K] [--repeat-every K]\n"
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
    "the firmware's 100 ms command timeout brakes the move). Faults: --corrupt-every K flips a\n"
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
    double tol = 5e-6, timeout = 10.0;  // tol: positions and heights [m]
    cl.text("build", build, "float|fixed");
    cl.text("elf", elf, "IMAGE", "build/arm-m4f/slosh_pil.elf, slosh_pil_q31.elf for --build fixed");
    cl.text("qemu", qemu, "PROGRAM");
    cl.text("scenario", scenario, "line|stop");
    cl.integer("ticks", ticks, 1, 10000000, "N");
    cl.integer("corrupt-every", faults.corrupt_every, 0, 1000000, "K", "0 (never)");
    cl.integer("repeat-every", faults.repeat_every, 0, 1000000, "K", "0 (never)");
    const CLI::Option *has_silence_from =
        cl.integer("silence-from", silence_from, -1, 100000000, "T", "-1 (never); 300 for --scenario stop");
    const CLI::Option *has_silence_ticks =
        cl.integer("silence-ticks", silence_ticks, 0, 100000000, "N", "0; 100000 for --scenario stop");
    cl.number("tolerance", tol, "M", true);
    cl.number("timeout", timeout, "S", true);
    cl.text("out", out, "FILE");
    cl.parse(argv);
    if (build != "float" && build != "fixed") throw UsageError("--build: float or fixed");
    const bool fixed = build == "fixed";
    if (scenario != "line" && scenario != "stop") throw UsageError("--scenario: line or stop");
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

    // The images carry the line scenario's configuration built in (firmware/mcu/scenario.h).
    const slosh_ctrl_config cfg = line_scenario_config();
    const slosh_ctrl_q31_config qcfg = line_scenario_config_q31();
    TimedFrame sp{0, {}};
    if (fixed) {
        const slosh_setpoint_q31 q = to_setpoint_q31(line_scenario_setpoint(), qcfg);
        slosh_link_q31_put_setpoint(&q, &sp.frame);
    } else {
        const slosh_setpoint s = line_scenario_setpoint();
        slosh_link_put_setpoint(&s, &sp.frame);
    }
    const std::vector<std::vector<uint8_t>> slots = build_pil_slots({sp}, ticks, faults);
    const PilRun pil = run_pil(qemu, elf, slots, timeout);
    const std::vector<slosh_link_frame> host = fixed ? run_host_mirror_q31(qcfg, slots) : run_host_mirror(cfg, slots);
    const std::vector<CommandedSample> pil_s = fixed ? decode_outputs_q31(pil.replies, qcfg) : decode_outputs(pil.replies);
    const std::vector<CommandedSample> host_s = fixed ? decode_outputs_q31(host, qcfg) : decode_outputs(host);
    const Diff d = compare(pil_s, host_s);
    long differing = 0;
    for (size_t k = 0; k < host.size() && k < pil.replies.size(); ++k) differing += !same_frame(host[k], pil.replies[k]);
    const bool complete = pil.exit_code == 0 && pil.replies.size() == host.size();
    const bool match = complete && (fixed ? differing == 0 : (d.pos <= tol && d.quat <= qtol && d.eta <= tol));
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
    return match ? 0 : 1;
}

}  // namespace slosh
