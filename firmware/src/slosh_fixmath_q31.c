/* slosh_fixmath_q31.c - saturating Q31 arithmetic, integer square root and
 * CORDIC sin/cos/atan2 (see slosh_fixmath.h). */
#include "slosh/slosh_fixmath.h"

#include <stddef.h>

int32_t slosh_asr32(int32_t v, int s)
{
    /* Bias into [0, 2^32), shift logically, remove the shifted bias: exact floor. */
    const uint32_t biased = (uint32_t)v + 0x80000000u;
    const int64_t r = (int64_t)(biased >> s) - (int64_t)(0x80000000u >> s);
    return (int32_t)r;
}

int32_t slosh_sat32(int64_t v)
{
    if (v > INT32_MAX) return INT32_MAX;
    if (v < INT32_MIN) return INT32_MIN;
    return (int32_t)v;
}

slosh_q31 slosh_q31_add(slosh_q31 a, slosh_q31 b) { return slosh_sat32((int64_t)a + (int64_t)b); }

slosh_q31 slosh_q31_sub(slosh_q31 a, slosh_q31 b) { return slosh_sat32((int64_t)a - (int64_t)b); }

int64_t slosh_asr64(int64_t v, int s)
{
    if (s == 0) return v; /* (the bias 2^63 itself does not fit int64) */
    const uint64_t biased = (uint64_t)v + 0x8000000000000000u;
    return (int64_t)(biased >> s) - (int64_t)(0x8000000000000000u >> s);
}

int32_t slosh_round_shift(int64_t v, int s)
{
    if (s == 0) return slosh_sat32(v);
    /* floor(v / 2^s + 1/2) without forming v + 2^(s-1), which could overflow. */
    const int64_t q = slosh_asr64(v, s);
    const uint64_t rem = (uint64_t)v & ((((uint64_t)1) << s) - 1u); /* v mod 2^s, in [0, 2^s) */
    return slosh_sat32(q + (rem >= ((uint64_t)1 << (s - 1)) ? 1 : 0));
}

int32_t slosh_fx_mul(int32_t a, int32_t b, int s)
{
    return slosh_round_shift((int64_t)a * (int64_t)b, s); /* |a b| <= 2^62 */
}

int32_t slosh_fx_mul64(int64_t a, uint32_t r, int s)
{
    /* a = ah 2^32 + al with ah in [-2^31, 2^31), al in [0, 2^32): a r = P 2^32 + Q. */
    const int64_t ah = slosh_asr64(a, 32);
    const uint64_t al = (uint64_t)a & 0xFFFFFFFFu;
    const int64_t P = ah * (int64_t)r; /* |P| < 2^63 */
    const uint64_t Q = al * (uint64_t)r;
    /* 128-bit value hi 2^64 + lo (two's complement in hi) */
    uint64_t lo = ((uint64_t)P << 32) + Q;
    int64_t hi = slosh_asr64(P, 32) + (lo < Q ? 1 : 0);
    if (s > 0) {
        const uint64_t half = (uint64_t)1 << (s - 1);
        const uint64_t lo2 = lo + half;
        hi += (lo2 < lo) ? 1 : 0; /* |hi| < 2^31 + 1: no overflow */
        lo = (lo2 >> s) | ((uint64_t)hi << (64 - s));
        hi = slosh_asr64(hi, s);
    }
    /* saturate the 128-bit result to int32 */
    if (hi > 0 || (hi == 0 && lo > (uint64_t)INT32_MAX)) return INT32_MAX;
    if (hi < -1 || (hi == -1 && lo < (uint64_t)0xFFFFFFFF80000000u)) return INT32_MIN;
    return (int32_t)(int64_t)lo;
}

int32_t slosh_fx_scale_div(int32_t v, int s, uint32_t m)
{
    if (m == 0) return v > 0 ? INT32_MAX : (v < 0 ? INT32_MIN : 0);
    const uint64_t a = (uint64_t)(v < 0 ? -(int64_t)v : (int64_t)v); /* <= 2^31 */
    uint64_t q;
    if (s <= 32) {
        q = ((a << s) + m / 2u) / m; /* a 2^s <= 2^63 */
    } else {
        /* (a 2^32 / m) 2^(s-32) + rounded remainder; a 2^32 <= 2^63 */
        const uint64_t n = a << 32, q0 = n / m, r0 = n % m;
        const int e = s - 32; /* r0 < 2^32, e <= 30: r0 2^e < 2^62 */
        if (q0 >> (62 - e)) return v < 0 ? INT32_MIN : INT32_MAX;
        q = (q0 << e) + (((r0 << e) + m / 2u) / m);
    }
    if (q > (uint64_t)INT32_MAX) return v < 0 ? INT32_MIN : INT32_MAX;
    return v < 0 ? -(int32_t)q : (int32_t)q;
}

int32_t slosh_fx_log2(uint64_t x)
{
    if (x == 0) return INT32_MIN;
    int e = 63;
    while (!(x >> e)) --e;
    /* mantissa in Q30, [1, 2) */
    uint64_t m = (e >= 30) ? (x >> (e - 30)) : (x << (30 - e));
    int32_t frac = 0;
    for (int i = 0; i < SLOSH_LOG2_FRAC; ++i) {
        m = (m * m) >> 30; /* < 2^62 */
        frac <<= 1;
        if (m >= ((uint64_t)1 << 31)) {
            m >>= 1;
            frac |= 1;
        }
    }
    return (int32_t)(e * (1 << SLOSH_LOG2_FRAC)) + frac;
}

int32_t slosh_fx_div(int32_t num, int32_t den, int s)
{
    if (den == 0) return num > 0 ? INT32_MAX : (num < 0 ? INT32_MIN : 0);
    /* |num 2^s| <= 2^62; work on magnitudes so the rounding is symmetric. */
    const int neg = (num < 0) != (den < 0);
    const uint64_t n = (uint64_t)(num < 0 ? -(int64_t)num : (int64_t)num) << s;
    const uint64_t d = (uint64_t)(den < 0 ? -(int64_t)den : (int64_t)den);
    const uint64_t q = (n + d / 2u) / d;
    const int64_t qs = q > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)q;
    return slosh_sat32(neg ? -qs : qs);
}

int32_t slosh_fx_neg(int32_t v) { return slosh_sat32(-(int64_t)v); }

int32_t slosh_fx_dot2(int32_t a0, int32_t b0, int32_t a1, int32_t b1, int s)
{
    const int64_t acc = slosh_asr64((int64_t)a0 * b0, 2) + slosh_asr64((int64_t)a1 * b1, 2);
    return slosh_round_shift(acc, s - 2);
}

int32_t slosh_fx_dot3(const int32_t a[3], const int32_t b[3], int s)
{
    int64_t acc = 0; /* each term |.| <= 2^60 */
    for (int i = 0; i < 3; ++i) acc += slosh_asr64((int64_t)a[i] * b[i], 2);
    return slosh_round_shift(acc, s - 2);
}

slosh_q31 slosh_q31_mul(slosh_q31 a, slosh_q31 b)
{
    return slosh_fx_mul(a, b, 31);
}

uint32_t slosh_isqrt64(uint64_t v)
{
    /* Digit-by-digit (binary) square root: exact floor. */
    uint64_t rem = 0, root = 0;
    for (int i = 0; i < 32; ++i) {
        rem = (rem << 2) | (v >> 62);
        v <<= 2;
        root <<= 1;
        const uint64_t trial = (root << 1) | 1u;
        if (rem >= trial) {
            rem -= trial;
            root |= 1u;
        }
    }
    return (uint32_t)root;
}

slosh_q31 slosh_q31_sqrt(slosh_q31 x)
{
    if (x <= 0) return 0;
    /* sqrt(x / 2^31) * 2^31 = sqrt(x * 2^31) */
    const uint32_t r = slosh_isqrt64((uint64_t)x << 31);
    return r > (uint32_t)INT32_MAX ? INT32_MAX : (slosh_q31)r;
}

void slosh_q31_sincos(slosh_angle a, slosh_q31 *s, slosh_q31 *c)
{
    if (s == NULL || c == NULL) return;
    if (a == 0) { /* exact, so that zero angles give exact identities */
        *s = 0;
        *c = SLOSH_Q31_ONE_MINUS;
        return;
    }
    /* Reduce to [-pi/2, pi/2]: rotating by pi negates both results. */
    int64_t z = a;
    int negate = 0;
    if (z > SLOSH_ANGLE_HALF_PI) {
        z -= 2147483648LL;
        negate = 1;
    } else if (z < -SLOSH_ANGLE_HALF_PI) {
        z += 2147483648LL;
        negate = 1;
    }
    int32_t x = slosh_cordic_gain_q30, y = 0, zz = (int32_t)z;
    for (int i = 0; i < SLOSH_CORDIC_STEPS; ++i) {
        const int32_t dx = slosh_asr32(y, i), dy = slosh_asr32(x, i);
        if (zz >= 0) {
            x -= dx;
            y += dy;
            zz -= slosh_cordic_atan[i];
        } else {
            x += dx;
            y -= dy;
            zz += slosh_cordic_atan[i];
        }
    }
    /* Q30 -> Q31, saturating at 1 - 2^-31. */
    int64_t cc = (int64_t)x * 2, ss = (int64_t)y * 2;
    if (negate) {
        cc = -cc;
        ss = -ss;
    }
    *c = slosh_sat32(cc);
    *s = slosh_sat32(ss);
}

slosh_angle slosh_q31_atan2(int32_t y, int32_t x)
{
    if (x == 0 && y == 0) return 0;
    /* Normalise to |max| in [2^28, 2^29) so the CORDIC gain (1.65) cannot overflow. */
    int64_t X = x, Y = y;
    const int64_t m = (X < 0 ? -X : X) > (Y < 0 ? -Y : Y) ? (X < 0 ? -X : X) : (Y < 0 ? -Y : Y);
    int shift = 0;
    while ((m << shift) < ((int64_t)1 << 28)) ++shift;
    int down = 0;
    while ((m >> down) >= ((int64_t)1 << 29)) ++down;
    X = shift ? X * ((int64_t)1 << shift) : slosh_asr64(X, down);
    Y = shift ? Y * ((int64_t)1 << shift) : slosh_asr64(Y, down);
    int64_t z = 0;
    if (X < 0) { /* rotate by pi into the right half-plane */
        X = -X;
        Y = -Y;
        z = 2147483648LL;
    }
    int32_t xi = (int32_t)X, yi = (int32_t)Y;
    for (int i = 0; i < SLOSH_CORDIC_STEPS; ++i) {
        const int32_t dx = slosh_asr32(yi, i), dy = slosh_asr32(xi, i);
        if (yi > 0) {
            xi += dx;
            yi -= dy;
            z += slosh_cordic_atan[i];
        } else {
            xi -= dx;
            yi += dy;
            z -= slosh_cordic_atan[i];
        }
    }
    /* Wrap to [-pi, pi). */
    while (z >= 2147483648LL) z -= 4294967296LL;
    while (z < -2147483648LL) z += 4294967296LL;
    return (slosh_angle)z;
}
