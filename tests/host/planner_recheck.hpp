// planner_recheck.hpp - the planner tests' independent check of a plan: every
// container's base-centre motion re-simulated by the double firmware estimator
// (PMD N = 3, PMSD height map, RK4 at 1 kHz, 2 s of rest after the motion, as
// `slosh estimate --motion` runs it), its peak within eta_max during the motion
// and within 0.2 eta_max after it.
#pragma once

#include <gtest/gtest.h>

#include "estimate_run.hpp"
#include "planner.hpp"
#include "planner_verify.hpp"

namespace slosh {
namespace planner {

// spec: the problem the plan was solved on (its path and planning model).
inline void expect_every_container_holds(const PlanSpec &spec, const PlanResult &r)
{
    const PlanProblem p(spec, r.eta_plan, r.residual_plan, r.steps);
    slosh_params par;
    ASSERT_GE(slosh_params_compute(&spec.container, 3, &par), 0);
    EstimateSettings s;
    s.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    s.rest = 2.0;
    for (int i = 0; i < spec.tray.n_containers; ++i) {
        const TraceSummary sum = summarize(estimate_motion(container_motion(p, r.x.data(), i, 1000.0), par, s));
        EXPECT_LE(sum.max_motion, spec.eta_max) << "container " << i + 1;
        EXPECT_LE(sum.max_rest, 0.2 * spec.eta_max) << "container " << i + 1;
    }
}

}  // namespace planner
}  // namespace slosh
