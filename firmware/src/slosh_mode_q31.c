/* slosh_mode_q31.c - closed-form PMD / PEN mode accelerations in fixed point (see header). */
#include "slosh/slosh_mode_q31.h"

#include <stddef.h>

/* cos(phi_x) below this (Q31, 3.05e-5) makes the pendulum equations singular. */
#define PEN_COS_MIN 65536

slosh_angle slosh_mode_q31_angle(const slosh_mode_q31_format *fmt, int32_t phi)
{
    return slosh_fx_round_shift((int64_t)phi * fmt->rad_to_angle, fmt->rad_to_angle_shift);
}

/* out = a x b, QF x QF -> QF. */
static void cross_fx(const int32_t a[3], const int32_t b[3], int F, int32_t out[3])
{
    out[0] = slosh_fx_dot2(a[1], b[2], slosh_fx_neg(a[2]), b[1], F);
    out[1] = slosh_fx_dot2(a[2], b[0], slosh_fx_neg(a[0]), b[2], F);
    out[2] = slosh_fx_dot2(a[0], b[1], slosh_fx_neg(a[1]), b[0], F);
}

/* a b floored by 2^3: a term of a Q(2F - 3) accumulator (|term| <= 2^59). */
static int64_t acc_term(int32_t a, int32_t b) { return slosh_fx_asr64((int64_t)a * b, 3); }

/* A = f + dw x p + w x (w x p) + 2 w x v_rel + jdqd: the relative acceleration
 * the constraint must cancel (slosh_mode.c), QF. Each component is summed in
 * one 64-bit accumulator (eight product terms and two scaled values, < 2^63
 * for any int32 inputs) and rounded once. */
static void frame_accel(const slosh_excitation_q31 *e, const int32_t p[3], const int32_t vrel[3],
                        const int32_t jdqd[3], int F, int32_t A[3])
{
    int32_t wp[3];
    cross_fx(e->w, p, F, wp);
    const int64_t one = (int64_t)1 << (F - 3); /* a QF value times this is Q(2F - 3) */
    _Pragma("GCC unroll 3") /* the cyclic indices become constants */
    for (int i = 0; i < 3; ++i) {
        const int j = i == 2 ? 0 : i + 1, k = i == 0 ? 2 : i - 1;
        const int64_t acc = (int64_t)e->f[i] * one + (int64_t)jdqd[i] * one +
                            acc_term(e->dw[j], p[k]) - acc_term(e->dw[k], p[j]) +
                            acc_term(e->w[j], wp[k]) - acc_term(e->w[k], wp[j]) +
                            2 * (acc_term(e->w[j], vrel[k]) - acc_term(e->w[k], vrel[j]));
        A[i] = slosh_fx_round_shift(acc, F - 3);
    }
}

static slosh_status pmd_accel(const slosh_mode_q31 *m, int F, const int32_t q[2], const int32_t qd[2],
                              const slosh_excitation_q31 *e, int32_t qdd[2])
{
    const int32_t x = q[0], y = q[1], a = qd[0], b = qd[1], il = m->inv_length;
    const int32_t u0 = slosh_fx_mul(x, il, F), u1 = slosh_fx_mul(y, il, F);
    const int32_t r2 = slosh_fx_dot2(x, x, y, y, F);
    const int32_t p[3] = {x, y, slosh_fx_sat32((int64_t)m->offset + slosh_fx_mul(r2, il, F + 1))};
    const int32_t vrel[3] = {a, b, slosh_fx_dot2(u0, a, u1, b, F)};
    const int32_t jdqd[3] = {0, 0, slosh_fx_mul(slosh_fx_dot2(a, a, b, b, F), il, F)};
    int32_t A[3];
    frame_accel(e, p, vrel, jdqd, F, A);
    /* -(I + u u^T)^-1 J^T A with J^T A = A_xy + u A_z, rearranged so that no
     * intermediate exceeds the size of A: -A_xy + u (u.A_xy - A_z) / (1 + |u|^2). */
    const int32_t den = slosh_fx_sat32(((int64_t)1 << F) + slosh_fx_dot2(u0, u0, u1, u1, F)); /* >= 1 */
    const int32_t num = slosh_fx_sat32((int64_t)slosh_fx_dot2(u0, A[0], u1, A[1], F) - A[2]);
    int sh;
    const uint32_t inv_den = slosh_fx_recip((uint32_t)den, &sh);
    const int32_t corr = slosh_fx_mul_recip(num, inv_den, sh, F);
    qdd[0] = slosh_fx_sat32(-(int64_t)A[0] + slosh_fx_mul(u0, corr, F) - slosh_fx_mul(m->damping, a, F));
    qdd[1] = slosh_fx_sat32(-(int64_t)A[1] + slosh_fx_mul(u1, corr, F) - slosh_fx_mul(m->damping, b, F));
    return SLOSH_OK;
}

static slosh_status pen_accel(const slosh_mode_q31 *m, const slosh_mode_q31_format *fmt, const int32_t q[2],
                              const int32_t qd[2], const slosh_excitation_q31 *e, int32_t qdd[2])
{
    const int F = SLOSH_Q31_FRAC;
    slosh_q31 sy, cy, sx, cx;
    slosh_fx_sincos(slosh_mode_q31_angle(fmt, q[0]), &sy, &cy);
    slosh_fx_sincos(slosh_mode_q31_angle(fmt, q[1]), &sx, &cx);
    if (cx < PEN_COS_MIN) return SLOSH_E_SINGULAR;
    const int32_t l = m->length, a = qd[0], b = qd[1];
    const slosh_q31 cxsy = slosh_fx_mul31(cx, sy), cxcy = slosh_fx_mul31(cx, cy);
    const slosh_q31 sxsy = slosh_fx_mul31(sx, sy), sxcy = slosh_fx_mul31(sx, cy);
    /* p = [-l cx sy, l sx, c0 + l - l cx cy] */
    const int32_t p[3] = {slosh_fx_neg(slosh_fx_mul(l, cxsy, 31)), slosh_fx_mul(l, sx, 31),
                          slosh_fx_sat32((int64_t)m->offset + l - slosh_fx_mul(l, cxcy, 31))};
    /* v_rel = l [-cx cy a + sx sy b, cx b, cx sy a + sx cy b] */
    const int32_t vrel[3] = {slosh_fx_mul(l, slosh_fx_dot2(slosh_fx_neg(cxcy), a, sxsy, b, 31), F),
                             slosh_fx_mul(l, slosh_fx_mul(cx, b, 31), F),
                             slosh_fx_mul(l, slosh_fx_dot2(cxsy, a, sxcy, b, 31), F)};
    /* J_d q_d = l [cx sy (a^2 + b^2) + sx cy 2ab, -sx b^2, cx cy (a^2 + b^2) - sx sy 2ab] */
    const int32_t s2 = slosh_fx_dot2(a, a, b, b, F), ab2 = slosh_fx_mul(a, b, F - 1), bb = slosh_fx_mul(b, b, F);
    const int32_t jdqd[3] = {slosh_fx_mul(l, slosh_fx_dot2(cxsy, s2, sxcy, ab2, 31), F),
                             slosh_fx_neg(slosh_fx_mul(l, slosh_fx_mul(sx, bb, 31), F)),
                             slosh_fx_mul(l, slosh_fx_dot2(cxcy, s2, slosh_fx_neg(sxsy), ab2, 31), F)};
    int32_t A[3];
    frame_accel(e, p, vrel, jdqd, F, A);
    const int32_t n0 = slosh_fx_mul(slosh_fx_dot2(cy, A[0], slosh_fx_neg(sy), A[2], 31), m->inv_length, F);
    const int32_t trig1[3] = {sxsy, cx, sxcy};
    const int32_t n1 = slosh_fx_mul(slosh_fx_dot3(trig1, A, 31), m->inv_length, F);
    int sh;
    const uint32_t inv_cx = slosh_fx_recip((uint32_t)cx, &sh);
    qdd[0] = slosh_fx_sat32((int64_t)slosh_fx_mul_recip(n0, inv_cx, sh, 31) - slosh_fx_mul(m->damping, a, F));
    qdd[1] = slosh_fx_sat32(-(int64_t)n1 - slosh_fx_mul(m->damping, b, F));
    return SLOSH_OK;
}

slosh_status slosh_mode_q31_accel(const slosh_mode_q31 *m, slosh_model_kind kind, const slosh_mode_q31_format *fmt,
                                  const int32_t q[2], const int32_t qd[2], const slosh_excitation_q31 *e,
                                  int32_t qdd[2])
{
    if (m == NULL || fmt == NULL || q == NULL || qd == NULL || e == NULL || qdd == NULL) return SLOSH_E_NULL;
    switch (kind) {
    case SLOSH_MODEL_PMD: return pmd_accel(m, SLOSH_Q31_FRAC, q, qd, e, qdd);
    case SLOSH_MODEL_PEN: return pen_accel(m, fmt, q, qd, e, qdd);
    default: return SLOSH_E_UNSUPPORTED;
    }
}
