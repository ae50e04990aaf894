// validation.hpp - estimators against measured sloshing heights.
//
// A data folder holds one sub-folder per experiment with motion.csv (the
// commanded container motion), measured.csv (t,eta) and meta.json (kind,
// duration T, radius, height); see tests/data/validation/README.md.
// Accuracy indices as the paper defines them (eqs. 63-64):
//   eps    = (max eta_model - max |eta_meas|) / max |eta_meas| * 100, over [0, T]
//   lambda = int_T^1.5T (eta_model - |eta_meas|) dt / int_0^T |eta_meas| dt * (T / 0.5T) * 100
// Integrals use the trapezoid rule on the measured samples, with the model
// interpolated linearly at the measured times.
#pragma once

#include <string>
#include <vector>

#include "estimate_run.hpp"

namespace slosh {

struct ValidationConfig {
    std::string label;  // e.g. "PMD N=3"
    EstimateSettings settings;
    int n_modes = 3;
};

struct AccuracyIndices {
    double eps = 0, lambda = 0;
    double peak_model = 0, peak_measured = 0;  // [m], over [0, T]
};

struct ValidationRun {
    std::string name, kind;
    double duration = 0, radius = 0, height = 0;
    AccuracyIndices idx;
    HeightTrace trace;                     // model
    std::vector<double> meas_t, meas_eta;  // |measured|
};

// Sub-folders of dir that hold a meta.json, sorted by name. Throws if none.
std::vector<std::string> list_validation_runs(const std::string &dir);

AccuracyIndices accuracy_indices(const HeightTrace &model, const std::vector<double> &meas_t,
                                 const std::vector<double> &meas_abs, double T);

ValidationRun validate_run(const std::string &run_dir, const ValidationConfig &cfg);

// The configurations the paper reports: PMD N = 1, 2, 3 and PEN-tan.
std::vector<ValidationConfig> standard_validation_configs();

}  // namespace slosh
