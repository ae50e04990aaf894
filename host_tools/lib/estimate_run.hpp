// estimate_run.hpp - runs the firmware estimator over a whole container motion.
//
// The estimator steps at a fixed rate. Motion samples are turned into
// body-frame excitations (slosh_excitation.h); between two samples the
// excitation is interpolated linearly, and after the last sample the
// container is held at rest in its final pose for `rest` seconds.
#pragma once

#include "input_error.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "motion.hpp"
#include "slosh/slosh_estimator.h"
#include "slosh/slosh_multirate_schedule.h"

namespace slosh {

struct EstimateSettings {
    slosh_estimator_config config{SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    // How the liquid turns about the container axis (slosh_liquid.h): with the
    // container (the published models), viscous dragging, or not at all (with
    // the forced-vortex term). Not for the multirate estimator.
    slosh_liquid_config liquid{SLOSH_LIQUID_CONTAINER, 0.0};
    // Corrections of a calibrated estimator (all neutral by default). Host-side:
    // every mode's damping ratio zeta_n times damping_scale, plus vortex_gain x
    // R^2 w_z^2 / (4 g) (the container's spin about its axis). The others are
    // the firmware estimator's calibration (slosh_calibration, slosh_estimator.h;
    // slosh_calibration_q31 with fixed_point), one implementation for host and
    // board: the height times height_gain, spin and drag damping, axis heights,
    // static correction, residual height. RK4 estimators (double, float, fixed);
    // the multirate one refuses them. See calibration.hpp.
    double damping_scale = 1.0;
    double height_gain = 1.0;
    double vortex_gain = 0.0;
    // Damping of the container's spin under the liquid: zeta_n + spin_damping
    // |w_z| / omega_n (the wall's boundary layer sweeping the waves).
    double spin_damping = 0.0;
    // Quadratic drag of the waves: zeta_n + drag_damping |d eta_n/dt| / (omega_n R),
    // with eta_n the mode's wall height (a damping force growing with the square
    // of the velocity: breaking and separation at the wall at large amplitudes;
    // the equivalent linear ratio of a cycle of height amplitude A is
    // 8/(3 pi) drag_damping A / R). Surface models, pmsd height.
    double drag_damping = 0.0;
    // The height at the four wall points on the liquid frame's x and y axes
    // instead of the largest around the wall (surface models).
    bool axis_heights = false;
    // Adds the quasi-static height of the modes above N that the model leaves
    // out (static correction): the linear wall height of a steady specific
    // force is R |f_perp| / f_z, of which mode n carries 2 / (xi_n^2 - 1)
    // (the shares sum to 1 over all modes); modes above N (> 7 Hz in these
    // containers) follow the motion quasi-statically, so their share
    // (1 - sum_{n<=N}) is added with the direction of f_perp in the liquid's
    // frame. Surface models with the pmsd height map.
    bool static_correction = false;
    // Residual height [m] added to the estimate (after height_gain): the
    // surface motion that the records carry at rest and on top of every
    // response, and that no model of the commanded motion produces (robot
    // vibration, meniscus, camera noise); at a peak it adds at its worst phase.
    double residual_height = 0.0;
    double rate_hz = 1000.0;
    double rest = -1.0;  // seconds after the motion; < 0: half the motion duration
    // Run the fixed-point twin (slosh_estimator_q31.h) instead of the double
    // estimator; its scaling is designed from the container and the largest
    // excitation of this motion (PMD and PEN only).
    bool fixed_point = false;
    // Run the controller tick's multirate estimator (slosh_multirate.h, or its
    // fixed-point twin with fixed_point) with the tick's schedule for the model
    // instead of RK4 at every sample: what the tick predicts, for comparisons.
    bool multirate = false;
    // With multirate: this schedule (and its method) instead of the tick's.
    const slosh_multirate_schedule *schedule = nullptr;
    // Container wall height above its base [m] (> fill height), 0 if unknown:
    // with the fill height it sets the trace's height limit (slosh_height_limit).
    double rim_height = 0.0;
};

struct HeightTrace {
    std::vector<double> t;
    std::vector<double> eta;                // total height [m]
    std::vector<std::vector<double>> mode;  // [mode][sample] per-mode map values [m]
    double motion_end = 0;                  // time the motion ends (rest begins)
    double limit = 0;                       // slosh_height_limit: heights above it are out of range [m]
};

struct TraceSummary {
    double max_motion = 0;  // max eta for t <= motion_end
    double max_rest = 0;    // max eta for t > motion_end
    double mean_rest = 0;
    size_t beyond = 0;        // samples with eta above tr.limit (out of the models' range or above the rim)
    double first_beyond = 0;  // time of the first of them [s]
};

struct EstimateError : InputError {
    using InputError::InputError;
};

// Steps of a run over `span` seconds at `rate_hz` (samples = steps + 1),
// checked in double before any cast: EstimateError naming `what` when the
// rate is not positive with a finite step, the span not finite and >= 0, or
// the samples beyond kMaxSamples (limits.hpp).
long checked_sample_count(double span, double rate_hz, const std::string &what);

// Excitation at any time t in [t0, t1] (the caller interpolates as it likes).
using ExcitationFn = std::function<slosh_excitation(double t)>;

// Precomputes the excitation of every sample and interpolates linearly;
// holds the final pose at rest after the last sample.
ExcitationFn sampled_excitation(const Motion &m, double g);

// With s.fixed_point the excitation is sampled first, its bounds feed
// slosh_qdesign_estimator, and the fixed-point estimator runs on the
// range-checked samples; heights are converted back to metres.
HeightTrace run_estimator(const ExcitationFn &exc, double t0, double motion_end, double t_end,
                     const slosh_params &params, const EstimateSettings &s);

// True where a height is above the trace's limit (an estimate no model stands for).
inline bool out_of_range(const HeightTrace &tr, size_t i) { return tr.limit > 0 && tr.eta[i] > tr.limit; }

// Convenience: a sampled motion with s.rest after it.
HeightTrace estimate_motion(const Motion &m, const slosh_params &params, const EstimateSettings &s);

TraceSummary summarize(const HeightTrace &tr);

}  // namespace slosh
