/*
 * slosh_hil_status.h - the HIL image's report frames (type-free, every build).
 *
 *   STATUS_REQUEST (host -> board, type 4): payload 4 bytes, a token (u32) the
 *                  host chooses; the board answers after its next tick.
 *   STATUS (board -> host, type 5): SLOSH_HIL_STATUS_SIZE bytes, the words
 *                  below in this order, each a little-endian u32:
 *
 *   token            the request's token, echoed (round-trip measurement)
 *   protocol         SLOSH_HIL_PROTOCOL: the version of this frame set. It stays
 *                    the second word of every future STATUS, so a host can name
 *                    the version of a board it does not speak (an image from
 *                    before versioning sends 24 words and reads as version 1)
 *   boots, boot_cause  slosh_watchdog.h: boots since power-on, why this one
 *   tick             ticks since this boot
 *   frames, bad_crc, oversized, bad_type, truncated, repeated, out_of_order,
 *   gaps, skipped    the board's link parser (slosh_link_stats)
 *   rx_overrun       received bytes lost because the receive ring was full,
 *                    or because the UART's receive buffer overran
 *   tx_overrun       frames not sent because the transmit ring was full
 *   deadline_overruns ticks whose work had not ended when the next period began
 *   missed_periods   SysTick periods that passed without a tick of their own
 *                    (after an overrun, or while the core slept: a clock that
 *                    jumped, as an emulator's does when its host deschedules it)
 *   worst_tick_cycles longest tick, SysTick start to the end of its work [core cycles]
 *   core_hz          the core clock (cycles per second)
 *   timeouts, rejected_setpoints, bad_frames  the link session (slosh_session_link.h)
 *   late_start_overruns  the deadline overruns of ticks that began more than
 *                    1/32 of a period after their period did, or a period
 *                    or more late (missed periods before them) (the timer's
 *                    interrupt came late: a real core enters it within cycles;
 *                    an emulator whose host descheduled it can be late by
 *                    most of a period), and the overruns that follow such a
 *                    one without a tick in time between (a cascade takes the
 *                    class of its first overrun). The board's own overruns, of ticks that
 *                    started on time and whose work did not fit, are
 *                    deadline_overruns - late_start_overruns.
 *   stopped          1 while the command-timeout stop is in force
 * (25 words: the link's largest payload. Version 1 had no protocol,
 * missed_periods or late_start_overruns word, but last_seq and a last word
 * status_requests. Version 3 added the TIMING frame below; STATUS is
 * unchanged. Version 4: TIMING's fifth word counts the configuration steps'
 * own overruns, version 3's only those before the session was armed.)
 * Counters start at zero on every boot.
 */
#ifndef SLOSH_HIL_STATUS_H
#define SLOSH_HIL_STATUS_H

#include <stdint.h>

#include "slosh/slosh_link.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint32_t token;
    uint32_t protocol;
    uint32_t boots, boot_cause;
    uint32_t tick;
    uint32_t frames, bad_crc, oversized, bad_type, truncated, repeated, out_of_order, gaps, skipped;
    uint32_t rx_overrun, tx_overrun;
    uint32_t deadline_overruns, missed_periods, worst_tick_cycles, core_hz;
    uint32_t timeouts, rejected_setpoints, bad_frames;
    uint32_t late_start_overruns, stopped;
} slosh_hil_status;

#define SLOSH_HIL_PROTOCOL 4u
#define SLOSH_HIL_STATUS_WORDS 25u
#define SLOSH_HIL_STATUS_SIZE (4u * SLOSH_HIL_STATUS_WORDS)
#define SLOSH_HIL_REQUEST_SIZE 4u

void slosh_hil_put_status(const slosh_hil_status *s, slosh_link_frame *f);
/* SLOSH_E_NULL, or SLOSH_E_RANGE for another type or length, or for another
 * protocol version (then s->protocol holds the board's version, if it can be
 * read, and every other word is zero). */
slosh_status slosh_hil_get_status(const slosh_link_frame *f, slosh_hil_status *s);
/* The protocol version a STATUS frame speaks: its second word, 1 for the
 * 24-word frames from before versioning, 0 when it is no STATUS frame. */
uint32_t slosh_hil_status_protocol(const slosh_link_frame *f);

void slosh_hil_put_request(uint32_t token, slosh_link_frame *f);
slosh_status slosh_hil_get_request(const slosh_link_frame *f, uint32_t *token);

/* LAW_START (host -> board, type 7): payload 4 bytes, the board tick (u32)
 * before which the HIL image starts its built-in law (scenario_law.h), so the
 * law's first output is that tick's. The first LAW_START after boot, at rest,
 * re-initialises the board in the law's configuration; a start tick of 0
 * only does that. A LAW_START the board cannot follow (not at rest, a start
 * tick already passed, a law the controller refuses) counts as a rejected
 * setpoint (rejected_setpoints). */
void slosh_hil_put_law_start(uint32_t start_tick, slosh_link_frame *f);
/* SLOSH_E_NULL, or SLOSH_E_RANGE for another type or length. */
slosh_status slosh_hil_get_law_start(const slosh_link_frame *f, uint32_t *start_tick);

/* Loading a law (slosh_law_image.h / slosh_law_image_q31.h) into the HIL
 * image, at rest and before the host's first command: LAW_LOAD frames (type 8) carry the image in order, each
 * the byte offset (u32) and up to SLOSH_HIL_LAW_LOAD_CHUNK bytes, offset 0
 * starting a new image; LAW_LOAD_END (type 9, u32: the image's length) ends
 * it. The board checks the image and the law's table (a few segments per
 * tick, slosh_law_checker) and answers LAW_LOADED (type 10: the status as
 * i32, SLOSH_OK or why it refused, and the law's n_seg: SLOSH_E_STATE when
 * the board cannot take a law now - moving, a law pending or checked, or the
 * session armed by the host's commands -, SLOSH_E_RANGE for a broken image). From then on
 * LAW_START plays the loaded law in the loaded configuration. */
#define SLOSH_HIL_LAW_LOAD_CHUNK 96u
#define SLOSH_HIL_LAW_LOADED_SIZE 8u
/* SLOSH_E_RANGE for n above the chunk. */
slosh_status slosh_hil_put_law_load(uint32_t offset, const uint8_t *bytes, uint32_t n, slosh_link_frame *f);
/* The offset, a pointer to the bytes in the frame and their count; SLOSH_E_RANGE for another type or length. */
slosh_status slosh_hil_get_law_load(const slosh_link_frame *f, uint32_t *offset, const uint8_t **bytes, uint32_t *n);
void slosh_hil_put_law_load_end(uint32_t length, slosh_link_frame *f);
slosh_status slosh_hil_get_law_load_end(const slosh_link_frame *f, uint32_t *length);
void slosh_hil_put_law_loaded(slosh_status st, uint32_t n_seg, slosh_link_frame *f);
slosh_status slosh_hil_get_law_loaded(const slosh_link_frame *f, slosh_status *st, uint32_t *n_seg);

/* TIMING (board -> host, type 11): sent right after every STATUS, the same
 * token first, then SLOSH_HIL_TIMING_WORDS little-endian u32 in this order:
 *   token            the STATUS's token
 *   rx_bytes_worst   most bytes the UART took in one period (the board takes
 *                    at most a receive budget per period and leaves the rest
 *                    waiting in the link, as a real UART's line rate would)
 *   rx_paced_periods periods in which the budget ran out
 *   own_overruns     deadline overruns of ticks that started on time
 *                    (deadline_overruns - late_start_overruns of STATUS)
 *   config_overruns  those of them in configuration steps at rest: before the
 *                    host's first command armed the session (booting, loading
 *                    a law), or in a tick that re-initialised the controller
 *                    (a LAW_START's switch to the law's configuration, the
 *                    first after boot or after a law load, or its fallback
 *                    to the line's; the end of a law load), and the overruns
 *                    of a cascade that one of them began (a cascade takes the
 *                    class of its first overrun, as for late starts)
 *   own_tick[6]      the board ticks of the last 6 own overruns, oldest first
 *                    (fewer than 6 so far: the first own_overruns are valid)
 *   own_rx_bytes[6]  the bytes the UART took in each of those periods
 *   own_late[6]      how far into its period each of those ticks began [core cycles]
 * Counters start at zero on every boot. */
/* The bytes the HIL image's UART takes per period at most (hil_board.h). */
#define SLOSH_HIL_RX_BYTES_PER_PERIOD 96u
#define SLOSH_HIL_TIMING_RECORDS 6u
#define SLOSH_HIL_TIMING_WORDS (5u + 3u * SLOSH_HIL_TIMING_RECORDS) /* 23: within the link's largest payload (25) */
#define SLOSH_HIL_TIMING_SIZE (4u * SLOSH_HIL_TIMING_WORDS)
typedef struct {
    uint32_t token;
    uint32_t rx_bytes_worst, rx_paced_periods;
    uint32_t own_overruns, config_overruns;
    uint32_t own_tick[SLOSH_HIL_TIMING_RECORDS];
    uint32_t own_rx_bytes[SLOSH_HIL_TIMING_RECORDS];
    uint32_t own_late[SLOSH_HIL_TIMING_RECORDS];
} slosh_hil_timing;

/* Records an own overrun of the tick `tick` (the oldest record gives way). */
void slosh_hil_timing_record(slosh_hil_timing *t, uint32_t tick, uint32_t rx_bytes, uint32_t late);
/* The records oldest first, as the frame carries them. */
void slosh_hil_put_timing(const slosh_hil_timing *t, slosh_link_frame *f);
/* The records oldest first (own_tick[0] the oldest of those kept);
 * SLOSH_E_NULL, or SLOSH_E_RANGE for another type or length. */
slosh_status slosh_hil_get_timing(const slosh_link_frame *f, slosh_hil_timing *t);

/* Frames the board's parser refused: bad_crc + oversized + bad_type + truncated + repeated + out_of_order. */
uint32_t slosh_hil_frames_bad(const slosh_hil_status *s);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_HIL_STATUS_H */
