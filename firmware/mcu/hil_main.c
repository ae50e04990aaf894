/*
 * hil_main.c - hardware-in-the-loop image: the controller tick on its own
 * 1 kHz SysTick, talking the framed link (slosh_link.h) over CMSDK UART0.
 *
 * Every period: kick the watchdog, feed the bytes the receive interrupt put
 * in its ring to the parser, then run one tick of the link session with the
 * newest command frame of the period (a SETPOINT before TICKs), and every
 * 10th tick queue an OUTPUT frame (the board's tick in its tick word) for the
 * transmit interrupt. The host paces nothing: with no command for the session's
 * timeout (250 ticks) the controller brakes to rest (slosh_session.h). The
 * timeout is armed by the first command after boot, so a board waiting for
 * its host counts none; a timeout also forgets the host's last sequence
 * number, so a host that restarted (sequence numbers from 0) is heard again.
 *
 * Other frames: STATUS_REQUEST is answered with a STATUS frame after the tick
 * (counters, slosh_hil_status.h); TEST_STALL (a test hook) sends a last
 * STATUS and stops the loop, so the watchdog restarts the board
 * (hil_board.h). LAW_START (slosh_hil_status.h) plays the built-in law
 * (scenario_law.h, its table checked at boot): the first one after boot, at
 * rest, re-initialises the controller in the law's configuration (the
 * position jumps to the law's start), and the law starts right before the
 * tick the frame names, at the cost of a tick; one the board cannot follow
 * counts as a rejected setpoint. LAW_LOAD frames (at rest, before the first
 * command arms the session; the built-in law is in use from the first) carry a law image
 * (a planned law and its configuration, slosh_law_image.h) into a staging
 * buffer; LAW_LOAD_END has it decoded and its table checked a few segments
 * per tick, then the controller re-initialised in the loaded configuration,
 * and LAW_LOADED reports the outcome: LAW_START then plays the loaded law.
 * A tick whose work has
 * not ended when the next period began counts as a deadline overrun; a period
 * that passed without a tick of its own (after an overrun, or while the core
 * slept and the clock jumped) as a missed period; an overrun of a tick that
 * began late (its interrupt came more than HIL_LATE_START_CYCLES after the
 * period began, as an emulator's does when its host deschedules it), and
 * every overrun that follows it without a tick in time between, is also
 * counted as a late start; the others, the board's own, are recorded with
 * their tick (TIMING frame, after every STATUS), and those of configuration
 * steps at rest (before the first command armed the session, or in the tick
 * that re-initialised the controller for a law: the fixed build's
 * initialisation alone takes about half a period) are also counted apart. The UART takes at most
 * HIL_RX_BYTES_PER_PERIOD bytes per period (hil_board.h): the link holds the
 * rest back, as a real line's rate does. The longest tick is kept in core cycles.
 * The image never exits. Built float (slosh_hil.elf) and fixed point
 * (slosh_hil_q31.elf).
 */
#include <stdint.h>

#include "hil_board.h"
#include "scenario.h"
#include "scenario_law.h"
#include "slosh/slosh_hil_status.h"

/* An OUTPUT frame every 10th tick (100 Hz, 10.4 kB/s): the full
 * frame at 1 kHz (104 kB/s) would need more than a 921 600-baud UART carries,
 * and QEMU's CMSDK UART moves one byte per interrupt. The host interpolates
 * the ticks between (slosh-hil-bridge). */
#define HIL_OUTPUT_EVERY 10u
/* The command timeout: 250 ms (not the session's default 100 ms), so that a host
 * heartbeat every 20 ms survives the scheduling pauses of a loaded host. */
#define HIL_TIMEOUT_TICKS 250u
/* A tick that began more than this many core cycles after its period did
 * began late: 1/32 of the period, 781 cycles (31 us). A core enters its
 * SysTick interrupt within 12 cycles and this image's interrupts are a few
 * dozen instructions (the UART's one byte each), so a real board begins
 * within about a hundred; an emulator's clock that jumped while its host
 * descheduled it can put the start anywhere in the period (a start 119 us
 * late was seen under QEMU, below the eighth of a period used before). */
#define HIL_LATE_START_CYCLES (HIL_CORE_HZ / HIL_TICK_HZ / 32u)
/* A start read fewer cycles than this into its period cannot follow the
 * interrupt it woke for: the SysTick handler and the loop up to the read
 * take more than 40 instructions (16 cycles of QEMU's counted clock at
 * shift 4, more on a core), so the counter has wrapped again since that
 * interrupt came, and the tick is a period or more late. Seen under QEMU
 * after its clock jumped: 23 starts read 1-2 cycles into their period in
 * the hour-long soak, all of them overruns. */
#define HIL_WRAPPED_START_CYCLES 4u

static volatile uint32_t pending_ticks;
static slosh_tick_ctrl ctrl;
static slosh_tick_session session;
static slosh_link_parser parser;
static slosh_hil_status st;
static slosh_hil_timing timing; /* where the own overruns were, the receive pacing (TIMING frame) */
static uint32_t law_refused; /* LAW_START frames not followed (reported as rejected setpoints) */
static int law_config;       /* 1 once the controller runs in the law's configuration */
static uint32_t law_at;      /* the tick the law starts before (0: none pending) */
static int reconfigured;     /* 1 in a tick that re-initialised the controller (a configuration step at rest) */

/* A law image received over the link (LAW_LOAD frames) into scenario_law_image(). */
static uint32_t law_image_len;   /* bytes received in order */
static int law_image_broken = 1; /* no image begun, or a frame out of order or beyond the buffer since offset 0 */
static int law_image_refused;    /* the image began while the board could not take one (moving, a law pending, armed) */
static int law_loading;        /* the loaded table's check runs */

void SysTick_Handler(void)
{
    pending_ticks++;
    hil_uart_rx_period();
}

static uint16_t tx_seq;

static void send_frame(slosh_link_frame *f)
{
    uint8_t bytes[SLOSH_LINK_MAX_FRAME];
    f->seq = tx_seq++;
    const size_t n = slosh_link_encode(f, bytes, sizeof bytes);
    if (n == 0u || !hil_uart_send(bytes, n)) st.tx_overrun++;
}

static void fill_status(void)
{
    const slosh_link_stats *s = &parser.stats;
    st.frames = s->frames;
    st.bad_crc = s->bad_crc;
    st.oversized = s->oversized;
    st.bad_type = s->bad_type;
    st.truncated = s->truncated;
    st.repeated = s->repeated;
    st.out_of_order = s->out_of_order;
    st.gaps = s->gaps;
    st.skipped = s->skipped;
    uint32_t period_bytes, lost;
    hil_uart_rx_stats(&period_bytes, &timing.rx_bytes_worst, &timing.rx_paced_periods, &lost);
    st.rx_overrun = hil_rx.dropped + s->overrun + lost;
    st.timeouts = session.link.timeouts;
    st.rejected_setpoints = session.link.rejected_setpoints + law_refused;
    st.bad_frames = session.link.bad_frames;
    st.stopped = (uint32_t)session.link.stopped;
}

/* A LAW_START at rest (the last tick's output neither moving nor playing). */
static void law_start(const slosh_link_frame *f, uint32_t last_flags)
{
    uint32_t at = 0;
    if (slosh_hil_get_law_start(f, &at) != SLOSH_OK || (last_flags & (SLOSH_CTRL_MOVING | SLOSH_CTRL_LAW)) != 0u ||
        law_at != 0u || law_loading || (at != 0u && at <= st.tick)) {
        law_refused++;
        return;
    }
    if (!law_config) {
        reconfigured = 1;
        if (scenario_law_init(&ctrl) != SLOSH_OK) {
            law_refused++;
            (void)scenario_init(&ctrl); /* back to the line's configuration */
            return;
        }
        law_config = 1;
    }
    law_at = at;
}

static void send_law_loaded(slosh_status result, uint32_t n_seg)
{
    slosh_link_frame f;
    slosh_hil_put_law_loaded(result, n_seg, &f);
    send_frame(&f);
}

/* LAW_LOAD: the next part of the image (offset 0 starts a new one); only at
 * rest and before the host's commands arm the session (loading re-initialises
 * the controller where the law starts). A new image makes the built-in law
 * the one in use until it is loaded (the buffer holds the loaded law's knots). */
static void law_load(const slosh_link_frame *f, uint32_t last_flags, int armed)
{
    uint32_t offset = 0, n = 0;
    const uint8_t *bytes = 0;
    if (slosh_hil_get_law_load(f, &offset, &bytes, &n) != SLOSH_OK) return;
    if (offset == 0u) {
        law_image_len = 0;
        law_image_refused =
            (last_flags & (SLOSH_CTRL_MOVING | SLOSH_CTRL_LAW)) != 0u || law_at != 0u || law_loading || armed;
        law_image_broken = law_image_refused;
        if (!law_image_broken) {
            scenario_law_forget();
            law_config = 0; /* the next LAW_START re-initialises in the configuration then in use */
        }
    }
    if (law_image_broken) return;
    if (offset != law_image_len || n > SCENARIO_LAW_IMAGE_BYTES - law_image_len) {
        law_image_broken = 1;
        return;
    }
    uint8_t *dst = scenario_law_image() + law_image_len;
    for (uint32_t i = 0; i < n; ++i) dst[i] = bytes[i];
    law_image_len += n;
}

/* LAW_LOAD_END: decode the image and start its check (LAW_LOADED answers now on error, else when the check ends). */
static void law_load_end(const slosh_link_frame *f)
{
    uint32_t len = 0;
    if (slosh_hil_get_law_load_end(f, &len) != SLOSH_OK) return;
    if (law_image_broken || law_loading || len != law_image_len) {
        /* SLOSH_E_STATE: not now (a check runs, or the image began while
         * the board could not take one); SLOSH_E_RANGE: a broken image. */
        send_law_loaded(law_loading || law_image_refused ? SLOSH_E_STATE : SLOSH_E_RANGE, 0);
        return;
    }
    const slosh_status st = scenario_law_load(len);
    if (st != SLOSH_OK) send_law_loaded(st, 0);
    else law_loading = 1;
    law_image_len = 0;
    law_image_broken = 1; /* the next image starts at offset 0 */
    law_image_refused = 0;
}

/* A tick's part of the loaded table's check; at its end the controller runs
 * in the loaded configuration (at rest: loads are refused while moving). */
static void law_load_step(void)
{
    uint32_t n_seg = 0;
    const int r = scenario_law_load_step(&n_seg);
    if (r == 1) return;
    law_loading = 0;
    slosh_status st = (slosh_status)r;
    if (st == SLOSH_OK) {
        reconfigured = 1;
        st = scenario_law_init(&ctrl);
        if (st == SLOSH_OK) law_config = 1;
        else (void)scenario_init(&ctrl);
    }
    send_law_loaded(st, n_seg);
}

static void send_status(void)
{
    fill_status();
    slosh_link_frame f;
    slosh_hil_put_status(&st, &f);
    send_frame(&f);
    timing.token = st.token;
    slosh_hil_put_timing(&timing, &f);
    send_frame(&f);
}

int main(void)
{
    const slosh_boot_cause cause = hil_board_init();
    st.boots = hil_boot()->boots;
    st.boot_cause = (uint32_t)cause;
    st.core_hz = HIL_CORE_HZ;
    st.protocol = SLOSH_HIL_PROTOCOL;
    (void)scenario_law_check(); /* every segment, before the clock runs; a failure refuses LAW_START */
    if (scenario_init(&ctrl) != SLOSH_OK) {
        for (;;) {
        } /* the watchdog restarts a board whose configuration fails */
    }
    slosh_tick_session_init(&session, &ctrl, HIL_TIMEOUT_TICKS);
    slosh_link_parser_init(&parser);
    hil_systick_start();
    const uint32_t period = hil_systick_reload() + 1u;
    int armed = 0, previous_overran = 0, cascade_late = 0, cascade_config = 0;
    uint32_t timeouts_seen = 0, last_flags = 0;
    for (;;) {
        while (pending_ticks == 0u) __asm volatile("wfi");
        __asm volatile("cpsid i" ::: "memory");
        const uint32_t due = pending_ticks;
        pending_ticks = 0;
        /* SysTick counts down from the reload: cycles since this period began
         * (read with the interrupt masked, so no boundary passes unseen). */
        const uint32_t late = period - hil_systick_value();
        __asm volatile("cpsie i" ::: "memory");
        if (due > 1u) st.missed_periods += due - 1u; /* periods that passed without a tick of their own */
        hil_watchdog_kick();

        uint8_t b;
        slosh_link_frame f, cmd;
        int have_cmd = 0, request = 0;
        reconfigured = 0;
        /* Frames are taken as they complete, so the parser's queue never fills. */
        for (uint32_t n = 0; n < 1024u && slosh_byte_ring_take(&hil_rx, &b); ++n) {
            (void)slosh_link_parser_push(&parser, b);
            while (slosh_link_parser_next(&parser, &f)) {
                if (f.type == SLOSH_LINK_STATUS_REQUEST && slosh_hil_get_request(&f, &st.token) == SLOSH_OK) {
                    request = 1;
                } else if (f.type == SLOSH_LINK_TEST_STALL && f.len == 0u) {
                    send_status();
                    hil_uart_flush(1000000u);
                    for (;;) {
                    } /* no more kicks: the watchdog restarts the board */
                } else if (f.type == SLOSH_LINK_LAW_START) {
                    law_start(&f, last_flags);
                } else if (f.type == SLOSH_LINK_LAW_LOAD) {
                    law_load(&f, last_flags, armed);
                } else if (f.type == SLOSH_LINK_LAW_LOAD_END) {
                    law_load_end(&f);
                } else if (f.type == SLOSH_LINK_SETPOINT || !have_cmd || cmd.type != SLOSH_LINK_SETPOINT) {
                    cmd = f; /* the newest command, a setpoint before plain ticks */
                    have_cmd = 1;
                }
            }
        }
        if (have_cmd) armed = 1;
        slosh_tick_output o;
        if (armed) (void)slosh_tick_session_step(&session, have_cmd ? &cmd : 0, &o);
        else (void)slosh_tick_step(&ctrl, 0, &o);
        if (session.link.timeouts != timeouts_seen) {
            timeouts_seen = session.link.timeouts;
            parser.have_seq = 0; /* hear a restarted host */
        }
        last_flags = o.flags;
        slosh_link_frame reply;
        slosh_tick_put_output(&o, st.tick++, &reply);
        if (st.tick % HIL_OUTPUT_EVERY == 0u) send_frame(&reply);
        if (request) send_status();
        if (law_loading) law_load_step();
        /* The law starts after the work of the tick before law_at (O(1): the
         * table was checked at boot); st.tick is now the next tick's number. */
        if (law_at != 0u && st.tick >= law_at) {
            if (st.tick != law_at || scenario_law_play(&ctrl) != SLOSH_OK) law_refused++;
            law_at = 0;
        }

        const uint32_t left = hil_systick_value();
        const uint32_t used = pending_ticks ? period : period - left;
        const int overran = pending_ticks != 0u;
        if (overran) {
            st.deadline_overruns++;
            /* The first overrun of a run of consecutive ones is a late start
             * when its tick began late by a period or more (due > 1) or by
             * more than HIL_LATE_START_CYCLES; every later overrun of the run began late
             * because of the one before and takes its class: a cascade that
             * a late interrupt began is the emulator host's, one that a tick
             * of the board's began stays the board's. */
            if (!previous_overran) {
                cascade_late = due > 1u || late > HIL_LATE_START_CYCLES || late < HIL_WRAPPED_START_CYCLES;
                cascade_config = !armed || reconfigured; /* a configuration step's, as the cascade it begins */
            }
            if (cascade_late) st.late_start_overruns++;
            else {
                uint32_t period_bytes, worst, paced, lost;
                hil_uart_rx_stats(&period_bytes, &worst, &paced, &lost); /* the period the tick overran */
                slosh_hil_timing_record(&timing, st.tick - 1u, period_bytes, late);
                if (cascade_config) timing.config_overruns++;
            }
        }
        previous_overran = overran;
        if (used > st.worst_tick_cycles) st.worst_tick_cycles = used;
    }
}
