/*
 * slosh_fx.h - fixed-point arithmetic for the fixed-point build: no
 * float, no libm, no undefined or implementation-defined behaviour.
 *
 * Formats:
 *   slosh_q31    value = raw / 2^31, range [-1, 1)
 *   slosh_angle  binary angle: angle = raw * pi / 2^31; wraps at +-pi like the angle itself
 *   "Qn"         any int32 with n fractional bits; products state their shift
 * Every function states its rounding and what it saturates. Right shifts of
 * negative numbers use slosh_fx_asr32/slosh_fx_asr64 (floor division by 2^s through
 * unsigned arithmetic), never >> on a negative signed value.
 * sin/cos: octant reduction and Taylor polynomials in Q30; atan2: 30 CORDIC
 * steps on Q30 operands. Constant tables: generated/slosh_fx_tables.c
 * (written by tools/gen_fx_tables.py).
 * The small primitives are inline: with constant shifts they compile to a
 * multiply-long and a few shifts.
 */
#ifndef SLOSH_FX_H
#define SLOSH_FX_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t slosh_q31;
typedef int32_t slosh_angle;

#define SLOSH_Q31_ONE_MINUS INT32_MAX /* largest Q31 value, 1 - 2^-31 */
#define SLOSH_ANGLE_HALF_PI 1073741824 /* pi/2 */
#define SLOSH_CORDIC_STEPS 30
#define SLOSH_SIN_TERMS 5
#define SLOSH_COS_TERMS 6

extern const int32_t slosh_cordic_atan[SLOSH_CORDIC_STEPS];
extern const int32_t slosh_cordic_gain_q30;
extern const int32_t slosh_sin_poly_q30[SLOSH_SIN_TERMS];
extern const int32_t slosh_cos_poly_q30[SLOSH_COS_TERMS];
extern const int32_t slosh_pi_q29;

/* floor(v / 2^s) for 0 <= s <= 31 (an arithmetic right shift, defined for negative v). */
static inline int32_t slosh_fx_asr32(int32_t v, int s)
{
    /* For v < 0, ~v = -v - 1 >= 0 shifts with defined behaviour and floor(v / 2^s) =
     * ~(~v >> s); compilers turn both branches into one arithmetic shift. */
    return v < 0 ? ~(~v >> s) : v >> s;
}

/* floor(v / 2^s) for 64-bit v and 0 <= s <= 62. */
static inline int64_t slosh_fx_asr64(int64_t v, int s)
{
    /* floor(v / 2^s) = ~(~v >> s) for negative v (~v = -v - 1 >= 0: a defined shift);
     * compilers turn both branches into one arithmetic shift (2 instructions on a
     * Cortex-M for a constant s, against 7 for a shift of the one's complement). */
    return v < 0 ? ~(~v >> s) : v >> s;
}

/* v clamped to [INT32_MIN, INT32_MAX]. */
static inline int32_t slosh_fx_sat32(int64_t v)
{
    /* v fits exactly when its high word is the sign of its low word: one comparison
     * of 32-bit words (and the result stays a 32-bit value for the products it feeds). */
    const uint32_t lo = (uint32_t)(uint64_t)v;
    const int32_t hi = (int32_t)(uint32_t)((uint64_t)v >> 32);
    const int32_t low = lo <= (uint32_t)INT32_MAX ? (int32_t)lo : -(int32_t)(~lo) - 1; /* lo as int32 */
    if (hi == (low < 0 ? -1 : 0)) return low;
    return hi < 0 ? INT32_MIN : INT32_MAX;
}

/* round(v / 2^s) (half up) for 0 <= s <= 62, saturated to int32: the
 * rescaling step of every fixed-point product. */
static inline int32_t slosh_fx_round_shift(int64_t v, int s)
{
    if (s == 0) return slosh_fx_sat32(v);
    /* floor(v / 2^s + 1/2) without forming v + 2^(s-1), which could overflow:
     * floor(v / 2^s) plus bit s-1 of v (set exactly when v mod 2^s >= 2^(s-1)). */
    return slosh_fx_sat32(slosh_fx_asr64(v, s) + (int64_t)(((uint64_t)v >> (s - 1)) & 1u));
}

/* a * b / 2^s for operands of any Q formats Qa, Qb giving Q(a+b-s): 64-bit
 * product, rounded half up, saturating; 0 <= s <= 62. (|a b| <= 2^62, so
 * adding 2^(s-1) cannot overflow: the same result as slosh_fx_round_shift.) */
static inline int32_t slosh_fx_mul(int32_t a, int32_t b, int s)
{
    const int64_t p = (int64_t)a * (int64_t)b;
    if (s == 0) return slosh_fx_sat32(p);
    return slosh_fx_sat32(slosh_fx_asr64(p + ((int64_t)1 << (s - 1)), s));
}

/* -v, saturating (-INT32_MIN gives INT32_MAX). */
static inline int32_t slosh_fx_neg(int32_t v) { return v == INT32_MIN ? INT32_MAX : -v; }

/* round((a0 b0 + a1 b1) / 2^s) and the three-term dot product, for any int32
 * operands and 2 <= s <= 62: each product is floored by 2^2 before the sum, so
 * the 64-bit accumulator cannot overflow (error < 1 LSB beyond the rounding). */
static inline int32_t slosh_fx_dot2(int32_t a0, int32_t b0, int32_t a1, int32_t b1, int s)
{
    const int64_t acc = slosh_fx_asr64((int64_t)a0 * b0, 2) + slosh_fx_asr64((int64_t)a1 * b1, 2);
    return slosh_fx_round_shift(acc, s - 2);
}

static inline int32_t slosh_fx_dot3(const int32_t a[3], const int32_t b[3], int s)
{
    const int64_t acc = slosh_fx_asr64((int64_t)a[0] * b[0], 2) + slosh_fx_asr64((int64_t)a[1] * b[1], 2) +
                        slosh_fx_asr64((int64_t)a[2] * b[2], 2); /* each term |.| <= 2^60 */
    return slosh_fx_round_shift(acc, s - 2);
}

/* a + b and a - b, saturating (64-bit intermediate). */
static inline slosh_q31 slosh_fx_add(slosh_q31 a, slosh_q31 b) { return slosh_fx_sat32((int64_t)a + (int64_t)b); }

/* a * b in Q31: 64-bit product, rounded half up, saturating (-1 * -1 gives 1 - 2^-31). */
static inline slosh_q31 slosh_fx_mul31(slosh_q31 a, slosh_q31 b) { return slosh_fx_mul(a, b, 31); }

/* round(a * r / 2^s) (half up) for a 64-bit a and an unsigned 32-bit factor r,
 * 0 <= s <= 62, saturated to int32: the product is formed exactly in 96 bits.
 * Used to scale running sums (a = sum of samples, r = 2^s / N). */
int32_t slosh_fx_mul64(int64_t a, uint32_t r, int s);

/* slosh_fx_mul64's common case (the cascade's running sums and scalings:
 * s >= 17, |a| < 2^46), exact: a = ah 2^16 + al, t = floor(a r / 2^16) =
 * ah r + floor(al r / 2^16) (|ah r| < 2^62), and since 2^(s-1) is a multiple
 * of 2^16, round(a r / 2^s) = floor((t + 2^(s-17)) / 2^(s-16)). */
static inline int slosh_fx_mul64_fast_ok(int64_t a, int s)
{
    return s >= 17 && a < ((int64_t)1 << 46) && a > -((int64_t)1 << 46);
}
/* round(t / 2^k) half up, saturated to int32, for |t| < 2^62 and a run-time
 * 1 <= k <= 31: the 64-bit shift written in 32-bit halves. (A Cortex-M has no
 * 64-bit shift; for a k known only at run time the compiler's sequence also
 * covers k >= 32, and with the rounding term and the saturation it takes about
 * twice the instructions.) The same value as slosh_fx_round_shift(t, k). */
static inline int32_t slosh_fx_round_shift_low(int64_t t, int k)
{
    const int64_t u = t + (int64_t)((uint32_t)1 << (k - 1)); /* |t| < 2^62: no overflow */
    const uint32_t lo = (uint32_t)(uint64_t)u;
    const int32_t hi = (int32_t)slosh_fx_asr64(u, 32);
    const uint32_t qlo = (lo >> k) | ((uint32_t)hi << (32 - k));
    const int32_t qhi = slosh_fx_asr32(hi, k);
    const int32_t low = qlo <= (uint32_t)INT32_MAX ? (int32_t)qlo : -(int32_t)(~qlo) - 1; /* qlo as int32 */
    if (qhi == (low < 0 ? -1 : 0)) return low;
    return qhi < 0 ? INT32_MIN : INT32_MAX;
}

/* floor(a r / 2^16) for |a| < 2^46: |.| < 2^62. */
static inline int64_t slosh_fx_mul64_part(int64_t a, uint32_t r)
{
    const int32_t ah = (int32_t)slosh_fx_asr64(a, 16); /* |ah| < 2^30 */
    const uint32_t al = (uint32_t)a & 0xFFFFu;
    return (int64_t)ah * (int64_t)r + (int64_t)(((uint64_t)al * r) >> 16);
}
static inline int32_t slosh_fx_mul64_fast(int64_t a, uint32_t r, int s)
{
    const int64_t t = slosh_fx_mul64_part(a, r);
    if (s - 16 < 32) return slosh_fx_round_shift_low(t, s - 16);
    return slosh_fx_sat32(slosh_fx_asr64(t + ((int64_t)1 << (s - 17)), s - 16));
}
/* slosh_fx_mul64 where the caller knows 17 <= s <= 47 and |a| < 2^46 (the
 * cascade's scalings of a stage, checked once per stage). */
static inline int32_t slosh_fx_mul64_low(int64_t a, uint32_t r, int s)
{
    return slosh_fx_round_shift_low(slosh_fx_mul64_part(a, r), s - 16);
}
/* slosh_fx_mul64 with the common case inline (the same value for every argument). */
static inline int32_t slosh_fx_mul64_inline(int64_t a, uint32_t r, int s)
{
    return slosh_fx_mul64_fast_ok(a, s) ? slosh_fx_mul64_fast(a, r, s) : slosh_fx_mul64(a, r, s);
}

/* floor(n / d) for d >= 1 and n < d 2^32 (the quotient fits 32 bits), and the
 * remainder in *rem (may be NULL): long division in two 16-bit digits with
 * 32-bit divisions (UDIV) instead of a 64-bit division routine. Outside that
 * domain (d = 0 included) UINT32_MAX with remainder 0, no division made. */
uint32_t slosh_fx_udiv64_32(uint64_t n, uint32_t d, uint32_t *rem);

/* num * 2^s / den rounded to nearest (ties away from zero), saturating;
 * 0 <= s <= 31; den = 0 gives the saturated value of num's sign (0 for 0).
 * Exact (a 64-bit division); see slosh_fx_recip for repeated divisors. */
int32_t slosh_fx_div(int32_t num, int32_t den, int s);

/* Reciprocal of d >= 1 by Newton's iteration (multiplications only):
 * 1/d = y / 2^(*shift) with y in (2^30, 2^31], relative error < 2^-29.
 * d = 0 gives y = 0. */
uint32_t slosh_fx_recip(uint32_t d, int *shift);

/* x * 2^s / d from a reciprocal (y, shift) of d: round(x y / 2^(shift - s)),
 * saturating; needs 0 <= shift - s <= 62. Within 1 LSB of slosh_fx_div plus the
 * reciprocal's relative error. */
static inline int32_t slosh_fx_mul_recip(int32_t x, uint32_t y, int shift, int s)
{
    return slosh_fx_round_shift((int64_t)x * (int64_t)y, shift - s); /* |x y| <= 2^62 */
}

/* round(v 2^s / m) for m >= 1 and 0 <= s <= 62, saturated to int32 (exact
 * long division; the inverse of a slosh_fx_mul64 scaling). */
int32_t slosh_fx_scale_div(int32_t v, int s, uint32_t m);

/* log2(x) in Q24 for x >= 1 (bit-by-bit squaring of a Q30 mantissa; error
 * < 2^-22); INT32_MIN for x = 0. */
#define SLOSH_LOG2_FRAC 24
int32_t slosh_fx_log2(uint64_t x);

/* floor(sqrt(v)), exact for every 64-bit v. */
uint32_t slosh_fx_isqrt64(uint64_t v);

/* sqrt(x) in Q31 for x >= 0 (floor, error < 1 LSB); 0 for x <= 0. */
slosh_q31 slosh_fx_sqrt(slosh_q31 x);

/* sin and cos of a binary angle in Q31 (|error| < 4e-9; cos(0) saturates to
 * 1 - 2^-31; exact at multiples of pi/2). */
void slosh_fx_sincos(slosh_angle a, slosh_q31 *s, slosh_q31 *c);

/* atan2(y, x) as a binary angle for any common scale of x and y (|error| < 3e-8 rad);
 * atan2(0, 0) = 0. */
slosh_angle slosh_fx_atan2(int32_t y, int32_t x);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_FX_H */
