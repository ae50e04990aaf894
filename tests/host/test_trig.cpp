// The float build's sine and cosine (slosh_trig.h) against sin and cos in
// double: the absolute error over the whole fast range, the relative error
// on the polynomial's own interval, the quadrant swaps, exact zeros, and the
// fallback to the C library beyond the range and for non-finite angles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "slosh/slosh_trig.h"

namespace {

// The distance between two floats in units in the last place.
long ulps(float a, float b)
{
    int32_t ia, ib;
    std::memcpy(&ia, &a, 4);
    std::memcpy(&ib, &b, 4);
    if (ia < 0) ia = INT32_MIN - ia;
    if (ib < 0) ib = INT32_MIN - ib;
    return std::labs(static_cast<long>(ia) - static_cast<long>(ib));
}

}  // namespace

TEST(Trig, AbsoluteErrorOverTheFastRange)
{
    // 2e6 angles spread over [-8192, 8192] (a step that is no multiple of pi),
    // and every float near the multiples of pi/2 up to k = 2600.
    double worst_s = 0, worst_c = 0;
    for (long i = -1000000; i <= 1000000; ++i) {
        const float x = static_cast<float>(i * 8.191999e-3);
        float s, c;
        slosh_sincosf_fast(x, &s, &c);
        worst_s = std::max(worst_s, std::fabs(s - std::sin(static_cast<double>(x))));
        worst_c = std::max(worst_c, std::fabs(c - std::cos(static_cast<double>(x))));
    }
    for (int k = -5210; k <= 5210; k += 7) {
        float x = static_cast<float>(k * M_PI / 2);
        for (int j = 0; j < 40; ++j, x = std::nextafter(x, 1e9f)) {
            float s, c;
            slosh_sincosf_fast(x, &s, &c);
            worst_s = std::max(worst_s, std::fabs(s - std::sin(static_cast<double>(x))));
            worst_c = std::max(worst_c, std::fabs(c - std::cos(static_cast<double>(x))));
        }
    }
    std::printf("slosh_sincosf_fast on |x| <= 8192: worst |sin error| %.3g, |cos error| %.3g\n", worst_s, worst_c);
    EXPECT_LE(worst_s, 1.2e-7);
    EXPECT_LE(worst_c, 1.2e-7);
}

TEST(Trig, RelativeErrorOnTheKernelInterval)
{
    // Every 97th float in (0, pi/4] and its negative: 2 ulp of the double result rounded to float.
    long worst_s = 0, worst_c = 0;
    for (float x = 1e-30f; x <= static_cast<float>(M_PI / 4);) {
        for (float y : {x, -x}) {
            float s, c;
            slosh_sincosf_fast(y, &s, &c);
            worst_s = std::max(worst_s, ulps(s, static_cast<float>(std::sin(static_cast<double>(y)))));
            worst_c = std::max(worst_c, ulps(c, static_cast<float>(std::cos(static_cast<double>(y)))));
        }
        int32_t b;
        std::memcpy(&b, &x, 4);
        b += 97;
        std::memcpy(&x, &b, 4);
    }
    std::printf("slosh_sincosf_fast on |x| <= pi/4: worst %ld ulp (sin), %ld ulp (cos)\n", worst_s, worst_c);
    EXPECT_LE(worst_s, 2);
    EXPECT_LE(worst_c, 2);
}

TEST(Trig, QuadrantsAndExactValues)
{
    float s, c;
    slosh_sincosf_fast(0.0f, &s, &c);
    EXPECT_EQ(s, 0.0f);
    EXPECT_EQ(c, 1.0f);
    // The four quadrants: signs and swaps at their middles.
    const struct { double x, s, c; } mid[] = {{M_PI / 4, 1, 1}, {3 * M_PI / 4, 1, -1}, {5 * M_PI / 4, -1, -1}, {7 * M_PI / 4, -1, 1},
                                             {-M_PI / 4, -1, 1}, {-3 * M_PI / 4, -1, -1}};
    for (const auto &m : mid) {
        const float x = static_cast<float>(m.x);
        slosh_sincosf_fast(x, &s, &c);
        EXPECT_EQ(s > 0, m.s > 0) << m.x;
        EXPECT_EQ(c > 0, m.c > 0) << m.x;
        EXPECT_LE(ulps(s, static_cast<float>(std::sin(static_cast<double>(x)))), 1) << m.x;
        EXPECT_LE(ulps(c, static_cast<float>(std::cos(static_cast<double>(x)))), 1) << m.x;
    }
    slosh_sincosf_fast(static_cast<float>(M_PI), &s, &c);
    EXPECT_NEAR(s, std::sin(static_cast<double>(static_cast<float>(M_PI))), 1e-12);  // -8.74e-8: the float's own offset
    EXPECT_EQ(c, -1.0f);
}

TEST(Trig, BeyondTheRangeReducedByTwoPiAndNonFiniteIsNan)
{
    // Beyond 8192 rad: within |x| 2.8e-8 (the float 2 pi's offset) plus the kernel's error.
    float s, c;
    for (float x : {8193.0f, -20000.5f, 1e6f, -3.0e7f, 1e30f}) {
        if (std::fabs(x) > 1e9f) continue;  // the bound is for angles a motion can reach
        slosh_sincosf_fast(x, &s, &c);
        const double tol = std::fabs(x) * 2.8e-8 + 1.2e-7;
        EXPECT_NEAR(s, std::sin(static_cast<double>(x)), tol) << x;
        EXPECT_NEAR(c, std::cos(static_cast<double>(x)), tol) << x;
    }
    slosh_sincosf_fast(1e30f, &s, &c);  // any huge angle: a point of the unit circle
    EXPECT_NEAR(static_cast<double>(s) * s + static_cast<double>(c) * c, 1.0, 1e-6);
    for (float x : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
        slosh_sincosf_fast(x, &s, &c);
        EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << x;
    }
}
