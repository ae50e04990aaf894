// pil_bridge.hpp - processor-in-the-loop bridge: runs a Cortex-M4F PIL image
// (float or fixed-point build) under QEMU (mps2-an386, -icount
// shift=0,sleep=off, semihosting) and exchanges one fixed 80-byte slot per
// tick with it over two FIFOs in a private temporary folder: a link frame
// (SETPOINT or TICK) in, one OUTPUT frame back. Reads block QEMU, so virtual
// time advances one tick per exchange (lockstep), and a run is bit-for-bit
// repeatable. Faults can be injected into the slots to exercise the
// firmware's link handling. The same slots can be replayed through the host
// build of the parser, session and tick (float or fixed) for comparison.
// Every wait on QEMU (opening the link, each exchange, its exit) is bounded
// by a timeout and watches whether QEMU is still running; QEMU is killed and
// the folder removed on every way out, including SIGINT/SIGTERM/SIGHUP.
#pragma once

#include <string>
#include <vector>

#include "commanded_motion.hpp"
#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_link_codec.h"

namespace slosh {

struct PilFaults {
    int corrupt_every = 0;      // flip one byte in every k-th slot's frame (0: never)
    int repeat_every = 0;       // resend the previous frame's sequence number every k-th slot
    long silence_from = -1;     // first tick of a silent stretch (all-zero slots), -1: none
    long silence_ticks = 0;
};

struct TimedFrame {
    long tick;                  // sent at this tick
    slosh_link_frame frame;     // an encoded SETPOINT (payload filled by a codec)
};

// The slots a run sends: frames[k] at its tick, TICK frames otherwise, faults applied.
std::vector<std::vector<uint8_t>> build_pil_slots(const std::vector<TimedFrame> &frames, long ticks,
                                                  const PilFaults &faults);

struct PilRun {
    std::vector<slosh_link_frame> replies;  // the firmware's OUTPUT frames, one per tick
    std::string firmware_report;            // the image's closing line (link counters)
    int exit_code = -1;
};

// Why `path` cannot be a PIL image ("" if it can): readable regular file,
// a 32-bit little-endian ARM ELF executable with its program headers.
std::string pil_image_problem(const std::string &path);

// Sends the slots to the image in lockstep and collects one OUTPUT frame per
// slot; throws std::runtime_error if QEMU cannot start, exits early or does
// not answer within `timeout` seconds (per wait).
// `image_args`: words for the image's semihosting command line (QEMU
// -semihosting-config arg=...), e.g. "law" for the built-in law.
PilRun run_pil(const std::string &qemu, const std::string &elf, const std::vector<std::vector<uint8_t>> &slots,
               double timeout, const std::vector<std::string> &image_args = {});

// The tick before which the PIL image started with "law" plays its built-in
// law (PIL_LAW_TICK in firmware/mcu/pil_main.c): after the tick-0 setpoint.
constexpr long kPilLawTick = 1;

// The same slots through the host builds: the float session and tick in
// double precision, or the fixed-point session and tick (the reference for a
// bit-identical comparison). One OUTPUT frame per slot, encoded like the image's.
// With `law`, the law is started right before tick `law_tick` as the image
// does (throws std::runtime_error if the host build refuses it).
std::vector<slosh_link_frame> run_host_mirror(const slosh_ctrl_config &cfg, const std::vector<std::vector<uint8_t>> &slots,
                                              const slosh_law *law = nullptr, long law_tick = kPilLawTick);
std::vector<slosh_link_frame> run_host_mirror_q31(const slosh_ctrl_q31_config &cfg,
                                                  const std::vector<std::vector<uint8_t>> &slots,
                                                  const slosh_law_q31 *law = nullptr, long law_tick = kPilLawTick);

// OUTPUT frames as commanded-motion samples in SI units (t = (k + 1) dt).
std::vector<CommandedSample> decode_outputs(const std::vector<slosh_link_frame> &frames);
std::vector<CommandedSample> decode_outputs_q31(const std::vector<slosh_link_frame> &frames,
                                                const slosh_ctrl_q31_config &cfg);

}  // namespace slosh
