// estimate_run.cpp - estimator driver over a motion (see header).
#include "estimate_run.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "limits.hpp"
#include "slosh/slosh_multirate.h"
#include "slosh/slosh_multirate_q31.h"
#include "slosh/slosh_qdesign.h"

namespace slosh {

long checked_sample_count(double span, double rate_hz, const std::string &what)
{
    std::ostringstream os;
    os.precision(6);
    if (!(rate_hz > 0) || !std::isfinite(rate_hz) || !std::isfinite(1.0 / rate_hz)) {
        os << what << ": rate " << rate_hz << " Hz must be positive with a finite step";
        throw EstimateError(os.str());
    }
    if (!(span >= 0) || !std::isfinite(span)) {
        os << what << ": time span " << span << " s must be finite and non-negative";
        throw EstimateError(os.str());
    }
    // In double, before any integer cast: span x rate may be far beyond long.
    const double steps = std::floor(span * rate_hz + 1e-9);
    if (!(steps + 1.0 <= kMaxSamples)) {
        os << what << ": " << span << " s at " << rate_hz << " Hz needs " << steps + 1.0
           << " samples, above the limit of " << kMaxSamples << " samples (span x rate) per run";
        throw EstimateError(os.str());
    }
    return static_cast<long>(steps);
}

ExcitationFn sampled_excitation(const Motion &m, double g)
{
    auto times = std::make_shared<std::vector<double>>();
    auto exc = std::make_shared<std::vector<slosh_excitation>>();
    times->reserve(m.samples.size() + 1);
    exc->reserve(m.samples.size() + 1);
    for (size_t i = 0; i < m.samples.size(); ++i) {
        slosh_excitation e;
        const slosh_status st = motion_excitation(m.kind, m.samples[i], g, &e);
        if (st != SLOSH_OK) {
            std::ostringstream os;
            os << "motion sample " << i << " (t = " << m.samples[i].t << "): " << slosh_status_str(st);
            throw EstimateError(os.str());
        }
        times->push_back(m.samples[i].t);
        exc->push_back(e);
    }
    slosh_excitation rest;
    if (!m.samples.empty()) motion_excitation(m.kind, rest_of(m.samples.back()), g, &rest);
    return [times, exc, rest](double t) -> slosh_excitation {
        const auto &T = *times;
        if (T.empty() || t > T.back()) return rest;
        if (t <= T.front()) return exc->front();
        const size_t j = static_cast<size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
        const size_t i = j - 1;
        slosh_excitation out;
        slosh_excitation_lerp(&(*exc)[i], &(*exc)[j], (t - T[i]) / (T[j] - T[i]), &out);
        return out;
    };
}

namespace {

[[noreturn]] void fail_at(const char *what, double t, slosh_status st)
{
    std::ostringstream os;
    os << what << " at t = " << t << " s: " << slosh_status_str(st);
    throw EstimateError(os.str());
}

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// A trace with room for n + 1 samples, its motion end and the container's height limit.
HeightTrace empty_trace(double motion_end, long n, const slosh_params &params, const EstimateSettings &s)
{
    HeightTrace tr;
    tr.motion_end = motion_end;
    tr.limit = slosh_height_limit(&params, s.rim_height);
    tr.mode.assign(static_cast<size_t>(params.n_modes), {});
    tr.t.reserve(static_cast<size_t>(n + 1));
    tr.eta.reserve(static_cast<size_t>(n + 1));
    for (auto &v : tr.mode) v.reserve(static_cast<size_t>(n + 1));
    return tr;
}

const slosh_multirate_schedule *tick_schedule(const EstimateSettings &s)
{
    if (s.schedule != nullptr) return s.schedule;
    return s.config.model == SLOSH_MODEL_PEN ? &slosh_multirate_tick_pen : &slosh_multirate_tick_pmd;
}

slosh_calibration calibration_of(const EstimateSettings &s)
{
    slosh_calibration c = slosh_calibration_off;
    c.spin_damping = s.spin_damping;
    c.drag_damping = s.drag_damping;
    c.static_correction = s.static_correction ? 1 : 0;
    c.axis_heights = s.axis_heights ? 1 : 0;
    c.height_gain = s.height_gain;
    c.residual_height = s.residual_height;
    return c;
}

HeightTrace estimate_q31(const ExcitationFn &exc, double t0, double motion_end, long n, double dt,
                         const slosh_params &params, const EstimateSettings &s)
{
    // First pass: the excitation's bounds for the design (not stored: the
    // excitation is evaluated again in the second pass).
    slosh_qdesign_bounds b{params.container.gravity, 0.0, 0.0};
    for (long k = 0; k <= n; ++k) {
        const slosh_excitation e = exc(t0 + static_cast<double>(k) * dt);
        if (!slosh_excitation_is_finite(&e)) fail_at("excitation", t0 + static_cast<double>(k) * dt, SLOSH_E_NONFINITE);
        b.max_specific_force = std::max(b.max_specific_force, norm3(e.f));
        b.max_omega = std::max(b.max_omega, norm3(e.w));
        b.max_domega = std::max(b.max_domega, norm3(e.dw));
    }
    slosh_estimator_q31_config qc;
    slosh_qdesign_units units;
    slosh_status st = slosh_qdesign_estimator(&params, &s.config, dt, &b, &qc, &units);
    if (st != SLOSH_OK) throw EstimateError(std::string("fixed-point design: ") + slosh_status_str(st));
    slosh_excitation_q31 q;
    const slosh_excitation e0 = exc(t0);
    st = slosh_qdesign_excitation(&units, &e0, &q);
    if (st != SLOSH_OK) fail_at("fixed-point excitation", t0, st);
    slosh_estimator_q31 est;
    slosh_multirate_q31 mr;
    st = s.multirate ? slosh_multirate_q31_init(&mr, &qc, tick_schedule(s), &q) : slosh_estimator_q31_init(&est, &qc, &q);
    if (st != SLOSH_OK) throw EstimateError(std::string("fixed-point estimator init: ") + slosh_status_str(st));
    {
        slosh_liquid_q31 lq;
        st = slosh_qdesign_liquid(&params, &s.liquid, &qc, &units, &lq);
        if (st == SLOSH_OK) st = s.multirate ? slosh_multirate_q31_set_liquid(&mr, &lq) : slosh_estimator_q31_set_liquid(&est, &lq);
        if (st != SLOSH_OK) throw EstimateError(std::string("fixed-point liquid rotation: ") + slosh_status_str(st));
        const slosh_calibration cal = calibration_of(s);
        slosh_calibration_q31 qcal;
        st = slosh_qdesign_calibration(&params, &s.config, &cal, &qc, &units, &qcal);
        if (st == SLOSH_OK)
            st = s.multirate ? slosh_multirate_q31_set_calibration(&mr, &qcal) : slosh_estimator_q31_set_calibration(&est, &qcal);
        if (st != SLOSH_OK) throw EstimateError(std::string("fixed-point calibration: ") + slosh_status_str(st));
    }
    HeightTrace tr = empty_trace(motion_end, n, params, s);
    for (long k = 0; k <= n; ++k) {
        const double t = t0 + static_cast<double>(k) * dt;
        if (k > 0) {
            const slosh_excitation e = exc(t);
            st = slosh_qdesign_excitation(&units, &e, &q);
            if (st != SLOSH_OK) fail_at("fixed-point excitation", t, st);
            st = s.multirate ? slosh_multirate_q31_step(&mr, &q) : slosh_estimator_q31_step(&est, &q);
            if (st != SLOSH_OK) fail_at("fixed-point estimator step", t, st);
        }
        int32_t eta, eta_mode[SLOSH_MAX_MODES];
        st = s.multirate ? slosh_multirate_q31_height(&mr, &eta, eta_mode) : slosh_estimator_q31_height(&est, &eta, eta_mode);
        if (st != SLOSH_OK) fail_at("fixed-point height", t, st);
        tr.t.push_back(t);
        tr.eta.push_back(slosh_qdesign_length_to_m(&units, eta));
        for (int m = 0; m < params.n_modes; ++m)
            tr.mode[static_cast<size_t>(m)].push_back(slosh_qdesign_length_to_m(&units, eta_mode[m]));
    }
    return tr;
}

}  // namespace

namespace {

HeightTrace run_plain(const ExcitationFn &exc, double t0, double motion_end, double t_end, const slosh_params &params,
                      const EstimateSettings &s);

}  // namespace

HeightTrace run_estimator(const ExcitationFn &exc, double t0, double motion_end, double t_end,
                          const slosh_params &params_in, const EstimateSettings &s)
{
    // Host-side only: the damping scale (the parameters) and the vortex gain
    // (after the estimate); the calibrated terms are the firmware estimator's
    // (slosh_calibration, slosh_estimator.h), checked there.
    const bool host_neutral = s.damping_scale == 1.0 && s.vortex_gain == 0.0;
    if (host_neutral) return run_plain(exc, t0, motion_end, t_end, params_in, s);
    if (!(s.damping_scale > 0) || !std::isfinite(s.damping_scale) || !(s.vortex_gain >= 0) ||
        !std::isfinite(s.vortex_gain))
        throw EstimateError("calibration: the damping scale must be positive, the vortex gain finite and >= 0");
    slosh_params params = params_in;
    for (int n = 0; n < params.n_modes; ++n) params.mode[n].zeta *= s.damping_scale;
    HeightTrace tr = run_plain(exc, t0, motion_end, t_end, params, s);
    const double R = params.container.radius, g = params.container.gravity;
    for (size_t k = 0; k < tr.t.size(); ++k) {
        const double wz = exc(tr.t[k]).w[2];
        tr.eta[k] += s.vortex_gain * R * R * wz * wz / (4.0 * g);
    }
    return tr;
}

namespace {

std::string calibration_error(slosh_status st)
{
    if (st == SLOSH_E_UNSUPPORTED)
        return "calibration: the drag damping and the static correction need a surface model (pmd, pmsd, lmsd) with "
               "the pmsd height, axis heights a surface model";
    return std::string("calibration: the spin and drag damping and the residual height must be finite and >= 0, the "
                       "height gain positive (") +
           slosh_status_str(st) + ")";
}

HeightTrace run_plain(const ExcitationFn &exc, double t0, double motion_end, double t_end, const slosh_params &params,
                      const EstimateSettings &s)
{
    const slosh_calibration cal = calibration_of(s);
    slosh_status st = slosh_calibration_check(&cal, &s.config);
    if (st != SLOSH_OK) throw EstimateError(calibration_error(st));
    const long n = checked_sample_count(t_end - t0, s.rate_hz, "simulation");
    const double dt = 1.0 / s.rate_hz;
    if (s.fixed_point) return estimate_q31(exc, t0, motion_end, n, dt, params, s);
    slosh_estimator est;
    slosh_multirate mr;
    slosh_excitation e0 = exc(t0);
    const slosh_multirate_schedule *sched = tick_schedule(s);
    st = !s.multirate ? slosh_estimator_init(&est, &params, &s.config, dt, &e0)
         : sched->method == SLOSH_MULTIRATE_EXPONENTIAL
             ? slosh_multirate_exponential_init(&mr, &params, &s.config, dt, sched, &e0)
             : slosh_multirate_init(&mr, &params, &s.config, dt, sched, &e0);
    if (st != SLOSH_OK) throw EstimateError(std::string("estimator init: ") + slosh_status_str(st));
    // (the exponential method has the published models only: its setters refuse)
    st = s.multirate ? slosh_multirate_set_liquid(&mr, &s.liquid) : slosh_estimator_set_liquid(&est, &s.liquid);
    if (st != SLOSH_OK) throw EstimateError(std::string("liquid rotation: ") + slosh_status_str(st));
    st = s.multirate ? slosh_multirate_set_calibration(&mr, &cal) : slosh_estimator_set_calibration(&est, &cal);
    if (st != SLOSH_OK) throw EstimateError(calibration_error(st));
    HeightTrace tr = empty_trace(motion_end, n, params, s);
    for (long k = 0; k <= n; ++k) {
        const double t = t0 + static_cast<double>(k) * dt;
        if (k > 0) {
            const slosh_excitation e = exc(t);
            st = s.multirate ? slosh_multirate_step(&mr, &e) : slosh_estimator_step(&est, &e);
            if (st != SLOSH_OK) {
                std::ostringstream os;
                os << "estimator step at t = " << t << " s: " << slosh_status_str(st);
                throw EstimateError(os.str());
            }
        }
        double eta, eta_mode[SLOSH_MAX_MODES];
        st = s.multirate ? slosh_multirate_height(&mr, &eta, eta_mode) : slosh_estimator_height(&est, &eta, eta_mode);
        if (st != SLOSH_OK) {
            std::ostringstream os;
            os << "height at t = " << t << " s: " << slosh_status_str(st);
            if (st == SLOSH_E_RANGE && cal.static_correction) os << " (static correction: vertical specific force below 0.1 g)";
            throw EstimateError(os.str());
        }
        tr.t.push_back(t);
        tr.eta.push_back(eta);
        for (int m = 0; m < params.n_modes; ++m) tr.mode[static_cast<size_t>(m)].push_back(eta_mode[m]);
    }
    return tr;
}

}  // namespace

HeightTrace estimate_motion(const Motion &m, const slosh_params &params, const EstimateSettings &s)
{
    if (m.samples.size() < 2) throw EstimateError("motion needs at least two samples");
    const double t0 = m.samples.front().t, t1 = m.samples.back().t;
    const double rest = s.rest < 0 ? 0.5 * (t1 - t0) : s.rest;
    // Bound the motion's span first (its samples are precomputed), then with the rest.
    checked_sample_count(t1 - t0, s.rate_hz, "motion");
    checked_sample_count((t1 - t0) + rest, s.rate_hz, "motion with its rest");
    return run_estimator(sampled_excitation(m, params.container.gravity), t0, t1, t1 + rest, params, s);
}

TraceSummary summarize(const HeightTrace &tr)
{
    TraceSummary s;
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < tr.t.size(); ++i) {
        if (out_of_range(tr, i) && s.beyond++ == 0) s.first_beyond = tr.t[i];
        if (tr.t[i] <= tr.motion_end + 1e-12) {
            s.max_motion = std::max(s.max_motion, tr.eta[i]);
        } else {
            s.max_rest = std::max(s.max_rest, tr.eta[i]);
            sum += tr.eta[i];
            ++n;
        }
    }
    s.mean_rest = n ? sum / static_cast<double>(n) : 0.0;
    return s;
}

}  // namespace slosh
