// planner_builtin.cpp - the MCU images' built-in planned law (see header).
#include "planner_builtin.hpp"

#include <sstream>
#include <stdexcept>

#include "planner_output.hpp"

namespace slosh {
namespace planner {

const char *const kBuiltinLawCommand =
    "build/host/bin/slosh law --builtin --c-source firmware/generated/slosh_builtin_law_f32.c "
    "--c-source-q31 firmware/generated/slosh_builtin_law_q31.c";

PlanSpec builtin_law_spec()
{
    PlanSpec s;
    s.path = Path::line(0.5, {1, 0, 0});
    slosh_container_water(&s.container, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
    s.tray.n_containers = 1;
    s.tray.theta0 = 0;
    s.tray.theta_end = 3.14159265358979323846;
    s.model = PlanModel::Pmd;
    s.pmd_modes = 3;
    s.eta_max = 0.020;
    s.jerk_weight = 1e-4;
    return s;
}

BuiltinLaw builtin_law()
{
    BuiltinLaw b;
    b.spec = builtin_law_spec();
    const SolveOptions opt;
    b.result = plan(b.spec, opt);
    if (!b.result.verified) throw std::runtime_error("the built-in law does not verify");
    const PlanProblem p(b.spec, b.result.eta_plan, b.result.residual_plan, b.result.steps);
    std::ostringstream os;
    write_law_csv(os, p, b.result.x.data(), opt.verify_rate);
    b.law_csv = os.str();
    return b;
}

}  // namespace planner
}  // namespace slosh
