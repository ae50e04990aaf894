// The reference liquid plant (sim/plant) against independent references:
//  - the double firmware estimator (fixed-step RK4 at 1 kHz) on the paper's
//    analytic paths, with the arm tracking perfectly;
//  - the analytic response of a damped linear oscillator (step and sinusoid);
//  - the analytic steady state of containers on a tray spinning at a constant
//    rate (centripetal excitation omega^2 r, the cubic PMSD equilibrium);
//  - finite differences of the rigid-body placement of offset containers;
//  - a tighter run of the plant itself (error control working);
// and its refusals (bad config, NaN, backwards time, singular state).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "liquid_plant.hpp"
#include "paper_paths.hpp"

using namespace slosh;
using namespace slosh::sim;

namespace {

// The tray frame is the container frame of the paper paths (offset 0).
TrayKinematics tray_from(RotationKind kind, const MotionSample &s)
{
    TrayKinematics k;
    k.t = s.t;
    k.p = {s.pos[0], s.pos[1], s.pos[2]};
    k.v = {s.vel[0], s.vel[1], s.vel[2]};
    k.a = {s.acc[0], s.acc[1], s.acc[2]};
    const Eigen::Vector3d axis = kind == RotationKind::Scara ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    k.R = Eigen::AngleAxisd(s.angle, axis).toRotationMatrix();
    k.w = s.rate * axis;  // the axis is fixed in both frames
    k.dw = s.accel * axis;
    return k;
}

MotionSample path_sample(const PaperPathMotion &m, double t)
{
    const double T = m.duration();
    MotionSample s = t <= T ? m.at(t) : rest_of(m.at(T));
    s.t = t;
    return s;
}

struct Compare {
    double peak_est = 0, peak_plant = 0, trace_err = 0;
    unsigned long steps = 0, rejected = 0, intervals = 0;
};

// Estimator at 1 kHz on the 1 kHz samples; plant on samples every 1/(1000 sub)
// s, compared at the 1 kHz instants, over the motion and half its duration at rest.
Compare against_estimator(PaperPath path, slosh_model_kind model, slosh_height_formula formula, int sub)
{
    const PaperPathMotion motion(path, paper_path_duration(path));
    const double T = motion.duration();
    PlantConfig cfg;
    cfg.model = model;
    cfg.formula = formula;
    LiquidPlant plant(cfg);
    slosh_estimator_config ec{model, formula, cfg.spring_alpha, cfg.spring_order};
    slosh_estimator est;
    slosh_excitation e;
    motion_excitation(motion.kind(), path_sample(motion, 0), SLOSH_G0, &e);
    EXPECT_EQ(slosh_estimator_init(&est, &plant.params(), &ec, 1e-3, &e), SLOSH_OK);
    EXPECT_EQ(plant.reset(tray_from(motion.kind(), path_sample(motion, 0))), PlantStatus::Ok);
    Compare r;
    const long n = static_cast<long>(std::llround(1.5 * T * 1000));
    for (long i = 1; i <= n; ++i) {
        motion_excitation(motion.kind(), path_sample(motion, 1e-3 * i), SLOSH_G0, &e);
        EXPECT_EQ(slosh_estimator_step(&est, &e), SLOSH_OK);
        for (int j = 1; j <= sub; ++j) {
            const double t = 1e-3 * (static_cast<double>(i - 1) + static_cast<double>(j) / sub);
            EXPECT_EQ(plant.advance(tray_from(motion.kind(), path_sample(motion, j == sub ? 1e-3 * i : t))),
                      PlantStatus::Ok);
        }
        double eta;
        slosh_estimator_height(&est, &eta, nullptr);
        const ContainerLiquid &c = plant.container(0);
        r.peak_est = std::max(r.peak_est, eta);
        r.peak_plant = std::max(r.peak_plant, c.eta);
        r.trace_err = std::max(r.trace_err, std::fabs(c.eta - eta));
    }
    r.steps = plant.container(0).steps;
    r.rejected = plant.container(0).rejected;
    r.intervals = plant.intervals();
    return r;
}

// Damped linear oscillator x'' + 2 zeta w x' + w^2 x = u(t) from rest.
double step_response(double u, double w, double zeta, double t)
{
    const double wd = w * std::sqrt(1 - zeta * zeta);
    return u / (w * w) * (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t)));
}

double sine_response(double B, double W, double w, double zeta, double t)
{
    // u = B sin(W t): particular C sin + D cos, homogeneous cancels x(0) = x'(0) = 0.
    const double k = w * w - W * W, c = 2 * zeta * w * W, den = k * k + c * c;
    const double C = B * k / den, D = -B * c / den;
    const double wd = w * std::sqrt(1 - zeta * zeta);
    const double E = -D, F = (zeta * w * E - C * W) / wd;
    return C * std::sin(W * t) + D * std::cos(W * t) + std::exp(-zeta * w * t) * (E * std::cos(wd * t) + F * std::sin(wd * t));
}

void expect_same(const LiquidPlant &a, const LiquidPlant &b)
{
    ASSERT_EQ(a.containers(), b.containers());
    EXPECT_EQ(a.time(), b.time());
    EXPECT_EQ(a.intervals(), b.intervals());
    for (size_t i = 0; i < a.containers(); ++i) {
        const ContainerLiquid &x = a.container(i), &y = b.container(i);
        EXPECT_EQ(x.eta, y.eta);
        EXPECT_EQ(x.peak, y.peak);
        EXPECT_EQ(x.steps, y.steps);
        EXPECT_EQ(x.rejected, y.rejected);
        EXPECT_EQ(x.p, y.p);
        EXPECT_EQ(x.a, y.a);
        for (int n = 0; n < x.modes; ++n) {
            EXPECT_EQ(x.state[n].q0, y.state[n].q0);
            EXPECT_EQ(x.state[n].q1, y.state[n].q1);
            EXPECT_EQ(x.state[n].dq0, y.state[n].dq0);
            EXPECT_EQ(x.state[n].dq1, y.state[n].dq1);
        }
    }
}

}  // namespace

// (1) Perfect tracking. The estimator is within 2.5e-3 % (peak) and 6 um
// (trace) of an exact-excitation adaptive integrator on these paths
// (test_integration_accuracy, N = 3; guarded there at 1e-4 relative and 25 um).
// Fed 10 kHz samples, the plant is close to the exact motion, so its
// difference to the estimator is the estimator's whole error: it must stay
// within those guards, here for N = 5 modes. Fed the same 1 kHz samples, the
// plant solves the estimator's own equation (linear excitation between
// samples) and the two differ by RK4's O(dt^4) truncation error alone: guarded
// at peak 1e-7 relative and trace 0.5 um (about 6 x the measured worst).
TEST(LiquidPlant, PerfectTrackingMatchesEstimatorOnPaperPaths)
{
    struct Cfg {
        const char *name;
        slosh_model_kind m;
        slosh_height_formula f;
    };
    const Cfg cfgs[] = {{"PMSD", SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD},
                        {"PMD", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD},
                        {"PEN-tan", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN},
                        {"PEN-vert", SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_VERT}};
    double worst[2] = {0, 0}, worst_trace[2] = {0, 0};
    for (const Cfg &c : cfgs)
        for (PaperPath path : all_paper_paths())
            for (int k = 0; k < 2; ++k) {
                const int sub = k == 0 ? 1 : 10;
                const Compare r = against_estimator(path, c.m, c.f, sub);
                const double peak_err = std::fabs(r.peak_plant - r.peak_est) / r.peak_est;
                std::printf("%-8s %s samples %2d kHz: peak %.4f mm (estimator %.4f mm), peak diff %.2e %%, "
                            "trace diff %.2e mm, %.2f steps/interval\n",
                            c.name, paper_path_name(path), sub, r.peak_plant * 1e3, r.peak_est * 1e3,
                            peak_err * 100, r.trace_err * 1e3,
                            static_cast<double>(r.steps) / static_cast<double>(r.intervals));
                const double peak_tol = sub == 1 ? 1e-7 : 1e-4, trace_tol = sub == 1 ? 0.5e-6 : 25e-6;
                EXPECT_LE(peak_err, peak_tol) << c.name << " " << paper_path_name(path) << " sub " << sub;
                EXPECT_LE(r.trace_err, trace_tol) << c.name << " " << paper_path_name(path) << " sub " << sub;
                worst[k] = std::max(worst[k], peak_err);
                worst_trace[k] = std::max(worst_trace[k], r.trace_err);
            }
    std::printf("worst vs estimator, same samples: peak %.2e %%, trace %.2e mm; 10 kHz samples: peak %.2e %%, "
                "trace %.2e mm\n",
                worst[0] * 100, worst_trace[0] * 1e3, worst[1] * 100, worst_trace[1] * 1e3);
    // Same samples: only RK4's O(dt^4) error remains, well below the whole error.
    EXPECT_LT(worst_trace[0], 0.1 * worst_trace[1]);
}

// (2) Small lateral acceleration: every PMSD mode is a damped linear
// oscillator x'' + 2 zeta w x' + w^2 x = -a_x (nonlinear terms are of relative
// size (x/l)^2 and alpha x^2/R^2, below 1e-8 here).
TEST(LiquidPlant, StepAccelerationMatchesDampedOscillator)
{
    PlantConfig cfg;
    LiquidPlant plant(cfg);
    const double A = 1e-3;  // m/s^2, from t = 0 on
    TrayKinematics k;
    k.a = {A, 0, 0};
    ASSERT_EQ(plant.reset(k), PlantStatus::Ok);
    const slosh_params &p = plant.params();
    double worst = 0;
    for (int i = 1; i <= 3000; ++i) {
        k.t = 1e-3 * i;
        ASSERT_EQ(plant.advance(k), PlantStatus::Ok);
        if (i % 10) continue;
        for (int n = 0; n < 5; ++n) {
            const double w = p.mode[n].omega, z = p.mode[n].zeta, amp = A / (w * w);
            const double x = step_response(-A, w, z, k.t);
            const ModeState &s = plant.container(0).state[n];
            worst = std::max(worst, std::fabs(s.q0 - x) / amp);
            EXPECT_NEAR(s.q0, x, 1e-6 * amp) << "mode " << n + 1 << " t " << k.t;
            EXPECT_NEAR(s.q1, 0.0, 1e-12 * amp);
        }
    }
    std::printf("step response: worst error %.2e of the static deflection\n", worst);
}

// Sinusoidal lateral acceleration B sin(W t), W below mode 1, fed at 1 kHz:
// linear interpolation between samples scales the forcing by 1 - (W dt)^2/12
// on average (7e-6 here) and errs by at most (W dt)^2/8 (1.1e-5) of B, so the
// response is checked to 5e-5 of its amplitude.
TEST(LiquidPlant, SinusoidalAccelerationMatchesDampedOscillator)
{
    PlantConfig cfg;
    LiquidPlant plant(cfg);
    const double B = 1e-3, W = 2 * M_PI * 1.5;
    TrayKinematics k;
    ASSERT_EQ(plant.reset(k), PlantStatus::Ok);
    const slosh_params &p = plant.params();
    double amp[5], worst = 0;
    for (int n = 0; n < 5; ++n) {
        const double w = p.mode[n].omega;
        amp[n] = B / std::fabs(w * w - W * W);
    }
    for (int i = 1; i <= 4000; ++i) {
        k.t = 1e-3 * i;
        k.a = {0, B * std::sin(W * k.t), 0};
        k.v = {0, -B / W * std::cos(W * k.t), 0};
        ASSERT_EQ(plant.advance(k), PlantStatus::Ok);
        for (int n = 0; n < 5; ++n) {
            const double y = sine_response(-B, W, p.mode[n].omega, p.mode[n].zeta, k.t);
            const double err = std::fabs(plant.container(0).state[n].q1 - y) / amp[n];
            worst = std::max(worst, err);
            EXPECT_LE(err, 5e-5) << "mode " << n + 1 << " t " << k.t;
        }
    }
    std::printf("sinusoid response: worst error %.2e of the amplitude\n", worst);
}

// (3) A tray spinning about its vertical at a constant rate W: the container
// at offset r feels the centripetal acceleration -W^2 R r, and each PMSD mode
// settles (in the container frame) where W^2 (r + x) = w_n^2 x + c_n x^3,
// c_n = alpha w_n^2 / R^2 (spring order 2), x along r. A viscous liquid
// (nu = 1e-3 m^2/s, zeta_1 ~ 0.2) makes the transient die out within 6 s.
TEST(LiquidPlant, SpinningTrayGivesCentripetalSteadyState)
{
    PlantConfig cfg;
    cfg.container.kinematic_viscosity = 1e-3;
    cfg.container_offsets = {{0, 0, 0}, {0.2, 0, 0}, {0, -0.15, 0}, {0.1, 0.1, 0.05}};
    LiquidPlant plant(cfg);
    const slosh_params &p = plant.params();
    const double W = 2.0, R = cfg.container.radius;
    auto tray = [&](double t) {
        TrayKinematics k;
        k.t = t;
        k.p = {0.5, -0.2, 0.8};
        k.R = Eigen::AngleAxisd(W * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        k.w = {0, 0, W};
        return k;
    };
    ASSERT_EQ(plant.reset(tray(0)), PlantStatus::Ok);
    for (int i = 1; i <= 6000; ++i) ASSERT_EQ(plant.advance(tray(1e-3 * i)), PlantStatus::Ok);
    const TrayKinematics k = tray(6.0);
    for (size_t c = 0; c < plant.containers(); ++c) {
        const ContainerLiquid &liq = plant.container(c);
        const Eigen::Vector3d r = cfg.container_offsets[c];
        // Placement: centripetal acceleration and the body-frame specific force.
        const Eigen::Vector3d a_expect = -W * W * (k.R * Eigen::Vector3d(r.x(), r.y(), 0));
        EXPECT_LE((liq.a - a_expect).norm(), 1e-12);
        EXPECT_NEAR(liq.excitation.f[0], -W * W * r.x(), 1e-12);
        EXPECT_NEAR(liq.excitation.f[1], -W * W * r.y(), 1e-12);
        EXPECT_NEAR(liq.excitation.f[2], cfg.g, 1e-12);
        const double rr = std::hypot(r.x(), r.y());
        double eta_expect = 0;
        for (int n = 0; n < 5; ++n) {
            const double wn2 = p.mode[n].omega * p.mode[n].omega, cn = cfg.spring_alpha * wn2 / (R * R);
            double x = W * W * rr / (wn2 - W * W);  // linear guess, then Newton on the cubic
            for (int it = 0; it < 50; ++it)
                x -= (wn2 * x + cn * x * x * x - W * W * (rr + x)) / (wn2 + 3 * cn * x * x - W * W);
            const double ux = rr > 0 ? r.x() / rr : 0, uy = rr > 0 ? r.y() / rr : 0;
            const ModeState &s = liq.state[n];
            const double tol = 1e-6 * std::max(x, 1e-9);
            EXPECT_NEAR(s.q0, x * ux, tol) << "container " << c << " mode " << n + 1;
            EXPECT_NEAR(s.q1, x * uy, tol) << "container " << c << " mode " << n + 1;
            EXPECT_NEAR(s.dq0, 0, 1e-6 * W * std::max(x, 1e-9));
            EXPECT_NEAR(s.dq1, 0, 1e-6 * W * std::max(x, 1e-9));
            // Table 1 PMSD map, summed over the modes.
            const double xi = p.mode[n].xi;
            eta_expect += 2 * R * wn2 / (cfg.g * (xi * xi - 1)) * x;
        }
        EXPECT_NEAR(liq.eta, eta_expect, 1e-6 * std::max(eta_expect, 1e-9)) << "container " << c;
        if (c == 1) std::printf("spinning tray, r = 0.2 m: mode-1 deflection %.4f mm, eta %.4f mm\n",
                                liq.state[0].q0 * 1e3, liq.eta * 1e3);
    }
}

// Rigid mounting: p_c = p + R r; v_c and a_c against central differences of
// p_c(t) on a tray that translates, spins and tilts.
TEST(LiquidPlant, OffsetContainerKinematicsMatchFiniteDifferences)
{
    auto tray = [](double t) {
        TrayKinematics k;
        k.t = t;
        k.p = {0.3 * std::sin(t), 0.2 * std::cos(2 * t), 0.1 * t * t};
        k.v = {0.3 * std::cos(t), -0.4 * std::sin(2 * t), 0.2 * t};
        k.a = {-0.3 * std::sin(t), -0.8 * std::cos(2 * t), 0.2};
        const double th = 0.7 * t * t, dth = 1.4 * t, ddth = 1.4;
        const double ps = 0.4 * std::sin(3 * t), dps = 1.2 * std::cos(3 * t), ddps = -3.6 * std::sin(3 * t);
        const Eigen::Matrix3d Rz = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        k.R = Rz * Eigen::AngleAxisd(ps, Eigen::Vector3d::UnitY()).toRotationMatrix();
        const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ(), ey = Rz * Eigen::Vector3d::UnitY();
        k.w = dth * ez + dps * ey;
        k.dw = ddth * ez + ddps * ey + (dth * ez).cross(dps * ey);
        return k;
    };
    PlantConfig cfg;
    cfg.container_offsets = {{0.25, -0.1, 0.03}};
    const Eigen::Vector3d r = cfg.container_offsets[0];
    const double t = 0.8, h = 1e-4;
    auto pc = [&](double s) {
        const TrayKinematics k = tray(s);
        return Eigen::Vector3d(k.p + k.R * r);
    };
    LiquidPlant plant(cfg);
    ASSERT_EQ(plant.reset(tray(t)), PlantStatus::Ok);
    const ContainerLiquid &c = plant.container(0);
    const Eigen::Vector3d v_fd = (pc(t + h) - pc(t - h)) / (2 * h);
    const Eigen::Vector3d a_fd = (pc(t + h) - 2 * pc(t) + pc(t - h)) / (h * h);
    EXPECT_LE((c.p - pc(t)).norm(), 1e-15);
    EXPECT_LE((c.v - v_fd).norm(), 1e-7);  // O(h^2) truncation
    EXPECT_LE((c.a - a_fd).norm(), 1e-5);  // O(h^2) truncation plus rounding eps/h^2
    // Body-frame excitation: R^T (a_c + g e_z), and the body rates R^T w, R^T dw.
    const TrayKinematics k = tray(t);
    const Eigen::Vector3d f = k.R.transpose() * (c.a + cfg.g * Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d wb = k.R.transpose() * k.w;
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(c.excitation.f[i], f[i], 1e-12);
        EXPECT_NEAR(c.excitation.w[i], wb[i], 1e-12);
    }
}

// (4) Bad configuration: a clear exception naming the problem.
TEST(LiquidPlant, BadConfigThrows)
{
    auto throws = [](const PlantConfig &c, const char *what) {
        try {
            LiquidPlant plant(c);
            ADD_FAILURE() << "no exception for " << what;
        } catch (const std::invalid_argument &e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    PlantConfig c;
    c.modes = 0;
    throws(c, "modes");
    c = PlantConfig();
    c.modes = SLOSH_MAX_MODES + 1;
    throws(c, "modes");
    c = PlantConfig();
    c.model = SLOSH_MODEL_PEN;
    c.formula = SLOSH_HEIGHT_PMSD;
    throws(c, "height formula");
    c = PlantConfig();
    c.formula = SLOSH_HEIGHT_PEN_TAN;
    throws(c, "height formula");
    c = PlantConfig();
    c.rtol = 0;
    throws(c, "rtol");
    c = PlantConfig();
    c.atol = std::nan("");
    throws(c, "atol");
    c = PlantConfig();
    c.h_max = -1e-3;
    throws(c, "h_max");
    c = PlantConfig();
    c.h_min = 1.0;
    throws(c, "h_min");
    c = PlantConfig();
    c.max_steps = 0;
    throws(c, "max_steps");
    c = PlantConfig();
    c.container_offsets.clear();
    throws(c, "container_offsets");
    c = PlantConfig();
    c.container_offsets.push_back({0, std::nan(""), 0});
    throws(c, "container_offsets[1]");
    c = PlantConfig();
    c.container.radius = 100.0;
    throws(c, "physical ranges");
    c = PlantConfig();
    c.spring_alpha = -1;
    throws(c, "alpha");
    c = PlantConfig();
    c.g = 9.81;
    throws(c, "differs from g");
    c = PlantConfig();
    c.g = 0;
    throws(c, "g must be");
    // The core's defaults: PEN gets pen-tan, the surface models pmsd.
    PlantConfig pen;
    pen.model = SLOSH_MODEL_PEN;
    EXPECT_EQ(LiquidPlant(pen).formula(), SLOSH_HEIGHT_PEN_TAN);
    EXPECT_EQ(LiquidPlant(PlantConfig()).formula(), SLOSH_HEIGHT_PMSD);
}

// Bad kinematics: an error status, and the plant exactly as before (a twin
// that never saw the bad input stays bit-identical afterwards).
TEST(LiquidPlant, BadKinematicsAreRefusedAndLeaveStateUnchanged)
{
    PlantConfig cfg;
    cfg.container_offsets = {{0, 0, 0}, {0.1, 0.2, 0}};
    LiquidPlant plant(cfg), twin(cfg);
    TrayKinematics k;
    EXPECT_EQ(plant.advance(k), PlantStatus::NotReset);
    auto moving = [](double t) {
        TrayKinematics m;
        m.t = t;
        m.a = {std::sin(5 * t), 0.5 * std::cos(3 * t), 0};
        m.R = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        m.w = {0, 0, 0.3};
        return m;
    };
    ASSERT_EQ(plant.reset(moving(0)), PlantStatus::Ok);
    ASSERT_EQ(twin.reset(moving(0)), PlantStatus::Ok);
    for (int i = 1; i <= 200; ++i) {
        ASSERT_EQ(plant.advance(moving(1e-3 * i)), PlantStatus::Ok);
        ASSERT_EQ(twin.advance(moving(1e-3 * i)), PlantStatus::Ok);
    }
    const double nan = std::nan(""), inf = INFINITY;
    std::vector<std::pair<TrayKinematics, PlantStatus>> bad;
    for (int field = 0; field < 8; ++field)
        for (double v : {nan, inf}) {
            TrayKinematics b = moving(0.201);
            switch (field) {
            case 0: b.t = v; break;
            case 1: b.p[1] = v; break;
            case 2: b.v[2] = v; break;
            case 3: b.a[0] = v; break;
            case 4: b.R(1, 2) = v; break;
            case 5: b.w[0] = v; break;
            case 6: b.dw[2] = v; break;
            case 7: b.a[2] = -v; break;
            }
            bad.push_back({b, PlantStatus::NonFinite});
        }
    bad.push_back({moving(0.2), PlantStatus::TimeNotIncreasing});
    bad.push_back({moving(0.1), PlantStatus::TimeNotIncreasing});
    TrayKinematics skew = moving(0.201);
    skew.R(0, 1) += 1e-3;
    bad.push_back({skew, PlantStatus::BadRotation});
    TrayKinematics mirror = moving(0.201);
    mirror.R.col(2) *= -1;
    bad.push_back({mirror, PlantStatus::BadRotation});
    for (const auto &b : bad) {
        EXPECT_EQ(plant.advance(b.first), b.second) << plant_status_str(b.second);
        expect_same(plant, twin);
        if (b.second != PlantStatus::TimeNotIncreasing) {
            EXPECT_EQ(plant.reset(b.first), b.second);
            expect_same(plant, twin);
        }
    }
    for (int i = 201; i <= 400; ++i) {
        ASSERT_EQ(plant.advance(moving(1e-3 * i)), PlantStatus::Ok);
        ASSERT_EQ(twin.advance(moving(1e-3 * i)), PlantStatus::Ok);
    }
    expect_same(plant, twin);
}

// A step the integrator cannot complete: a pendulum in a container laid on its
// side (body force along y) settles towards phi_x = -90 deg, where J^T J is
// singular; a step limit; a minimum step larger than the error control
// allows. Each is reported, nothing non-finite is stored, state unchanged.
TEST(LiquidPlant, IncompleteStepsAreReportedAndLeaveStateUnchanged)
{
    PlantConfig pen;
    pen.model = SLOSH_MODEL_PEN;
    pen.modes = 1;
    pen.container.kinematic_viscosity = 1e-2;  // zeta ~ 0.6: settles within seconds
    LiquidPlant plant(pen);
    TrayKinematics k;
    k.R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    ASSERT_EQ(plant.reset(k), PlantStatus::Ok);
    PlantStatus st = PlantStatus::Ok;
    int i = 0;
    LiquidPlant before = plant;
    while (i < 2000 && st == PlantStatus::Ok) {
        before = plant;
        k.t = 0.01 * ++i;
        st = plant.advance(k);
    }
    std::printf("pendulum settling at the pole: '%s' after %d intervals of 10 ms, phi_x %.6f rad\n",
                plant_status_str(st), i, plant.container(0).state[0].q1);
    ASSERT_TRUE(st == PlantStatus::Singular || st == PlantStatus::StepUnderflow || st == PlantStatus::StepLimit)
        << plant_status_str(st);
    expect_same(plant, before);
    EXPECT_TRUE(std::isfinite(plant.container(0).eta));

    PlantConfig few;
    few.max_steps = 3;
    LiquidPlant limited(few);
    TrayKinematics z;
    ASSERT_EQ(limited.reset(z), PlantStatus::Ok);
    const LiquidPlant rest = limited;
    z.t = 0.01;  // at least 10 steps of h_max = 1 ms
    EXPECT_EQ(limited.advance(z), PlantStatus::StepLimit);
    expect_same(limited, rest);

    PlantConfig coarse;
    coarse.h_min = 1e-3;  // every step must be 1 ms, which rtol 1e-14 cannot accept
    coarse.rtol = 1e-14;
    coarse.atol = 1e-18;
    LiquidPlant under(coarse);
    TrayKinematics s;
    ASSERT_EQ(under.reset(s), PlantStatus::Ok);
    const LiquidPlant kept = under;
    s.t = 0.01;
    s.a = {3, 0, 0};
    EXPECT_EQ(under.advance(s), PlantStatus::StepUnderflow);
    expect_same(under, kept);
}

// (5) Step statistics and error control: on path Se (PMSD N = 5), the
// default tolerances take at least one step per 1 ms interval (h_max) and few
// more, reject few, and agree with a run 1000 x tighter (rtol 1e-13, h_max
// 0.1 ms) to 1 nm over the trace; a run at rtol 1e-6 needs fewer steps (the
// error control, not h_max, sets the step count at the default tolerances).
TEST(LiquidPlant, AdaptiveStepStatisticsAreSane)
{
    const PaperPathMotion motion(PaperPath::Se, paper_path_duration(PaperPath::Se));
    auto run = [&](double rtol, double atol, double h_max, std::vector<double> *eta) {
        PlantConfig cfg;
        cfg.rtol = rtol;
        cfg.atol = atol;
        cfg.h_max = h_max;
        cfg.max_steps = 1000000;
        LiquidPlant plant(cfg);
        EXPECT_EQ(plant.reset(tray_from(motion.kind(), path_sample(motion, 0))), PlantStatus::Ok);
        const long n = static_cast<long>(std::llround(1.5 * motion.duration() * 1000));
        unsigned long max_per = 0;
        for (long i = 1; i <= n; ++i) {
            EXPECT_EQ(plant.advance(tray_from(motion.kind(), path_sample(motion, 1e-3 * i))), PlantStatus::Ok);
            const ContainerLiquid &c = plant.container(0);
            EXPECT_GE(c.last_steps, h_max < 1e-3 ? 10u : 1u);
            max_per = std::max(max_per, c.last_steps + c.last_rejected);
            if (eta) eta->push_back(c.eta);
        }
        const ContainerLiquid &c = plant.container(0);
        const double per = static_cast<double>(c.steps) / static_cast<double>(plant.intervals());
        std::printf("rtol %.0e atol %.0e h_max %.0e: %.3f steps per 1 ms interval (max %lu), %lu rejected of %lu\n",
                    rtol, atol, h_max, per, max_per, c.rejected, c.steps);
        EXPECT_EQ(plant.intervals(), static_cast<unsigned long>(n));
        EXPECT_LE(c.rejected, c.steps / 10);
        return per;
    };
    std::vector<double> eta, eta_ref;
    const double per = run(1e-10, 1e-12, 1e-3, &eta);
    EXPECT_GE(per, 1.0);
    EXPECT_LE(per, 20.0);
    run(1e-13, 1e-16, 1e-4, &eta_ref);
    ASSERT_EQ(eta.size(), eta_ref.size());
    double diff = 0;
    for (size_t i = 0; i < eta.size(); ++i) diff = std::max(diff, std::fabs(eta[i] - eta_ref[i]));
    std::printf("default vs tight run: max trace difference %.2e mm\n", diff * 1e3);
    EXPECT_LE(diff, 1e-9);
    const double loose = run(1e-6, 1e-9, 1e-3, nullptr);
    EXPECT_LT(loose, per);
}
