/*
 * slosh_trig.h - sine and cosine of one angle together, for the tick.
 *
 * The double build takes the C library's sin and cos. The float build
 * reduces the angle by the nearest multiple k of pi/2 with pi/2 split in
 * three parts (P1 8 and P2 11 significant bits, so k P1 and k P2 are exact
 * for |k| < 2^13; P3 the rest rounded to float, pi/2 - P1 - P2 - P3 =
 * -1.8e-15) and evaluates the Taylor polynomials of sin to r^9 and cos to
 * r^10 on |r| <= pi/4 (truncation below 3e-9, under half a float ulp of
 * either result), then swaps and negates by the quadrant k mod 4: about 25
 * FPU operations and no branch on the polynomial, where newlib's sinf and
 * cosf each run a range reduction and their own kernel (about 690
 * instructions per controller tick on the Cortex-M4F, README), and with
 * them newlib's 3 KB of reduction code and tables leave the images. An angle
 * beyond SLOSH_SINCOS_FAST_MAX is first reduced by the float nearest 2 pi
 * (fmodf, exact): off by |x| 2.8e-8, under half an ulp of the angle itself.
 * Infinite or NaN angles give NaN. Against sin/cos in double
 * (tests/host/test_trig.cpp): absolute error at most 1.2e-7 on
 * |x| <= SLOSH_SINCOS_FAST_MAX, relative 2 ulp on |x| <= pi/4.
 */
#ifndef SLOSH_TRIG_H
#define SLOSH_TRIG_H

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest |x| [rad] of the float build's reduction by pi/2 (k < 2^13). */
#define SLOSH_SINCOS_FAST_MAX 8192.0f

/* The float build's sine and cosine (slosh_trig.c; in every build, for its tests).
 * Out of line: nine call sites would otherwise add 3.4 KB to the images. */
void slosh_sincosf_fast(float x, float *s, float *c);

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
