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
//   damping_scale K  every mode's damping ratio (paper eq. 17) times K
//   height_gain G    the wall height over the modal height map: run-up of the
//                    wave at the wall that the linear map leaves out
//   spin_damping B   zeta_n + B |w_z| / omega_n: the container's wall turning
//                    under a liquid that does not turn with it (t99 = R^2/nu is
//                    thousands of seconds) sweeps its boundary layer through the
//                    waves and damps them in proportion to the relative spin
// Structure (no constant): PMD N = 3 on the liquid's frame with viscous
// dragging at the thesis' spin-up time t99 = R^2/nu, its height taken at the
// wall points on the frame's x and y axes, where the experiments' two cameras
// see the wall, instead of the largest around the wall. Fit on all 24 runs
// (objective: mean |eps| + 0.5 mean |lambda| + 5 per point of conservative
// fraction below 90 %): mean |eps| 7.30 %, mean |lambda| 16.21 %, eps >= -2 %
// on 22 of 24 runs; held out (leave one family out): 9.70 %, 17.02 %, 20 of
// 24. Better than the published models on eps (best 9.98 %) and safer (92 %
// against 88 %), but it does NOT reach the goal (6 %, 10 %): SCARA RD 6.5 s
// stays 6 % low and lambda is not improved.
const CalibratedConstants kCalibrated = {
    "pmd3-axes-viscous", SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 3, SLOSH_LIQUID_VISCOUS, true,
    2.0,  // K: the rest-phase heights want twice eq. 17's damping (the measured decay at
          //    rest, slosh validate --standard, scatters around 0.7 x eq. 17)
    1.1,  // G: wall run-up 10 % above the modal map (keeps the RD runs on the safe side)
    2.0,  // B: spin damping (the LE and TRD SCARA runs, whose container turns by 900 and 270 deg)
};

}  // namespace

const CalibratedConstants &calibrated_constants() { return kCalibrated; }

ValidationConfig calibrated_config(const std::string &structure, double K, double G, double B)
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
    s.spin_damping = B;
    c.label = "calibrated";
    return c;
}

ValidationConfig calibrated_validation_config()
{
    const CalibratedConstants &k = kCalibrated;
    return calibrated_config(k.structure, k.damping_scale, k.height_gain, k.spin_damping);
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
