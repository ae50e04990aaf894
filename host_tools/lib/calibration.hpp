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

// The constants of a calibrated configuration (the names of
// scripts/fit_calibration.py and tests/data/calibration_fit.json).
struct CalibratedValues {
    double damping_scale = 1.0;  // K: every zeta_n (eq. 17) times K
    double height_gain = 1.0;    // G: the height times G
    double spin_damping = 0.0;   // B: zeta_n + B |w_z| / omega_n
    double drag_damping = 0.0;   // D: zeta_n + D |d eta_n/dt| / (omega_n R)
    double residual_height = 0.0;  // c [m]: eta -> G eta + c
};

struct CalibratedConstants {
    const char *structure;  // the grid's structure name (scripts/fit_calibration.py)
    CalibratedValues values;
};

// The constants of `--preset calibrated`.
const CalibratedConstants &calibrated_constants();

// The settings (and mode count) of a structure name with its constants;
// throws std::invalid_argument for an unknown structure. Structures:
//   pmd3                      PMD N = 3 (published)
//   pmd3-viscous              with viscous dragging (t99 = R^2/nu)
//   pmd3-axes-viscous         and the heights at the wall points on the liquid frame's x/y axes
//   pmd3-axes-viscous-static  and the static correction of the modes above N (EstimateSettings)
//   pen1-tan-xy               PEN-tan-xy
ValidationConfig calibrated_config(const std::string &structure, const CalibratedValues &v);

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
