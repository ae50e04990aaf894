// test_free_surface.cpp - the liquid's free surface from the plant's state:
// Bessel mode shapes, volume and centre of mass against the paper's
// integrals (A.1, A.2), the wall height against the plant's eta, and the
// side the liquid rises on under a known acceleration.
#include <gtest/gtest.h>

#include <cmath>

#include "render_test_util.hpp"

using namespace slosh::sim;
using namespace slosh::sim::test;

namespace {

// Midpoint-rule integral over the disc of f(r, theta) r dr dtheta.
template <class F>
double disc_integral(double R, F f, int nr = 400, int nt = 400)
{
    double s = 0;
    for (int i = 0; i < nr; ++i) {
        const double r = R * (i + 0.5) / nr;
        for (int j = 0; j < nt; ++j) {
            const double t = 2 * M_PI * (j + 0.5) / nt;
            s += f(r, t) * r;
        }
    }
    return s * (R / nr) * (2 * M_PI / nt);
}

}  // namespace

TEST(FreeSurface, ModeProfilesAreOneAndFlatAtTheWall)
{
    const slosh_params p = paper_params();
    for (int n = 0; n < 5; ++n) {
        const double xi = p.mode[n].xi;
        EXPECT_NEAR(mode_profile(xi, 1.0), 1.0, 1e-14);
        EXPECT_NEAR(mode_profile_slope(xi, 1.0), 0.0, 1e-7) << "xi_n must be a root of J1'";
        for (double u : {0.0, 0.2, 0.55, 0.9}) {
            const double h = 1e-6, fd = (mode_profile(xi, u + h) - mode_profile(xi, std::max(0.0, u - h))) / (u > 0 ? 2 * h : h);
            EXPECT_NEAR(mode_profile_slope(xi, u), fd, 1e-6 * (1 + std::fabs(fd)));
        }
        // Paper (A.1a): int_0^R r^2 J1(xi r/R)/J1(xi) dr = R^3/xi^2 (with R = 1).
        double s = 0;
        const int N = 20000;
        for (int i = 0; i < N; ++i) {
            const double r = (i + 0.5) / N;
            s += r * r * mode_profile(xi, r) / N;
        }
        EXPECT_NEAR(s, 1.0 / (xi * xi), 1e-8);
    }
}

TEST(FreeSurface, VolumeIsKeptAndTheCentreOfMassIsThePapers)
{
    const slosh_params p = paper_params();
    LiquidSurface s = single_mode(0.0, 0.0);
    s.modes = 3;
    const double A[3] = {0.012, 0.004, 0.002}, th[3] = {0.3, -1.2, 2.0};
    for (int n = 0; n < 3; ++n) s.mode[static_cast<size_t>(n)] = {p.mode[n].xi, A[n], th[n]};
    s.spin = 4.0;
    const double R = s.radius, h = s.fill_height;
    const double vol = disc_integral(R, [&](double r, double t) { return surface_elevation(s, r, t); });
    EXPECT_NEAR(vol, 0.0, 1e-6 * M_PI * R * R * 0.01);
    // (A.2), (A.3): x_G = R/h sum A_n/xi_n^2 cos theta_n (the vortex is axisymmetric).
    const double xg = disc_integral(R, [&](double r, double t) { return surface_elevation(s, r, t) * r * std::cos(t); }) / (M_PI * R * R * h);
    const double yg = disc_integral(R, [&](double r, double t) { return surface_elevation(s, r, t) * r * std::sin(t); }) / (M_PI * R * R * h);
    double xw = 0, yw = 0;
    for (int n = 0; n < 3; ++n) {
        xw += R / h * A[n] / (p.mode[n].xi * p.mode[n].xi) * std::cos(th[n]);
        yw += R / h * A[n] / (p.mode[n].xi * p.mode[n].xi) * std::sin(th[n]);
    }
    EXPECT_NEAR(xg, xw, 1e-4 * std::fabs(xw));
    EXPECT_NEAR(yg, yw, 1e-4 * std::fabs(yw) + 1e-9);
    // Wall elevation: the surface at r = R, and its closed-form maximum.
    double best = -1;
    for (int k = 0; k < 36000; ++k) best = std::max(best, wall_elevation(s, 2 * M_PI * k / 36000));
    EXPECT_NEAR(max_wall_elevation(s), best, 1e-9);
    EXPECT_NEAR(wall_elevation(s, 0.7), surface_elevation(s, R, 0.7), 1e-15);
    EXPECT_NEAR(wall_elevation(s, 0.0) - (A[0] * std::cos(th[0]) + A[1] * std::cos(th[1]) + A[2] * std::cos(th[2])),
                R * R * 16.0 / (4 * s.gravity), 1e-15);
}

// The liquid piles up at the back of an accelerating container: accelerate
// the tray along +x, and the wall at theta = pi rises, in every model.
TEST(FreeSurface, LiquidRisesAtTheBackUnderAcceleration)
{
    for (slosh_model_kind model : {SLOSH_MODEL_PMSD, SLOSH_MODEL_PMD, SLOSH_MODEL_PEN}) {
        PlantConfig pc;
        pc.model = model;
        pc.modes = model == SLOSH_MODEL_PEN ? 1 : 5;
        LiquidPlant plant(pc);
        auto push = [](double t) {
            TrayKinematics k;
            k.t = t;
            k.a.x() = 2.0;
            k.v.x() = 2.0 * t;
            k.p.x() = t * t;
            return k;
        };
        ASSERT_EQ(plant.reset(push(0)), PlantStatus::Ok);
        for (int k = 1; k <= 40; ++k) ASSERT_EQ(plant.advance(push(k * 1e-3)), PlantStatus::Ok);
        const LiquidSurface s = plant_surface(plant, 0);
        EXPECT_GT(wall_elevation(s, M_PI), 1e-4) << "model " << model;
        EXPECT_LT(wall_elevation(s, 0.0), -1e-4) << "model " << model;
    }
}

// One mode (or the pendulum's formula, which counts mode 1 only): the largest
// wall height is the plant's eta; several modes: the plant's eta (the sum of
// the amplitudes) bounds it, and on a straight line (every mode along x) the
// wall height at theta = 0 is the signed sum.
TEST(FreeSurface, WallHeightAgreesWithThePlantsEta)
{
    struct Case {
        slosh_model_kind model;
        int modes;
    } cases[] = {{SLOSH_MODEL_PMSD, 1}, {SLOSH_MODEL_PEN, 1}, {SLOSH_MODEL_PEN, 3}, {SLOSH_MODEL_PMSD, 5}};
    for (const Case &c : cases) {
        for (int planar = 0; planar < 2; ++planar) {
            PlantConfig pc;
            pc.model = c.model;
            pc.modes = c.modes;
            LiquidPlant plant(pc);
            double worst = 0, slack_min = 1e9;
            run_plant(plant, planar ? planar_motion : line_motion, 1.5, 60, [&](double, const LiquidPlant &pl) {
                const LiquidSurface s = plant_surface(pl, 0);
                const ContainerLiquid &cl = pl.container(0);
                const double vortex = s.radius * s.radius * s.spin * s.spin / (4 * s.gravity);
                const double wall = max_wall_elevation(s) - vortex;
                const bool single = c.modes == 1 || pl.formula() == SLOSH_HEIGHT_PEN_TAN;
                if (single) worst = std::max(worst, std::fabs(wall - cl.eta));
                slack_min = std::min(slack_min, cl.eta - wall);
                if (!planar && c.model != SLOSH_MODEL_PEN) {
                    double signed_sum = 0;
                    for (int n = 0; n < cl.modes; ++n) {
                        const ModeState &m = cl.state[static_cast<size_t>(n)];
                        EXPECT_LT(std::fabs(m.q1), 1e-12);
                        signed_sum += (m.q0 >= 0 ? 1 : -1) * cl.eta_mode[static_cast<size_t>(n)];
                    }
                    EXPECT_NEAR(wall_elevation(s, 0.0) - vortex, signed_sum, 1e-12);
                }
            });
            EXPECT_LT(worst, 1e-12) << "model " << c.model << " modes " << c.modes;
            EXPECT_GT(slack_min, -1e-12) << "eta must bound the wall height";
        }
    }
}
