// calibration.hpp - the calibrated estimator and the models shown beside the
// published ones by `slosh validate --standard`.
//
// The calibrated estimator is a published model structure plus at most four
// global constants (no per-run constant), each with a physical meaning; they
// live in calibration.cpp (kCalibrated) and were fitted by
// scripts/fit_calibration.py to the 24 measured runs with leave-one-family-out
// cross-validation (tests/data/calibration_fit.json holds the figures).
#pragma once

#include <string>
#include <vector>

#include "validation.hpp"

namespace slosh {

struct CalibratedConstants {
    const char *structure;  // the grid's structure name (scripts/fit_calibration.py)
    slosh_model_kind model;
    slosh_height_formula formula;
    int n_modes;
    slosh_liquid_rotation liquid;
    bool axis_heights;
    double damping_scale;  // K
    double height_gain;    // G
    double spin_damping;   // B
};

// The constants of `--preset calibrated`.
const CalibratedConstants &calibrated_constants();

// The settings (and mode count) of a structure name with constants K, G, B;
// throws std::invalid_argument for an unknown structure.
ValidationConfig calibrated_config(const std::string &structure, double K, double G, double B);

// --preset calibrated.
ValidationConfig calibrated_validation_config();

// The thesis' rotation variants of PMD N=3 (viscous: NL_vd, none: NL_p) and
// the calibrated estimator: the new rows of `slosh validate --standard`.
std::vector<ValidationConfig> fidelity_validation_configs();

// Decay at rest: the measured damping ratio of mode 1 from the rest phase
// [T, min(T + span, end of record)] of a run: the half-amplitude of |eta| in
// windows of one mode-1 period, ln of it fitted linearly against time,
// zeta = -slope / omega_1. NaN when fewer than three windows stand above
// the noise floor (0.5 mm).
struct RestDecay {
    double zeta_measured = 0;  // NaN if not measurable
    double log_decrement = 0;  // 2 pi zeta / sqrt(1 - zeta^2)
    int windows = 0;
};
RestDecay measured_rest_decay(const ValidationRun &run, double omega1, double span = 4.0);

}  // namespace slosh
