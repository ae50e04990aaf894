/* slosh_session.c - link frames to controller ticks, with the command timeout (see header). */
#include "slosh/slosh_session.h"

#include <stddef.h>

void slosh_session_init(slosh_session *s, slosh_ctrl *ctrl, unsigned long timeout_ticks)
{
    if (s == NULL) return;
    s->ctrl = ctrl;
    slosh_session_link_init(&s->link, timeout_ticks);
}

slosh_status slosh_session_tick(slosh_session *s, const slosh_link_frame *frame, slosh_ctrl_output *out)
{
    if (s == NULL || s->ctrl == NULL || out == NULL) return SLOSH_E_NULL;
    slosh_setpoint sp;
    const int decoded = frame != NULL && slosh_link_get_setpoint(frame, &sp) == SLOSH_OK;
    switch (slosh_session_link_take(&s->link, frame, decoded)) {
    case SLOSH_SESSION_SETPOINT:
        return slosh_session_link_result(&s->link, slosh_ctrl_step(s->ctrl, &sp, out));
    case SLOSH_SESSION_STOP:
        slosh_ctrl_stop_setpoint(s->ctrl, &sp);
        slosh_ctrl_step(s->ctrl, &sp, out);
        return SLOSH_OK;
    default:
        return slosh_ctrl_step(s->ctrl, NULL, out);
    }
}
