// The liquid-rotation models (slosh_liquid.h) against independent references:
// - the thesis' viscous-dragging equations (2.24, 2.26), transcribed here for
//   PMSD on a SCARA motion, at random states (round-off agreement);
// - for every model kind, the liquid-frame excitation against the container
//   model driven by a SCARA motion at theta_l (the generalisation is exact);
// - for a general 6-DOF rotation, the liquid frame's excitation against
//   finite differences of R_L = R_B Rz(delta);
// - the spin-up of a step in the container's spin against the exponential of
//   eq. (2.24), and the exact per-step advance against a fine RK4;
// - the parabolic superposition (none): translation-only equations (eq. 2.36)
//   and the forced-vortex term in the height.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slosh/slosh_estimator.h"
#include "slosh/slosh_liquid.h"
#include "slosh/slosh_mode.h"

namespace {

constexpr double kG = 9.80665;

slosh_params water(double R = 0.049, double h = 0.078, int n = 3)
{
    slosh_container c;
    slosh_container_water(&c, R, h);
    slosh_params p;
    EXPECT_EQ(slosh_params_compute(&c, n, &p), SLOSH_OK);
    return p;
}

void solve2(double a, double b, double d, double r0, double r1, double out[2])
{
    const double det = a * d - b * b;
    out[0] = (d * r0 - b * r1) / det;
    out[1] = (a * r1 - b * r0) / det;
}

// Eq. (2.26) with (2.24): NL_vd, PMSD on a SCARA motion, C_s / R = 1 / l_s,
// the spring written as alpha (r^2 / R^2)^(w-1) (the project's normalisation of
// alpha, eq. 2.14's alpha_s k_s per unit mass), gravity inside omega_s^2 = g / l_s.
// th = (theta_l, dtheta_l, ddtheta_l); a = world base acceleration.
void eq226(const slosh_mode_model &m, double R, double alpha, int w_order, const double q[2], const double qd[2],
           const double th[3], const double a[3], double out[2])
{
    const double x = q[0], y = q[1], xd = qd[0], yd = qd[1], Cr2 = 1.0 / (m.length * m.length);
    const double om = m.omega, z = m.zeta, c = std::cos(th[0]), s = std::sin(th[0]);
    const double r2 = x * x + y * y;
    const double spring = 1 + alpha * std::pow(r2 / (R * R), w_order - 1);
    const double common = Cr2 * (x * xd + y * yd);
    const double rx = -Cr2 * (xd * xd + yd * yd) * x + (2 * th[1] * yd + th[1] * th[1] * x + th[2] * y) -
                      om * om * x * spring - 2 * om * z * (xd + common * x) - a[0] * c - a[1] * s -
                      a[2] * x / m.length;
    const double ry = -Cr2 * (xd * xd + yd * yd) * y + (-2 * th[1] * xd + th[1] * th[1] * y - th[2] * x) -
                      om * om * y * spring - 2 * om * z * (yd + common * y) + a[0] * s - a[1] * c -
                      a[2] * y / m.length;
    solve2(1 + Cr2 * x * x, Cr2 * x * y, 1 + Cr2 * y * y, rx, ry, out);
}

TEST(LiquidRotation, ViscousMatchesThesisEq226AtRandomStates)
{
    const slosh_params p = water();
    const double R = p.container.radius;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    const slosh_liquid_config cfg{SLOSH_LIQUID_VISCOUS, 3.0};  // a fast spin-up so kappa matters
    slosh_liquid_model lm;
    ASSERT_EQ(slosh_liquid_model_init(&lm, &cfg, &p, 1e-3), SLOSH_OK);
    EXPECT_NEAR(lm.rate, std::log(100.0) / 3.0, 1e-12);
    for (int trial = 0; trial < 500; ++trial) {
        const int n = trial % 3, w_order = 1 + trial % 3;
        const double alpha = 0.3 + 0.5 * (u(rng) + 1);
        slosh_mode_model m;
        ASSERT_EQ(slosh_mode_model_init(&m, &p, n, SLOSH_MODEL_PMSD, alpha, w_order), SLOSH_OK);
        const double q[2] = {0.02 * u(rng), 0.02 * u(rng)}, qd[2] = {0.3 * u(rng), 0.3 * u(rng)};
        const double acc[3] = {5 * u(rng), 5 * u(rng), 3 * u(rng)};
        const double th0 = 3 * u(rng), dth0 = 4 * u(rng), ddth0 = 20 * u(rng);
        slosh_liquid_state ls{2 * u(rng), 3 * u(rng)};  // delta, u = dtheta_l - dtheta_0
        slosh_excitation e, el;
        ASSERT_EQ(slosh_excitation_scara(&e, acc, th0, dth0, ddth0, kG), SLOSH_OK);
        slosh_liquid_frame(&lm, &ls, &e, &el);
        double ours[2];
        ASSERT_EQ(slosh_mode_accel(&m, q, qd, &el, ours), SLOSH_OK);
        const double dth_l = dth0 + ls.rate;
        const double th[3] = {th0 + ls.angle, dth_l, lm.rate * (dth0 - dth_l)};  // eq. (2.24): J ddth_l = k (dth_0 - dth_l)
        double ref[2];
        eq226(m, R, alpha, w_order, q, qd, th, acc, ref);
        const double scale = 1.0 + std::fabs(ref[0]) + std::fabs(ref[1]);
        EXPECT_NEAR(ours[0], ref[0], 1e-10 * scale) << trial;
        EXPECT_NEAR(ours[1], ref[1], 1e-10 * scale) << trial;
    }
}

// Every model kind: the masses in the liquid frame feel the container model's
// excitation for a SCARA motion at theta_l (the frame does not depend on the model).
TEST(LiquidRotation, EveryModelSeesTheScaraMotionAtThetaL)
{
    const slosh_params p = water();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (slosh_liquid_rotation rot : {SLOSH_LIQUID_VISCOUS, SLOSH_LIQUID_NONE}) {
        const slosh_liquid_config cfg{rot, 5.0};
        slosh_liquid_model lm;
        ASSERT_EQ(slosh_liquid_model_init(&lm, &cfg, &p, 1e-3), SLOSH_OK);
        for (slosh_model_kind kind : {SLOSH_MODEL_PMSD, SLOSH_MODEL_PMD, SLOSH_MODEL_LMSD, SLOSH_MODEL_PEN}) {
            slosh_mode_model m;
            ASSERT_EQ(slosh_mode_model_init(&m, &p, 0, kind, 0.58, 2), SLOSH_OK);
            for (int trial = 0; trial < 200; ++trial) {
                const double sc = kind == SLOSH_MODEL_PEN ? 0.5 : 0.02;
                const double q[2] = {sc * u(rng), sc * u(rng)}, qd[2] = {10 * sc * u(rng), 10 * sc * u(rng)};
                const double acc[3] = {5 * u(rng), 5 * u(rng), 3 * u(rng)};
                const double th0 = 3 * u(rng), dth0 = 4 * u(rng), ddth0 = 20 * u(rng);
                slosh_liquid_state ls{2 * u(rng), 3 * u(rng)};
                slosh_excitation e, el, er;
                ASSERT_EQ(slosh_excitation_scara(&e, acc, th0, dth0, ddth0, kG), SLOSH_OK);
                slosh_liquid_frame(&lm, &ls, &e, &el);
                // theta_l: the container's plus delta (viscous) or none at all (dtheta_l = 0)
                const double dth_l = rot == SLOSH_LIQUID_NONE ? 0.0 : dth0 + ls.rate;
                const double ddth_l = rot == SLOSH_LIQUID_NONE ? 0.0 : lm.rate * (dth0 - dth_l);
                ASSERT_EQ(slosh_excitation_scara(&er, acc, th0 + ls.angle, dth_l, ddth_l, kG), SLOSH_OK);
                double a1[2], a2[2];
                ASSERT_EQ(slosh_mode_accel(&m, q, qd, &el, a1), SLOSH_OK);
                ASSERT_EQ(slosh_mode_accel(&m, q, qd, &er, a2), SLOSH_OK);
                for (int i = 0; i < 2; ++i) EXPECT_NEAR(a1[i], a2[i], 1e-10 * (1 + std::fabs(a2[i]))) << kind;
            }
        }
    }
}

// R(t) = Rz(a) Ry(b) Rx(c) with smooth angles; body rates by finite differences.
struct Mat {
    double m[9];
};
Mat mul(const Mat &A, const Mat &B)
{
    Mat C{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) C.m[3 * i + j] += A.m[3 * i + k] * B.m[3 * k + j];
    return C;
}
Mat rz(double a) { return {{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}}; }
Mat ry(double a) { return {{std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}}; }
Mat rx(double a) { return {{1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}}; }
Mat body(double t) { return mul(mul(rz(0.7 * t + 0.3 * t * t), ry(0.4 * std::sin(1.3 * t))), rx(0.2 * std::cos(2.1 * t))); }

// Body angular velocity of R at t: R^T dR/dt (central difference).
void body_rate(Mat (*R)(double, const void *), const void *ctx, double t, double w[3])
{
    const double h = 1e-5;
    const Mat a = R(t - h, ctx), b = R(t + h, ctx), r = R(t, ctx);
    Mat d;
    for (int i = 0; i < 9; ++i) d.m[i] = (b.m[i] - a.m[i]) / (2 * h);
    Mat rt;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rt.m[3 * i + j] = r.m[3 * j + i];
    const Mat s = mul(rt, d);
    w[0] = 0.5 * (s.m[7] - s.m[5]);
    w[1] = 0.5 * (s.m[2] - s.m[6]);
    w[2] = 0.5 * (s.m[3] - s.m[1]);
}

struct LiquidPath {
    double delta, u, du, t0;
};
Mat body_fn(double t, const void *) { return body(t); }
Mat liquid_fn(double t, const void *ctx)
{
    const LiquidPath &l = *static_cast<const LiquidPath *>(ctx);
    const double s = t - l.t0;
    return mul(body(t), rz(l.delta + l.u * s + 0.5 * l.du * s * s));
}

TEST(LiquidRotation, SixDofFrameMatchesFiniteDifferencesOfTheLiquidFrame)
{
    const slosh_params p = water();
    const slosh_liquid_config cfg{SLOSH_LIQUID_VISCOUS, 2.0};
    slosh_liquid_model lm;
    ASSERT_EQ(slosh_liquid_model_init(&lm, &cfg, &p, 1e-3), SLOSH_OK);
    for (double t : {0.1, 0.8, 1.7}) {
        double w[3], dw[3], wp[3], wm[3];
        const double h = 1e-3;
        body_rate(body_fn, nullptr, t, w);
        body_rate(body_fn, nullptr, t + h, wp);
        body_rate(body_fn, nullptr, t - h, wm);
        for (int i = 0; i < 3; ++i) dw[i] = (wp[i] - wm[i]) / (2 * h);
        const Mat R = body(t);
        const double acc[3] = {0.7, -1.2, 0.4};
        slosh_excitation e;
        ASSERT_EQ(slosh_excitation_from_matrix(&e, acc, R.m, w, dw, kG), SLOSH_OK);
        const slosh_liquid_state ls{0.9, -0.6};
        slosh_excitation el;
        slosh_liquid_frame(&lm, &ls, &e, &el);
        // the drag law fixes d(u)/dt: -kappa u - dw_z
        const LiquidPath path{ls.angle, ls.rate, -lm.rate * ls.rate - dw[2], t};
        double wl[3], wlp[3], wlm[3];
        body_rate(liquid_fn, &path, t, wl);
        body_rate(liquid_fn, &path, t + h, wlp);
        body_rate(liquid_fn, &path, t - h, wlm);
        const Mat RL = liquid_fn(t, &path);
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(el.w[i], wl[i], 1e-7) << i;
            EXPECT_NEAR(el.dw[i], (wlp[i] - wlm[i]) / (2 * h), 2e-5) << i;
            // f_L = R_L^T (acc + g e_z)
            const double f = RL.m[0 + i] * acc[0] + RL.m[3 + i] * acc[1] + RL.m[6 + i] * (acc[2] + kG);
            EXPECT_NEAR(el.f[i], f, 1e-12) << i;
        }
        // the liquid's spin about the axis: w_z + u
        EXPECT_NEAR(el.w[2], w[2] + ls.rate, 1e-12);
    }
}

// Spin-up (eq. 2.24): the container goes from rest to a constant spin W in one
// sample (w_z ramps over the first step); the liquid's spin w_z + u follows
// W (1 - e^(-kappa t) (e^(kappa h) - 1) / (kappa h)) exactly.
TEST(LiquidRotation, SpinUpIsTheExponentialOfEq224)
{
    const slosh_params p = water();
    const double h = 1e-3, W = 2.0;
    for (double t99 : {0.5, 4.0, 0.0 /* R^2/nu */}) {
        slosh_estimator est;
        const slosh_estimator_config ec{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
        slosh_excitation e0;
        slosh_excitation_rest(&e0, kG);
        ASSERT_EQ(slosh_estimator_init(&est, &p, &ec, h, &e0), SLOSH_OK);
        const slosh_liquid_config lc{SLOSH_LIQUID_VISCOUS, t99};
        ASSERT_EQ(slosh_estimator_set_liquid(&est, &lc), SLOSH_OK);
        const double T = t99 > 0 ? t99 : slosh_liquid_spin_up_time(&p);
        const double kappa = std::log(100.0) / T;
        EXPECT_NEAR(est.liquid.rate, kappa, 1e-12 * kappa);
        if (t99 == 0.0) { EXPECT_NEAR(T, 0.049 * 0.049 / 1e-6, 1.0); }
        const slosh_real zero[3] = {0, 0, 0};
        slosh_excitation e;
        ASSERT_EQ(slosh_excitation_scara(&e, zero, 0, W, 0, kG), SLOSH_OK);
        const long n = t99 > 0 ? static_cast<long>(1.5 * T / h) : 3000;
        double worst = 0;
        for (long k = 1; k <= n; ++k) {
            ASSERT_EQ(slosh_estimator_step(&est, &e), SLOSH_OK);
            const double t = static_cast<double>(k) * h;
            const double ref = W * (1 - std::exp(-kappa * t) * std::expm1(kappa * h) / (kappa * h));
            worst = std::max(worst, std::fabs(W + est.liquid_state.rate - ref));
        }
        EXPECT_LT(worst, 1e-12) << t99;
        if (t99 > 0) {  // 99 % at t99 (the ramp's half-step delay aside)
            const double at = W * (1 - std::exp(-kappa * (T - 0.5 * h)));
            EXPECT_NEAR(at / W, 0.99, 1e-3);
        }
    }
}

// The per-step advance (exact for a linear w_z) against RK4 with 1000 substeps.
TEST(LiquidRotation, AdvanceIsExactForLinearSpin)
{
    const slosh_params p = water();
    for (slosh_liquid_rotation rot : {SLOSH_LIQUID_VISCOUS, SLOSH_LIQUID_NONE}) {
        const slosh_liquid_config cfg{rot, 0.05};  // kappa h = 0.9: far from the series' range
        const double h = 0.01;
        slosh_liquid_model lm;
        ASSERT_EQ(slosh_liquid_model_init(&lm, &cfg, &p, h), SLOSH_OK);
        const slosh_liquid_state s0{0.3, rot == SLOSH_LIQUID_NONE ? -1.5 : 0.7};
        const double wz0 = 1.5, wz1 = -2.5;
        for (int half : {0, 1}) {
            slosh_liquid_state out;
            slosh_liquid_advance(&lm, &s0, wz0, wz1, half, &out);
            const double tau = half ? 0.5 * h : h, b = (wz1 - wz0) / h;
            double d = s0.angle, u = s0.rate;
            const int N = 1000;
            const double dt = tau / N;
            auto f = [&](double t, double uu) { return rot == SLOSH_LIQUID_NONE ? -b : -lm.rate * uu - b; (void)t; };
            for (int k = 0; k < N; ++k) {
                const double t = k * dt;
                const double k1 = f(t, u), k2 = f(t, u + 0.5 * dt * k1), k3 = f(t, u + 0.5 * dt * k2),
                             k4 = f(t, u + dt * k3);
                const double l1 = u, l2 = u + 0.5 * dt * k1, l3 = u + 0.5 * dt * k2, l4 = u + dt * k3;
                d += dt / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
                u += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            }
            EXPECT_NEAR(out.rate, u, 1e-12) << rot << half;
            EXPECT_NEAR(out.angle, d, 1e-12) << rot << half;
            if (rot == SLOSH_LIQUID_NONE) { EXPECT_NEAR(out.rate, -(wz0 + b * tau), 1e-14); }
        }
    }
}

// none: the masses feel the translation only (eq. 2.36: theta_l = 0), and the
// height adds R^2 w_z^2 / (4 g) (eq. 2.35); container: unchanged from the published model.
TEST(LiquidRotation, NoneIsTranslationOnlyPlusVortex)
{
    const slosh_params p = water();
    const double h = 1e-3;
    const slosh_estimator_config ec{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
    slosh_excitation e0;
    slosh_excitation_rest(&e0, kG);
    slosh_estimator a, b, c;
    ASSERT_EQ(slosh_estimator_init(&a, &p, &ec, h, &e0), SLOSH_OK);
    ASSERT_EQ(slosh_estimator_init(&b, &p, &ec, h, &e0), SLOSH_OK);
    ASSERT_EQ(slosh_estimator_init(&c, &p, &ec, h, &e0), SLOSH_OK);
    const slosh_liquid_config none{SLOSH_LIQUID_NONE, 0};
    ASSERT_EQ(slosh_estimator_set_liquid(&a, &none), SLOSH_OK);
    // a rotates and translates; b translates only (the same world acceleration); c is the published model
    double maxdiff = 0, th = 0, thd = 0;
    for (int k = 1; k <= 2000; ++k) {
        const double t = k * h;
        const double thdd = 30 * std::sin(5 * t);
        const double thd_old = thd;
        thd += thdd * h;
        th += 0.5 * (thd_old + thd) * h;  // the trapezoid of the samples' w_z, as the frame angle
        const slosh_real acc[3] = {3 * std::sin(7 * t), 2 * std::cos(4 * t), 0};
        slosh_excitation ea, eb;
        ASSERT_EQ(slosh_excitation_scara(&ea, acc, th, thd, thdd, kG), SLOSH_OK);
        ASSERT_EQ(slosh_excitation_scara(&eb, acc, 0, 0, 0, kG), SLOSH_OK);
        ASSERT_EQ(slosh_estimator_step(&a, &ea), SLOSH_OK);
        ASSERT_EQ(slosh_estimator_step(&b, &eb), SLOSH_OK);
        ASSERT_EQ(slosh_estimator_step(&c, &ea), SLOSH_OK);
        double eta_a, eta_b;
        ASSERT_EQ(slosh_estimator_height(&a, &eta_a, nullptr), SLOSH_OK);
        ASSERT_EQ(slosh_estimator_height(&b, &eta_b, nullptr), SLOSH_OK);
        const double vortex = 0.049 * 0.049 * thd * thd / (4 * kG);
        maxdiff = std::max(maxdiff, std::fabs(eta_a - (eta_b + vortex)));
    }
    // the frame angle is the trapezoid of the samples' w_z, as theta above, so the
    // liquid frame is the world's at every sample; at the RK4 midpoint the container
    // excitation is the chord between two rotated samples, which differs from the
    // world-frame chord by O((w_z h)^2) = 2.5e-5 of f here: a few 1e-7 m of the
    // ~1e-2 m heights (measured 3.4e-7 m)
    EXPECT_LT(maxdiff, 1e-6);
    // the published model differs (the rotation acts on the masses)
    double eta_c, eta_b;
    ASSERT_EQ(slosh_estimator_height(&c, &eta_c, nullptr), SLOSH_OK);
    ASSERT_EQ(slosh_estimator_height(&b, &eta_b, nullptr), SLOSH_OK);
    EXPECT_GT(std::fabs(eta_c - eta_b), 1e-6);
}

TEST(LiquidRotation, ConfigurationErrors)
{
    const slosh_params p = water();
    slosh_estimator est;
    const slosh_estimator_config ec{SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0, 1};
    slosh_excitation e0;
    slosh_excitation_rest(&e0, kG);
    ASSERT_EQ(slosh_estimator_init(&est, &p, &ec, 1e-3, &e0), SLOSH_OK);
    slosh_liquid_config bad{static_cast<slosh_liquid_rotation>(9), 0};
    EXPECT_EQ(slosh_estimator_set_liquid(&est, &bad), SLOSH_E_UNSUPPORTED);
    bad = {SLOSH_LIQUID_VISCOUS, NAN};
    EXPECT_EQ(slosh_estimator_set_liquid(&est, &bad), SLOSH_E_NONFINITE);
    EXPECT_EQ(slosh_estimator_set_liquid(&est, nullptr), SLOSH_E_NULL);
    EXPECT_EQ(est.liquid.rotation, SLOSH_LIQUID_CONTAINER);
    const slosh_liquid_config ok{SLOSH_LIQUID_VISCOUS, 0};
    ASSERT_EQ(slosh_estimator_step(&est, &e0), SLOSH_OK);
    EXPECT_EQ(slosh_estimator_set_liquid(&est, &ok), SLOSH_E_STATE);  // configuration time only
}

}  // namespace
