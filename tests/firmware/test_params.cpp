// Tests of slosh_params: Table 2 of the 4D sloshing paper and input checks.
#include <gtest/gtest.h>

#include <cmath>

#include "slosh/slosh_params.h"

namespace {

// |value - printed| must not exceed half a unit of the printed last digit.
void expect_printed(double value, double printed, int decimals, const char *what)
{
    const double half_unit = 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
    EXPECT_LE(std::fabs(value - printed), half_unit) << what << ": computed " << value << ", printed " << printed;
}

struct Table2Row {
    double h_mm, mF;
    double omega[3], l_mm[3], m[3], hn_mm[3], zeta[3];
};

// Table 2 of Di Leva et al. (R = 49 mm), as printed.
const Table2Row kTable2[] = {
    {30, 0.2259, {17.2772, 32.6174, 41.3319}, {32.9, 9.2, 5.7}, {0.1358, 0.0050, 0.0012}, {-6.6, 5.8, 9.3},
     {0.0064, 0.0051, 0.0050}},
    {49, 0.3689, {18.7189, 32.6644, 41.3331}, {28.0, 9.2, 5.7}, {0.1595, 0.0050, 0.0012}, {-0.8, 15.3, 18.8},
     {0.0055, 0.0050, 0.0050}},
    {78, 0.5873, {19.1414, 32.6651, 41.3331}, {26.8, 9.2, 5.7}, {0.1667, 0.0050, 0.0012}, {12.5, 29.8, 33.3},
     {0.0052, 0.0050, 0.0050}},
};

}  // namespace

TEST(Params, ReproducesTable2ToEveryPrintedDigit)
{
    for (const auto &row : kTable2) {
        slosh_container c;
        slosh_container_water(&c, 0.049, row.h_mm * 1e-3);
        slosh_params p;
        ASSERT_GE(slosh_params_compute(&c, 3, &p), 0);
        SCOPED_TRACE("h = " + std::to_string(row.h_mm) + " mm");
        expect_printed(p.liquid_mass, row.mF, 4, "m_F");
        for (int n = 0; n < 3; ++n) {
            SCOPED_TRACE("mode " + std::to_string(n + 1));
            expect_printed(p.mode[n].omega, row.omega[n], 4, "omega");
            expect_printed(p.mode[n].length * 1e3, row.l_mm[n], 1, "l");
            expect_printed(p.mode[n].mass, row.m[n], 4, "m");
            expect_printed(p.mode[n].height * 1e3, row.hn_mm[n], 1, "h_n");
            expect_printed(p.mode[n].zeta, row.zeta[n], 4, "zeta");
        }
    }
}

TEST(Params, BesselRootsAreZerosOfJ1Prime)
{
    slosh_container c;
    slosh_container_water(&c, 0.05, 0.06);
    slosh_params p;
    ASSERT_EQ(slosh_params_compute(&c, SLOSH_MAX_MODES, &p), SLOSH_OK);
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) {
        const double x = p.mode[n].xi;
        // J1'(x) = (J0(x) - J2(x)) / 2, evaluated independently by the C++17 library.
        const double d = 0.5 * (std::cyl_bessel_j(0.0, x) - std::cyl_bessel_j(2.0, x));
        EXPECT_NEAR(d, 0.0, 1e-9) << "root " << n + 1;
        if (n > 0) {
            EXPECT_GT(x, p.mode[n - 1].xi + 3.0);
        }
    }
}

TEST(Params, PendulumLengthMatchesEq29)
{
    slosh_container c;
    slosh_container_water(&c, 0.05, 0.06);
    slosh_params p;
    ASSERT_EQ(slosh_params_compute(&c, 5, &p), SLOSH_OK);
    for (int n = 0; n < 5; ++n) {
        const double xi = p.mode[n].xi;
        EXPECT_NEAR(p.mode[n].length, 0.05 / (xi * std::tanh(xi * 0.06 / 0.05)), 1e-12);
    }
}

TEST(Params, RejectsBadInputAndLeavesOutputUntouched)
{
    slosh_params p;
    p.n_modes = 42;
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.078);
    EXPECT_EQ(slosh_params_compute(nullptr, 3, &p), SLOSH_E_NULL);
    EXPECT_EQ(slosh_params_compute(&c, 3, nullptr), SLOSH_E_NULL);
    EXPECT_EQ(slosh_params_compute(&c, 0, &p), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_params_compute(&c, 6, &p), SLOSH_E_RANGE);
    slosh_container bad = c;
    bad.radius = -0.01;
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_RANGE);
    bad = c;
    bad.fill_height = 0;
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_RANGE);
    bad = c;
    bad.radius = NAN;
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_NONFINITE);
    bad = c;
    bad.gravity = INFINITY;
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_NONFINITE);
    bad = c;
    bad.kinematic_viscosity = 0;
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_RANGE);
    bad = c;
    bad.fill_height = 0.29 * bad.radius;  // h/R below 0.3
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_RANGE);
    bad.fill_height = 3.01 * bad.radius;  // above 3
    EXPECT_EQ(slosh_params_compute(&bad, 3, &p), SLOSH_E_RANGE);
    EXPECT_EQ(p.n_modes, 42);  // untouched by every failed call
}

TEST(Params, WarnsOutsideValidatedRange)
{
    slosh_container c;
    slosh_params p;
    slosh_container_water(&c, 0.05, 0.025);  // h/R = 0.5
    EXPECT_EQ(slosh_params_compute(&c, 3, &p), SLOSH_WARN_UNVALIDATED_RANGE);
    slosh_container_water(&c, 0.05, 0.1);  // h/R = 2
    EXPECT_EQ(slosh_params_compute(&c, 3, &p), SLOSH_WARN_UNVALIDATED_RANGE);
    slosh_container_water(&c, 0.05, 0.05);
    EXPECT_EQ(slosh_params_compute(&c, 3, &p), SLOSH_OK);
    EXPECT_STRNE(slosh_status_str(SLOSH_E_RANGE), "");
}

// Physical ranges: values beyond them are refused (a gravity of 1e-300 m/s^2,
// a 1e-300 m or 1e300 m container), the ends themselves are accepted, and
// every accepted container gives finite parameters.
TEST(Params, PhysicalRangesAreEnforced)
{
    slosh_container c;
    slosh_params p;
    p.n_modes = 42;
    const auto with = [](double R, double h, double rho, double nu, double g) {
        slosh_container k;
        k.radius = R;
        k.fill_height = h;
        k.density = rho;
        k.kinematic_viscosity = nu;
        k.gravity = g;
        return k;
    };
    const double rho = SLOSH_WATER_DENSITY, nu = SLOSH_WATER_KINEMATIC_VISCOSITY, g = SLOSH_G0;
    const slosh_container refused[] = {
        with(1e-300, 1e-300, rho, nu, g), with(1e300, 1e300, rho, nu, g), with(0.049, 0.078, rho, nu, 1e-300),
        with(0.049, 0.078, rho, nu, 0.99), with(0.049, 0.078, rho, nu, 100.1), with(0.049, 0.078, 99.0, nu, g),
        with(0.049, 0.078, 3.01e4, nu, g), with(0.049, 0.078, rho, 0.99e-8, g), with(0.049, 0.078, rho, 1.01e-2, g),
        with(0.99e-3, 0.99e-3, rho, nu, g), with(10.01, 10.0, rho, nu, g)};
    for (const slosh_container &k : refused) EXPECT_EQ(slosh_params_compute(&k, 3, &p), SLOSH_E_RANGE);
    EXPECT_EQ(p.n_modes, 42);
    const slosh_container ends[] = {with(SLOSH_RADIUS_MIN, SLOSH_RADIUS_MIN, SLOSH_DENSITY_MIN,
                                         SLOSH_KINEMATIC_VISCOSITY_MIN, SLOSH_GRAVITY_MIN),
                                    with(SLOSH_RADIUS_MAX, 3 * SLOSH_RADIUS_MAX, SLOSH_DENSITY_MAX,
                                         SLOSH_KINEMATIC_VISCOSITY_MAX, SLOSH_GRAVITY_MAX),
                                    with(SLOSH_RADIUS_MIN, 0.3 * SLOSH_RADIUS_MIN, SLOSH_DENSITY_MAX,
                                         SLOSH_KINEMATIC_VISCOSITY_MAX, SLOSH_GRAVITY_MIN)};
    for (const slosh_container &k : ends) {
        c = k;
        ASSERT_GE(slosh_params_compute(&c, 5, &p), SLOSH_OK);
        EXPECT_TRUE(std::isfinite(p.liquid_mass) && p.liquid_mass > 0);
        for (int n = 0; n < 5; ++n) {
            const slosh_mode_params &m = p.mode[n];
            for (double v : {m.omega, m.length, m.mass, m.height, m.zeta}) EXPECT_TRUE(std::isfinite(v));
            EXPECT_GT(m.omega, 0);
            EXPECT_GT(m.mass, 0);
        }
    }
}
