/* slosh_session_link.c - frame classification, command timeout and counters of a link session (see header). */
#include "slosh/slosh_session_link.h"

#include <stddef.h>
#include <string.h>

void slosh_session_link_init(slosh_session_link *l, unsigned long timeout_ticks)
{
    if (l == NULL) return;
    memset(l, 0, sizeof *l);
    l->timeout_ticks = timeout_ticks ? timeout_ticks : SLOSH_SESSION_DEFAULT_TIMEOUT;
}

slosh_session_action slosh_session_link_take(slosh_session_link *l, const slosh_link_frame *frame, int decoded)
{
    int valid = 0;
    if (frame != NULL) {
        if (decoded || (frame->type == SLOSH_LINK_TICK && frame->len == 0))
            valid = 1;
        else
            l->bad_frames++;
    }
    if (valid) {
        l->silent_ticks = 0;
        l->stopped = 0;
        return decoded ? SLOSH_SESSION_SETPOINT : SLOSH_SESSION_HOLD;
    }
    if (++l->silent_ticks >= l->timeout_ticks && !l->stopped) {
        l->stopped = 1;
        l->timeouts++;
        return SLOSH_SESSION_STOP;
    }
    return SLOSH_SESSION_HOLD;
}

slosh_status slosh_session_link_result(slosh_session_link *l, slosh_status st)
{
    if (st != SLOSH_OK) l->rejected_setpoints++;
    return st;
}
