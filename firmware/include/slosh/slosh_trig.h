/*
 * slosh_trig.h - sine and cosine of one angle together, for the tick.
 *
 * The double build takes the C library's sin and cos. The float build
 * reduces the angle by the nearest multiple k of pi/2 with pi/2 split in
 * three parts (P1 8 and P2 10 significant bits, so k P1 and k P2 are exact
 * for |k| < 2^14; P3 the rest rounded to float, pi/2 - P1 - P2 - P3 =
 * -1.8e-15) and evaluates the Taylor polynomials of sin to r^9 and cos to
 * r^10 on |r| <= pi/4 (truncation below 3e-9, under half a float ulp of
 * either result), then swaps and negates by the quadrant k mod 4. A dozen
 * FPU multiply-adds and no branch on the polynomial, where newlib's sinf and
 * cosf each run a range reduction and their own kernel (about 690
 * instructions per controller tick on the Cortex-M4F, README). Angles beyond
 * SLOSH_SINCOS_FAST_MAX and non-finite ones take sinf/cosf (a NaN stays NaN).
 * Against sin/cos in double (tests/host/test_trig.cpp): absolute error at
 * most 1.2e-7 on |x| <= SLOSH_SINCOS_FAST_MAX, relative 2 ulp on |x| <= pi/4.
 */
#ifndef SLOSH_TRIG_H
#define SLOSH_TRIG_H

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest |x| [rad] of the float build's own reduction (k < 2^12). */
#define SLOSH_SINCOS_FAST_MAX 4096.0f

/* The float build's sine and cosine (defined in every build, for its tests). */
static inline void slosh_sincosf_fast(float x, float *s, float *c)
{
    if (!(fabsf(x) <= SLOSH_SINCOS_FAST_MAX)) {
        *s = sinf(x);
        *c = cosf(x);
        return;
    }
    const float t = x * 0.636619772f; /* 2/pi */
    const int k = (int)(t + (t >= 0.0f ? 0.5f : -0.5f));
    const float kf = (float)k;
    const float r = ((x - kf * 0x1.92p+0f) - kf * 0x1.fb4p-12f) - kf * 0x1.4442d2p-24f;
    const float r2 = r * r;
    const float sr = r + r * r2 * (-1.66666672e-1f + r2 * (8.33333377e-3f + r2 * (-1.98412701e-4f + r2 * 2.75573188e-6f)));
    const float cr = 1.0f + r2 * (-0.5f + r2 * (4.16666679e-2f + r2 * (-1.38888892e-3f + r2 * (2.48015876e-5f + r2 * -2.75573188e-7f))));
    switch (k & 3) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}

/* s = sin(x), c = cos(x) in the build's scalar type. */
static inline void slosh_sincos(slosh_real x, slosh_real *s, slosh_real *c)
{
#if defined(SLOSH_REAL_DOUBLE) && SLOSH_REAL_DOUBLE
    *s = sin(x);
    *c = cos(x);
#else
    slosh_sincosf_fast(x, s, c);
#endif
}

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_TRIG_H */
