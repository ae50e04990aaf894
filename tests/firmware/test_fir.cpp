// FIR cascade: minimum-time design, step response against the continuous
// analytic profile, exact peaks, continuity, rest behaviour, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "slosh/slosh_fir.h"

namespace {

// Continuous step response of a cascade of moving averages, by inclusion-
// exclusion: y(t) = h / prod T_i * sum_S (-1)^|S| (t - sum_S T_i)_+^n / n!,
// and its derivatives (lower powers).
double cascade_step(const std::vector<double> &T, double h, double t, int deriv)
{
    const int n = static_cast<int>(T.size());
    double prod = 1, sum = 0;
    for (double x : T) prod *= x;
    for (int mask = 0; mask < (1 << n); ++mask) {
        double shift = 0;
        int bits = 0;
        for (int i = 0; i < n; ++i) {
            if (mask & (1 << i)) shift += T[i], ++bits;
        }
        const double tau = t - shift;
        if (tau <= 0) continue;
        const int p = n - deriv;  // power after differentiating
        double term = std::pow(tau, p);
        for (int k = 2; k <= p; ++k) term /= k;
        sum += (bits % 2 ? -1 : 1) * term;
    }
    return h / prod * sum;
}

}  // namespace

TEST(FirDesign, MinimumTimeDurations)
{
    double T[6];
    const double lim[3] = {1.0, 4.0, 50.0};
    ASSERT_EQ(slosh_fir_design(0.5, lim, 3, T), SLOSH_OK);  // all limits reachable
    EXPECT_NEAR(T[0], 0.5, 1e-12);
    EXPECT_NEAR(T[1], 0.25, 1e-12);
    EXPECT_NEAR(T[2], 0.08, 1e-12);
    ASSERT_EQ(slosh_fir_design(0.1, lim, 3, T), SLOSH_OK);  // velocity not reached
    EXPECT_NEAR(T[0], std::sqrt(0.1 / 4.0), 1e-12);
    EXPECT_NEAR(T[1], T[0], 1e-12);
    EXPECT_NEAR(T[2], 0.08, 1e-12);
    const double lim2[3] = {1.0, 40.0, 50.0};
    ASSERT_EQ(slosh_fir_design(0.001, lim2, 3, T), SLOSH_OK);  // only jerk reached
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(T[i], std::cbrt(0.001 / 50.0), 1e-12);
    // Peaks h/(T1..Tk) never exceed the limits, and at least the last is met.
    for (double h : {1e-4, 0.01, 0.3, 2.0, 50.0}) {
        ASSERT_EQ(slosh_fir_design(h, lim, 3, T), SLOSH_OK);
        double prod = 1;
        for (int k = 0; k < 3; ++k) {
            prod *= T[k];
            EXPECT_LE(h / prod, lim[k] * (1 + 1e-12)) << "h = " << h << " k = " << k;
            if (k) {
                EXPECT_GE(T[k - 1], T[k] * (1 - 1e-12));
            }
        }
        EXPECT_NEAR(h / prod, lim[2], 1e-9 * lim[2]);
    }
    ASSERT_EQ(slosh_fir_design(0.0, lim, 3, T), SLOSH_OK);
    EXPECT_EQ(T[0], 0.0);
    EXPECT_EQ(slosh_fir_design(-1.0, lim, 3, T), SLOSH_E_RANGE);
    const double bad[3] = {1.0, 0.0, 3.0};
    EXPECT_EQ(slosh_fir_design(1.0, bad, 3, T), SLOSH_E_RANGE);
    const double nan_lim[3] = {1.0, NAN, 3.0};
    EXPECT_EQ(slosh_fir_design(1.0, nan_lim, 3, T), SLOSH_E_NONFINITE);
    EXPECT_EQ(slosh_fir_design(1.0, lim, 0, T), SLOSH_E_RANGE);
}

// A step of 0.5 m through stages of 500, 250, 80 and 52 samples at 1 kHz.
TEST(FirCascade, StepResponseIsTheAnalyticMinimumTimeProfile)
{
    const double dt = 1e-3, h = 0.5;
    const int len[4] = {500, 250, 80, 52};
    std::vector<double> mem(slosh_fir_memory_size(len, 4, 1));
    slosh_fir f;
    const double zero = 0;
    ASSERT_EQ(slosh_fir_init(&f, 4, 1, len, dt, mem.data(), mem.size(), &zero), SLOSH_OK);
    const std::vector<double> T = {0.5, 0.25, 0.08, 0.052};
    double peak[5] = {0, 0, 0, 0, 0}, worst[4] = {0, 0, 0, 0};
    int settle = -1;
    for (int k = 0; k < 1200; ++k) {
        ASSERT_EQ(slosh_fir_step(&f, &h), SLOSH_OK);
        // Each discrete stage averages samples whose centroid lies dt/2 later than the
        // continuous window's, and the sampled step itself stands for a step at -dt/2:
        // sample k matches the continuous profile at t_k + (n + 1) dt / 2; level d is a
        // d-fold backward difference of it, centred d dt / 2 earlier.
        for (int d = 0; d <= 3; ++d) {
            const double t = k * dt + 2.5 * dt - 0.5 * d * dt;
            peak[d] = std::max(peak[d], std::fabs(f.out[d][0]));
            worst[d] = std::max(worst[d], std::fabs(f.out[d][0] - cascade_step(T, h, t, d)));
        }
        peak[4] = std::max(peak[4], std::fabs(f.out[4][0]));
        if (settle < 0 && std::fabs(f.out[0][0] - h) < 1e-12) settle = k;
    }
    // Exact discrete facts: peaks h/T1, h/(T1 T2), h/(T1 T2 T3); rest after sum(N) - n + 1 samples.
    EXPECT_NEAR(peak[1], h / 0.5, 1e-12);
    EXPECT_NEAR(peak[2], h / (0.5 * 0.25), 1e-9);
    EXPECT_NEAR(peak[3], h / (0.5 * 0.25 * 0.08), 1e-6);
    EXPECT_NEAR(peak[4], h / (0.5 * 0.25 * 0.08 * 0.052), 1e-3);
    EXPECT_EQ(settle, 500 + 250 + 80 + 52 - 4);
    EXPECT_EQ(f.out[1][0], 0.0);
    EXPECT_TRUE(slosh_fir_at_rest(&f));
    EXPECT_EQ(f.out[0][0], h);  // exactly, at rest
    // Against the continuous profile, aligned as above: the difference is O(dt^2).
    std::printf("max deviation from the continuous profile: pos %.2e m, vel %.2e m/s, acc %.2e m/s^2, jerk %.2e m/s^3\n",
                worst[0], worst[1], worst[2], worst[3]);
    EXPECT_LT(worst[0], dt * dt * peak[2]);
    EXPECT_LT(worst[1], dt * dt * peak[3]);
    EXPECT_LT(worst[2], dt * dt * peak[4]);
}

TEST(FirCascade, OutputsAreConsistentDerivativesAndVectorsStayStraight)
{
    const double dt = 1e-3;
    const int len[3] = {300, 120, 40};
    std::vector<double> mem(slosh_fir_memory_size(len, 3, 3));
    slosh_fir f;
    const double start[3] = {0.1, -0.2, 0.3}, goal[3] = {0.4, 0.2, 0.1};
    ASSERT_EQ(slosh_fir_init(&f, 3, 3, len, dt, mem.data(), mem.size(), start), SLOSH_OK);
    double prev[4][3];
    for (int k = 0; k < 600; ++k) {
        for (int d = 0; d <= 3; ++d)
            for (int i = 0; i < 3; ++i) prev[d][i] = f.out[d][i];
        ASSERT_EQ(slosh_fir_step(&f, goal), SLOSH_OK);
        for (int d = 0; d < 3; ++d)
            for (int i = 0; i < 3; ++i)  // backward difference of level d equals level d+1
                EXPECT_NEAR((f.out[d][i] - prev[d][i]) / dt, f.out[d + 1][i], 1e-6 * (1 + std::fabs(f.out[d + 1][i])));
        // On the line from start to goal.
        const double s = (f.out[0][0] - start[0]) / (goal[0] - start[0]);
        for (int i = 1; i < 3; ++i) EXPECT_NEAR(f.out[0][i], start[i] + s * (goal[i] - start[i]), 1e-12);
    }
    for (int i = 0; i < 3; ++i) EXPECT_EQ(f.out[0][i], goal[i]);
}

TEST(FirCascade, RejectsBadInput)
{
    const int len[2] = {10, 5};
    std::vector<double> mem(slosh_fir_memory_size(len, 2, 3));
    slosh_fir f;
    const double x[3] = {0, 0, 0};
    EXPECT_EQ(slosh_fir_init(&f, 2, 3, len, 1e-3, mem.data(), mem.size() - 1, x), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_fir_init(&f, 0, 3, len, 1e-3, mem.data(), mem.size(), x), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_fir_init(&f, 2, 4, len, 1e-3, mem.data(), mem.size(), x), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_fir_init(&f, 2, 3, len, 0.0, mem.data(), mem.size(), x), SLOSH_E_RANGE);
    const int bad_len[2] = {10, 0};
    EXPECT_EQ(slosh_fir_init(&f, 2, 3, bad_len, 1e-3, mem.data(), mem.size(), x), SLOSH_E_RANGE);
    ASSERT_EQ(slosh_fir_init(&f, 2, 3, len, 1e-3, mem.data(), mem.size(), x), SLOSH_OK);
    const double nan_in[3] = {0, NAN, 0};
    const slosh_fir before = f;
    const std::vector<double> mem_before = mem;
    EXPECT_EQ(slosh_fir_step(&f, nan_in), SLOSH_E_NONFINITE);
    EXPECT_EQ(std::memcmp(&before, &f, sizeof f), 0);
    EXPECT_EQ(mem, mem_before);
}
