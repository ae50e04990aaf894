// Fixed-point tilt law (slosh_tilt_q31.h) against the double law: angles
// within 1e-4 rad (tilt, alpha, and the rotation between the two orientations),
// angular velocity and acceleration within 1e-4 of their scale, over random
// planned states including saturated tilts and the law switched off; and, as a
// regression guard, within about 4 x the errors measured now.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "slosh/slosh_qdesign.h"
#include "slosh/slosh_tilt.h"

namespace {
constexpr double kPi = 3.14159265358979323846;
double angle_of(slosh_angle a) { return static_cast<double>(a) * kPi / 2147483648.0; }
double wrap(double a) { return std::remainder(a, 2 * kPi); }
}  // namespace

TEST(TiltQ31, MatchesTheDoubleLaw)
{
    // Formats as the controller designs them: workspace 2 m, limits v 1, a 4 (level 2 also holds a + g),
    // j 60, s 1500; gamma 2 pi, 4, 20, 400.
    const double lin_bound[5] = {2.0, 1.0, 4.0 + 9.81, 60.0, 1500.0}, rot_bound[4] = {7.0, 4.0, 20.0, 400.0};
    slosh_fir_q31_format lin, rot;
    ASSERT_EQ(slosh_qdesign_fir(1e-3, lin_bound, 5, &lin), SLOSH_OK);
    ASSERT_EQ(slosh_qdesign_fir(1e-3, rot_bound, 4, &rot), SLOSH_OK);
    const double g = 9.81, beta_max = 0.45;
    const double max_w = 30.0, max_dw = 2000.0;
    slosh_tilt_q31_format fmt;
    ASSERT_EQ(slosh_qdesign_tilt(&lin, &rot, g, beta_max, max_w, max_dw, &fmt), SLOSH_OK);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst_angle = 0, worst_rate = 0, worst_acc = 0;
    int saturated = 0;
    for (int k = 0; k < 20000; ++k) {
        const int enable = (k % 10) != 0;
        double acc[3], jerk[3], snap[3];
        for (int i = 0; i < 3; ++i) {
            acc[i] = 4.0 * u(rng) / std::sqrt(3.0) * (k % 7 == 0 ? 1.6 : 1.0);  // some beyond beta_max
            jerk[i] = 60.0 * u(rng) / std::sqrt(3.0);
            snap[i] = 1500.0 * u(rng) / std::sqrt(3.0);
        }
        const double gam = 6.2 * u(rng), dgam = 4.0 * u(rng), ddgam = 20.0 * u(rng);
        int32_t qa[3], qj[3], qs[3];
        for (int i = 0; i < 3; ++i) {
            qa[i] = slosh_qdesign_quantize(acc[i], fmt.acc_shift);
            qj[i] = slosh_qdesign_quantize(jerk[i], fmt.jerk_shift);
            qs[i] = slosh_qdesign_quantize(snap[i], fmt.snap_shift);
            acc[i] = std::ldexp(qa[i], -fmt.acc_shift);  // both laws see the same inputs
            jerk[i] = std::ldexp(qj[i], -fmt.jerk_shift);
            snap[i] = std::ldexp(qs[i], -fmt.snap_shift);
        }
        const int32_t qg = slosh_qdesign_quantize(gam, fmt.gamma_shift), qdg = slosh_qdesign_quantize(dgam, fmt.dgamma_shift),
                      qddg = slosh_qdesign_quantize(ddgam, fmt.ddgamma_shift);
        slosh_tilt ref;
        ASSERT_EQ(slosh_tilt_compute(enable, acc, jerk, snap, std::ldexp(qg, -fmt.gamma_shift),
                                     std::ldexp(qdg, -fmt.dgamma_shift), std::ldexp(qddg, -fmt.ddgamma_shift), g,
                                     beta_max, &ref),
                  SLOSH_OK);
        slosh_tilt_q31 fx;
        ASSERT_EQ(slosh_tilt_q31_compute(enable, qa, qj, qs, qg, qdg, qddg, &fmt, &fx), SLOSH_OK);
        saturated += fx.saturated;
        EXPECT_EQ(fx.saturated, ref.saturated);
        // Orientation: angle of M = R_ref^T R_fx from its skew part and trace
        // (atan2 keeps small angles accurate, unlike acos of the trace).
        double M[9];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                M[3 * r + c] = 0;
                for (int k2 = 0; k2 < 3; ++k2) M[3 * r + c] += ref.rot[3 * k2 + r] * std::ldexp(fx.rot[3 * k2 + c], -30);
            }
        const double sx = M[7] - M[5], sy = M[2] - M[6], sz = M[3] - M[1];
        const double rot_err = std::atan2(0.5 * std::sqrt(sx * sx + sy * sy + sz * sz), 0.5 * (M[0] + M[4] + M[8] - 1));
        double err = std::max(rot_err, std::fabs(angle_of(fx.beta) - ref.beta));
        if (enable && ref.beta > 1e-3) err = std::max(err, std::fabs(wrap(angle_of(fx.alpha) - ref.alpha)));
        worst_angle = std::max(worst_angle, err);
        double wscale = 1, dwscale = 1;
        for (int i = 0; i < 3; ++i) {
            wscale = std::max(wscale, std::fabs(ref.omega[i]));
            dwscale = std::max(dwscale, std::fabs(ref.domega[i]));
        }
        for (int i = 0; i < 3; ++i) {
            worst_rate = std::max(worst_rate, std::fabs(std::ldexp(fx.omega[i], -fmt.omega_shift) - ref.omega[i]) / wscale);
            worst_acc = std::max(worst_acc, std::fabs(std::ldexp(fx.domega[i], -fmt.domega_shift) - ref.domega[i]) / dwscale);
        }
    }
    std::printf("tilt law: worst angle error %.2e rad (bound 1e-4), omega %.2e, domega %.2e of scale; %d saturated\n",
                worst_angle, worst_rate, worst_acc, saturated);
    // Requirement: 1e-4 (rad, and of the rate scale).
    EXPECT_LE(worst_angle, 1e-4);
    EXPECT_LE(worst_rate, 1e-4);
    EXPECT_LE(worst_acc, 1e-4);
    // Regression guards, about 4 x the measured values (2.66e-8 rad, 8.73e-8, 1.11e-6).
    EXPECT_LE(worst_angle, 1e-7);
    EXPECT_LE(worst_rate, 3.5e-7);
    EXPECT_LE(worst_acc, 4.5e-6);
    EXPECT_GT(saturated, 100);
}

TEST(TiltQ31, UprightAtRestIsExactAndBadInputIsRejected)
{
    const double lin_bound[5] = {2.0, 1.0, 4.0 + 9.81, 60.0, 1500.0}, rot_bound[4] = {7.0, 4.0, 20.0, 400.0};
    slosh_fir_q31_format lin, rot;
    ASSERT_EQ(slosh_qdesign_fir(1e-3, lin_bound, 5, &lin), SLOSH_OK);
    ASSERT_EQ(slosh_qdesign_fir(1e-3, rot_bound, 4, &rot), SLOSH_OK);
    slosh_tilt_q31_format fmt;
    ASSERT_EQ(slosh_qdesign_tilt(&lin, &rot, 9.81, 0.45, 30, 2000, &fmt), SLOSH_OK);
    const int32_t zero[3] = {0, 0, 0};
    slosh_tilt_q31 t;
    ASSERT_EQ(slosh_tilt_q31_compute(1, zero, zero, zero, 0, 0, 0, &fmt, &t), SLOSH_OK);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(t.rot[i], (i % 4 == 0) ? SLOSH_Q30_ONE : 0) << i;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(t.omega[i], 0);
    const int32_t down[3] = {0, 0, -fmt.gravity};
    EXPECT_EQ(slosh_tilt_q31_compute(1, down, zero, zero, 0, 0, 0, &fmt, &t), SLOSH_E_RANGE);
    slosh_tilt_q31_format bad = fmt;
    bad.beta_max = SLOSH_ANGLE_HALF_PI;
    EXPECT_EQ(slosh_tilt_q31_compute(1, zero, zero, zero, 0, 0, 0, &bad, &t), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_tilt_q31_compute(1, nullptr, zero, zero, 0, 0, 0, &fmt, &t), SLOSH_E_NULL);
    EXPECT_EQ(slosh_qdesign_tilt(&lin, &rot, 9.81, 1.7, 30, 2000, &fmt), SLOSH_E_RANGE);
}
