/*
 * pil_main.c - processor-in-the-loop image: the controller tick driven by a
 * host bridge in lockstep over semihosting file I/O on two host FIFOs.
 *
 * Protocol: the bridge writes fixed slots of SLOT bytes to "pil_in", one per
 * tick, each holding a link frame (SETPOINT or TICK) padded with zeros, or
 * anything else (corrupted, truncated, silence = all zeros). The image feeds
 * a slot's bytes to the frame parser, runs one tick of the link session with
 * the frame that emerged (or none), and answers with one OUTPUT frame on
 * "pil_out". A read blocks QEMU until the bridge writes, so virtual time
 * advances exactly one tick per exchange. At end of file it prints the link
 * counters and exits with code 0. Built float (slosh_pil.elf) and fixed
 * point (slosh_pil_q31.elf); the OUTPUT words are SI floats or raw integers.
 *
 * With the word "law" on the semihosting command line (QEMU
 * -semihosting-config ...,arg=law) the image starts in the configuration of
 * its built-in planned law (scenario_law.h) instead of the line scenario, and
 * starts the law right before tick PIL_LAW_TICK (after the host's tick-0
 * setpoint, which switches tilt compensation off at rest); the closing line
 * then ends with "law=played" or "law=refused".
 */
#include <stdint.h>

#include "scenario.h"
#include "scenario_law.h"
#include "semihosting.h"

#define SLOT 80
#define PIL_LAW_TICK 1u /* host side: kPilLawTick in host_tools/target/pil_bridge.hpp */

static slosh_tick_ctrl ctrl;
static slosh_tick_session session;
static slosh_link_parser parser;

void SysTick_Handler(void) {}

static void put_stat(const char *name, uint32_t v)
{
    semihosting_write0(" ");
    semihosting_write0(name);
    semihosting_write0("=");
    semihosting_write_uint(v);
}

/* 1 if the semihosting command line holds the word "law". */
static int law_requested(void)
{
    char line[64];
    if (semihosting_get_cmdline(line, (int)sizeof line) < 0) return 0;
    for (int i = 0; line[i]; ++i)
        if ((i == 0 || line[i - 1] == ' ') && line[i] == 'l' && line[i + 1] == 'a' && line[i + 2] == 'w' &&
            (line[i + 3] == 0 || line[i + 3] == ' '))
            return 1;
    return 0;
}

int main(void)
{
    const int law = law_requested();
    if (law && scenario_law_check() != SLOSH_OK) semihosting_exit(2);
    if ((law ? scenario_law_init(&ctrl) : scenario_init(&ctrl)) != SLOSH_OK) semihosting_exit(2);
    int law_status = 1; /* 1: not started yet */
    slosh_tick_session_init(&session, &ctrl, 100u);
    slosh_link_parser_init(&parser);
    const int in = semihosting_open("pil_in", 1);
    const int out = semihosting_open("pil_out", 5);
    if (in < 0 || out < 0) semihosting_exit(3);
    uint8_t slot[SLOT], frame_bytes[SLOSH_LINK_MAX_FRAME];
    uint32_t tick = 0;
    uint16_t seq = 0;
    for (;;) {
        int got = 0;
        while (got < SLOT) {
            const int n = semihosting_read(in, slot + got, SLOT - got);
            if (n <= 0) break;
            got += n;
        }
        if (got < SLOT) break; /* end of the run */
        if (law && tick == PIL_LAW_TICK) law_status = scenario_law_play(&ctrl);
        slosh_link_frame f;
        const int have = slosh_link_parser_take_slot(&parser, slot, SLOT, &f);
        slosh_tick_output o;
        slosh_tick_session_step(&session, have ? &f : 0, &o);
        slosh_link_frame reply;
        slosh_tick_put_output(&o, tick++, &reply);
        reply.seq = seq++;
        const size_t n = slosh_link_encode(&reply, frame_bytes, sizeof frame_bytes);
        if (semihosting_write(out, frame_bytes, (int)n) != 0) semihosting_exit(4);
    }
    semihosting_write0("pil (" SLOSH_TICK_BUILD "): ticks=");
    semihosting_write_uint(tick);
    const slosh_link_stats *s = &parser.stats;
    put_stat("frames", s->frames);
    put_stat("bad_crc", s->bad_crc);
    put_stat("oversized", s->oversized);
    put_stat("bad_type", s->bad_type);
    put_stat("truncated", s->truncated);
    put_stat("repeated", s->repeated);
    put_stat("out_of_order", s->out_of_order);
    put_stat("gaps", s->gaps);
    put_stat("rejected_setpoints", session.link.rejected_setpoints);
    put_stat("timeouts", session.link.timeouts);
    if (law) semihosting_write0(law_status == SLOSH_OK ? " law=played" : " law=refused");
    semihosting_write0("\n");
    semihosting_exit(0);
}
