/* slosh_liquid_q31.c - fixed-point liquid rotation (see header). */
#include "slosh/slosh_liquid_q31.h"

#include <stddef.h>

slosh_status slosh_liquid_q31_check(const slosh_liquid_q31 *m)
{
    if (m == NULL) return SLOSH_E_NULL;
    switch (m->rotation) {
    case SLOSH_LIQUID_CONTAINER:
    case SLOSH_LIQUID_VISCOUS:
    case SLOSH_LIQUID_NONE: break;
    default: return SLOSH_E_UNSUPPORTED;
    }
    if (m->rate < 0 || m->vortex_gain < 0) return SLOSH_E_RANGE;
    if (m->rotation == SLOSH_LIQUID_NONE && m->vortex_gain == 0) return SLOSH_E_RANGE;
    for (int i = 0; i < 2; ++i)
        if (m->decay[i] < 0 || m->g1[i] < 0 || m->g2[i] < 0) return SLOSH_E_RANGE;
    return SLOSH_OK;
}

void slosh_liquid_q31_start(const slosh_liquid_q31 *m, const slosh_excitation_q31 *e0, slosh_liquid_q31_state *s)
{
    s->angle = 0;
    s->rate = m->rotation == SLOSH_LIQUID_NONE ? slosh_fx_neg(e0->w[2]) : 0;
}

/* A QF radian increment given as X / 2^(31 + step_shift) (X in 64 bits) as a binary angle. */
static slosh_angle increment(const slosh_mode_q31_format *fmt, int step_shift, int64_t x)
{
    /* to QF + 8 fractional bits first (|x| < 2^63, the result far below), then by the
     * binary-angle factor: rad_to_angle / 2^(shift + 8) per unit */
    const int64_t y = (int64_t)slosh_fx_asr64(x + ((int64_t)1 << (22 + step_shift)), 23 + step_shift);
    return slosh_fx_mul64(y, (uint32_t)fmt->rad_to_angle, fmt->rad_to_angle_shift + 8);
}

void slosh_liquid_q31_advance(const slosh_liquid_q31 *m, const slosh_mode_q31_format *fmt, int step_shift,
                              const slosh_liquid_q31_state *s, int32_t wz0, int32_t wz1, int half,
                              slosh_liquid_q31_state *out)
{
    const int i = half ? 1 : 0;
    const int64_t db = (int64_t)wz1 - wz0;
    switch (m->rotation) {
    case SLOSH_LIQUID_VISCOUS: {
        out->rate = slosh_fx_sat32(slosh_fx_asr64((int64_t)s->rate * m->decay[i] - db * m->g1[i] + ((int64_t)1 << 30), 31));
        const int64_t x = (int64_t)s->rate * m->g1[i] - db * m->g2[i];
        out->angle = (slosh_angle)((uint32_t)s->angle + (uint32_t)increment(fmt, step_shift, x));
        return;
    }
    case SLOSH_LIQUID_NONE: {
        /* c = 1 or 1/2: -(w_z0 c + db c^2 / 2) as X / 2^31 */
        const int64_t wz_end = half ? (int64_t)wz0 + db / 2 : (int64_t)wz1;
        out->rate = slosh_fx_sat32(-wz_end);
        const int64_t x = half ? -((int64_t)wz0 * ((int64_t)1 << 30) + db * ((int64_t)1 << 28))
                               : -((int64_t)wz0 * ((int64_t)1 << 31) + db * ((int64_t)1 << 30));
        out->angle = (slosh_angle)((uint32_t)s->angle + (uint32_t)increment(fmt, step_shift, x));
        return;
    }
    default: *out = *s; return;
    }
}

/* out = Rz(angle)^T v, c and s Q31. */
static void turn_back(slosh_q31 c, slosh_q31 s, const int32_t v[3], int32_t out[3])
{
    out[0] = slosh_fx_dot2(c, v[0], s, v[1], 31);
    out[1] = slosh_fx_dot2(slosh_fx_neg(s), v[0], c, v[1], 31);
    out[2] = v[2];
}

void slosh_liquid_q31_frame(const slosh_liquid_q31 *m, const slosh_liquid_q31_state *s, const slosh_excitation_q31 *e,
                            slosh_excitation_q31 *out)
{
    if (m->rotation == SLOSH_LIQUID_CONTAINER) {
        *out = *e;
        return;
    }
    const int F = SLOSH_Q31_FRAC;
    const int none = m->rotation == SLOSH_LIQUID_NONE;
    const int32_t u = none ? slosh_fx_neg(e->w[2]) : s->rate;
    /* dw_z + du: 0 without rotation, -kappa u with the drag */
    const int32_t dwz = none ? 0 : slosh_fx_neg(slosh_fx_mul(m->rate, u, F));
    slosh_q31 sn, c;
    slosh_fx_sincos(s->angle, &sn, &c);
    const int32_t w[3] = {e->w[0], e->w[1], slosh_fx_sat32((int64_t)e->w[2] + u)};
    const int32_t dw[3] = {slosh_fx_sat32((int64_t)e->dw[0] + slosh_fx_mul(u, e->w[1], F)),
                           slosh_fx_sat32((int64_t)e->dw[1] - slosh_fx_mul(u, e->w[0], F)), dwz};
    turn_back(c, sn, e->f, out->f);
    turn_back(c, sn, w, out->w);
    turn_back(c, sn, dw, out->dw);
}
