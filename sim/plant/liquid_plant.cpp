// liquid_plant.cpp - reference liquid plant (see liquid_plant.hpp).
#include "liquid_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "slosh/slosh_height.h"

namespace slosh::sim {

namespace {

constexpr int kStates = 4 * SLOSH_MAX_MODES;
using State = std::array<double, kStates>;

// Dormand-Prince 5(4) tableau (Hairer, Norsett, Wanner, Table II.5.2); e = b5 - b4.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

// Step-size controller: safety factor, bounds of the change per step, order 5.
constexpr double kSafety = 0.9, kShrinkMin = 0.2, kGrowMax = 5.0;

bool finite(const Eigen::Vector3d &v) { return v.allFinite(); }

void invalid(const std::string &what) { throw std::invalid_argument("liquid plant: " + what); }

}  // namespace

slosh_height_formula default_height_formula(slosh_model_kind model)
{
    return model == SLOSH_MODEL_PEN ? SLOSH_HEIGHT_PEN_TAN : SLOSH_HEIGHT_PMSD;
}

slosh_container default_plant_container()
{
    slosh_container c;
    slosh_container_water(&c, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
    return c;
}

const char *plant_status_str(PlantStatus s)
{
    switch (s) {
    case PlantStatus::Ok: return "ok";
    case PlantStatus::NotReset: return "plant not reset";
    case PlantStatus::NonFinite: return "non-finite kinematics";
    case PlantStatus::TimeNotIncreasing: return "time does not increase";
    case PlantStatus::BadRotation: return "R is not a rotation matrix";
    case PlantStatus::StepUnderflow: return "integrator step size underflow";
    case PlantStatus::StepLimit: return "integrator step limit reached";
    case PlantStatus::Singular: return "state left the model's valid region";
    }
    return "unknown plant status";
}

LiquidPlant::LiquidPlant(const PlantConfig &cfg) : cfg_(cfg)
{
    if (!(std::isfinite(cfg.g) && cfg.g >= SLOSH_GRAVITY_MIN && cfg.g <= SLOSH_GRAVITY_MAX))
        invalid("g must be a finite gravity in [" + std::to_string(SLOSH_GRAVITY_MIN) + ", " +
                std::to_string(SLOSH_GRAVITY_MAX) + "] m/s^2");
    if (!(std::fabs(cfg.container.gravity - cfg.g) <= 1e-12 * cfg.g))
        invalid("container.gravity (" + std::to_string(cfg.container.gravity) + ") differs from g (" +
                std::to_string(cfg.g) + ")");
    if (cfg.modes < 1 || cfg.modes > SLOSH_MAX_MODES)
        invalid("modes must be 1.." + std::to_string(SLOSH_MAX_MODES) + ", got " + std::to_string(cfg.modes));
    if (slosh_params_compute(&cfg.container, cfg.modes, &params_) < 0)
        invalid("container outside the model's physical ranges (slosh_params_compute)");
    est_config_.model = cfg.model;
    est_config_.formula = cfg.formula ? *cfg.formula : default_height_formula(cfg.model);
    est_config_.spring_alpha = cfg.spring_alpha;
    est_config_.spring_order = cfg.spring_order;
    if (slosh_height_check(cfg.model, est_config_.formula) != SLOSH_OK)
        invalid("height formula " + std::to_string(static_cast<int>(est_config_.formula)) +
                " is not defined for model " + std::to_string(static_cast<int>(cfg.model)));
    if (cfg.model == SLOSH_MODEL_PMSD &&
        !(std::isfinite(cfg.spring_alpha) && cfg.spring_alpha >= 0 && cfg.spring_order >= 1 &&
          cfg.spring_order <= SLOSH_SPRING_ORDER_MAX))
        invalid("PMSD spring needs alpha >= 0 and order 1.." + std::to_string(SLOSH_SPRING_ORDER_MAX));
    if (!(std::isfinite(cfg.rtol) && cfg.rtol > 0 && cfg.rtol < 1)) invalid("rtol must be in (0, 1)");
    if (!(std::isfinite(cfg.atol) && cfg.atol > 0)) invalid("atol must be finite and > 0");
    if (cfg.rtol < 1e-14 && cfg.atol < 1e-14)
        invalid("rtol and atol both below 1e-14: below double precision's reach");
    if (!(std::isfinite(cfg.h_max) && cfg.h_max > 0)) invalid("h_max must be finite and > 0");
    if (!(std::isfinite(cfg.h_min) && cfg.h_min > 0 && cfg.h_min <= cfg.h_max))
        invalid("h_min must be in (0, h_max]");
    if (cfg.max_steps < 1) invalid("max_steps must be >= 1");
    if (cfg.container_offsets.empty()) invalid("container_offsets is empty (one entry per container)");
    for (size_t i = 0; i < cfg.container_offsets.size(); ++i)
        if (!finite(cfg.container_offsets[i])) invalid("container_offsets[" + std::to_string(i) + "] is not finite");
    slosh_excitation rest;
    slosh_excitation_rest(&rest, cfg.g);
    if (slosh_estimator_init(&model_, &params_, &est_config_, cfg.h_max, &rest) != SLOSH_OK)
        invalid("the firmware refused the model configuration (slosh_estimator_init)");
    liquid_.resize(cfg.container_offsets.size());
    for (size_t i = 0; i < liquid_.size(); ++i) {
        liquid_[i].offset = cfg.container_offsets[i];
        liquid_[i].modes = cfg.modes;
    }
    h_next_.assign(liquid_.size(), cfg.h_max);
}

PlantStatus LiquidPlant::check(const TrayKinematics &k) const
{
    if (!std::isfinite(k.t) || !finite(k.p) || !finite(k.v) || !finite(k.a) || !k.R.allFinite() || !finite(k.w) ||
        !finite(k.dw))
        return PlantStatus::NonFinite;
    const double orth = (k.R.transpose() * k.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orth <= 1e-6) || !(k.R.determinant() > 0)) return PlantStatus::BadRotation;
    return PlantStatus::Ok;
}

void LiquidPlant::place(const TrayKinematics &k, ContainerLiquid &c) const
{
    const Eigen::Vector3d rw = k.R * c.offset;
    c.p = k.p + rw;
    c.v = k.v + k.w.cross(rw);
    c.a = k.a + k.dw.cross(rw) + k.w.cross(k.w.cross(rw));
    c.R = k.R;
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rot = k.R;
    const Eigen::Vector3d wb = k.R.transpose() * k.w, dwb = k.R.transpose() * k.dw;
    slosh_excitation_from_matrix(&c.excitation, c.a.data(), rot.data(), wb.data(), dwb.data(), cfg_.g);
}

bool LiquidPlant::height(const slosh_mode_state *s, const slosh_excitation &e, double *eta, double *eta_mode) const
{
    // The sum of slosh_estimator_height, on a state that is not the estimator's.
    const slosh_height_formula f = est_config_.formula;
    const int sum = slosh_height_sums_modes(f);
    double total = 0;
    for (int n = 0; n < params_.n_modes; ++n) {
        double en;
        if (slosh_height_mode(&params_, n, f, &s[n].s[0], &en) != SLOSH_OK) return false;
        if (eta_mode != nullptr) eta_mode[n] = en;
        if (sum || n == 0) total += en;
    }
    if (f == SLOSH_HEIGHT_LP) total += slosh_height_vortex(&params_, e.w[2]);
    if (!std::isfinite(total)) return false;
    *eta = total;
    return true;
}

PlantStatus LiquidPlant::reset(const TrayKinematics &at)
{
    const PlantStatus st = check(at);
    if (st != PlantStatus::Ok) return st;
    std::vector<ContainerLiquid> next = liquid_;
    for (ContainerLiquid &c : next) {
        place(at, c);
        c.state.fill(ModeState{});
        slosh_mode_state zero[SLOSH_MAX_MODES] = {};
        c.eta_mode.fill(0);
        if (!height(zero, c.excitation, &c.eta, c.eta_mode.data())) return PlantStatus::Singular;
        c.peak = c.eta;
        c.peak_t = at.t;
        c.steps = c.rejected = c.last_steps = c.last_rejected = 0;
    }
    liquid_ = std::move(next);
    h_next_.assign(liquid_.size(), cfg_.h_max);
    last_ = at;
    intervals_ = 0;
    ready_ = true;
    return PlantStatus::Ok;
}

PlantStatus LiquidPlant::integrate(size_t i, const slosh_excitation &ex1, double dt, ContainerLiquid &out,
                                   double *h_out) const
{
    const ContainerLiquid &c = liquid_[i];
    const slosh_excitation ex0 = c.excitation;
    const int nm = params_.n_modes;
    const int ns = 4 * nm;
    const double t0 = last_.t;

    // y' = F(tau, y), tau in [0, dt], excitation linear in tau.
    slosh_status eval_status = SLOSH_OK;
    auto rhs = [&](double tau, const State &y, State &dy) {
        slosh_excitation e;
        slosh_excitation_lerp(&ex0, &ex1, tau / dt, &e);
        slosh_mode_state s[SLOSH_MAX_MODES], ds[SLOSH_MAX_MODES];
        for (int n = 0; n < nm; ++n)
            for (int k = 0; k < 4; ++k) s[n].s[k] = y[4 * n + k];
        eval_status = slosh_estimator_derivative(&model_, s, &e, ds);
        if (eval_status != SLOSH_OK) return false;
        for (int n = 0; n < nm; ++n)
            for (int k = 0; k < 4; ++k) {
                dy[4 * n + k] = ds[n].s[k];
                if (!std::isfinite(dy[4 * n + k])) {
                    eval_status = SLOSH_E_NONFINITE;
                    return false;
                }
            }
        return true;
    };

    State y{};
    for (int n = 0; n < nm; ++n) {
        y[4 * n + 0] = c.state[n].q0;
        y[4 * n + 1] = c.state[n].q1;
        y[4 * n + 2] = c.state[n].dq0;
        y[4 * n + 3] = c.state[n].dq1;
    }
    double tau = 0, h = std::min(h_next_[i], cfg_.h_max);
    double h_prop = h;  // the controller's proposal, kept across a shortened last step
    unsigned long steps = 0, rejected = 0;
    double peak = c.peak, peak_t = c.peak_t;
    State k1, k2, k3, k4, k5, k6, k7, tmp, yn;
    bool have_k1 = false;
    PlantStatus fail = PlantStatus::StepUnderflow;
    while (tau < dt) {
        if (static_cast<long>(steps + rejected) >= cfg_.max_steps) return PlantStatus::StepLimit;
        const double rest = dt - tau;
        const bool last = h >= rest * (1 - 1e-12);
        const double hs = last ? rest : h;
        if (hs < cfg_.h_min && !last) return fail;
        if (!have_k1) {
            // The committed state is finite: a failing derivative means it is out of the model's region.
            if (!rhs(tau, y, k1)) return PlantStatus::Singular;
            have_k1 = true;
        }
        bool ok = true;
        for (int j = 0; j < ns; ++j) tmp[j] = y[j] + hs * a21 * k1[j];
        ok = ok && rhs(tau + c2 * hs, tmp, k2);
        if (ok) {
            for (int j = 0; j < ns; ++j) tmp[j] = y[j] + hs * (a31 * k1[j] + a32 * k2[j]);
            ok = rhs(tau + c3 * hs, tmp, k3);
        }
        if (ok) {
            for (int j = 0; j < ns; ++j) tmp[j] = y[j] + hs * (a41 * k1[j] + a42 * k2[j] + a43 * k3[j]);
            ok = rhs(tau + c4 * hs, tmp, k4);
        }
        if (ok) {
            for (int j = 0; j < ns; ++j)
                tmp[j] = y[j] + hs * (a51 * k1[j] + a52 * k2[j] + a53 * k3[j] + a54 * k4[j]);
            ok = rhs(tau + c5 * hs, tmp, k5);
        }
        if (ok) {
            for (int j = 0; j < ns; ++j)
                tmp[j] = y[j] + hs * (a61 * k1[j] + a62 * k2[j] + a63 * k3[j] + a64 * k4[j] + a65 * k5[j]);
            ok = rhs(tau + hs, tmp, k6);
        }
        if (ok) {
            for (int j = 0; j < ns; ++j)
                yn[j] = y[j] + hs * (b1 * k1[j] + b3 * k3[j] + b4 * k4[j] + b5 * k5[j] + b6 * k6[j]);
            ok = rhs(tau + hs, yn, k7);
        }
        double err = 0;
        if (ok) {
            for (int j = 0; j < ns; ++j) {
                const double ej =
                    hs * (e1 * k1[j] + e3 * k3[j] + e4 * k4[j] + e5 * k5[j] + e6 * k6[j] + e7 * k7[j]);
                const double sc = cfg_.atol + cfg_.rtol * std::max(std::fabs(y[j]), std::fabs(yn[j]));
                err = std::max(err, std::fabs(ej) / sc);
            }
            if (!std::isfinite(err)) ok = false;
        }
        if (!ok) {
            // A stage left the valid region or overflowed: retry much shorter.
            fail = eval_status == SLOSH_E_SINGULAR ? PlantStatus::Singular : PlantStatus::StepUnderflow;
            ++rejected;
            h = hs * kShrinkMin;
            h_prop = h;
            if (h < cfg_.h_min) return fail;
            continue;
        }
        if (err <= 1.0) {
            slosh_mode_state s[SLOSH_MAX_MODES];
            for (int n = 0; n < nm; ++n)
                for (int k = 0; k < 4; ++k) s[n].s[k] = yn[4 * n + k];
            slosh_excitation e;
            slosh_excitation_lerp(&ex0, &ex1, (tau + hs) / dt, &e);
            double eta;
            if (!height(s, e, &eta, nullptr)) return PlantStatus::Singular;
            tau = last ? dt : tau + hs;
            y = yn;
            k1 = k7;  // first same as last: the excitation is continuous in tau
            ++steps;
            if (eta > peak) {
                peak = eta;
                peak_t = t0 + tau;
            }
            const double fac = err > 0 ? kSafety * std::pow(err, -0.2) : kGrowMax;
            const double hn = hs * std::clamp(fac, kShrinkMin, kGrowMax);
            // A shortened last step says little about the step the error allows.
            h_prop = last && hs < h_prop ? std::max(h_prop, hn) : hn;
            h = std::min(h_prop, cfg_.h_max);
        } else {
            ++rejected;
            fail = PlantStatus::StepUnderflow;
            h = hs * std::clamp(kSafety * std::pow(err, -0.2), kShrinkMin, 1.0);
            h_prop = h;
            if (h < cfg_.h_min) return fail;
        }
    }
    for (int n = 0; n < nm; ++n) out.state[n] = ModeState{y[4 * n], y[4 * n + 1], y[4 * n + 2], y[4 * n + 3]};
    slosh_mode_state s[SLOSH_MAX_MODES];
    for (int n = 0; n < nm; ++n)
        for (int k = 0; k < 4; ++k) s[n].s[k] = y[4 * n + k];
    if (!height(s, ex1, &out.eta, out.eta_mode.data())) return PlantStatus::Singular;
    out.peak = std::max(peak, out.eta);
    out.peak_t = out.eta >= peak ? t0 + dt : peak_t;
    out.last_steps = steps;
    out.last_rejected = rejected;
    out.steps = c.steps + steps;
    out.rejected = c.rejected + rejected;
    out.excitation = ex1;
    *h_out = std::min(h_prop, cfg_.h_max);  // first step of the next interval
    return PlantStatus::Ok;
}

PlantStatus LiquidPlant::advance(const TrayKinematics &to)
{
    if (!ready_) return PlantStatus::NotReset;
    const PlantStatus st = check(to);
    if (st != PlantStatus::Ok) return st;
    if (!(to.t > last_.t)) return PlantStatus::TimeNotIncreasing;
    const double dt = to.t - last_.t;
    std::vector<ContainerLiquid> next = liquid_;
    std::vector<double> h_next(liquid_.size());
    for (size_t i = 0; i < next.size(); ++i) {
        ContainerLiquid placed = liquid_[i];
        place(to, placed);
        const PlantStatus s = integrate(i, placed.excitation, dt, next[i], &h_next[i]);
        if (s != PlantStatus::Ok) return s;
        next[i].p = placed.p;
        next[i].v = placed.v;
        next[i].a = placed.a;
        next[i].R = placed.R;
    }
    liquid_ = std::move(next);
    h_next_ = std::move(h_next);
    last_ = to;
    ++intervals_;
    return PlantStatus::Ok;
}

}  // namespace slosh::sim
