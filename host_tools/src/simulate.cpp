// simulate.cpp - estimator driver over a motion (see header).
#include "simulate.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace slosh {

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
            throw SimulationError(os.str());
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

HeightTrace simulate(const ExcitationFn &exc, double t0, double motion_end, double t_end,
                     const slosh_params &params, const EstimateSettings &s)
{
    if (!(s.rate_hz > 0) || !std::isfinite(s.rate_hz)) throw SimulationError("rate must be positive and finite");
    const double dt = 1.0 / s.rate_hz;
    slosh_estimator est;
    slosh_excitation e0 = exc(t0);
    slosh_status st = slosh_estimator_init(&est, &params, &s.config, dt, &e0);
    if (st != SLOSH_OK) throw SimulationError(std::string("estimator init: ") + slosh_status_str(st));
    HeightTrace tr;
    tr.motion_end = motion_end;
    tr.mode.assign(static_cast<size_t>(params.n_modes), {});
    const long n = static_cast<long>(std::floor((t_end - t0) * s.rate_hz + 1e-9));
    tr.t.reserve(static_cast<size_t>(n + 1));
    tr.eta.reserve(static_cast<size_t>(n + 1));
    for (auto &v : tr.mode) v.reserve(static_cast<size_t>(n + 1));
    for (long k = 0; k <= n; ++k) {
        const double t = t0 + static_cast<double>(k) * dt;
        if (k > 0) {
            const slosh_excitation e = exc(t);
            st = slosh_estimator_step(&est, &e);
            if (st != SLOSH_OK) {
                std::ostringstream os;
                os << "estimator step at t = " << t << " s: " << slosh_status_str(st);
                throw SimulationError(os.str());
            }
        }
        double eta, eta_mode[SLOSH_MAX_MODES];
        st = slosh_estimator_height(&est, &eta, eta_mode);
        if (st != SLOSH_OK) {
            std::ostringstream os;
            os << "height at t = " << t << " s: " << slosh_status_str(st);
            throw SimulationError(os.str());
        }
        tr.t.push_back(t);
        tr.eta.push_back(eta);
        for (int m = 0; m < params.n_modes; ++m) tr.mode[static_cast<size_t>(m)].push_back(eta_mode[m]);
    }
    return tr;
}

HeightTrace simulate_motion(const Motion &m, const slosh_params &params, const EstimateSettings &s)
{
    if (m.samples.size() < 2) throw SimulationError("motion needs at least two samples");
    const double t0 = m.samples.front().t, t1 = m.samples.back().t;
    const double rest = s.rest < 0 ? 0.5 * (t1 - t0) : s.rest;
    return simulate(sampled_excitation(m, params.container.gravity), t0, t1, t1 + rest, params, s);
}

TraceSummary summarize(const HeightTrace &tr)
{
    TraceSummary s;
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < tr.t.size(); ++i) {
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
