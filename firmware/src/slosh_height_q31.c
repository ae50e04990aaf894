/* slosh_height_q31.c - sloshing-height maps in fixed point (see header). */
#include "slosh/slosh_height_q31.h"

#include <stddef.h>

/* 1e-6 in Q31: below it a tangent formula is singular, as in the float build. */
#define TAN_COS_MIN 2147

/* floor(sqrt(a^2 + b^2)) for QF a, b: QF (exact integer root of the 64-bit sum). */
static int32_t hypot_fx(int32_t a, int32_t b)
{
    const uint64_t s = (uint64_t)((int64_t)a * a) + (uint64_t)((int64_t)b * b); /* < 2^63 */
    const uint32_t r = slosh_fx_isqrt64(s);
    return r > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)r;
}

/* sqrt(a^2 + b^2) for Q31 a, b with a^2 + b^2 <= 1: Q31. */
static slosh_q31 hypot_q31(slosh_q31 a, slosh_q31 b)
{
    return slosh_fx_sqrt(slosh_fx_add(slosh_fx_mul31(a, a), slosh_fx_mul31(b, b)));
}

static int32_t abs_q31(int32_t v) { return v < 0 ? slosh_fx_neg(v) : v; }

slosh_status slosh_height_q31_mode(const slosh_mode_q31 *m, slosh_model_kind kind, slosh_height_formula formula,
                                   const slosh_mode_q31_format *fmt, const int32_t q[2], int32_t *eta)
{
    if (m == NULL || fmt == NULL || q == NULL || eta == NULL) return SLOSH_E_NULL;
    const slosh_status ok = slosh_height_check(kind, formula);
    if (ok != SLOSH_OK) return ok;
    const int F = SLOSH_Q31_FRAC;
    if (kind != SLOSH_MODEL_PEN) {
        *eta = slosh_fx_mul(m->height_gain, hypot_fx(q[0], q[1]), F);
        return SLOSH_OK;
    }
    slosh_q31 sy, cy, sx, cx;
    const slosh_angle ay = slosh_mode_q31_angle(fmt, q[0]), ax = slosh_mode_q31_angle(fmt, q[1]);
    slosh_fx_sincos(ay, &sy, &cy);
    slosh_fx_sincos(ax, &sx, &cx);
    switch (formula) {
    case SLOSH_HEIGHT_PEN_TAN: {
        const slosh_q31 c = abs_q31(slosh_fx_mul31(cx, cy));
        if (c < TAN_COS_MIN) return SLOSH_E_SINGULAR;
        const slosh_q31 sin_beta = hypot_q31(sx, slosh_fx_mul31(cx, sy));
        *eta = slosh_fx_mul(m->height_gain, slosh_fx_div(sin_beta, c, F), F);
        return SLOSH_OK;
    }
    case SLOSH_HEIGHT_PEN_TAN_XY: {
        if (abs_q31(cx) < TAN_COS_MIN || abs_q31(cy) < TAN_COS_MIN) return SLOSH_E_SINGULAR;
        const int32_t tx = slosh_fx_div(sx, cx, F), ty = slosh_fx_div(sy, cy, F);
        *eta = slosh_fx_mul(m->height_gain, hypot_fx(tx, ty), F);
        return SLOSH_OK;
    }
    case SLOSH_HEIGHT_PEN_RAD:
        *eta = slosh_fx_mul(m->height_gain, hypot_q31(slosh_fx_mul31(sy, cx), sx), 31);
        return SLOSH_OK;
    case SLOSH_HEIGHT_PEN_VERT: {
        /* (1 - cx cy)/2 = hx^2 + cx hy^2 with h = sin(angle/2): Q31, <= 1 for a hanging pendulum;
         * sqrt(2 (1 - cx cy)) = 2 sqrt((1 - cx cy)/2). */
        slosh_q31 hx, hy, unused;
        slosh_fx_sincos(slosh_fx_asr32(ax, 1), &hx, &unused);
        slosh_fx_sincos(slosh_fx_asr32(ay, 1), &hy, &unused);
        const slosh_q31 half = slosh_fx_add(slosh_fx_mul31(hx, hx), slosh_fx_mul31(cx, slosh_fx_mul31(hy, hy)));
        *eta = slosh_fx_mul(m->height_gain, slosh_fx_sqrt(half), 30);
        return SLOSH_OK;
    }
    default: break;
    }
    return SLOSH_E_UNSUPPORTED;
}

int32_t slosh_height_q31_vortex(int32_t vortex_gain, int32_t w_z)
{
    return slosh_fx_mul(vortex_gain, slosh_fx_mul(w_z, w_z, SLOSH_Q31_FRAC), SLOSH_Q31_FRAC);
}
