/* slosh_tilt_q31.c - tilt-compensation law in fixed point (see header). */
#include "slosh/slosh_tilt_q31.h"

#include <stddef.h>

#define Q29_ONE (1 << 29)

/* v mod 2^32 as a binary angle in [-2^31, 2^31). */
static slosh_angle wrap_angle(int64_t v)
{
    int64_t r = (int64_t)((uint64_t)v & 0xFFFFFFFFu);
    if (r >= ((int64_t)1 << 31)) r -= (int64_t)1 << 32;
    return (slosh_angle)r;
}

/* round(v / 2^s) half up in 64 bits, 0 <= s <= 62 (no saturation needed: |v| <= 2^62). */
static int64_t round_shift64(int64_t v, int s)
{
    if (s == 0) return v;
    const uint64_t rem = (uint64_t)v & ((((uint64_t)1) << s) - 1u);
    return slosh_fx_asr64(v, s) + (rem >= ((uint64_t)1 << (s - 1)) ? 1 : 0);
}

/* A value with `from` fractional bits re-expressed with `to` bits (rounded, saturating). */
static int32_t rescale(int32_t v, int from, int to)
{
    if (to >= from) return slosh_fx_sat32((int64_t)v * ((int64_t)1 << (to - from)));
    return slosh_fx_round_shift(v, from - to);
}

/* o = a (x) b with a in Q(A), b in Q29, o in Q(A + 29 - s): each component a
 * four-term sum, formed as two rounded pairs. Inlined: the law's quaternions
 * have literal zero components (z of the shortest rotations, x and y of the
 * gamma turn), whose products the compiler drops (the same sums). */
static inline __attribute__((always_inline)) void quat_mul_fx(const int32_t a[4], const int32_t b[4], int s, int32_t o[4])
{
    o[0] = slosh_fx_sat32((int64_t)slosh_fx_dot2(a[0], b[0], slosh_fx_neg(a[1]), b[1], s) +
                       slosh_fx_dot2(slosh_fx_neg(a[2]), b[2], slosh_fx_neg(a[3]), b[3], s));
    o[1] = slosh_fx_sat32((int64_t)slosh_fx_dot2(a[0], b[1], a[1], b[0], s) +
                       slosh_fx_dot2(a[2], b[3], slosh_fx_neg(a[3]), b[2], s));
    o[2] = slosh_fx_sat32((int64_t)slosh_fx_dot2(a[0], b[2], slosh_fx_neg(a[1]), b[3], s) +
                       slosh_fx_dot2(a[2], b[0], a[3], b[1], s));
    o[3] = slosh_fx_sat32((int64_t)slosh_fx_dot2(a[0], b[3], a[1], b[2], s) +
                       slosh_fx_dot2(slosh_fx_neg(a[2]), b[1], a[3], b[0], s));
}

/* 2 vec(a (x) conj(q)) for a in Q(A), q in Q29: the world rate, Q(A). */
static inline __attribute__((always_inline)) void rate_of(const int32_t a[4], const int32_t q[4], int32_t out[3])
{
    const int32_t qc[4] = {q[0], slosh_fx_neg(q[1]), slosh_fx_neg(q[2]), slosh_fx_neg(q[3])};
    int32_t p[4];
    quat_mul_fx(a, qc, 28, p); /* shift 28 = 29 - 1: includes the factor 2 */
    out[0] = p[1];
    out[1] = p[2];
    out[2] = p[3];
}

/* mu = sqrt(2 (1 + z)) in Q29 for z in Q29, z >= -1. */
static int32_t mu_of(int32_t z)
{
    const int64_t one_plus = (int64_t)Q29_ONE + z;
    if (one_plus <= 0) return 0;
    return (int32_t)slosh_fx_isqrt64((uint64_t)one_plus << 30); /* sqrt(2 (1+z) 2^58) <= 2^30 */
}

static int shift_ok(int s) { return s >= 0 && s <= 40; }

/* The law; alpha (one atan2) only when with_alpha, else 0. */
static slosh_status compute(int enable, const int32_t acc[3], const int32_t jerk[3], const int32_t snap[3],
                            int32_t gamma, int32_t dgamma, int32_t ddgamma, const slosh_tilt_q31_format *fmt,
                            int with_alpha, slosh_tilt_q31 *out)
{
    if (acc == NULL || jerk == NULL || snap == NULL || fmt == NULL || out == NULL) return SLOSH_E_NULL;
    const int A = fmt->acc_shift, J = fmt->jerk_shift, S = fmt->snap_shift, W = fmt->omega_shift,
              D = fmt->domega_shift, G1 = fmt->dgamma_shift, G2 = fmt->ddgamma_shift;
    if (!shift_ok(A) || !shift_ok(J) || !shift_ok(S) || !shift_ok(W) || !shift_ok(D) || !shift_ok(G1) ||
        !shift_ok(G2) || !shift_ok(fmt->gamma_shift) || fmt->gamma_to_angle_shift < 0 ||
        fmt->gamma_to_angle_shift > 62)
        return SLOSH_E_RANGE;
    if (fmt->beta_max <= 0 || fmt->beta_max >= SLOSH_ANGLE_HALF_PI) return SLOSH_E_RANGE;
    const int jw = W - J + A, sd = D - S + A, ww = 2 * W - D;
    if (jw < 0 || jw > 31 || sd < 0 || sd > 31 || ww < 2 || ww > 62 || 29 + G1 - W < 2 || 29 + G2 - D < 2 ||
        G1 + W - D < 2)
        return SLOSH_E_RANGE;

    /* gamma quaternion [cos(gamma/2), 0, 0, sin(gamma/2)], Q29 */
    const slosh_angle half_gamma =
        wrap_angle(round_shift64((int64_t)gamma * fmt->gamma_to_angle, fmt->gamma_to_angle_shift));
    slosh_q31 sg, cg;
    slosh_fx_sincos(half_gamma, &sg, &cg);
    const int32_t qg[4] = {slosh_fx_round_shift(cg, 2), 0, 0, slosh_fx_round_shift(sg, 2)};

    slosh_tilt_q31 t;
    t.saturated = 0;
    int32_t q[4];
    if (!enable) {
        t.alpha = t.beta = 0;
        for (int i = 0; i < 4; ++i) q[i] = qg[i];
        t.omega[0] = t.omega[1] = t.domega[0] = t.domega[1] = 0;
        t.omega[2] = rescale(dgamma, G1, W);
        t.domega[2] = rescale(ddgamma, G2, D);
    } else {
        const int32_t f[3] = {acc[0], acc[1], slosh_fx_sat32((int64_t)acc[2] + fmt->gravity)};
        if (f[2] <= 0) return SLOSH_E_RANGE;
        const uint64_t fh2 = (uint64_t)((int64_t)f[0] * f[0]) + (uint64_t)((int64_t)f[1] * f[1]);
        const uint32_t fh_u = slosh_fx_isqrt64(fh2);
        const int32_t fh = fh_u > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)fh_u;
        const uint32_t n_u = slosh_fx_isqrt64(fh2 + (uint64_t)((int64_t)f[2] * f[2]));
        const int32_t n = n_u > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)n_u;
        t.beta = slosh_fx_atan2(fh, f[2]);
        t.alpha = with_alpha ? wrap_angle((fh > 0 ? (int64_t)slosh_fx_atan2(f[1], f[0]) : 0) - 2 * (int64_t)half_gamma)
                             : 0;
        /* unit direction and its derivatives */
        int32_t u[3], jn[3], sn[3], ud[3], udd[3];
        int sh_n;
        const uint32_t inv_n = slosh_fx_recip((uint32_t)n, &sh_n); /* n >= f_z > 0 */
        for (int i = 0; i < 3; ++i) {
            u[i] = slosh_fx_mul_recip(f[i], inv_n, sh_n, 29);
            jn[i] = slosh_fx_mul_recip(jerk[i], inv_n, sh_n, jw);
            sn[i] = slosh_fx_mul_recip(snap[i], inv_n, sh_n, sd);
        }
        const int32_t nd = slosh_fx_dot3(u, jn, 29); /* Q W */
        for (int i = 0; i < 3; ++i) ud[i] = slosh_fx_sat32((int64_t)jn[i] - slosh_fx_mul(u[i], nd, 29));
        const int32_t ndd = slosh_fx_sat32((int64_t)slosh_fx_dot3(ud, jn, ww) + slosh_fx_dot3(u, sn, 29)); /* Q D */
        for (int i = 0; i < 3; ++i)
            udd[i] = slosh_fx_sat32((int64_t)sn[i] - 2 * (int64_t)slosh_fx_mul(ud[i], nd, ww) - slosh_fx_mul(u[i], ndd, 29));
        int32_t us[3] = {u[0], u[1], u[2]};
        if (t.beta > fmt->beta_max) { /* scale the horizontal part down to beta_max */
            slosh_q31 sb, cb;
            slosh_fx_sincos(fmt->beta_max, &sb, &cb);
            const int32_t sb29 = slosh_fx_round_shift(sb, 2);
            const uint32_t uh_u = slosh_fx_isqrt64((uint64_t)((int64_t)u[0] * u[0]) + (uint64_t)((int64_t)u[1] * u[1]));
            const int32_t uh = uh_u > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)uh_u;
            us[0] = slosh_fx_div(slosh_fx_mul(u[0], sb29, 29), uh, 29);
            us[1] = slosh_fx_div(slosh_fx_mul(u[1], sb29, 29), uh, 29);
            us[2] = slosh_fx_round_shift(cb, 2);
            t.beta = fmt->beta_max;
            t.saturated = 1;
        }
        /* shortest rotation e_z -> us (orientation) and e_z -> u (rates) */
        const int32_t mu = mu_of(u[2]), mus = t.saturated ? mu_of(us[2]) : mu; /* us = u unless saturated */
        if (mus <= 0 || mu <= 0) return SLOSH_E_RANGE;
        int sh_s, sh;
        const uint32_t inv_mu = slosh_fx_recip((uint32_t)mu, &sh);
        uint32_t inv_mus = inv_mu;
        sh_s = sh;
        if (t.saturated) inv_mus = slosh_fx_recip((uint32_t)mus, &sh_s);
        const int32_t qt[4] = {slosh_fx_mul_recip(slosh_fx_sat32((int64_t)Q29_ONE + us[2]), inv_mus, sh_s, 29),
                               slosh_fx_mul_recip(slosh_fx_neg(us[1]), inv_mus, sh_s, 29),
                               slosh_fx_mul_recip(us[0], inv_mus, sh_s, 29), 0};
        const int32_t md = slosh_fx_mul_recip(ud[2], inv_mu, sh, 29);
        const int32_t mdd = slosh_fx_mul_recip(slosh_fx_sat32((int64_t)udd[2] - slosh_fx_mul(md, md, ww)), inv_mu, sh, 29);
        const int32_t p[4] = {slosh_fx_sat32((int64_t)Q29_ONE + u[2]), slosh_fx_neg(u[1]), u[0], 0};
        const int32_t pd[4] = {ud[2], slosh_fx_neg(ud[1]), ud[0], 0};
        const int32_t pdd[4] = {udd[2], slosh_fx_neg(udd[1]), udd[0], 0};
        /* p, pd, pdd have no z component, so neither have qu, qd, qdd (products of 0) */
        int32_t qu[4], qd[4], qdd[4];
        qu[3] = qd[3] = qdd[3] = 0;
        for (int i = 0; i < 3; ++i) {
            qu[i] = slosh_fx_mul_recip(p[i], inv_mu, sh, 29);
            qd[i] = slosh_fx_mul_recip(slosh_fx_sat32((int64_t)pd[i] - slosh_fx_mul(qu[i], md, 29)), inv_mu, sh, 29);
            qdd[i] = slosh_fx_mul_recip(slosh_fx_sat32((int64_t)pdd[i] - slosh_fx_mul(qu[i], mdd, 29) -
                                                    2 * (int64_t)slosh_fx_mul(md, qd[i], ww)),
                                        inv_mu, sh, 29);
        }
        int32_t wt[3], dwt[3];
        rate_of(qd, qu, wt);
        rate_of(qdd, qu, dwt);
        quat_mul_fx(qt, qg, 29, q);
        for (int i = 0; i < 3; ++i) {
            t.omega[i] = slosh_fx_sat32((int64_t)wt[i] + slosh_fx_mul(dgamma, us[i], 29 + G1 - W));
            t.domega[i] = slosh_fx_sat32((int64_t)dwt[i] + slosh_fx_mul(ddgamma, us[i], 29 + G2 - D) +
                                      slosh_fx_mul(dgamma, ud[i], G1 + W - D));
        }
    }
    if (q[0] < 0)
        for (int i = 0; i < 4; ++i) q[i] = slosh_fx_neg(q[i]);
    /* R from the Q29 quaternion, Q30: 1 - 2 (y^2 + z^2) etc.; products are Q58, 2x/2^58 * 2^30 = x/2^27 */
    const int64_t w = q[0], x = q[1], y = q[2], z = q[3];
    t.rot[0] = slosh_fx_sat32(SLOSH_Q30_ONE - (int64_t)slosh_fx_round_shift(y * y + z * z, 27));
    t.rot[1] = slosh_fx_round_shift(x * y - w * z, 27);
    t.rot[2] = slosh_fx_round_shift(x * z + w * y, 27);
    t.rot[3] = slosh_fx_round_shift(x * y + w * z, 27);
    t.rot[4] = slosh_fx_sat32(SLOSH_Q30_ONE - (int64_t)slosh_fx_round_shift(x * x + z * z, 27));
    t.rot[5] = slosh_fx_round_shift(y * z - w * x, 27);
    t.rot[6] = slosh_fx_round_shift(x * z - w * y, 27);
    t.rot[7] = slosh_fx_round_shift(y * z + w * x, 27);
    t.rot[8] = slosh_fx_sat32(SLOSH_Q30_ONE - (int64_t)slosh_fx_round_shift(x * x + y * y, 27));
    for (int i = 0; i < 4; ++i) t.quat[i] = slosh_fx_sat32(2 * (int64_t)q[i]);
    *out = t;
    return SLOSH_OK;
}

slosh_status slosh_tilt_q31_compute(int enable, const int32_t acc[3], const int32_t jerk[3], const int32_t snap[3],
                                    int32_t gamma, int32_t dgamma, int32_t ddgamma,
                                    const slosh_tilt_q31_format *fmt, slosh_tilt_q31 *out)
{
    return compute(enable, acc, jerk, snap, gamma, dgamma, ddgamma, fmt, 1, out);
}

slosh_status slosh_tilt_q31_compute_pose(int enable, const int32_t acc[3], const int32_t jerk[3],
                                         const int32_t snap[3], int32_t gamma, int32_t dgamma, int32_t ddgamma,
                                         const slosh_tilt_q31_format *fmt, slosh_tilt_q31 *out)
{
    return compute(enable, acc, jerk, snap, gamma, dgamma, ddgamma, fmt, 0, out);
}
