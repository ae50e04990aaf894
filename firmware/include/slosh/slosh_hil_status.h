/*
 * slosh_hil_status.h - the HIL image's report frames (type-free, every build).
 *
 *   STATUS_REQUEST (host -> board, type 4): payload 4 bytes, a token (u32) the
 *                  host chooses; the board answers after its next tick.
 *   STATUS (board -> host, type 5): SLOSH_HIL_STATUS_SIZE bytes, the words
 *                  below in this order, each a little-endian u32:
 *
 *   token            the request's token, echoed (round-trip measurement)
 *   boots, boot_cause  slosh_watchdog.h: boots since power-on, why this one
 *   tick             ticks since this boot
 *   frames, bad_crc, oversized, bad_type, truncated, repeated, out_of_order,
 *   gaps, skipped    the board's link parser (slosh_link_stats)
 *   rx_overrun       received bytes lost because the receive ring was full
 *   tx_overrun       frames not sent because the transmit ring was full
 *   deadline_overruns ticks whose work had not ended when the next period began
 *   worst_tick_cycles longest tick, SysTick start to the end of its work [core cycles]
 *   core_hz          the core clock (cycles per second)
 *   timeouts, rejected_setpoints, bad_frames  the link session (slosh_session_link.h)
 *   last_seq         sequence number of the last frame the board accepted from the host
 *   stopped          1 while the command-timeout stop is in force
 *   status_requests  STATUS_REQUEST frames answered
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
    uint32_t boots, boot_cause;
    uint32_t tick;
    uint32_t frames, bad_crc, oversized, bad_type, truncated, repeated, out_of_order, gaps, skipped;
    uint32_t rx_overrun, tx_overrun;
    uint32_t deadline_overruns, worst_tick_cycles, core_hz;
    uint32_t timeouts, rejected_setpoints, bad_frames;
    uint32_t last_seq, stopped, status_requests;
} slosh_hil_status;

#define SLOSH_HIL_STATUS_WORDS 24u
#define SLOSH_HIL_STATUS_SIZE (4u * SLOSH_HIL_STATUS_WORDS)
#define SLOSH_HIL_REQUEST_SIZE 4u

void slosh_hil_put_status(const slosh_hil_status *s, slosh_link_frame *f);
/* SLOSH_E_NULL, or SLOSH_E_RANGE for another type or length. */
slosh_status slosh_hil_get_status(const slosh_link_frame *f, slosh_hil_status *s);

void slosh_hil_put_request(uint32_t token, slosh_link_frame *f);
slosh_status slosh_hil_get_request(const slosh_link_frame *f, uint32_t *token);

/* Frames the board's parser refused: bad_crc + oversized + bad_type + truncated + repeated + out_of_order. */
uint32_t slosh_hil_frames_bad(const slosh_hil_status *s);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_HIL_STATUS_H */
