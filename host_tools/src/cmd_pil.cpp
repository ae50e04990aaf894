// cmd_pil.cpp - `slosh pil`: the controller image in the loop under QEMU.
#include <cmath>
#include <cstdio>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "pil_bridge.hpp"

namespace slosh {

const char *const kPilHelp =
    "usage: slosh pil [--elf build/arm-m4f/slosh_pil.elf] [--qemu qemu-system-arm] [--scenario line|stop]\n"
    "                 [--ticks N] [--corrupt-every K] [--repeat-every K]\n"
    "                 [--silence-from T --silence-ticks N] [--tolerance M] [--out pil.csv]\n"
    "\n"
    "Runs the Cortex-M4F PIL image under qemu-system-arm -M mps2-an386 (-icount shift=0,sleep=off,\n"
    "semihosting) in lockstep: one 80-byte slot per tick over a FIFO (a SETPOINT or TICK frame),\n"
    "one OUTPUT frame back. The same slots go through the host build of the parser, link session\n"
    "and tick; the run matches when positions and heights agree within --tolerance metres\n"
    "(default 5e-6) and quaternion components within 4x that. Scenarios: line (0.5 m, 180 deg,\n"
    "compensated about the pendulum mass), stop (the same, with the host silent from tick 300 so\n"
    "the firmware's 100 ms command timeout brakes the move). Faults: --corrupt-every K flips a\n"
    "byte in every K-th frame, --repeat-every K repeats a sequence number, --silence-* sends\n"
    "all-zero slots. --out writes the firmware's commanded motion with eta_pmd, eta_pen.\n"
    "Exit code 0 only on a match.\n";

int cmd_pil(const std::vector<std::string> &argv)
{
    const Args a(argv,
                 {"elf", "qemu", "scenario", "ticks", "corrupt-every", "repeat-every", "silence-from", "silence-ticks",
                  "tolerance", "out"},
                 {});
    const std::string scenario = a.str("scenario", "line");
    if (scenario != "line" && scenario != "stop") throw UsageError("--scenario: line or stop");
    PilFaults faults;
    faults.corrupt_every = a.integer("corrupt-every", 0, 0, 1000000);
    faults.repeat_every = a.integer("repeat-every", 0, 0, 1000000);
    faults.silence_from = a.integer("silence-from", scenario == "stop" ? 300 : -1, -1, 100000000);
    faults.silence_ticks = a.integer("silence-ticks", scenario == "stop" ? 100000 : 0, 0, 100000000);
    const long ticks = a.integer("ticks", 2500, 1, 10000000);
    const double tol = a.number("tolerance", 5e-6, true);  // positions and heights [m]
    const double qtol = 4 * tol;                             // quaternion components
    slosh_ctrl_config cfg;  // must match the image's built-in configuration (firmware/mcu/pil_main.c)
    slosh_ctrl_config_default(&cfg, 0.049, 0.078);
    const slosh_setpoint sp = {{0.5, 0, 0}, 3.14159265358979, {1.0, 3.0, 30.0, 0}, {6.0, 20.0, 300.0, 0}, 1};
    const PilResult pil =
        run_pil(a.str("qemu", "qemu-system-arm"), a.str("elf", "build/arm-m4f/slosh_pil.elf"), {{0, sp}}, ticks, faults);
    const std::vector<CommandedSample> host = run_host_mirror(cfg, pil.slots);
    double dpos = 0, dq = 0, deta = 0;
    for (size_t k = 0; k < host.size() && k < pil.samples.size(); ++k) {
        const slosh_ctrl_output &x = pil.samples[k].out, &y = host[k].out;
        for (int i = 0; i < 3; ++i) dpos = std::max(dpos, std::fabs(x.position[i] - y.position[i]));
        double qp = 0, qm = 0;
        for (int i = 0; i < 4; ++i) {
            qp = std::max(qp, std::fabs(x.quat[i] - y.quat[i]));
            qm = std::max(qm, std::fabs(x.quat[i] + y.quat[i]));
        }
        dq = std::max(dq, std::min(qp, qm));
        deta = std::max(deta, std::max(std::fabs(x.eta_pmd - y.eta_pmd), std::fabs(x.eta_pen - y.eta_pen)));
    }
    const bool match = pil.exit_code == 0 && pil.samples.size() == host.size() && dpos <= tol && dq <= qtol && deta <= tol;
    if (a.has("out")) {
        CommandedRun run;
        run.samples = pil.samples;
        AtomicFile f(a.str("out", ""));
        write_commanded_csv(f.stream(), run);
        f.commit();
    }
    std::printf("firmware: %s (exit code %d)\n", pil.firmware_report.c_str(), pil.exit_code);
    std::printf("PIL (float, Cortex-M4F) vs host build (double) over %zu ticks: position %.2e m, quaternion %.2e, "
                "height %.2e m (tolerances %.1e m, %.1e): %s\n",
                pil.samples.size(), dpos, dq, deta, tol, qtol, match ? "match" : "MISMATCH");
    return match ? 0 : 1;
}

}  // namespace slosh
