/* slosh_session_q31.c - link frames to fixed-point ticks, with the command timeout (see header). */
#include "slosh/slosh_session_q31.h"

#include <stddef.h>
#include <string.h>

void slosh_session_q31_init(slosh_session_q31 *s, slosh_ctrl_q31 *ctrl, unsigned long timeout_ticks)
{
    if (s == NULL) return;
    memset(s, 0, sizeof *s);
    s->ctrl = ctrl;
    s->timeout_ticks = timeout_ticks ? timeout_ticks : 100u;
}

/* v |v| / (2 a) brought from (level 1, level 2) to level 0: num 2^(s0 + s2 - 2 s1) / (2 a). */
static int64_t braking_offset(int64_t num, int32_t acc, int e)
{
    if (acc <= 0) return 0;
    const int64_t den = 2 * (int64_t)acc;
    int64_t q = num / den; /* |num| <= 2^62 */
    if (e < 0) return slosh_fx_asr64(q, e < -62 ? 62 : -e);
    if (e > 30) e = 30;
    if (q > ((int64_t)1 << 32) || q < -((int64_t)1 << 32)) return q > 0 ? INT32_MAX : INT32_MIN;
    return q * ((int64_t)1 << e);
}

static int32_t clamp(int64_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : (int32_t)v); }

static void stop_setpoint(const slosh_session_q31 *s, slosh_setpoint_q31 *sp)
{
    const slosh_ctrl_q31 *c = s->ctrl;
    const slosh_ctrl_q31_config *cfg = &c->cfg;
    const slosh_fir_q31 *lf = &c->lin.fir;
    uint64_t v2 = 0;
    for (int i = 0; i < 3; ++i) v2 += (uint64_t)((int64_t)lf->out[1][i] * lf->out[1][i]);
    const int64_t speed = slosh_fx_isqrt64(v2);
    const int *L = cfg->lin_fmt.level_shift, *G = cfg->rot_fmt.level_shift;
    for (int i = 0; i < 3; ++i) {
        const int64_t x = lf->out[0][i] + braking_offset(lf->out[1][i] * speed, c->lin.active.acc, L[0] + L[2] - 2 * L[1]);
        sp->target[i] = clamp(x, cfg->workspace_min[i], cfg->workspace_max[i]);
    }
    const int64_t w = c->rot.fir.out[1][0];
    const int64_t g = c->rot.fir.out[0][0] + braking_offset(w * (w < 0 ? -w : w), c->rot.active.acc, G[0] + G[2] - 2 * G[1]);
    sp->gamma = clamp(g, -cfg->gamma_max, cfg->gamma_max);
    sp->lin = c->lin.active;
    sp->rot = c->rot.active;
    sp->tilt = c->tilt_active;
}

slosh_status slosh_session_q31_tick(slosh_session_q31 *s, const slosh_link_frame *frame, slosh_ctrl_q31_output *out)
{
    if (s == NULL || s->ctrl == NULL || out == NULL) return SLOSH_E_NULL;
    slosh_setpoint_q31 sp;
    const slosh_setpoint_q31 *use = NULL;
    int valid = 0;
    if (frame != NULL) {
        if (frame->type == SLOSH_LINK_SETPOINT && slosh_link_q31_get_setpoint(frame, &sp) == SLOSH_OK) {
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
        slosh_setpoint_q31 stop;
        stop_setpoint(s, &stop);
        s->stopped = 1;
        s->timeouts++;
        slosh_ctrl_q31_step(s->ctrl, &stop, out);
        return SLOSH_OK;
    }
    const slosh_status st = slosh_ctrl_q31_step(s->ctrl, use, out);
    if (use != NULL && st != SLOSH_OK) s->rejected_setpoints++;
    return st;
}
