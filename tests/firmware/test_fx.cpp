// Fixed-point primitives against exact integer references and libm (long double).
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <random>

#include "slosh/slosh_fx.h"

namespace {
constexpr long double kPi = 3.141592653589793238462643383279502884L;
long double q31(int32_t v) { return static_cast<long double>(v) / 2147483648.0L; }
long double angle(int32_t v) { return static_cast<long double>(v) * kPi / 2147483648.0L; }
}  // namespace

TEST(Fixmath, ArithmeticShiftIsFloorDivision)
{
    std::mt19937_64 rng(11);
    const int32_t edge[] = {INT32_MIN, INT32_MIN + 1, -3, -2, -1, 0, 1, 2, 3, INT32_MAX - 1, INT32_MAX};
    for (int s = 0; s <= 31; ++s) {
        for (int32_t v : edge)
            EXPECT_EQ(slosh_fx_asr32(v, s), static_cast<int32_t>(std::floor(static_cast<long double>(v) / std::ldexp(1.0L, s))))
                << v << " >> " << s;
        for (int k = 0; k < 2000; ++k) {
            const int32_t v = static_cast<int32_t>(rng());
            ASSERT_EQ(slosh_fx_asr32(v, s), static_cast<int32_t>(std::floor(static_cast<long double>(v) / std::ldexp(1.0L, s))));
        }
    }
}

TEST(Fixmath, SaturatingAddSubMul)
{
    EXPECT_EQ(slosh_fx_add(INT32_MAX, 1), INT32_MAX);
    EXPECT_EQ(slosh_fx_add(INT32_MIN, -1), INT32_MIN);
    EXPECT_EQ(slosh_fx_mul31(INT32_MIN, INT32_MIN), INT32_MAX);  // -1 * -1
    EXPECT_EQ(slosh_fx_mul31(INT32_MIN, INT32_MAX), -INT32_MAX);
    EXPECT_EQ(slosh_fx_mul31(1 << 30, 1 << 30), 1 << 29);        // 0.5 * 0.5
    std::mt19937_64 rng(3);
    for (int k = 0; k < 100000; ++k) {
        const int32_t a = static_cast<int32_t>(rng()), b = static_cast<int32_t>(rng());
        const long double exact = q31(a) * q31(b) * 2147483648.0L;
        const long double want = std::min<long double>(std::floor(exact + 0.5L), INT32_MAX);
        ASSERT_EQ(static_cast<long double>(slosh_fx_mul31(a, b)), want) << a << " * " << b;
        ASSERT_EQ(static_cast<int64_t>(slosh_fx_add(a, b)),
                  std::clamp<int64_t>(static_cast<int64_t>(a) + b, INT32_MIN, INT32_MAX));
    }
}

TEST(Fixmath, IntegerSquareRootIsExactFloor)
{
    std::mt19937_64 rng(9);
    const uint64_t edge[] = {0, 1, 2, 3, 4, 15, 16, 17, UINT64_MAX, (uint64_t)UINT32_MAX * UINT32_MAX,
                             (uint64_t)UINT32_MAX * UINT32_MAX - 1};
    auto check = [](uint64_t v) {
        const uint64_t r = slosh_fx_isqrt64(v);
        return r * r <= v && (r + 1 == (1ull << 32) || (r + 1) * (r + 1) > v);
    };
    for (uint64_t v : edge) EXPECT_TRUE(check(v)) << v;
    for (int k = 0; k < 200000; ++k) {
        const uint64_t v = rng() >> (rng() % 64);
        ASSERT_TRUE(check(v)) << v;
    }
    for (int k = 0; k < 100000; ++k) {
        const int32_t x = static_cast<int32_t>(rng() & 0x7FFFFFFF);
        const long double want = std::sqrt(q31(x)) * 2147483648.0L;
        ASSERT_LE(want - slosh_fx_sqrt(x), 1.0L);
        ASSERT_GE(want - slosh_fx_sqrt(x), 0.0L);
    }
    EXPECT_EQ(slosh_fx_sqrt(-5), 0);
    EXPECT_EQ(slosh_fx_sqrt(0), 0);
}

// sin/cos with every product and sum saturated (slosh_fx_mul, slosh_fx_sat32): the
// reference for slosh_fx_sincos, which skips the saturation it shows never acts.
static void sincos_saturating(int32_t a, slosh_q31 *s, slosh_q31 *c)
{
    const uint32_t shifted = static_cast<uint32_t>(a) + 0x20000000u;
    const unsigned q = shifted >> 30;
    const int32_t r = static_cast<int32_t>(static_cast<int64_t>(shifted & 0x3FFFFFFFu) - 0x20000000);
    const int32_t x = slosh_fx_mul(r, slosh_pi_q29, 29);
    const int32_t x2 = slosh_fx_mul(x, x, 31);
    int32_t ps = slosh_sin_poly_q30[SLOSH_SIN_TERMS - 1], pc = slosh_cos_poly_q30[SLOSH_COS_TERMS - 1];
    for (int i = SLOSH_SIN_TERMS - 2; i >= 0; --i) ps = slosh_fx_sat32(static_cast<int64_t>(slosh_sin_poly_q30[i]) + slosh_fx_mul(x2, ps, 31));
    for (int i = SLOSH_COS_TERMS - 2; i >= 0; --i) pc = slosh_fx_sat32(static_cast<int64_t>(slosh_cos_poly_q30[i]) + slosh_fx_mul(x2, pc, 31));
    const int32_t sr = slosh_fx_mul(x, ps, 30), cr = slosh_fx_sat32(static_cast<int64_t>(pc) * 2);
    const int32_t v[4][2] = {{sr, cr}, {cr, slosh_fx_neg(sr)}, {slosh_fx_neg(sr), slosh_fx_neg(cr)}, {slosh_fx_neg(cr), sr}};
    *s = v[q & 3u][0];
    *c = v[q & 3u][1];
}

TEST(Fixmath, SinCosEqualsTheSaturatingProductsBitForBit)
{
    // Every 4093rd angle of the 2^32 (about 1.05e6, all octants), the ends of every
    // quadrant's reduced interval, and 1e6 random angles.
    long n = 0, diff = 0;
    auto check = [&](int32_t a) {
        slosh_q31 s, c, rs, rc;
        slosh_fx_sincos(a, &s, &c);
        sincos_saturating(a, &rs, &rc);
        diff += (s != rs) + (c != rc);
        ++n;
    };
    for (uint64_t u = 0; u < (1ull << 32); u += 4093) check(static_cast<int32_t>(static_cast<uint32_t>(u)));
    for (uint32_t k = 0; k < 4; ++k)
        for (int d = -3; d <= 3; ++d) {
            check(static_cast<int32_t>(k * 0x40000000u + 0x20000000u + static_cast<uint32_t>(d)));
            check(static_cast<int32_t>(k * 0x40000000u + static_cast<uint32_t>(d)));
        }
    std::mt19937_64 rng(5);
    for (int k = 0; k < 1000000; ++k) check(static_cast<int32_t>(rng()));
    std::printf("slosh_fx_sincos against the saturating products: %ld angles, %ld different results\n", n, diff);
    EXPECT_EQ(diff, 0);
}

TEST(Fixmath, PolynomialSinCosAndCordicAtan2)
{
    std::mt19937_64 rng(21);
    long double worst_sc = 0, worst_at = 0;
    int32_t wy = 0, wx = 0;
    for (int k = 0; k < 200000; ++k) {
        const int32_t a = static_cast<int32_t>(rng());
        slosh_q31 s, c;
        slosh_fx_sincos(a, &s, &c);
        worst_sc = std::max(worst_sc, std::fabs(q31(s) - std::sin(angle(a))));
        worst_sc = std::max(worst_sc, std::fabs(q31(c) - std::cos(angle(a))));
        // atan2 at random scales, including tiny and full-range operands.
        const int sh = static_cast<int>(rng() % 31);
        const int32_t y = slosh_fx_asr32(static_cast<int32_t>(rng()), sh), x = slosh_fx_asr32(static_cast<int32_t>(rng()), sh);
        if (x == 0 && y == 0) continue;
        long double d = angle(slosh_fx_atan2(y, x)) - std::atan2(static_cast<long double>(y), static_cast<long double>(x));
        if (d > kPi) d -= 2 * kPi;
        if (d < -kPi) d += 2 * kPi;
        if (std::fabs(d) > worst_at) {
            worst_at = std::fabs(d);
            wy = y;
            wx = x;
        }
    }
    std::printf("worst error: sin/cos %.2Le, atan2 %.2Le rad (at y = %d, x = %d)\n", worst_sc, worst_at, wy, wx);
    EXPECT_LT(worst_sc, 4e-9L);
    EXPECT_LT(worst_at, 3e-8L);
    EXPECT_EQ(slosh_fx_atan2(0, 0), 0);
    EXPECT_LE(std::abs(slosh_fx_atan2(0, 5)), 8);  // a few LSB of 2^-31 pi
    slosh_q31 s, c;
    slosh_fx_sincos(0, &s, &c);
    EXPECT_EQ(c, INT32_MAX);  // saturates at 1 - 2^-31
    EXPECT_EQ(s, 0);
    slosh_fx_sincos(INT32_MIN, &s, &c);  // -pi
    EXPECT_EQ(c, -INT32_MAX);
    EXPECT_EQ(s, 0);
    slosh_fx_sincos(SLOSH_ANGLE_HALF_PI, &s, &c);  // exact at multiples of pi/2
    EXPECT_EQ(s, INT32_MAX);
    EXPECT_EQ(c, 0);
    slosh_fx_sincos(-SLOSH_ANGLE_HALF_PI, &s, &c);
    EXPECT_EQ(s, -INT32_MAX);
    EXPECT_EQ(c, 0);
    EXPECT_NEAR(static_cast<double>(angle(slosh_fx_atan2(INT32_MIN, INT32_MIN))), -0.75 * M_PI, 2e-8);
    EXPECT_NEAR(std::fabs(static_cast<double>(angle(slosh_fx_atan2(1, INT32_MIN)))), M_PI, 2e-8);  // +-pi
}

TEST(Fixmath, GeneralProductAndQuotientRoundToNearest)
{
    std::mt19937_64 rng(21);
    for (int k = 0; k < 200000; ++k) {
        const int32_t a = static_cast<int32_t>(rng()), b = static_cast<int32_t>(rng());
        const int s = static_cast<int>(rng() % 63);
        const long double exact = static_cast<long double>(a) * b / std::ldexp(1.0L, s);
        const long double want = std::clamp<long double>(std::floor(exact + 0.5L), INT32_MIN, INT32_MAX);
        ASSERT_EQ(static_cast<long double>(slosh_fx_mul(a, b, s)), want) << a << " * " << b << " >> " << s;
        const int t = static_cast<int>(rng() % 32);
        const int32_t d = static_cast<int32_t>(rng()) >> static_cast<int>(rng() % 31);
        if (d == 0) continue;
        const long double q = static_cast<long double>(a) * std::ldexp(1.0L, t) / d;
        const long double qr = q < 0 ? -std::floor(-q + 0.5L) : std::floor(q + 0.5L);
        ASSERT_EQ(static_cast<long double>(slosh_fx_div(a, d, t)), std::clamp<long double>(qr, INT32_MIN, INT32_MAX))
            << a << " << " << t << " / " << d;
    }
    EXPECT_EQ(slosh_fx_div(5, 0, 3), INT32_MAX);
    EXPECT_EQ(slosh_fx_div(-5, 0, 3), INT32_MIN);
    EXPECT_EQ(slosh_fx_div(0, 0, 3), 0);
    EXPECT_EQ(slosh_fx_mul(INT32_MIN, INT32_MIN, 0), INT32_MAX);
    EXPECT_EQ(slosh_fx_round_shift(INT64_MIN, 62), -2);
    EXPECT_EQ(slosh_fx_round_shift(INT64_MAX, 62), 2);
    EXPECT_EQ(slosh_fx_round_shift(-3, 1), -1);  // -1.5 rounds half up to -1
    EXPECT_EQ(slosh_fx_round_shift(3, 1), 2);
}

TEST(Fixmath, WideProductIsExactlyRounded)
{
    std::mt19937_64 rng(31);
    auto reference = [](int64_t a, uint32_t r, int s) {
        __int128 v = static_cast<__int128>(a) * r;
        if (s > 0) v += static_cast<__int128>(1) << (s - 1);
        v >>= s;  // arithmetic shift on the host compiler (floor)
        if (v > INT32_MAX) return static_cast<int64_t>(INT32_MAX);
        if (v < INT32_MIN) return static_cast<int64_t>(INT32_MIN);
        return static_cast<int64_t>(v);
    };
    const int64_t edge_a[] = {INT64_MIN, INT64_MIN + 1, -(1ll << 40), -1, 0, 1, (1ll << 40), INT64_MAX};
    const uint32_t edge_r[] = {0u, 1u, 3u, 0x80000000u, 0xFFFFFFFFu};
    for (int s = 0; s <= 62; ++s) {
        for (int64_t a : edge_a)
            for (uint32_t r : edge_r) ASSERT_EQ(slosh_fx_mul64(a, r, s), reference(a, r, s)) << a << " " << r << " " << s;
        for (int k = 0; k < 5000; ++k) {
            // magnitudes spread over the whole 64-bit range
            const int64_t a = static_cast<int64_t>(rng()) >> static_cast<int>(rng() % 63);
            const uint32_t r = static_cast<uint32_t>(rng()) >> static_cast<int>(rng() % 32);
            ASSERT_EQ(slosh_fx_mul64(a, r, s), reference(a, r, s)) << a << " " << r << " " << s;
        }
    }
}

// The cascade's short forms (slosh_fx_round_shift_low, slosh_fx_mul64_low) against the general
// ones, on their whole domains' edges and spread magnitudes: the same values bit for bit.
TEST(Fixmath, ShortRoundingShiftsEqualTheGeneralOnes)
{
    std::mt19937_64 rng(37);
    const int64_t lim62 = (1ll << 62) - 1;
    for (int k = 1; k <= 31; ++k) {
        const int64_t half = 1ll << (k - 1);
        const int64_t edge[] = {-lim62, -lim62 + 1, -(1ll << (31 + k)) - half, -(1ll << (31 + k)) - half - 1,
                                -half - 1, -half, -half + 1, -1, 0, 1, half - 1, half, half + 1,
                                (1ll << (31 + k)) - half - 1, (1ll << (31 + k)) - half, lim62 - 1, lim62};
        for (int64_t t : edge) ASSERT_EQ(slosh_fx_round_shift_low(t, k), slosh_fx_round_shift(t, k)) << t << " " << k;
        for (int i = 0; i < 20000; ++i) {
            const int64_t t = (static_cast<int64_t>(rng()) >> 2) >> static_cast<int>(rng() % 62);  // |t| < 2^62
            ASSERT_EQ(slosh_fx_round_shift_low(t, k), slosh_fx_round_shift(t, k)) << t << " " << k;
        }
    }
    const int64_t lim46 = (1ll << 46) - 1;
    const int64_t edge_a[] = {-lim46, -lim46 + 1, -(1ll << 31), -65537, -65536, -1, 0, 1, 65535, 65536, lim46};
    const uint32_t edge_r[] = {0u, 1u, 3u, 0x80000000u, 0xFFFFFFFFu};
    for (int s = 17; s <= 47; ++s) {
        for (int64_t a : edge_a)
            for (uint32_t r : edge_r) ASSERT_EQ(slosh_fx_mul64_low(a, r, s), slosh_fx_mul64(a, r, s)) << a << " " << r << " " << s;
        for (int i = 0; i < 20000; ++i) {
            const int64_t a = (static_cast<int64_t>(rng()) >> 18) >> static_cast<int>(rng() % 46);  // |a| < 2^46
            const uint32_t r = static_cast<uint32_t>(rng()) >> static_cast<int>(rng() % 32);
            ASSERT_EQ(slosh_fx_mul64_low(a, r, s), slosh_fx_mul64(a, r, s)) << a << " " << r << " " << s;
        }
    }
}

TEST(Fixmath, DivisionWithA32BitQuotientIsExact)
{
    // Against the compiler's 64-bit division: random divisors of every width, numerators
    // up to the largest allowed (quotient 2^32 - 1), and the edges d = 1, 2^31, 2^32 - 1.
    std::mt19937_64 rng(43);
    auto check = [](uint64_t n, uint32_t d) {
        uint32_t r = 0;
        const uint32_t q = slosh_fx_udiv64_32(n, d, &r);
        ASSERT_EQ(q, n / d) << n << " / " << d;
        ASSERT_EQ(r, n % d) << n << " % " << d;
        ASSERT_EQ(slosh_fx_udiv64_32(n, d, nullptr), q);
    };
    const uint32_t edge_d[] = {1u, 2u, 3u, 0xFFFFu, 0x10000u, 0x10001u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu};
    for (uint32_t d : edge_d) {
        const uint64_t top = (static_cast<uint64_t>(d) << 32) - 1u;
        for (uint64_t n : {uint64_t{0}, uint64_t{1}, uint64_t{d} - 1u, uint64_t{d}, top, top - d, top / 2u}) check(n, d);
    }
    for (int k = 0; k < 2000000; ++k) {
        const uint32_t d = static_cast<uint32_t>(rng() >> static_cast<int>(32 + rng() % 32)) | 1u;
        const uint64_t top = static_cast<uint64_t>(d) << 32;
        uint64_t n = rng() % top;
        if (k % 4 == 0) n = top - 1u - (rng() % std::min<uint64_t>(top, 4096u));
        check(n, d);
    }
    // Outside the domain: a zero divisor or a quotient of 2^32 or more saturates (no trap).
    for (const auto &[n, d] : {std::pair<uint64_t, uint32_t>{0, 0}, {12345, 0}, {~uint64_t{0}, 0}, {uint64_t{1} << 32, 1},
                               {uint64_t{7} << 32, 7}, {~uint64_t{0}, 0xFFFFFFFFu}}) {
        uint32_t r = 99;
        EXPECT_EQ(slosh_fx_udiv64_32(n, d, &r), UINT32_MAX) << n << " / " << d;
        EXPECT_EQ(r, 0u);
    }
}

TEST(Fixmath, ScaledDivisionAndLog2)
{
    std::mt19937_64 rng(41);
    for (int k = 0; k < 200000; ++k) {
        const int32_t v = static_cast<int32_t>(rng()) >> static_cast<int>(rng() % 31);
        const int s = static_cast<int>(rng() % 63);
        const uint32_t m = static_cast<uint32_t>(rng() >> static_cast<int>(32 + rng() % 32)) | 1u;
        __int128 num = static_cast<__int128>(v < 0 ? -static_cast<int64_t>(v) : v) << s;
        __int128 q = (num + m / 2) / m;
        if (v < 0) q = -q;
        const int64_t want = q > INT32_MAX ? INT32_MAX : (q < INT32_MIN ? INT32_MIN : static_cast<int64_t>(q));
        ASSERT_EQ(slosh_fx_scale_div(v, s, m), want) << v << " << " << s << " / " << m;
    }
    EXPECT_EQ(slosh_fx_log2(0), INT32_MIN);
    EXPECT_EQ(slosh_fx_log2(1), 0);
    for (int e = 0; e < 64; ++e) EXPECT_EQ(slosh_fx_log2(1ull << e), e << SLOSH_LOG2_FRAC);
    double worst = 0;
    for (int k = 0; k < 100000; ++k) {
        const uint64_t x = (rng() >> static_cast<int>(rng() % 64)) | 1u;
        const double got = std::ldexp(static_cast<double>(slosh_fx_log2(x)), -SLOSH_LOG2_FRAC);
        worst = std::max(worst, std::fabs(got - static_cast<double>(std::log2(static_cast<long double>(x)))));
    }
    EXPECT_LE(worst, std::ldexp(1.0, -22));
}

TEST(Fixmath, NewtonReciprocal)
{
    std::mt19937_64 rng(51);
    long double worst = 0;
    for (int k = 0; k < 200000; ++k) {
        const uint32_t d = static_cast<uint32_t>(rng() >> static_cast<int>(32 + rng() % 32)) | 1u;
        int shift;
        const uint32_t y = slosh_fx_recip(d, &shift);
        const long double got = std::ldexp(static_cast<long double>(y), -shift);
        worst = std::max(worst, std::fabs(got * d - 1.0L));
        // quotients within 1 LSB + relative 2^-29 of the exact rounded one
        const int32_t x = static_cast<int32_t>(rng());
        const int s = static_cast<int>(rng() % 20);
        if (shift - s < 0 || d > static_cast<uint32_t>(INT32_MAX)) continue;
        const int32_t q = slosh_fx_mul_recip(x, y, shift, s), e = slosh_fx_div(x, static_cast<int32_t>(d), s);
        ASSERT_LE(std::fabs(static_cast<long double>(q) - e), 1.0L + std::fabs(static_cast<long double>(e)) * 4e-9L)
            << x << " / " << d;
    }
    std::printf("Newton reciprocal: worst relative error %.2Le\n", worst);
    EXPECT_LT(worst, std::ldexp(1.0L, -29));
    int shift;
    EXPECT_LE((1u << 31) - slosh_fx_recip(1, &shift), 2u);
    EXPECT_EQ(shift, 31);
    EXPECT_EQ(slosh_fx_recip(0, &shift), 0u);
}
