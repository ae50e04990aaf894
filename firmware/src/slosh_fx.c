/* slosh_fx.c - saturating Q31 arithmetic, integer square root and
 * CORDIC sin/cos/atan2 (see slosh_fx.h). */
#include "slosh/slosh_fx.h"

#include <stddef.h>



int32_t slosh_fx_mul64(int64_t a, uint32_t r, int s)
{
    if (slosh_fx_mul64_fast_ok(a, s)) return slosh_fx_mul64_fast(a, r, s); /* slosh_fx.h */
    /* a = ah 2^32 + al with ah in [-2^31, 2^31), al in [0, 2^32): a r = P 2^32 + Q. */
    const int64_t ah = slosh_fx_asr64(a, 32);
    const uint64_t al = (uint64_t)a & 0xFFFFFFFFu;
    const int64_t P = ah * (int64_t)r; /* |P| < 2^63 */
    const uint64_t Q = al * (uint64_t)r;
    /* 128-bit value hi 2^64 + lo (two's complement in hi) */
    uint64_t lo = ((uint64_t)P << 32) + Q;
    int64_t hi = slosh_fx_asr64(P, 32) + (lo < Q ? 1 : 0);
    if (s > 0) {
        const uint64_t half = (uint64_t)1 << (s - 1);
        const uint64_t lo2 = lo + half;
        hi += (lo2 < lo) ? 1 : 0; /* |hi| < 2^31 + 1: no overflow */
        lo = (lo2 >> s) | ((uint64_t)hi << (64 - s));
        hi = slosh_fx_asr64(hi, s);
    }
    /* saturate the 128-bit result to int32 */
    if (hi > 0 || (hi == 0 && lo > (uint64_t)INT32_MAX)) return INT32_MAX;
    if (hi < -1 || (hi == -1 && lo < (uint64_t)0xFFFFFFFF80000000u)) return INT32_MIN;
    return (int32_t)(int64_t)lo;
}

uint32_t slosh_fx_udiv64_32(uint64_t n, uint32_t d, uint32_t *rem)
{
    if ((n >> 32) >= d) { /* d = 0 or a quotient of 2^32 or more: saturated, no division */
        if (rem != NULL) *rem = 0;
        return UINT32_MAX;
    }
    /* Normalise d to d 2^z >= 2^31 (n shifted alike: the quotient is unchanged,
     * the remainder scaled by 2^z); then each quotient digit from the top 32 bits
     * of the partial remainder over the divisor's top 16, corrected down (at
     * most twice) until digit * divisor fits the remainder. */
    const int z = __builtin_clz(d);
    const uint32_t dn = d << z, dh = dn >> 16, dl = dn & 0xFFFFu;
    const uint32_t hi = z ? (uint32_t)(n >> (32 - z)) : (uint32_t)(n >> 32); /* < dn */
    const uint32_t lo = (uint32_t)n << z, lo1 = lo >> 16, lo0 = lo & 0xFFFFu;
    /* first digit: (hi 2^16 + lo1) / dn */
    uint32_t q1 = hi / dh, r = hi - q1 * dh;
    while (q1 > 0xFFFFu || q1 * dl > ((r << 16) | lo1)) {
        --q1;
        r += dh;
        if (r > 0xFFFFu) break;
    }
    const uint32_t p1 = (hi << 16) + lo1 - q1 * dn; /* the partial remainder, < dn (mod 2^32 exact) */
    uint32_t q0 = p1 / dh;
    r = p1 - q0 * dh;
    while (q0 > 0xFFFFu || q0 * dl > ((r << 16) | lo0)) {
        --q0;
        r += dh;
        if (r > 0xFFFFu) break;
    }
    if (rem != NULL) *rem = ((p1 << 16) + lo0 - q0 * dn) >> z;
    return (q1 << 16) | q0;
}

int32_t slosh_fx_scale_div(int32_t v, int s, uint32_t m)
{
    if (m == 0) return v > 0 ? INT32_MAX : (v < 0 ? INT32_MIN : 0);
    const uint64_t a = (uint64_t)(v < 0 ? -(int64_t)v : (int64_t)v); /* <= 2^31 */
    uint64_t q;
    /* A quotient of 2^32 or more saturates: the 32-bit-quotient division covers the rest. */
    if (s <= 32) {
        const uint64_t n = (a << s) + m / 2u; /* a 2^s <= 2^63 */
        if ((n >> 32) >= m) return v < 0 ? INT32_MIN : INT32_MAX;
        q = slosh_fx_udiv64_32(n, m, NULL);
    } else {
        /* (a 2^32 / m) 2^(s-32) + rounded remainder; a 2^32 <= 2^63 */
        if (a >= m) return v < 0 ? INT32_MIN : INT32_MAX; /* a 2^32 / m >= 2^32 */
        uint32_t r0;
        const uint64_t q0 = slosh_fx_udiv64_32(a << 32, m, &r0);
        const int e = s - 32; /* r0 < 2^32, e <= 30: r0 2^e < 2^62, and that over m is < 2^30 */
        if (q0 >> (62 - e)) return v < 0 ? INT32_MIN : INT32_MAX;
        q = (q0 << e) + slosh_fx_udiv64_32(((uint64_t)r0 << e) + m / 2u, m, NULL);
    }
    if (q > (uint64_t)INT32_MAX) return v < 0 ? INT32_MIN : INT32_MAX;
    return v < 0 ? -(int32_t)q : (int32_t)q;
}

int32_t slosh_fx_log2(uint64_t x)
{
    if (x == 0) return INT32_MIN;
    const int e = 63 - __builtin_clzll(x); /* the top set bit */
    /* mantissa in Q30, [1, 2): it stays below 2^31, so each square is one 32x32 product */
    uint32_t m = (uint32_t)((e >= 30) ? (x >> (e - 30)) : (x << (30 - e)));
    int32_t frac = 0;
    for (int i = 0; i < SLOSH_LOG2_FRAC; ++i) {
        m = (uint32_t)(((uint64_t)m * m) >> 30); /* < 2^32 */
        frac <<= 1;
        if (m >= ((uint32_t)1 << 31)) {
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
    const uint64_t nr = n + d / 2u;
    if ((nr >> 32) >= d) return neg ? INT32_MIN : INT32_MAX; /* quotient >= 2^32: saturated */
    const int64_t qs = slosh_fx_udiv64_32(nr, (uint32_t)d, NULL);
    return slosh_fx_sat32(neg ? -qs : qs);
}


uint32_t slosh_fx_isqrt64(uint64_t v)
{
    if (v == 0) return 0;
    /* Normalise: v 4^k in [2^62, 2^64); floor(sqrt(v)) = floor(sqrt(v 4^k)) >> k. */
    const int k = __builtin_clzll(v) >> 1;
    v <<= 2 * k;
    /* root = floor(sqrt(top)) of the top 32 bits (top in [2^30, 2^32), root in [2^15, 2^16)):
     * a linear first guess (within 6 %: sqrt(x) ~ (1 + 2x)/3 on [1/4, 1) times 2^16), three
     * 32-bit Newton steps (6 % -> 2e-3 -> 2e-6 -> exact within a unit), then the exact floor.
     * rem = top - root^2 <= 2 root. */
    const uint32_t top = (uint32_t)(v >> 32);
    uint32_t root = (uint32_t)((((uint64_t)1 << 32) + 2u * (uint64_t)top) / 3u >> 16);
    for (int i = 0; i < 3; ++i) root = (root + top / root) >> 1;
    while (root > 0xFFFFu || root * root > top) --root;
    while (root < 0xFFFFu && (root + 1u) * (root + 1u) <= top) ++root;
    const uint32_t rem = top - root * root;
    /* One Newton step from r0 = root 2^16 in 32-bit arithmetic: v - r0^2 = rem 2^32 + low
     * (rem <= 2 root < 2^17), so r0 + (v - r0^2) / (2 r0) ~ r0 + (rem 2^15 + low / 2^17) / root,
     * whose numerator stays below 2^32 (one UDIV). It lands within a couple of units of the
     * root; then the exact floor. */
    const uint32_t num = (rem << 15) + ((uint32_t)v >> 17);
    uint64_t r = ((uint64_t)root << 16) + num / root;
    if (r > 0xFFFFFFFFu) r = 0xFFFFFFFFu;
    while (r * r > v) --r; /* r < 2^32: r^2 < 2^64 */
    while (r < 0xFFFFFFFFu && (r + 1u) * (r + 1u) <= v) ++r;
    return (uint32_t)(r >> k);
}

slosh_q31 slosh_fx_sqrt(slosh_q31 x)
{
    if (x <= 0) return 0;
    /* sqrt(x / 2^31) * 2^31 = sqrt(x * 2^31) */
    const uint32_t r = slosh_fx_isqrt64((uint64_t)x << 31);
    return r > (uint32_t)INT32_MAX ? INT32_MAX : (slosh_q31)r;
}

/* round(a b / 2^s) (half up) where the result is known to fit: slosh_fx_mul
 * without its saturation (the same value whenever that does not act). */
static inline int32_t mul_fits(int32_t a, int32_t b, int s)
{
    return (int32_t)slosh_fx_asr64((int64_t)a * (int64_t)b + ((int64_t)1 << (s - 1)), s);
}

void slosh_fx_sincos(slosh_angle a, slosh_q31 *s, slosh_q31 *c)
{
    if (s == NULL || c == NULL) return;
    /* a = q pi/2 + r with r in [-pi/4, pi/4): q from the top bits (mod 2^32) */
    const uint32_t shifted = (uint32_t)a + 0x20000000u;
    const unsigned q = (unsigned)(shifted >> 30);
    const int32_t r = (int32_t)(shifted & 0x3FFFFFFFu) - 0x20000000; /* |r| <= 2^29 */
    /* x = r pi / 2^31 rad in Q31 (|x| <= pi/4 2^31). No step below saturates, so
     * none is tested: |x2| <= 0.62 2^31 and every Horner partial sum of either
     * series is a value of magnitude at most 1 (2^30 in Q30); the tests compare
     * every result with the saturating products bit for bit. */
    const int32_t x = mul_fits(r, slosh_pi_q29, 29);
    const int32_t x2 = mul_fits(x, x, 31); /* Q31 */
    int32_t ps = slosh_sin_poly_q30[SLOSH_SIN_TERMS - 1], pc = slosh_cos_poly_q30[SLOSH_COS_TERMS - 1];
    _Pragma("GCC unroll 8")
    for (int i = SLOSH_SIN_TERMS - 2; i >= 0; --i) ps = slosh_sin_poly_q30[i] + mul_fits(x2, ps, 31);
    _Pragma("GCC unroll 8")
    for (int i = SLOSH_COS_TERMS - 2; i >= 0; --i) pc = slosh_cos_poly_q30[i] + mul_fits(x2, pc, 31);
    const int32_t sr = mul_fits(x, ps, 30);                 /* Q31 */
    const int32_t cr = slosh_fx_sat32((int64_t)pc * 2);     /* Q30 -> Q31, cos(0) saturates */
    switch (q & 3u) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = slosh_fx_neg(sr); break;
    case 2: *s = slosh_fx_neg(sr); *c = slosh_fx_neg(cr); break;
    default: *s = slosh_fx_neg(cr); *c = sr; break;
    }
}

uint32_t slosh_fx_recip(uint32_t d, int *shift)
{
    if (d == 0) {
        *shift = 0;
        return 0;
    }
    const int z = __builtin_clz(d);
    const uint64_t D = (uint64_t)(d << z); /* d 2^z in [2^31, 2^32): d_n = D / 2^32 in [1/2, 1) */
    /* y ~ 2^30 / d_n: start from 48/17 - 32/17 d_n (error < 1/17), three Newton steps
     * y <- y (2 - d_n y) square the error each time. */
    uint64_t y = 3031741620u - ((2021161080u * D) >> 32);
    for (int i = 0; i < 3; ++i) {
        const uint64_t dy = (D * y) >> 32;             /* d_n y in Q30, < 2^31 */
        const uint64_t e = ((uint64_t)1 << 31) - dy;   /* 2 - d_n y in Q30, > 0 */
        y = (y * e) >> 30;
    }
    if (y > ((uint64_t)1 << 31)) y = (uint64_t)1 << 31;
    /* 1/d = (y / 2^30) / (d_n 2^(32 - z)) = y / 2^(62 - z) */
    *shift = 62 - z;
    return (uint32_t)y;
}

slosh_angle slosh_fx_atan2(int32_t y, int32_t x)
{
    if (x == 0 && y == 0) return 0;
    /* Normalise to |max| in [2^28, 2^29) so the CORDIC gain (1.65) cannot overflow. */
    int64_t X = x, Y = y;
    const int64_t m = (X < 0 ? -X : X) > (Y < 0 ? -Y : Y) ? (X < 0 ? -X : X) : (Y < 0 ? -Y : Y);
    /* m <= 2^31: its top set bit b; shift up by 28 - b, or down by b - 28 */
    const int b = 63 - __builtin_clzll((uint64_t)m);
    const int shift = b < 28 ? 28 - b : 0, down = b > 28 ? b - 28 : 0;
    X = shift ? X * ((int64_t)1 << shift) : slosh_fx_asr64(X, down);
    Y = shift ? Y * ((int64_t)1 << shift) : slosh_fx_asr64(Y, down);
    int64_t z = 0;
    if (X < 0) { /* rotate by pi into the right half-plane */
        X = -X;
        Y = -Y;
        z = 2147483648LL;
    }
    int32_t xi = (int32_t)X, yi = (int32_t)Y;
    for (int i = 0; i < SLOSH_CORDIC_STEPS; ++i) {
        const int32_t dx = slosh_fx_asr32(yi, i), dy = slosh_fx_asr32(xi, i);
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
