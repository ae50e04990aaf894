// The generic moving-frame model against the paper's special-case equations
// of motion, transcribed here independently: (55) PMSD/SCARA, (57) PEN/SCARA,
// (59) PMSD/tilt with the corrections noted in README (1/l^2 in the damping
// term, accelerations where velocities are printed), and (62) PEN/tilt with
// the h/2 pivot offset that eq. (61) leaves out. At random states and
// excitations they must agree with the generic model to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slosh/slosh_mode.h"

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
    // 200 random states and SCARA (tilt = false) or tilting excitations: the
    // generic model against oracle(m, q, qd, u, ref); `scale` sizes the tolerance.
    template <class Oracle>
    void check(slosh_model_kind kind, int n, double alpha, int w_order, bool tilt, double scale, Oracle oracle)
    {
        slosh_mode_model m;
        ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, n, kind, alpha, w_order), SLOSH_OK);
        const bool pen = kind == SLOSH_MODEL_PEN;
        for (int k = 0; k < 200; ++k) {
            const double amp = pen ? 1.2 : 0.8 * m.length, rate = pen ? 5 : 0.5;
            const double q[2] = {uni(amp), uni(amp)}, qd[2] = {uni(rate), uni(rate)};
            const Motion4D u = random_motion();
            const double acc[3] = {u.ax, u.ay, u.az};
            slosh_excitation e;
            ASSERT_EQ(tilt ? slosh_excitation_tilt(&e, acc, u.ang, u.w, u.dw, SLOSH_G0)
                           : slosh_excitation_scara(&e, acc, u.ang, u.w, u.dw, SLOSH_G0),
                      SLOSH_OK);
            double got[2], ref[2];
            ASSERT_EQ(slosh_mode_accel(&m, q, qd, &e, got), SLOSH_OK);
            oracle(m, q, qd, u, ref);
            expect_close(got, ref, scale);
        }
    }
};

}  // namespace

TEST_F(Oracles, PmsdScaraMatchesEq55)
{
    const double R = rig.p.container.radius, alpha = 0.7;
    for (int w_order = 1; w_order <= 3; ++w_order)
        for (int n = 0; n < 3; ++n)
            check(SLOSH_MODEL_PMSD, n, alpha, w_order, false, 100, [&](const slosh_mode_model &m, const double *q,
                                                                      const double *qd, const Motion4D &u, double *ref) {
                eq55(m, alpha / std::pow(R, 2 * w_order - 2), w_order, q, qd, u, ref);
            });
}

TEST_F(Oracles, PmdTiltMatchesCorrectedEq59)
{
    const double R = rig.p.container.radius;
    for (double alpha : {0.0, 0.5})
        for (int n = 0; n < 3; ++n)
            check(alpha == 0 ? SLOSH_MODEL_PMD : SLOSH_MODEL_PMSD, n, alpha, 3, true, 100,
                  [&](const slosh_mode_model &m, const double *q, const double *qd, const Motion4D &u, double *ref) {
                      eq59(m, alpha / std::pow(R, 4), 3, SLOSH_G0, q, qd, u, ref);
                  });
}

TEST_F(Oracles, PendulumScaraMatchesEq57)
{
    for (int n = 0; n < 3; ++n)
        check(SLOSH_MODEL_PEN, n, 0, 1, false, 1e4,
              [&](const slosh_mode_model &m, const double *q, const double *qd, const Motion4D &u, double *ref) {
                  eq57(m, SLOSH_G0, q, qd, u, ref);
              });
}

TEST_F(Oracles, PendulumTiltMatchesEq62WithPivotOffset)
{
    for (int n = 0; n < 3; ++n)
        check(SLOSH_MODEL_PEN, n, 0, 1, true, 1e4,
              [&](const slosh_mode_model &m, const double *q, const double *qd, const Motion4D &u, double *ref) {
                  eq62(m, SLOSH_G0, q, qd, u, ref);
              });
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

// General 6-DOF motion, with no special case to lean on: the accelerations of
// the generic model must satisfy Euler-Lagrange's equations built numerically
// from the Lagrangian L = |s_dot|^2/2 - g s_z - V_e/m and D = zeta omega |p_dot|^2,
// s = S(t) + R(t) p(q), for a container that translates and turns about all
// three axes. Only the surface p(q) is taken from the model; J, R_dot, w, w_dot
// and every derivative of L come from central differences here.
namespace {

struct Pose {
    double S[3], R[9];
};

Pose pose_at(double t)
{
    const double a = 0.7 * std::sin(2.6 * t) + 0.2, b = 0.5 * std::sin(1.8 * t + 0.4), c = 0.4 * std::cos(3.4 * t);
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
                 sc = std::sin(c);
    // R = Rz(a) Ry(b) Rx(c)
    Pose p;
    const double R[9] = {ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc,
                         sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc,
                         -sb,     cb * sc,                cb * cc};
    for (int i = 0; i < 9; ++i) p.R[i] = R[i];
    p.S[0] = 0.3 * std::sin(2.1 * t);
    p.S[1] = 0.2 * std::cos(1.4 * t);
    p.S[2] = 0.1 * std::sin(3.0 * t + 1.0);
    return p;
}

void matvec(const double R[9], const double v[3], double out[3])
{
    for (int i = 0; i < 3; ++i) out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

}  // namespace

TEST_F(Oracles, GeneralMotionSatisfiesEulerLagrange)
{
    const double g = SLOSH_G0, h = 1e-4;
    const double kTol = 3e-5;  // finite-difference noise: about 1e-5 of g |J|; a 1 % error in one rotational term gives 2e-4
    double worst = 0;
    for (slosh_model_kind kind : {SLOSH_MODEL_PMD, SLOSH_MODEL_PMSD, SLOSH_MODEL_LMSD, SLOSH_MODEL_PEN}) {
        slosh_mode_model m;
        ASSERT_EQ(slosh_mode_model_init(&m, &rig.p, 0, kind, 0.8, 2), SLOSH_OK);
        const bool pen = kind == SLOSH_MODEL_PEN;
        auto pos = [&](const double q[2], double p[3]) { slosh_mode_position(&m, q, p); };
        auto spring = [&](const double q[2]) {  // V_e/m: the energy at rest with g = 0
            const double zero[2] = {0, 0};
            return slosh_mode_energy(&m, q, zero, 0.0);
        };
        // s(q, t) and s_dot(q, qd, t) by differences in time and q.
        auto s_of = [&](const double q[2], double t, double out[3]) {
            const Pose P = pose_at(t);
            double p[3], rp[3];
            pos(q, p);
            matvec(P.R, p, rp);
            for (int i = 0; i < 3; ++i) out[i] = P.S[i] + rp[i];
        };
        auto sdot = [&](const double q[2], const double qd[2], double t, double out[3]) {
            const double qa[2] = {q[0] + h * qd[0], q[1] + h * qd[1]}, qb[2] = {q[0] - h * qd[0], q[1] - h * qd[1]};
            double a[3], b[3];
            s_of(qa, t + h, a);
            s_of(qb, t - h, b);
            for (int i = 0; i < 3; ++i) out[i] = (a[i] - b[i]) / (2 * h);
        };
        auto lagrangian = [&](const double q[2], const double qd[2], double t) {
            double v[3], s[3];
            sdot(q, qd, t, v);
            s_of(q, t, s);
            return 0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - g * s[2] - spring(q);
        };
        // dL/dqd_i and dD/dqd_i by central differences in qd.
        auto dL_dqd = [&](const double q[2], const double qd[2], double t, int i) {
            double a[2] = {qd[0], qd[1]}, b[2] = {qd[0], qd[1]};
            a[i] += 1e-4;
            b[i] -= 1e-4;
            return (lagrangian(q, a, t) - lagrangian(q, b, t)) / 2e-4;
        };
        for (int k = 0; k < 20; ++k) {
            const double t = uni(3.0);
            const double amp = pen ? 0.6 : 0.5 * m.length, rate = pen ? 2 : 0.2;
            const double q[2] = {uni(amp), uni(amp)}, qd[2] = {uni(rate), uni(rate)};
            // Body-frame excitation from the pose: w from R^T R_dot, w_dot by differencing w.
            auto body_w = [&](double tt, double w[3]) {
                const Pose a = pose_at(tt + 1e-5), b = pose_at(tt - 1e-5), c = pose_at(tt);
                double W[9];  // R^T R_dot
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) {
                        double sum = 0;
                        for (int r = 0; r < 3; ++r) sum += c.R[3 * r + i] * (a.R[3 * r + j] - b.R[3 * r + j]) / 2e-5;
                        W[3 * i + j] = sum;
                    }
                w[0] = 0.5 * (W[7] - W[5]);
                w[1] = 0.5 * (W[2] - W[6]);
                w[2] = 0.5 * (W[3] - W[1]);
            };
            double w[3], wa[3], wb[3], dw[3], acc[3];
            body_w(t, w);
            body_w(t + 1e-4, wa);
            body_w(t - 1e-4, wb);
            for (int i = 0; i < 3; ++i) dw[i] = (wa[i] - wb[i]) / 2e-4;
            const Pose P0 = pose_at(t), Pa = pose_at(t + 1e-4), Pb = pose_at(t - 1e-4);
            for (int i = 0; i < 3; ++i) acc[i] = (Pa.S[i] - 2 * P0.S[i] + Pb.S[i]) / 1e-8;
            slosh_excitation e;
            ASSERT_EQ(slosh_excitation_from_matrix(&e, acc, P0.R, w, dw, g), SLOSH_OK);
            double qdd[2];
            ASSERT_EQ(slosh_mode_accel(&m, q, qd, &e, qdd), SLOSH_OK);
            // Residual of d/dt(dL/dqd) - dL/dq + dD/dqd along q(t) with this qdd.
            for (int i = 0; i < 2; ++i) {
                const double tau = 1e-4;
                auto along = [&](double s) {
                    const double qs[2] = {q[0] + qd[0] * s + 0.5 * qdd[0] * s * s, q[1] + qd[1] * s + 0.5 * qdd[1] * s * s};
                    const double vs[2] = {qd[0] + qdd[0] * s, qd[1] + qdd[1] * s};
                    return dL_dqd(qs, vs, t + s, i);
                };
                const double ddt = (along(tau) - along(-tau)) / (2 * tau);
                double qa[2] = {q[0], q[1]}, qb[2] = {q[0], q[1]};
                qa[i] += 1e-6;
                qb[i] -= 1e-6;
                const double dLdq = (lagrangian(qa, qd, t) - lagrangian(qb, qd, t)) / 2e-6;
                // D = zeta omega |J qd|^2, J by differences of p.
                double pa[3], pb[3], Jqd[3], Ji[3];
                const double qpa[2] = {q[0] + 1e-6 * qd[0], q[1] + 1e-6 * qd[1]}, qpb[2] = {q[0] - 1e-6 * qd[0], q[1] - 1e-6 * qd[1]};
                pos(qpa, pa);
                pos(qpb, pb);
                for (int j = 0; j < 3; ++j) Jqd[j] = (pa[j] - pb[j]) / 2e-6;
                pos(qa, pa);
                pos(qb, pb);
                for (int j = 0; j < 3; ++j) Ji[j] = (pa[j] - pb[j]) / 2e-6;
                const double dDdqd = 2 * m.zeta * m.omega * (Jqd[0] * Ji[0] + Jqd[1] * Ji[1] + Jqd[2] * Ji[2]);
                const double residual = ddt - dLdq + dDdqd;
                const double scale = g * (std::fabs(Ji[0]) + std::fabs(Ji[1]) + std::fabs(Ji[2]));
                worst = std::max(worst, std::fabs(residual) / scale);
                EXPECT_NEAR(residual, 0.0, kTol * scale) << "model " << kind << " coordinate " << i;
            }
        }
    }
    std::printf("Euler-Lagrange residual: worst %.2e of g |J|\n", worst);
}
