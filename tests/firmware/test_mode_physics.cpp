// Physical references for the estimator: the linear steady state of
// footnote 2 (damped form), energy conservation of the undamped free motion,
// and second-order agreement of PMSD and PEN at small amplitudes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slosh/slosh_estimator.h"

namespace {

slosh_params container(int modes)
{
    slosh_container c;
    slosh_container_water(&c, 0.049, 0.078);
    slosh_params p;
    slosh_params_compute(&c, modes, &p);
    return p;
}

slosh_excitation lateral(double ax)
{
    const double acc[3] = {ax, 0, 0};
    slosh_excitation e;
    slosh_excitation_scara(&e, acc, 0, 0, 0, SLOSH_G0);
    return e;
}

// Horizontal x of the mode mass in the container frame.
double mass_x(const slosh_estimator &est, int n)
{
    double p[3];
    slosh_mode_position(&est.mode[n], est.state[n].s, p);
    return p[0];
}

}  // namespace

// x_c = X0 cos(Omega t): the steady state x_n = X0 Omega^2 / sqrt((w^2-Omega^2)^2 + (2 zeta w Omega)^2)
// cos(Omega t - phi) (footnote 2 with damping). Started exactly on it, the
// estimator must stay on it; its height must follow eq. (7) / (21).
TEST(Physics, LinearSteadyStateOfHarmonicLateralExcitation)
{
    for (slosh_model_kind kind : {SLOSH_MODEL_PMD, SLOSH_MODEL_LMSD, SLOSH_MODEL_PEN}) {
        for (double ratio : {0.5, 0.9, 1.3}) {
            slosh_params p = container(1);
            const slosh_mode_params &mp = p.mode[0];
            const double w = mp.omega, z = mp.zeta, Om = ratio * w, X0 = 2e-5;
            const double A = X0 * Om * Om / std::hypot(w * w - Om * Om, 2 * z * w * Om);
            const double phi = std::atan2(2 * z * w * Om, w * w - Om * Om);
            const slosh_estimator_config cfg{kind, kind == SLOSH_MODEL_PEN ? SLOSH_HEIGHT_PEN_RAD : SLOSH_HEIGHT_PMSD,
                                             0, 1};
            const double dt = 1e-3;
            slosh_excitation e0 = lateral(-X0 * Om * Om);
            slosh_estimator est;
            ASSERT_EQ(slosh_estimator_init(&est, &p, &cfg, dt, &e0), SLOSH_OK);
            const double x0 = A * std::cos(phi), v0 = A * Om * std::sin(phi);
            if (kind == SLOSH_MODEL_PEN) {  // x = -l sin(phi_y)
                est.state[0].s[0] = -std::asin(x0 / mp.length);
                est.state[0].s[2] = -v0 / (mp.length * std::cos(est.state[0].s[0]));
            } else {
                est.state[0].s[0] = x0;
                est.state[0].s[2] = v0;
            }
            double worst = 0, worst_eta = 0;
            const double eta_gain = 2 * p.container.radius * w * w / (p.container.gravity * (mp.xi * mp.xi - 1));
            for (int k = 1; k <= 5000; ++k) {
                const double t = k * dt;
                const slosh_excitation e = lateral(-X0 * Om * Om * std::cos(Om * t));
                ASSERT_EQ(slosh_estimator_step(&est, &e), SLOSH_OK);
                const double ref = A * std::cos(Om * t - phi);
                worst = std::max(worst, std::fabs(mass_x(est, 0) - ref));
                double eta;
                ASSERT_EQ(slosh_estimator_height(&est, &eta, nullptr), SLOSH_OK);
                worst_eta = std::max(worst_eta, std::fabs(eta - eta_gain * std::fabs(ref)));
            }
            SCOPED_TRACE(std::string("model ") + std::to_string(kind) + ", Omega/omega = " + std::to_string(ratio));
            EXPECT_LT(worst, 2e-4 * A);
            EXPECT_LT(worst_eta, 2e-4 * eta_gain * A);
        }
    }
}

TEST(Physics, UndampedFreeMotionConservesEnergy)
{
    struct Case {
        slosh_model_kind kind;
        slosh_height_formula f;
        double alpha;
        int w;
        double q0, q1;  // initial displacement (metres or radians)
    };
    const Case cases[] = {{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1, 0.010, -0.006},
                          {SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 0.5, 3, 0.010, -0.006},
                          {SLOSH_MODEL_LMSD, SLOSH_HEIGHT_PMSD, 1, 1, 0.010, -0.006},
                          {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0, 1, 0.4, -0.25}};
    for (const Case &c : cases) {
        slosh_params p = container(3);
        for (int n = 0; n < 3; ++n) p.mode[n].zeta = 0;
        const slosh_estimator_config cfg{c.kind, c.f, c.alpha, c.w};
        slosh_excitation rest;
        slosh_excitation_rest(&rest, SLOSH_G0);
        slosh_estimator est;
        ASSERT_EQ(slosh_estimator_init(&est, &p, &cfg, 1e-3, &rest), SLOSH_OK);
        double e0[3], e_rest[3];
        const double zero[2] = {0, 0};
        for (int n = 0; n < 3; ++n) {
            const double scale = (c.kind == SLOSH_MODEL_PEN) ? 1.0 : p.mode[n].length / p.mode[0].length;
            est.state[n].s[0] = c.q0 * scale;
            est.state[n].s[1] = c.q1 * scale;
            est.state[n].s[3] = 0.3 * scale;
            e0[n] = slosh_mode_energy(&est.mode[n], est.state[n].s, est.state[n].s + 2, SLOSH_G0);
            e_rest[n] = slosh_mode_energy(&est.mode[n], zero, zero, SLOSH_G0);
        }
        double drift = 0;
        for (int k = 0; k < 10000; ++k) {
            ASSERT_EQ(slosh_estimator_step(&est, &rest), SLOSH_OK);
            for (int n = 0; n < 3; ++n) {
                const double e = slosh_mode_energy(&est.mode[n], est.state[n].s, est.state[n].s + 2, SLOSH_G0);
                drift = std::max(drift, std::fabs(e - e0[n]) / (e0[n] - e_rest[n]));
            }
        }
        SCOPED_TRACE("model " + std::to_string(c.kind));
        EXPECT_LT(drift, 1e-5) << "relative energy drift over 10 s at 1 kHz";
    }
}

// The paraboloid and the sphere agree to second order at the rest point
// (eqs. 39-43): the difference of the mass paths must shrink like amplitude^2.
TEST(Physics, PmsdAndPendulumAgreeToSecondOrder)
{
    auto run = [](slosh_model_kind kind, double X0) {
        slosh_params p = container(1);
        const double w = p.mode[0].omega, Om = 0.8 * w;
        const slosh_estimator_config cfg{kind, kind == SLOSH_MODEL_PEN ? SLOSH_HEIGHT_PEN_RAD : SLOSH_HEIGHT_PMSD, 0, 1};
        slosh_excitation e0 = lateral(0);
        slosh_estimator est;
        slosh_estimator_init(&est, &p, &cfg, 1e-3, &e0);
        std::vector<double> x;
        for (int k = 1; k <= 4000; ++k) {
            const double t = k * 1e-3;
            const slosh_excitation e = lateral(X0 * Om * Om * std::sin(Om * t));
            slosh_estimator_step(&est, &e);
            x.push_back(mass_x(est, 0));
        }
        return x;
    };
    auto rel_diff = [&](double X0) {
        const std::vector<double> a = run(SLOSH_MODEL_PMD, X0), b = run(SLOSH_MODEL_PEN, X0);
        double d = 0, m = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            d = std::max(d, std::fabs(a[i] - b[i]));
            m = std::max(m, std::fabs(a[i]));
        }
        return d / m;
    };
    const double d1 = rel_diff(1e-3), d2 = rel_diff(5e-4), d3 = rel_diff(2.5e-4);
    EXPECT_LT(d1, 0.05);
    EXPECT_GT(d1 / d2, 3.5);
    EXPECT_LT(d1 / d2, 4.5);
    EXPECT_GT(d2 / d3, 3.5);
    EXPECT_LT(d2 / d3, 4.5);
    std::printf("PMD vs PEN relative path difference: %.3e, %.3e, %.3e (ratios %.2f, %.2f)\n", d1, d2, d3, d1 / d2,
                d2 / d3);
}
