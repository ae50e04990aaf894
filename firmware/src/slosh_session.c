/* slosh_session.c - link frames to controller ticks, with the command timeout (see header). */
#include "slosh/slosh_session.h"

#include <stddef.h>
#include <string.h>

void slosh_session_init(slosh_session *s, slosh_ctrl *ctrl, unsigned long timeout_ticks)
{
    if (s == NULL) return;
    memset(s, 0, sizeof *s);
    s->ctrl = ctrl;
    s->timeout_ticks = timeout_ticks ? timeout_ticks : 100u;
}

/* Target where the rotation centre stops when braking at the acceleration
 * limit from its current velocity: x + v |v| / (2 a). */
static void stop_setpoint(const slosh_session *s, slosh_setpoint *sp)
{
    const slosh_ctrl *c = s->ctrl;
    const slosh_fir *lf = &c->lin.fir;
    slosh_real v2 = SLOSH_R(0);
    for (int i = 0; i < 3; ++i) v2 += lf->out[1][i] * lf->out[1][i];
    const slosh_real k = slosh_sqrt(v2) / (SLOSH_R(2) * c->lin.active.acc);
    for (int i = 0; i < 3; ++i) {
        slosh_real x = lf->out[0][i] + k * lf->out[1][i];
        if (x < c->cfg.workspace_min[i]) x = c->cfg.workspace_min[i];
        if (x > c->cfg.workspace_max[i]) x = c->cfg.workspace_max[i];
        sp->target[i] = x;
    }
    const slosh_real w = c->rot.fir.out[1][0];
    slosh_real g = c->rot.fir.out[0][0] + w * slosh_fabs(w) / (SLOSH_R(2) * c->rot.active.acc);
    if (g > c->cfg.gamma_max) g = c->cfg.gamma_max;
    if (g < -c->cfg.gamma_max) g = -c->cfg.gamma_max;
    sp->gamma = g;
    sp->lin = c->lin.active;
    sp->rot = c->rot.active;
    sp->tilt = c->tilt_active;
}

slosh_status slosh_session_tick(slosh_session *s, const slosh_link_frame *frame, slosh_ctrl_output *out)
{
    if (s == NULL || s->ctrl == NULL || out == NULL) return SLOSH_E_NULL;
    slosh_setpoint sp;
    const slosh_setpoint *use = NULL;
    int valid = 0;
    if (frame != NULL) {
        if (frame->type == SLOSH_LINK_SETPOINT && slosh_link_get_setpoint(frame, &sp) == SLOSH_OK) {
            use = &sp;
            valid = 1;
        } else if (frame->type == SLOSH_LINK_TICK && frame->len == 0) {
            valid = 1;
        } else {
            s->bad_frames++;
        }
    }
    if (valid) {
        s->silent_ticks = 0;
        s->stopped = 0;
    } else if (++s->silent_ticks >= s->timeout_ticks && !s->stopped) {
        slosh_setpoint stop;
        stop_setpoint(s, &stop);
        s->stopped = 1;
        s->timeouts++;
        slosh_ctrl_step(s->ctrl, &stop, out);
        return SLOSH_OK;
    }
    const slosh_status st = slosh_ctrl_step(s->ctrl, use, out);
    if (use != NULL && st != SLOSH_OK) s->rejected_setpoints++;
    return st;
}
