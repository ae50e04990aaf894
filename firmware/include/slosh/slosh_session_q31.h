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

typedef struct {
    slosh_ctrl_q31 *ctrl;
    unsigned long timeout_ticks;
    unsigned long silent_ticks;
    int stopped;
    uint32_t rejected_setpoints;
    uint32_t bad_frames;
    uint32_t timeouts;
} slosh_session_q31;

void slosh_session_q31_init(slosh_session_q31 *s, slosh_ctrl_q31 *ctrl, unsigned long timeout_ticks);
slosh_status slosh_session_q31_tick(slosh_session_q31 *s, const slosh_link_frame *frame, slosh_ctrl_q31_output *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SESSION_Q31_H */
