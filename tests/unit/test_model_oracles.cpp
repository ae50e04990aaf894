// The generic moving-frame model against the paper's special-case equations
// of motion, transcribed here independently: (55) PMSD/SCARA, (57) PEN/SCARA,
// (59) PMSD/tilt with the corrections noted in README (1/l^2 in the damping
// term, accelerations where velocities are printed), and (62) PEN/tilt with
// the h/2 pivot offset that eq. (61) leaves out. At random states and
// excitations they must agree with the generic model to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slosh/slosh_model.h"

namespace {

struct Rig {
    slosh_params p;
    Rig()
    {
        slosh_container c;
        slosh_container_water(&c, 0.049, 0.078);
        slosh_params_compute(&c, 3, &p);
    }
};

struct Motion4D {
    double ax, ay, az;   // base-centre acceleration (world)
    double ang, w, dw;   // theta or psi and its derivatives
};

// Solves [a b; b d] q = r.
void solve2(double a, double b, double d, double r0, double r1, double out[2])
{
    const double det = a * d - b * b;
    out[0] = (d * r0 - b * r1) / det;
    out[1] = (a * r1 - b * r0) / det;
}

// Eq. (55): PMSD, SCARA. q = (x, y).
void eq55(const slosh_mode_model &m, double alpha_over_R, int w_order, const double q[2], const double qd[2],
          const Motion4D &u, double out[2])
{
    const double x = q[0], y = q[1], xd = qd[0], yd = qd[1], l = m.length, l2 = l * l;
    const double om = m.omega, z = m.zeta, c = std::cos(u.ang), s = std::sin(u.ang);
    const double r2 = x * x + y * y;
    const double spring = 1 + alpha_over_R * std::pow(r2, w_order - 1);
    const double common = (x * xd + y * yd) / l2;
    const double rx = -(xd * xd + yd * yd) / l2 * x + (2 * u.w * yd + u.w * u.w * x + u.dw * y) -
                      om * om * x * spring - 2 * om * z * (xd + common * x) - u.ax * c - u.ay * s - u.az * x / l;
    const double ry = -(xd * xd + yd * yd) / l2 * y + (-2 * u.w * xd + u.w * u.w * y - u.dw * x) -
                      om * om * y * spring - 2 * om * z * (yd + common * y) + u.ax * s - u.ay * c - u.az * y / l;
    solve2(1 + x * x / l2, x * y / l2, 1 + y * y / l2, rx, ry, out);
}

// Eq. (59), corrected: PMSD, tilt about y. q = (x, y). H_n per eq. (60).
void eq59(const slosh_mode_model &m, double alpha_over_R, int w_order, double g, const double q[2],
          const double qd[2], const Motion4D &u, double out[2])
{
    const double x = q[0], y = q[1], xd = qd[0], yd = qd[1], l = m.length, l2 = l * l;
    const double om = m.omega, z = m.zeta, c = std::cos(u.ang), s = std::sin(u.ang);
    const double r2 = x * x + y * y;
    const double H = m.offset + r2 / (2 * l);  // h/2 + h_n + (x^2 + y^2)/(2 l)
    const double spring = alpha_over_R * std::pow(r2, w_order - 1);
    const double common = (x * xd + y * yd) / l2;
    const double vert = (u.ax * s + u.az * c) / l;  // printed with velocities; accelerations belong here
    const double rx = -(xd * xd + yd * yd) / l2 * x +
                      (-2 / l * y * yd * u.w + (x + H / l * x) * u.w * u.w - (H - x * x / l) * u.dw) -
                      om * om * x * (c + spring) - 2 * om * z * (xd + common * x) - (u.ax * c - u.az * s) - vert * x +
                      g * s;
    const double ry = -(xd * xd + yd * yd) / l2 * y + (2 / l * y * xd * u.w + H / l * y * u.w * u.w + x * y / l * u.dw) -
                      om * om * y * (c + spring) - 2 * om * z * (yd + common * y) - u.ay - vert * y;
    solve2(1 + x * x / l2, x * y / l2, 1 + y * y / l2, rx, ry, out);
}

// Eq. (57): PEN, SCARA. q = (phi_y, phi_x).
void eq57(const slosh_mode_model &m, double g, const double q[2], const double qd[2], const Motion4D &u,
          double out[2])
{
    const double py = q[0], px = q[1], pyd = qd[0], pxd = qd[1], l = m.length;
    const double cy = std::cos(py), sy = std::sin(py), cx = std::cos(px), sx = std::sin(px);
    const double ct = std::cos(u.ang), st = std::sin(u.ang), om = m.omega, z = m.zeta;
    const double lhs_y = -2 * om * z * cx * pyd + cy * (ct * u.ax + st * u.ay) / l - sy * (g + u.az) / l +
                         2 * sx * pyd * pxd - cy * sx * u.dw + cx * cy * (sy * u.w * u.w - 2 * u.w * pxd);
    out[0] = lhs_y / cx;
    out[1] = -2 * om * z * pxd + (cx * st - sx * ct * sy) * u.ax / l - (sx * sy * st + ct * cx) * u.ay / l -
             cy * sx * (g + u.az) / l + sy * u.dw - cx * sx * pyd * pyd + cx * cy * cy * sx * u.w * u.w +
             2 * cx * cx * cy * u.w * pyd;
}

// Eq. (62), with the pivot at h/2 + h_n + l_n above the base centre: PEN, tilt.
void eq62(const slosh_mode_model &m, double g, const double q[2], const double qd[2], const Motion4D &u,
          double out[2])
{
    const double py = q[0], px = q[1], pyd = qd[0], pxd = qd[1], l = m.length;
    const double cy = std::cos(py), sy = std::sin(py), cx = std::cos(px), sx = std::sin(px);
    const double cs = std::cos(u.ang + py), ss = std::sin(u.ang + py), om = m.omega, z = m.zeta;
    const double P = m.offset + l;  // pivot height
    const double lhs_y = -2 * om * z * cx * pyd + cs * u.ax / l - ss * (g + u.az) / l + 2 * sx * pxd * (u.w + pyd) -
                         (l * cx - P * cy) * u.dw / l + P / l * sy * u.w * u.w;
    out[0] = lhs_y / cx;
    out[1] = -2 * om * z * pxd - sx * ss * u.ax / l - cx * u.ay / l - sx * cs * (g + u.az) / l -
             P / l * sy * sx * u.dw - sx * (l * cx - P * cy) * u.w * u.w / l - sx * cx * pyd * pyd -
             2 * sx * cx * pyd * u.w;
}

class Oracles : public ::testing::Test {
protected:
    Rig rig;
    std::mt19937_64 rng{12345};
    double uni(double a) { return std::uniform_real_distribution<double>(-a, a)(rng); }
    Motion4D random_motion()
    {
        return {uni(8), uni(8), uni(8), uni(3.0), uni(4), uni(12)};
    }
    static void expect_close(const double a[2], const double b[2], double scale)
    {
        for (int i = 0; i < 2; ++i) EXPECT_NEAR(a[i], b[i], 1e-11 * scale) << "component " << i;
    }
};

}  // namespace

TEST_F(Oracles, PmsdScaraMatchesEq55)
{
    for (int w_order = 1; w_order <= 3; ++w_order)
        for (int n = 0; n < 3; ++n) {
            const double alpha = 0.7;
            slosh_mode_model m;
            ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, n, SLOSH_MODEL_PMSD, alpha, w_order), SLOSH_OK);
            const double R = rig.p.container.radius;
            for (int k = 0; k < 200; ++k) {
                const double l = m.length;
                const double q[2] = {uni(0.8 * l), uni(0.8 * l)}, qd[2] = {uni(0.5), uni(0.5)};
                const Motion4D u = random_motion();
                const double acc[3] = {u.ax, u.ay, u.az};
                slosh_excitation e;
                ASSERT_EQ(slosh_excitation_scara(&e, acc, u.ang, u.w, u.dw, SLOSH_G0), SLOSH_OK);
                double got[2], ref[2];
                ASSERT_EQ(slosh_mode_accel(&m, q, qd, &e, got), SLOSH_OK);
                eq55(m, alpha / std::pow(R, 2 * w_order - 2), w_order, q, qd, u, ref);
                expect_close(got, ref, 100);
            }
        }
}

TEST_F(Oracles, PmdTiltMatchesCorrectedEq59)
{
    for (double alpha : {0.0, 0.5})
        for (int n = 0; n < 3; ++n) {
            slosh_mode_model m;
            const slosh_model_kind kind = alpha == 0 ? SLOSH_MODEL_PMD : SLOSH_MODEL_PMSD;
            ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, n, kind, alpha, 3), SLOSH_OK);
            const double R = rig.p.container.radius;
            for (int k = 0; k < 200; ++k) {
                const double l = m.length;
                const double q[2] = {uni(0.8 * l), uni(0.8 * l)}, qd[2] = {uni(0.5), uni(0.5)};
                const Motion4D u = random_motion();
                const double acc[3] = {u.ax, u.ay, u.az};
                slosh_excitation e;
                ASSERT_EQ(slosh_excitation_tilt(&e, acc, u.ang, u.w, u.dw, SLOSH_G0), SLOSH_OK);
                double got[2], ref[2];
                ASSERT_EQ(slosh_mode_accel(&m, q, qd, &e, got), SLOSH_OK);
                eq59(m, alpha / std::pow(R, 4), 3, SLOSH_G0, q, qd, u, ref);
                expect_close(got, ref, 100);
            }
        }
}

TEST_F(Oracles, PendulumScaraMatchesEq57)
{
    for (int n = 0; n < 3; ++n) {
        slosh_mode_model m;
        ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, n, SLOSH_MODEL_PEN, 0, 1), SLOSH_OK);
        for (int k = 0; k < 200; ++k) {
            const double q[2] = {uni(1.2), uni(1.2)}, qd[2] = {uni(5), uni(5)};
            const Motion4D u = random_motion();
            const double acc[3] = {u.ax, u.ay, u.az};
            slosh_excitation e;
            ASSERT_EQ(slosh_excitation_scara(&e, acc, u.ang, u.w, u.dw, SLOSH_G0), SLOSH_OK);
            double got[2], ref[2];
            ASSERT_EQ(slosh_mode_accel(&m, q, qd, &e, got), SLOSH_OK);
            eq57(m, SLOSH_G0, q, qd, u, ref);
            expect_close(got, ref, 1e4);
        }
    }
}

TEST_F(Oracles, PendulumTiltMatchesEq62WithPivotOffset)
{
    for (int n = 0; n < 3; ++n) {
        slosh_mode_model m;
        ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, n, SLOSH_MODEL_PEN, 0, 1), SLOSH_OK);
        for (int k = 0; k < 200; ++k) {
            const double q[2] = {uni(1.2), uni(1.2)}, qd[2] = {uni(5), uni(5)};
            const Motion4D u = random_motion();
            const double acc[3] = {u.ax, u.ay, u.az};
            slosh_excitation e;
            ASSERT_EQ(slosh_excitation_tilt(&e, acc, u.ang, u.w, u.dw, SLOSH_G0), SLOSH_OK);
            double got[2], ref[2];
            ASSERT_EQ(slosh_mode_accel(&m, q, qd, &e, got), SLOSH_OK);
            eq62(m, SLOSH_G0, q, qd, u, ref);
            expect_close(got, ref, 1e4);
        }
    }
}

TEST_F(Oracles, QuaternionFormMatchesScaraAndTilt)
{
    slosh_mode_model m;
    ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, 0, SLOSH_MODEL_PEN, 0, 1), SLOSH_OK);
    for (int k = 0; k < 100; ++k) {
        const Motion4D u = random_motion();
        const double acc[3] = {u.ax, u.ay, u.az};
        slosh_excitation a, b;
        // Rz(theta) as a quaternion, body rates along z.
        const double qz[4] = {std::cos(u.ang / 2), 0, 0, std::sin(u.ang / 2)};
        const double wz[3] = {0, 0, u.w}, dwz[3] = {0, 0, u.dw};
        slosh_excitation_scara(&a, acc, u.ang, u.w, u.dw, SLOSH_G0);
        slosh_excitation_6dof(&b, acc, qz, wz, dwz, SLOSH_G0);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.f[i], b.f[i], 1e-12);
        const double qy[4] = {2 * std::cos(u.ang / 2), 0, 2 * std::sin(u.ang / 2), 0};  // not unit: normalised
        const double wy[3] = {0, u.w, 0}, dwy[3] = {0, u.dw, 0};
        slosh_excitation_tilt(&a, acc, u.ang, u.w, u.dw, SLOSH_G0);
        slosh_excitation_6dof(&b, acc, qy, wy, dwy, SLOSH_G0);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.f[i], b.f[i], 1e-12);
    }
    const double zero_q[4] = {0, 0, 0, 0}, acc[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    slosh_excitation e;
    EXPECT_EQ(slosh_excitation_6dof(&e, acc, zero_q, w, w, SLOSH_G0), SLOSH_E_RANGE);
    const double nan_q[4] = {NAN, 0, 0, 0};
    EXPECT_EQ(slosh_excitation_6dof(&e, acc, nan_q, w, w, SLOSH_G0), SLOSH_E_NONFINITE);
}
