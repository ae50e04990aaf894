/*
 * slosh_session.h - the controller side of the link: one tick per call,
 * fed by the frames the parser accepted (what a frame does, the command
 * timeout and the counters: slosh_session_link.h).
 *
 *   SETPOINT frame -> decoded and handed to the tick (rejected ones are counted;
 *                     the last valid setpoint stays in force)
 *   TICK frame     -> a tick without a new setpoint
 *   nothing        -> a tick without a new setpoint; after `timeout_ticks`
 *                     ticks without a valid frame the session commands a stop:
 *                     the controller's stop setpoint (slosh_ctrl_stop_setpoint),
 *                     so the planners brake within their limits to a standstill.
 */
#ifndef SLOSH_SESSION_H
#define SLOSH_SESSION_H

#include "slosh/slosh_link_codec.h"
#include "slosh/slosh_session_link.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    slosh_ctrl *ctrl;        /* initialised controller, caller-owned */
    slosh_session_link link; /* timeout and counters */
} slosh_session;

/* timeout_ticks 0 gives the default of 100 ticks (100 ms at 1 kHz). */
void slosh_session_init(slosh_session *s, slosh_ctrl *ctrl, unsigned long timeout_ticks);

/* One tick. frame may be NULL (nothing arrived this tick). Returns the status
 * of the setpoint it carried (SLOSH_OK otherwise); *out is always filled. */
slosh_status slosh_session_tick(slosh_session *s, const slosh_link_frame *frame, slosh_ctrl_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SESSION_H */
