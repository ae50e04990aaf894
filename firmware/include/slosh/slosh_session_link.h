/*
 * slosh_session_link.h - the part of a link session that does not depend on
 * the numeric build: what a tick does with the frame of its slot, the command
 * timeout, and the counters. Shared by slosh_session.h (float tick) and
 * slosh_session_q31.h (fixed tick), which add the decoding and the tick.
 *
 *   SETPOINT frame the build's codec decoded -> tick with that setpoint
 *   TICK frame (empty payload)                -> tick without a new setpoint
 *   any other frame                           -> counted as bad, tick without a new setpoint
 *   nothing                                   -> tick without a new setpoint
 * A valid frame (the first two) restarts the silence count. The tick on which
 * `timeout_ticks` ticks in a row have passed without one commands the stop
 * (the controller's stop setpoint, slosh_ctrl_stop_setpoint), once, until the
 * next valid frame. No float types: one object for every build.
 */
#ifndef SLOSH_SESSION_LINK_H
#define SLOSH_SESSION_LINK_H

#include <stdint.h>

#include "slosh/slosh_link.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_SESSION_DEFAULT_TIMEOUT 100u /* ticks: 100 ms at 1 kHz */

/* What this tick does. */
typedef enum {
    SLOSH_SESSION_HOLD = 0, /* tick without a new setpoint */
    SLOSH_SESSION_SETPOINT, /* tick with the frame's decoded setpoint */
    SLOSH_SESSION_STOP      /* command timeout: tick with the stop setpoint */
} slosh_session_action;

typedef struct {
    unsigned long timeout_ticks; /* command timeout */
    unsigned long silent_ticks;  /* ticks since the last valid frame */
    int stopped;                 /* 1 once the timeout stop was commanded (until a valid frame) */
    uint32_t rejected_setpoints; /* decoded but refused by the controller */
    uint32_t bad_frames;         /* wrong type or payload length */
    uint32_t timeouts;           /* stops commanded */
} slosh_session_link;

/* timeout_ticks 0 gives SLOSH_SESSION_DEFAULT_TIMEOUT. */
void slosh_session_link_init(slosh_session_link *l, unsigned long timeout_ticks);

/* This tick's frame (NULL: nothing arrived) and whether the build's codec
 * decoded it as a setpoint; counts bad frames and timeouts and returns what
 * the tick does. */
slosh_session_action slosh_session_link_take(slosh_session_link *l, const slosh_link_frame *frame, int decoded);

/* The status of a tick that carried a decoded setpoint: counts a refusal and returns st. */
slosh_status slosh_session_link_result(slosh_session_link *l, slosh_status st);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SESSION_LINK_H */
