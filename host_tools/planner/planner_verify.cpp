// planner_verify.cpp - nonlinear re-simulation of a plan (see header).
#include "planner_verify.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimate_run.hpp"

namespace slosh {
namespace planner {

namespace {

// The motion of container i at `rate` from 0 to the first sample at or after T.
template <class TrayAt>
Motion sample_motion(const PlanProblem &p, const TrayAt &tray_at, double T, int i, double rate)
{
    const long n = static_cast<long>(std::ceil(T * rate - 1e-9));
    Motion m;
    m.kind = RotationKind::Scara;
    m.samples.reserve(static_cast<size_t>(n + 1));
    for (long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) / rate;
        const TrayState tr = tray_at(t);
        const ContainerState c = p.container(tr, i);
        MotionSample s;
        s.t = t;
        s.pos = c.r;
        s.vel = c.v;
        s.acc = c.a;
        s.angle = tr.theta;
        s.rate = tr.dtheta;
        s.accel = tr.ddtheta;
        m.samples.push_back(s);
    }
    return m;
}

template <class MotionOf>
std::vector<Verified> verify_motions(const PlanProblem &p, const MotionOf &motion_of, double t_end, double rate)
{
    slosh_params params;
    if (slosh_params_compute(&p.spec().container, 3, &params) < 0)
        throw std::invalid_argument("verify: container outside the model's ranges");
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rate_hz = rate;
    const double period = 2.0 * 3.14159265358979323846 / params.mode[0].omega;
    s.rest = std::max({1.0, 0.5 * t_end, 4.0 * period});
    std::vector<Verified> out;
    for (int i = 0; i < p.spec().tray.n_containers; ++i) {
        const Motion m = motion_of(i);
        const TraceSummary sum = summarize(estimate_motion(m, params, s));
        out.push_back({sum.max_motion, sum.max_rest});
    }
    return out;
}

}  // namespace

// The tray from x (a free rotation law included).
Motion container_motion(const PlanProblem &p, const double *x, int i, double rate)
{
    return sample_motion(p, [&](double t) { return p.tray(x, t); }, x[0], i, rate);
}

Motion container_motion(const PlanProblem &p, const LawFn &law, double T, int i, double rate)
{
    return sample_motion(p, [&](double t) { return p.tray_at(law(t)); }, T, i, rate);
}

std::vector<Verified> verify(const PlanProblem &p, const double *x, double rate)
{
    return verify_motions(p, [&](int i) { return container_motion(p, x, i, rate); }, x[0], rate);
}

std::vector<Verified> verify(const PlanProblem &p, const LawFn &law, double t_end, double rate)
{
    return verify_motions(p, [&](int i) { return container_motion(p, law, t_end, i, rate); }, t_end, rate);
}

}  // namespace planner
}  // namespace slosh
