// calibration.cpp - the calibrated estimator's constants and the new validation rows (see header).
#include "calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slosh {

namespace {

// The calibrated estimator: fitted by scripts/fit_calibration.py (the grid,
// the objective and the cross-validation are there; its output is
// tests/data/calibration_fit.json). Every constant has a physical meaning:
//   damping_scale K  every mode's damping ratio (paper eq. 17) times K: the
//                    decay at rest that the measured records show
//   height_gain G    the wall height over the modal height map: run-up of the
//                    wave at the wall that the linear map leaves out
//   vortex_gain C    C R^2 w_z^2 / (4 g): the share of the container's spin the
//                    free surface takes up as a forced vortex (C = 1: all of it)
// Structure (no constant): PMD N = 3 on the liquid's frame with viscous
// dragging at the thesis' spin-up time t99 = R^2/nu (the liquid hardly turns in
// a run), its height taken at the wall points on the frame's x and y axes,
// where the experiments' two cameras see the wall, instead of the largest
// around the wall. Fit on all 24 runs (objective: mean |eps| + 0.5 mean |lambda|
// + 5 per point of conservative fraction below 90 %): mean |eps| 11.57 %,
// mean |lambda| 15.09 %, eps >= -2 % on 22 of 24 runs; held out (leave one
// family out): 12.71 %, 15.92 %, 20 of 24. This does NOT reach the goal
// (6 %, 10 %, 90 %): the bias is per motion family (SCARA LE +29...+36 %,
// SCARA RD -5...-9 %), which no global constant of this kind removes.
const CalibratedConstants kCalibrated = {
    "pmd3-axes-viscous", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 3, SLOSH_LIQUID_VISCOUS, true,
    2.0,  // K: the rest-phase mean height (lambda) wants twice eq. 17's damping; the measured
          //    decay at rest (slosh validate --standard) scatters around 0.7 x eq. 17
    1.1,  // G: wall run-up 10 % above the modal map (keeps the RD runs on the safe side)
    0.0,  // C: no forced vortex (fitted to 0 of the grid's 0 and 1: the liquid does not spin up)
};

}  // namespace

const CalibratedConstants &calibrated_constants() { return kCalibrated; }

ValidationConfig calibrated_config(const std::string &structure, double K, double G, double C)
{
    ValidationConfig c;
    EstimateSettings &s = c.settings;
    if (structure == "pmd3" || structure == "pmd3-viscous" || structure == "pmd3-axes-viscous") {
        c.n_modes = 3;
        s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
        if (structure != "pmd3") s.liquid = {SLOSH_LIQUID_VISCOUS, 0.0};
        s.axis_heights = structure == "pmd3-axes-viscous";
    } else if (structure == "pen1-tan-xy") {
        c.n_modes = 1;
        s.config = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN_XY, 0.0, 1};
    } else {
        throw std::invalid_argument("unknown calibrated structure " + structure);
    }
    s.damping_scale = K;
    s.height_gain = G;
    s.vortex_gain = C;
    c.label = "calibrated";
    return c;
}

ValidationConfig calibrated_validation_config()
{
    const CalibratedConstants &k = kCalibrated;
    return calibrated_config(k.structure, k.damping_scale, k.height_gain, k.vortex_gain);
}

std::vector<ValidationConfig> fidelity_validation_configs()
{
    std::vector<ValidationConfig> v;
    ValidationConfig vd;
    vd.label = "PMD N=3 vd";
    vd.n_modes = 3;
    vd.settings.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    vd.settings.liquid = {SLOSH_LIQUID_VISCOUS, 0.0};
    v.push_back(vd);
    ValidationConfig p = vd;
    p.label = "PMD N=3 p";
    p.settings.liquid = {SLOSH_LIQUID_NONE, 0.0};
    v.push_back(p);
    v.push_back(calibrated_validation_config());
    return v;
}

RestDecay measured_rest_decay(const ValidationRun &run, double omega1, double span)
{
    RestDecay d;
    d.zeta_measured = std::numeric_limits<double>::quiet_NaN();
    d.log_decrement = d.zeta_measured;
    const double period = 2.0 * M_PI / omega1, T = run.duration;
    const double end = std::min(T + span, run.meas_t.empty() ? T : run.meas_t.back());
    std::vector<double> tw, la;
    for (double a = T; a + period <= end + 1e-12; a += period) {
        double hi = 0;
        int n = 0;
        for (size_t i = 0; i < run.meas_t.size(); ++i)
            if (run.meas_t[i] >= a && run.meas_t[i] < a + period) hi = std::max(hi, run.meas_eta[i]), ++n;
        if (n < 3 || hi < 0.5e-3) continue;
        tw.push_back(a + 0.5 * period);
        la.push_back(std::log(hi));
    }
    d.windows = static_cast<int>(tw.size());
    if (d.windows < 3) return d;
    double mt = 0, ml = 0;
    for (size_t i = 0; i < tw.size(); ++i) mt += tw[i], ml += la[i];
    mt /= static_cast<double>(tw.size());
    ml /= static_cast<double>(tw.size());
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < tw.size(); ++i) sxy += (tw[i] - mt) * (la[i] - ml), sxx += (tw[i] - mt) * (tw[i] - mt);
    const double slope = sxy / sxx;
    d.zeta_measured = -slope / omega1;
    const double z = std::max(-0.99, std::min(0.99, d.zeta_measured));
    d.log_decrement = 2.0 * M_PI * z / std::sqrt(1.0 - z * z);
    return d;
}

}  // namespace slosh
