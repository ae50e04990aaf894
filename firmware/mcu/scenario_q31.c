/* scenario_q31.c - built-in scenario of the fixed-point images (see scenario.h). */
#include "scenario.h"

#include "slosh/slosh_scenario_q31.h"

slosh_status scenario_init(slosh_tick_ctrl *c) { return slosh_ctrl_q31_init(c, &slosh_scenario_q31_config); }

const slosh_tick_setpoint *scenario_line(void) { return &slosh_scenario_q31_line; }

int scenario_output_ok(const slosh_tick_output *o)
{
    (void)o;
    return 1;
}

int scenario_at_target(const slosh_tick_output *o)
{
    /* 10 um in level-0 units */
    const int64_t tol = (int64_t)10 << slosh_scenario_q31_config.lin_fmt.level_shift[0];
    const int64_t err = ((int64_t)o->centre[0] - slosh_scenario_q31_line.target[0]) * 1000000;
    return err < tol && err > -tol;
}

uint32_t scenario_eta_um(const slosh_tick_output *o, int pen)
{
    const int64_t eta = pen ? o->eta_pen : o->eta_pmd;
    return eta > 0 ? (uint32_t)((eta * 1000000) >> slosh_scenario_q31_config.lin_fmt.level_shift[0]) : 0u;
}
