// pil_bridge.hpp - processor-in-the-loop bridge: runs the Cortex-M4F PIL
// image under QEMU (mps2-an386, -icount shift=0,sleep=off, semihosting) and
// exchanges one fixed 80-byte slot per tick with it over two FIFOs in a
// private temporary folder: a link frame (SETPOINT or TICK) in, one OUTPUT
// frame back. Reads block QEMU, so virtual time advances one tick per
// exchange (lockstep), and a run is bit-for-bit repeatable. Faults can be
// injected into the slots to exercise the firmware's link handling.
#pragma once

#include <string>
#include <vector>

#include "commanded_motion.hpp"
#include "slosh/slosh_link_codec.h"
#include "slosh/slosh_session.h"

namespace slosh {

struct PilFaults {
    int corrupt_every = 0;      // flip one byte in every k-th slot's frame (0: never)
    int repeat_every = 0;       // resend the previous frame's sequence number every k-th slot
    long silence_from = -1;     // first tick of a silent stretch (all-zero slots), -1: none
    long silence_ticks = 0;
};

struct PilResult {
    std::vector<CommandedSample> samples;  // the firmware's outputs, one per tick
    std::vector<slosh_link_frame> sent;    // what each slot was meant to carry
    std::vector<std::vector<uint8_t>> slots;
    std::string firmware_report;           // the image's closing line (link counters)
    int exit_code = -1;
};

// Runs `ticks` ticks; setpoints[k] (if present) goes out at tick k, else a TICK frame.
PilResult run_pil(const std::string &qemu, const std::string &elf, const std::vector<TimedSetpoint> &setpoints,
                  long ticks, const PilFaults &faults);

// The same slots through the host build (double) of the parser, session and
// tick: the reference the PIL run is compared with.
std::vector<CommandedSample> run_host_mirror(const slosh_ctrl_config &cfg, const std::vector<std::vector<uint8_t>> &slots);

}  // namespace slosh
