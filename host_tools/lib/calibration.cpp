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
// tests/data/calibration_fit.json).
// Structure (no constant): PMD N = 3 on the liquid's frame with viscous
// dragging at the thesis' spin-up time t99 = R^2/nu; the height taken at the
// wall points on the frame's x and y axes, where the experiments' two cameras
// see the wall, instead of the largest around the wall; the static
// correction: the quasi-static height of the modes above N, (1 - sum_{n<=3}
// 2/(xi_n^2 - 1)) R f_perp / f_z = 6.2 % of the flat tilted surface, which the
// three modes leave out; damping ratios of eq. 17 unscaled (K = 1: the decay
// measured at rest is of that order). Four constants, each with a physical
// meaning:
//   spin_damping B   zeta_n + B |w_z| / omega_n: the container's wall turning
//                    under a liquid that does not turn with it (t99 = R^2/nu is
//                    thousands of seconds) sweeps its boundary layer through the
//                    waves and damps them in proportion to the relative spin
//   drag_damping D   zeta_n + D |d eta_n/dt| / (omega_n R): a damping force that
//                    grows with the square of the wave's velocity (breaking and
//                    separation at large amplitudes): the equivalent ratio of a
//                    cycle of height amplitude A is 8/(3 pi) D A / R, 0.28 at
//                    A = 20 mm with D = 0.8, the order of the fastest decays the
//                    records show after the largest waves
//   height_gain G    the wall height over the modal map: run-up of the wave at
//                    the wall that the linear map leaves out (fitted to 1: none)
//   residual c       eta -> G eta + c: the surface motion the records carry at
//                    rest and on top of every response, 1-3 mm where the models
//                    predict none (robot vibration, meniscus, the cameras'
//                    noise; before the motion the records read 0.2-1.6 mm); at
//                    a peak it adds at its worst phase
// Fit on all 24 runs (objective: mean |eps| + 0.5 mean |lambda| + 5 per point
// of conservative fraction below 90 %, grid in the script): mean |eps| 5.34 %,
// mean |lambda| 6.09 %, eps >= -2 % on 22 of 24 runs; held out (leave one
// family out, pooled): 5.39 %, 6.21 %, 22 of 24. Both meet the goal (6 %,
// 10 %, 90 %); SCARA RD 6.5 s stays 5 % low.
// The values live in the firmware (slosh_calibration_tick, slosh_estimator.c),
// where they are the controller tick's default PMD estimator.
const CalibratedConstants kCalibrated = {
    "pmd3-axes-viscous-static",
    {
        1.0,                                    // K: eq. 17 as published
        slosh_calibration_tick.height_gain,     // G = 1: no run-up beyond the modal map
        slosh_calibration_tick.spin_damping,    // B = 3: spin damping (the SCARA runs, whose container turns by 270 to 900 deg)
        slosh_calibration_tick.drag_damping,    // D = 0.8: quadratic drag of the waves
        slosh_calibration_tick.residual_height, // c = 1.5 mm: residual height [m]
    },
};

}  // namespace

const CalibratedConstants &calibrated_constants() { return kCalibrated; }

ValidationConfig calibrated_config(const std::string &structure, const CalibratedValues &v)
{
    ValidationConfig c;
    EstimateSettings &s = c.settings;
    if (structure == "pmd3" || structure == "pmd3-viscous" || structure == "pmd3-axes-viscous" ||
        structure == "pmd3-axes-viscous-static") {
        c.n_modes = 3;
        s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
        if (structure != "pmd3") s.liquid = {SLOSH_LIQUID_VISCOUS, 0.0};
        s.axis_heights = structure == "pmd3-axes-viscous" || structure == "pmd3-axes-viscous-static";
        s.static_correction = structure == "pmd3-axes-viscous-static";
    } else if (structure == "pen1-tan-xy") {
        c.n_modes = 1;
        s.config = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN_XY, 0.0, 1};
    } else {
        throw std::invalid_argument("unknown calibrated structure " + structure);
    }
    s.damping_scale = v.damping_scale;
    s.height_gain = v.height_gain;
    s.spin_damping = v.spin_damping;
    s.drag_damping = v.drag_damping;
    s.residual_height = v.residual_height;
    c.label = "calibrated";
    return c;
}

ValidationConfig calibrated_validation_config()
{
    return calibrated_config(kCalibrated.structure, kCalibrated.values);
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
