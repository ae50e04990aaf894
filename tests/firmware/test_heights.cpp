// Sloshing-height formulations against independent constructions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slosh/slosh_height.h"

namespace {

slosh_params container()
{
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.078);
    slosh_params p;
    slosh_params_compute(&c, 3, &p);
    return p;
}

// Rod direction n = Ry(phi_y) Rx(phi_x) [0,0,-1] (eq. 31), built from matrices.
void rod(double py, double px, double n[3])
{
    const double v[3] = {0, 0, -1};
    const double rx[3][3] = {{1, 0, 0}, {0, std::cos(px), -std::sin(px)}, {0, std::sin(px), std::cos(px)}};
    const double ry[3][3] = {{std::cos(py), 0, std::sin(py)}, {0, 1, 0}, {-std::sin(py), 0, std::cos(py)}};
    double t[3];
    for (int i = 0; i < 3; ++i) t[i] = rx[i][0] * v[0] + rx[i][1] * v[1] + rx[i][2] * v[2];
    for (int i = 0; i < 3; ++i) n[i] = ry[i][0] * t[0] + ry[i][1] * t[1] + ry[i][2] * t[2];
}

}  // namespace

// PEN-tan: the free surface is the plane through the axis normal to the rod;
// its highest point on the wall circle of radius R, found by sampling the
// circle, is the sloshing height.
TEST(Heights, PenTanIsThePlaneNormalToTheRodAtTheWall)
{
    const slosh_params p = container();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.9, 0.9);
    for (int k = 0; k < 50; ++k) {
        const double q[2] = {u(rng), u(rng)};
        double n[3];
        rod(q[0], q[1], n);
        double best = 0;
        for (int i = 0; i < 20000; ++i) {
            const double a = 2 * M_PI * i / 20000.0, x = 0.049 * std::cos(a), y = 0.049 * std::sin(a);
            best = std::max(best, -(n[0] * x + n[1] * y) / n[2]);  // plane n . r = 0
        }
        double eta;
        ASSERT_EQ(slosh_height_mode(&p, 0, SLOSH_HEIGHT_PEN_TAN, q, &eta), SLOSH_OK);
        EXPECT_NEAR(eta, best, 1e-6 * 0.049 + 1e-7);
        // The authors' variant R sqrt(tan^2 phi_y + tan^2 phi_x): since
        // tan^2 beta = tan^2 phi_x / cos^2 phi_y + tan^2 phi_y, it is never above R tan beta.
        double xy;
        ASSERT_EQ(slosh_height_mode(&p, 0, SLOSH_HEIGHT_PEN_TAN_XY, q, &xy), SLOSH_OK);
        EXPECT_LE(xy, eta * (1 + 1e-12));
        const double tx = std::tan(q[1]), ty = std::tan(q[0]);
        EXPECT_NEAR(eta, 0.049 * std::sqrt(tx * tx / (std::cos(q[0]) * std::cos(q[0])) + ty * ty), 1e-12);
    }
    const double on_axis[2] = {0.6, 0};
    double a, b;
    slosh_height_mode(&p, 0, SLOSH_HEIGHT_PEN_TAN, on_axis, &a);
    slosh_height_mode(&p, 0, SLOSH_HEIGHT_PEN_TAN_XY, on_axis, &b);
    EXPECT_NEAR(a, 0.049 * std::tan(0.6), 1e-12);
    EXPECT_NEAR(b, a, 1e-12);
}

// PEN-rad and PEN-vert (Table 1) from the mass position of eq. (33): radial
// displacement sqrt(x^2 + y^2) and rise z' = l (1 - cos phi_x cos phi_y).
TEST(Heights, PenRadialAndVerticalFromMassPosition)
{
    const slosh_params p = container();
    for (int n = 0; n < 3; ++n) {
        const double l = p.mode[n].length, xi = p.mode[n].xi, R = 0.049;
        for (double py : {-0.5, 0.1, 0.7})
            for (double px : {-0.3, 0.0, 0.4}) {
                const double q[2] = {py, px};
                double nrod[3];
                rod(py, px, nrod);
                const double x = l * nrod[0], y = l * nrod[1], zr = l * (1 + nrod[2]);
                double rad, vert;
                slosh_height_mode(&p, n, SLOSH_HEIGHT_PEN_RAD, q, &rad);
                slosh_height_mode(&p, n, SLOSH_HEIGHT_PEN_VERT, q, &vert);
                // eq. (21) with omega^2/g = 1/l, and eq. (38) with 2 z'/l.
                EXPECT_NEAR(rad, 2 * R / (l * (xi * xi - 1)) * std::hypot(x, y), 1e-12);
                EXPECT_NEAR(vert, 2 * R / (xi * xi - 1) * std::sqrt(2 * zr / l), 1e-12);
                EXPECT_GE(vert, rad * (1 - 1e-12));  // the sphere rises faster than its radius grows
            }
    }
}

// The PMSD map (eq. 21) and the thesis' NL map (2.18) are the same number
// (eqs. 12-13); the L map (2.19) differs by 4/xi^2.
TEST(Heights, SurfaceMapsAgreeWithTheirDefinitions)
{
    const slosh_params p = container();
    const double q[2] = {0.004, -0.003};
    for (int n = 0; n < 3; ++n) {
        double pmsd, nl, l;
        slosh_height_mode(&p, n, SLOSH_HEIGHT_PMSD, q, &pmsd);
        slosh_height_mode(&p, n, SLOSH_HEIGHT_NL, q, &nl);
        slosh_height_mode(&p, n, SLOSH_HEIGHT_L, q, &l);
        EXPECT_NEAR(pmsd, nl, 1e-12);
        EXPECT_NEAR(l, nl * 4 / (p.mode[n].xi * p.mode[n].xi), 1e-12);
        // eq. (21) written with the mass ratio.
        EXPECT_NEAR(pmsd, p.mode[n].xi * p.mode[n].xi * 0.078 * p.mode[n].mass / (0.049 * p.liquid_mass) * 0.005, 1e-12);
    }
    // Forced vortex (thesis 2.35): volume-conserving paraboloid z = hc + w^2 r^2 / 2g.
    const double w = 6.0, R = 0.049;
    const double hc = 0.078 - w * w * R * R / (4 * SLOSH_G0);
    EXPECT_NEAR(slosh_height_vortex(&p, w), hc + w * w * R * R / (2 * SLOSH_G0) - 0.078, 1e-15);
}

TEST(Heights, FormulaModelCompatibility)
{
    for (slosh_model_kind k : {SLOSH_MODEL_PMSD, SLOSH_MODEL_PMD, SLOSH_MODEL_LMSD}) {
        for (slosh_height_formula f : {SLOSH_HEIGHT_PMSD, SLOSH_HEIGHT_L, SLOSH_HEIGHT_NL, SLOSH_HEIGHT_LP})
            EXPECT_EQ(slosh_height_check(k, f), SLOSH_OK);
        for (slosh_height_formula f :
             {SLOSH_HEIGHT_PEN_TAN, SLOSH_HEIGHT_PEN_TAN_XY, SLOSH_HEIGHT_PEN_RAD, SLOSH_HEIGHT_PEN_VERT})
            EXPECT_EQ(slosh_height_check(k, f), SLOSH_E_UNSUPPORTED);
    }
    EXPECT_EQ(slosh_height_check(SLOSH_MODEL_PEN, SLOSH_HEIGHT_PMSD), SLOSH_E_UNSUPPORTED);
    EXPECT_EQ(slosh_height_check(SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_VERT), SLOSH_OK);
    EXPECT_EQ(slosh_height_check(SLOSH_MODEL_PEN, (slosh_height_formula)99), SLOSH_E_UNSUPPORTED);
    const slosh_params p = container();
    const double q90[2] = {0, M_PI / 2};
    double eta = -1;
    EXPECT_EQ(slosh_height_mode(&p, 0, SLOSH_HEIGHT_PEN_TAN, q90, &eta), SLOSH_E_SINGULAR);
    EXPECT_EQ(eta, -1);
    EXPECT_EQ(slosh_height_mode(&p, 3, SLOSH_HEIGHT_PMSD, q90, &eta), SLOSH_E_RANGE);
}

// No map returns a non-finite height as a success, whatever finite state it is
// given: the squares of a surface model's x, y overflow from 1.4e154 on, its
// scaled height from about 1e308, and a tangent map meets cos -> 0. A refused
// height leaves *eta alone.
TEST(Heights, EveryMapIsFiniteOrRefusedOverTheWholeNumberRange)
{
    const slosh_params p = container();
    const double mags[] = {0.0, 1e-300, 1e-3, 0.7, 1.5707963, 3.0, 1e3, 1e20, 1e154, 1e200, 1e306, 1.7e308};
    const slosh_height_formula all[] = {SLOSH_HEIGHT_PMSD,    SLOSH_HEIGHT_NL,      SLOSH_HEIGHT_L,
                                        SLOSH_HEIGHT_LP,      SLOSH_HEIGHT_PEN_TAN, SLOSH_HEIGHT_PEN_TAN_XY,
                                        SLOSH_HEIGHT_PEN_RAD, SLOSH_HEIGHT_PEN_VERT};
    int refused = 0, finite_large = 0;
    for (slosh_height_formula f : all)
        for (double a : mags)
            for (double b : mags)
                for (int sign = 0; sign < 4; ++sign) {
                    const double q[2] = {(sign & 1) ? -a : a, (sign & 2) ? -b : b};
                    for (int n = 0; n < p.n_modes; ++n) {
                        double eta = -42;
                        const slosh_status st = slosh_height_mode(&p, n, f, q, &eta);
                        if (st == SLOSH_OK) {
                            ASSERT_TRUE(std::isfinite(eta)) << "formula " << f << " q = " << q[0] << ", " << q[1];
                            if (eta > 1e150) ++finite_large;
                        } else {
                            ASSERT_EQ(st, SLOSH_E_SINGULAR) << "formula " << f;
                            ASSERT_EQ(eta, -42);
                            ++refused;
                        }
                    }
                }
    EXPECT_GT(refused, 0);       // 1e306 and up overflow the scaled surface maps
    EXPECT_GT(finite_large, 0);  // 1e154 .. 1e200 no longer overflow the root
}
