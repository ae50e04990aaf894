// Tilt-compensation law against eqs. (12)-(15) of the slosh-free tilt paper,
// and its closed-form rates against finite differences.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "slosh/slosh_tilt.h"

namespace {

using M3 = std::array<double, 9>;

M3 mul(const M3 &a, const M3 &b)
{
    M3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
    return c;
}
M3 rz(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }
M3 ry(double a) { return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}; }

// A smooth planned motion: acceleration and its derivatives, gamma and its derivatives.
struct Plan {
    double acc[3], jerk[3], snap[3], g, gd, gdd;
};
Plan plan_at(double t)
{
    Plan p;
    const double A[3] = {3.0, -2.0, 1.5}, w[3] = {2.0, 3.0, 1.3}, ph[3] = {0.3, 1.1, -0.4};
    for (int i = 0; i < 3; ++i) {
        p.acc[i] = A[i] * std::sin(w[i] * t + ph[i]);
        p.jerk[i] = A[i] * w[i] * std::cos(w[i] * t + ph[i]);
        p.snap[i] = -A[i] * w[i] * w[i] * std::sin(w[i] * t + ph[i]);
    }
    p.g = 0.8 * std::sin(1.7 * t);
    p.gd = 0.8 * 1.7 * std::cos(1.7 * t);
    p.gdd = -0.8 * 1.7 * 1.7 * std::sin(1.7 * t);
    return p;
}

}  // namespace

TEST(Tilt, MatchesEqs12To15AtRandomAccelerations)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-6, 6), ug(-3, 3);
    const double zero[3] = {0, 0, 0};
    for (int k = 0; k < 1000; ++k) {
        const double acc[3] = {u(rng), u(rng), 0.5 * u(rng)}, gamma = ug(rng);
        slosh_tilt t;
        ASSERT_EQ(slosh_tilt_compute(1, acc, zero, zero, gamma, 0, 0, SLOSH_G0, 1.5, &t), SLOSH_OK);
        const double alpha = -gamma + std::atan2(acc[1], acc[0]);
        const double beta = std::atan(std::sqrt(acc[0] * acc[0] + acc[1] * acc[1]) / (acc[2] + SLOSH_G0));
        const M3 R = mul(mul(mul(rz(gamma), rz(alpha)), ry(beta)), rz(-alpha));
        EXPECT_NEAR(t.beta, beta, 1e-12);
        EXPECT_NEAR(std::remainder(t.alpha - alpha, 2 * M_PI), 0.0, 1e-12);
        for (int i = 0; i < 9; ++i) EXPECT_NEAR(t.rot[i], R[i], 1e-12) << "element " << i;
        // The container axis is the specific-force direction.
        const double f[3] = {acc[0], acc[1], acc[2] + SLOSH_G0};
        const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(t.rot[3 * i + 2], f[i] / n, 1e-12);
        EXPECT_NEAR(t.quat[0] * t.quat[0] + t.quat[1] * t.quat[1] + t.quat[2] * t.quat[2] + t.quat[3] * t.quat[3], 1.0, 1e-12);
        EXPECT_EQ(t.saturated, 0);
    }
}

TEST(Tilt, RatesMatchFiniteDifferences)
{
    for (int enable = 0; enable <= 1; ++enable)
        for (double t0 : {0.1, 0.7, 1.9, 3.3}) {
            const double h = 1e-5;
            auto at = [&](double t) {
                const Plan p = plan_at(t);
                slosh_tilt out;
                EXPECT_EQ(slosh_tilt_compute(enable, p.acc, p.jerk, p.snap, p.g, p.gd, p.gdd, SLOSH_G0, 1.5, &out),
                          SLOSH_OK);
                return out;
            };
            const slosh_tilt a = at(t0 - h), b = at(t0), c = at(t0 + h);
            // [omega]x = R_dot R^T
            double W[9] = {0};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    for (int k = 0; k < 3; ++k) W[3 * i + j] += (c.rot[3 * i + k] - a.rot[3 * i + k]) / (2 * h) * b.rot[3 * j + k];
            const double w_fd[3] = {W[7], W[2], W[3]};
            for (int i = 0; i < 3; ++i) {
                EXPECT_NEAR(b.omega[i], w_fd[i], 1e-7) << "enable " << enable << " t " << t0;
                EXPECT_NEAR(b.domega[i], (c.omega[i] - a.omega[i]) / (2 * h), 1e-6) << "enable " << enable;
            }
        }
}

TEST(Tilt, OffIsPureYawAndBadInputIsRejected)
{
    const double acc[3] = {2, 1, 0}, zero[3] = {0, 0, 0};
    slosh_tilt t;
    ASSERT_EQ(slosh_tilt_compute(0, acc, zero, zero, 0.4, 1, 2, SLOSH_G0, 0.5, &t), SLOSH_OK);
    const M3 R = rz(0.4);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(t.rot[i], R[i], 1e-15);
    EXPECT_EQ(t.omega[2], 1.0);
    EXPECT_EQ(t.domega[2], 2.0);
    const double fall[3] = {0, 0, -SLOSH_G0};
    EXPECT_EQ(slosh_tilt_compute(1, fall, zero, zero, 0, 0, 0, SLOSH_G0, 0.5, &t), SLOSH_E_RANGE);
    const double nan_acc[3] = {NAN, 0, 0};
    EXPECT_EQ(slosh_tilt_compute(1, nan_acc, zero, zero, 0, 0, 0, SLOSH_G0, 0.5, &t), SLOSH_E_NONFINITE);
    EXPECT_EQ(slosh_tilt_compute(1, acc, zero, zero, 0, 0, 0, SLOSH_G0, 0.0, &t), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_tilt_compute(1, acc, zero, zero, 0, 0, 0, SLOSH_G0, 2.0, &t), SLOSH_E_RANGE);
    // Saturation: beta limited, axis still in the acceleration's vertical plane.
    const double big[3] = {8, 0, 0};
    ASSERT_EQ(slosh_tilt_compute(1, big, zero, zero, 0, 0, 0, SLOSH_G0, 0.3, &t), SLOSH_OK);
    EXPECT_EQ(t.saturated, 1);
    EXPECT_NEAR(std::acos(t.rot[8]), 0.3, 1e-12);
    EXPECT_NEAR(t.rot[5], 0.0, 1e-12);
}
