/* slosh_session_q31.c - link frames to fixed-point ticks, with the command timeout (see header). */
#include "slosh/slosh_session_q31.h"

#include <stddef.h>

void slosh_session_q31_init(slosh_session_q31 *s, slosh_ctrl_q31 *ctrl, unsigned long timeout_ticks)
{
    if (s == NULL) return;
    s->ctrl = ctrl;
    slosh_session_link_init(&s->link, timeout_ticks);
}

slosh_status slosh_session_q31_tick(slosh_session_q31 *s, const slosh_link_frame *frame, slosh_ctrl_q31_output *out)
{
    if (s == NULL || s->ctrl == NULL || out == NULL) return SLOSH_E_NULL;
    slosh_setpoint_q31 sp;
    const int decoded = frame != NULL && slosh_link_q31_get_setpoint(frame, &sp) == SLOSH_OK;
    switch (slosh_session_link_take(&s->link, frame, decoded)) {
    case SLOSH_SESSION_SETPOINT:
        return slosh_session_link_result(&s->link, slosh_ctrl_q31_step(s->ctrl, &sp, out));
    case SLOSH_SESSION_STOP:
        slosh_ctrl_q31_stop_setpoint(s->ctrl, &sp);
        slosh_ctrl_q31_step(s->ctrl, &sp, out);
        return SLOSH_OK;
    default:
        return slosh_ctrl_q31_step(s->ctrl, NULL, out);
    }
}
