/*
 * slosh_session_q31.h - fixed-point twin of slosh_session.h: link frames to
 * ticks of the fixed tick, with the same command timeout and counters
 * (slosh_session_link.h) and the fixed controller's stop setpoint
 * (slosh_ctrl_q31_stop_setpoint).
 */
#ifndef SLOSH_SESSION_Q31_H
#define SLOSH_SESSION_Q31_H

#include "slosh/slosh_link_codec_q31.h"
#include "slosh/slosh_session_link.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The fields of slosh_session (slosh_session.h), for the fixed tick. */
typedef struct {
    slosh_ctrl_q31 *ctrl;    /* initialised controller, caller-owned */
    slosh_session_link link; /* timeout and counters */
} slosh_session_q31;

/* timeout_ticks 0 gives the default of 100 ticks (100 ms at 1 kHz). */
void slosh_session_q31_init(slosh_session_q31 *s, slosh_ctrl_q31 *ctrl, unsigned long timeout_ticks);

/* One tick with the frame of this slot (or NULL); returns the status of the setpoint it carried. */
slosh_status slosh_session_q31_tick(slosh_session_q31 *s, const slosh_link_frame *frame, slosh_ctrl_q31_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SESSION_Q31_H */
