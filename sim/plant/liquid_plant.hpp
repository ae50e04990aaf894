// liquid_plant.hpp - the simulation's reference liquid plant: the sloshing of
// every container on a tray, driven by the tray's actual motion.
//
// Model: the firmware's generic moving-frame model in double precision
// (slosh_mode.h, slosh_estimator_derivative), N = 1..5 modes of PMSD (default),
// PMD, LMSD or PEN with any height formula the core allows for the model.
// Each container is rigidly mounted on the tray (same orientation R) with its
// base centre at offset r in the tray frame, so with r_w = R r
//   p_c = p + r_w,  v_c = v + w x r_w,  a_c = a + dw x r_w + w x (w x r_w),
// and its body-frame excitation is f = R^T (a_c + g e_z), R^T w, R^T dw.
//
// Integrator: Dormand-Prince 5(4) with error control per container (max norm
// of the local error over atol + rtol |y| per state component), steps capped
// at h_max and never crossing the end of an interval. It is deliberately not
// the controller's fixed-step RK4.
//
// Interpolation inside one advance(): each container's body-frame excitation
// (f, w, dw) is linear in time between its values at the two kinematics
// samples, the scheme of the firmware estimator (slosh_estimator_step). Fed
// the same 1 kHz samples, plant and estimator therefore solve the same
// equation and differ by the estimator's RK4 truncation error only; fed
// denser samples, the plant approaches the exact continuous motion (the
// interpolation error is at most dt^2/8 times the excitation's second
// derivative).
//
// Errors (non-finite input, time not increasing, a rotation that is not one,
// a step the integrator cannot complete) come back as a negative PlantStatus
// and leave the plant exactly as it was: nothing non-finite is ever stored.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "slosh/slosh_estimator.h"

namespace slosh::sim {

// Tray frame origin in the world frame (z up, SI units) at time t: position,
// velocity, acceleration; R maps tray to world; w, dw are the world-frame
// angular velocity and acceleration of the tray.
struct TrayKinematics {
    double t = 0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
};

// The height formula the tools use when none is given: PEN_TAN for the
// pendulum, PMSD for the surface models.
slosh_height_formula default_height_formula(slosh_model_kind model);

// The container and the paper's defaults (water, R = 49 mm, h = 78 mm).
slosh_container default_plant_container();

struct PlantConfig {
    slosh_container container = default_plant_container();  // its gravity must equal g
    slosh_model_kind model = SLOSH_MODEL_PMSD;
    int modes = 5;                                // 1..SLOSH_MAX_MODES
    std::optional<slosh_height_formula> formula;  // unset: default_height_formula(model)
    double spring_alpha = 0.58;                   // PMSD only, >= 0 (the tools' default)
    int spring_order = 2;                         // PMSD only, 1..SLOSH_SPRING_ORDER_MAX
    // Base centres of the containers in the tray frame [m], one per container.
    std::vector<Eigen::Vector3d> container_offsets{Eigen::Vector3d::Zero()};
    double rtol = 1e-10;     // relative local-error tolerance per state component
    double atol = 1e-12;     // absolute local-error tolerance [m, rad, m/s, rad/s]
    double h_max = 1e-3;     // largest integrator step [s]
    double h_min = 1e-12;    // a step below this is an underflow [s]
    long max_steps = 100000; // accepted + rejected steps per container and advance()
    double g = SLOSH_G0;     // gravity of the world frame [m/s^2]
};

enum class PlantStatus {
    Ok = 0,
    NotReset = -1,           // advance() before a successful reset()
    NonFinite = -2,          // a kinematics field is NaN or infinite
    TimeNotIncreasing = -3,  // to.t <= the plant's time
    BadRotation = -4,        // R is not a rotation (|R^T R - I| > 1e-6 or det R < 0)
    StepUnderflow = -5,      // the error control asked for a step below h_min
    StepLimit = -6,          // more than max_steps steps in one interval
    Singular = -7            // the state left the model's valid region (pendulum at 90 deg)
};

const char *plant_status_str(PlantStatus s);

// Generalised coordinates and rates of one mode (PMSD/PMD/LMSD: x, y [m];
// PEN: phi_y, phi_x [rad]).
struct ModeState {
    double q0 = 0, q1 = 0, dq0 = 0, dq1 = 0;
};

struct ContainerLiquid {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // base centre in the tray frame
    // Base centre in the world frame now, and the container orientation.
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    slosh_excitation excitation{};  // body-frame excitation now
    int modes = 0;
    double eta = 0;                                // wall height, total per the formula [m]
    std::array<double, SLOSH_MAX_MODES> eta_mode{};  // per-mode map values [m]
    std::array<ModeState, SLOSH_MAX_MODES> state{};
    double peak = 0, peak_t = 0;  // largest eta since reset (at sample and step ends) and its time
    unsigned long steps = 0, rejected = 0;            // integrator steps since reset
    unsigned long last_steps = 0, last_rejected = 0;  // in the last advance()
};

class LiquidPlant {
public:
    // Throws std::invalid_argument naming the field on a bad configuration.
    explicit LiquidPlant(const PlantConfig &cfg);

    // Liquid at rest relative to each container at `at`. On error (non-finite
    // or not a rotation) the plant is unchanged.
    PlantStatus reset(const TrayKinematics &at);

    // Integrates from the last kinematics to `to` (to.t > time()).
    PlantStatus advance(const TrayKinematics &to);

    bool ready() const { return ready_; }
    double time() const { return last_.t; }
    const TrayKinematics &kinematics() const { return last_; }
    size_t containers() const { return liquid_.size(); }
    const ContainerLiquid &container(size_t i) const { return liquid_.at(i); }
    const slosh_params &params() const { return params_; }
    const PlantConfig &config() const { return cfg_; }
    slosh_height_formula formula() const { return est_config_.formula; }
    unsigned long intervals() const { return intervals_; }  // successful advance() calls since reset

private:
    PlantStatus check(const TrayKinematics &k) const;
    void place(const TrayKinematics &k, ContainerLiquid &c) const;
    PlantStatus integrate(size_t i, const slosh_excitation &e1, double dt, ContainerLiquid &out, double *h_out) const;
    bool height(const slosh_mode_state *s, const slosh_excitation &e, double *eta, double *eta_mode) const;

    PlantConfig cfg_;
    slosh_params params_{};
    slosh_estimator_config est_config_{};
    slosh_estimator model_{};  // mode models and the shared derivative; its own state is unused
    std::vector<ContainerLiquid> liquid_;
    std::vector<double> h_next_;  // proposed next step per container
    TrayKinematics last_;
    bool ready_ = false;
    unsigned long intervals_ = 0;
};

}  // namespace slosh::sim
