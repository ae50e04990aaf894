/*
 * slosh_session_q31.h - fixed-point twin of slosh_session.h: link frames to
 * ticks of the fixed tick, with the same command timeout and braking stop
 * (target x + v |v| / (2 a) in integers, clamped to the workspace).
 */
#ifndef SLOSH_SESSION_Q31_H
#define SLOSH_SESSION_Q31_H

#include "slosh/slosh_link_codec_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The fields of slosh_session (slosh_session.h), for the fixed tick. */
typedef struct {
    slosh_ctrl_q31 *ctrl;         /* initialised controller, caller-owned */
    unsigned long timeout_ticks;  /* command timeout */
    unsigned long silent_ticks;   /* ticks since the last valid frame */
    int stopped;                  /* 1 once the timeout stop was commanded */
    uint32_t rejected_setpoints;  /* decoded but refused by the controller */
    uint32_t bad_frames;          /* wrong type or payload length */
    uint32_t timeouts;
} slosh_session_q31;

/* timeout_ticks 0 gives the default of 100 ticks (100 ms at 1 kHz). */
void slosh_session_q31_init(slosh_session_q31 *s, slosh_ctrl_q31 *ctrl, unsigned long timeout_ticks);

/* One tick with the frame of this slot (or NULL); returns the status of the setpoint it carried. */
slosh_status slosh_session_q31_tick(slosh_session_q31 *s, const slosh_link_frame *frame, slosh_ctrl_q31_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SESSION_Q31_H */
