/*
 * slosh_fixmath.h - fixed-point arithmetic for the fixed-point build: no
 * float, no libm, no undefined or implementation-defined behaviour.
 *
 * Formats:
 *   slosh_q31    value = raw / 2^31, range [-1, 1)
 *   slosh_angle  binary angle: angle = raw * pi / 2^31; wraps at +-pi like the angle itself
 * Every function states its rounding and what it saturates. Right shifts of
 * negative numbers use slosh_asr32 (floor division by 2^s, computed through
 * unsigned arithmetic), never >> on a negative signed value.
 * sin/cos and atan2 use 30 CORDIC steps on Q30 operands with the arctangent
 * table in generated/slosh_cordic_table.c (written by tools/gen_cordic_table.py).
 */
#ifndef SLOSH_FIXMATH_H
#define SLOSH_FIXMATH_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t slosh_q31;
typedef int32_t slosh_angle;

#define SLOSH_Q31_ONE_MINUS INT32_MAX /* largest Q31 value, 1 - 2^-31 */
#define SLOSH_ANGLE_HALF_PI 1073741824 /* pi/2 */
#define SLOSH_CORDIC_STEPS 30

extern const int32_t slosh_cordic_atan[SLOSH_CORDIC_STEPS];
extern const int32_t slosh_cordic_gain_q30;

/* floor(v / 2^s) for 0 <= s <= 31 (an arithmetic right shift, defined for negative v). */
int32_t slosh_asr32(int32_t v, int s);

/* v clamped to [INT32_MIN, INT32_MAX]. */
int32_t slosh_sat32(int64_t v);

/* a + b and a - b, saturating (64-bit intermediate). */
slosh_q31 slosh_q31_add(slosh_q31 a, slosh_q31 b);
slosh_q31 slosh_q31_sub(slosh_q31 a, slosh_q31 b);

/* floor(v / 2^s) for 64-bit v and 0 <= s <= 62. */
int64_t slosh_asr64(int64_t v, int s);

/* round(v / 2^s) (half up) for 0 <= s <= 62, saturated to int32: the
 * rescaling step of every fixed-point product. */
int32_t slosh_round_shift(int64_t v, int s);

/* a * b / 2^s for operands of any Q formats Qa, Qb giving Q(a+b-s): 64-bit
 * product, rounded half up, saturating; 0 <= s <= 62. */
int32_t slosh_fx_mul(int32_t a, int32_t b, int s);

/* round(a * r / 2^s) (half up) for a 64-bit a and an unsigned 32-bit factor r,
 * 0 <= s <= 62, saturated to int32: the product is formed exactly in 96 bits.
 * Used to scale running sums (a = sum of samples, r = 2^s / N). */
int32_t slosh_fx_mul64(int64_t a, uint32_t r, int s);

/* num * 2^s / den rounded to nearest (ties away from zero), saturating;
 * 0 <= s <= 31; den = 0 gives the saturated value of num's sign (0 for 0). */
int32_t slosh_fx_div(int32_t num, int32_t den, int s);

/* -v, saturating (-INT32_MIN gives INT32_MAX). */
int32_t slosh_fx_neg(int32_t v);

/* round((a0 b0 + a1 b1) / 2^s) and the three-term dot product, for any int32
 * operands and 2 <= s <= 62: each product is floored by 2^2 before the sum, so
 * the 64-bit accumulator cannot overflow (error < 1 LSB beyond the rounding). */
int32_t slosh_fx_dot2(int32_t a0, int32_t b0, int32_t a1, int32_t b1, int s);
int32_t slosh_fx_dot3(const int32_t a[3], const int32_t b[3], int s);

/* round(v 2^s / m) for m >= 1 and 0 <= s <= 62, saturated to int32 (exact
 * long division; the inverse of a slosh_fx_mul64 scaling). */
int32_t slosh_fx_scale_div(int32_t v, int s, uint32_t m);

/* log2(x) in Q24 for x >= 1 (bit-by-bit squaring of a Q30 mantissa; error
 * < 2^-22); INT32_MIN for x = 0. */
#define SLOSH_LOG2_FRAC 24
int32_t slosh_fx_log2(uint64_t x);

/* a * b in Q31: 64-bit product, rounded half up, saturating (-1 * -1 gives 1 - 2^-31). */
slosh_q31 slosh_q31_mul(slosh_q31 a, slosh_q31 b);

/* floor(sqrt(v)), exact for every 64-bit v. */
uint32_t slosh_isqrt64(uint64_t v);

/* sqrt(x) in Q31 for x >= 0 (floor, error < 1 LSB); 0 for x <= 0. */
slosh_q31 slosh_q31_sqrt(slosh_q31 x);

/* sin and cos of a binary angle in Q31 (|error| < 2e-8; cos(0) saturates to 1 - 2^-31). */
void slosh_q31_sincos(slosh_angle a, slosh_q31 *s, slosh_q31 *c);

/* atan2(y, x) as a binary angle for any common scale of x and y (|error| < 3e-8 rad);
 * atan2(0, 0) = 0. */
slosh_angle slosh_q31_atan2(int32_t y, int32_t x);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_FIXMATH_H */
