/*
 * slosh_session.h - the controller side of the link: one tick per call,
 * fed by the frames the parser accepted.
 *
 *   SETPOINT frame -> decoded and handed to the tick (rejected ones are counted;
 *                     the last valid setpoint stays in force)
 *   TICK frame     -> a tick without a new setpoint
 *   nothing        -> a tick without a new setpoint; after `timeout_ticks`
 *                     ticks without a valid frame the session commands a stop:
 *                     the target becomes the point where the rotation centre
 *                     would come to rest at the acceleration limit, so the
 *                     planners brake within their limits to a standstill.
 */
#ifndef SLOSH_SESSION_H
#define SLOSH_SESSION_H

#include "slosh/slosh_link_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    slosh_ctrl *ctrl;            /* initialised controller, caller-owned */
    unsigned long timeout_ticks; /* command timeout (default 100 = 100 ms at 1 kHz) */
    unsigned long silent_ticks;  /* ticks since the last valid frame */
    int stopped;                 /* 1 once the timeout stop was commanded (until a valid frame) */
    uint32_t rejected_setpoints; /* decoded but refused by the controller */
    uint32_t bad_frames;         /* wrong type or payload length */
    uint32_t timeouts;
} slosh_session;

void slosh_session_init(slosh_session *s, slosh_ctrl *ctrl, unsigned long timeout_ticks);

/* One tick. frame may be NULL (nothing arrived this tick). Returns the status
 * of the setpoint it carried (SLOSH_OK otherwise); *out is always filled. */
slosh_status slosh_session_tick(slosh_session *s, const slosh_link_frame *frame, slosh_ctrl_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SESSION_H */
