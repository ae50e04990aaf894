/* scenario_float.c - built-in scenario of the float images (see scenario.h). */
#include "scenario.h"

#include "slosh/slosh_scenario_f32.h"

slosh_status scenario_init(slosh_tick_ctrl *c) { return slosh_ctrl_init(c, &slosh_scenario_f32_config); }

const slosh_tick_setpoint *scenario_line(void) { return &slosh_scenario_f32_line; }

int scenario_output_ok(const slosh_tick_output *o)
{
    const slosh_real *p = &o->position[0];
    const slosh_real *end = &o->eta_pen + 1;
    for (; p < end; ++p)
        if (!slosh_isfinite(*p)) return 0;
    return 1;
}

int scenario_at_target(const slosh_tick_output *o)
{
    const float err = o->centre[0] - slosh_scenario_f32_line.target[0];
    return err < SLOSH_R(1e-5) && err > SLOSH_R(-1e-5);
}

uint32_t scenario_eta_um(const slosh_tick_output *o, int pen)
{
    const float eta = pen ? o->eta_pen : o->eta_pmd;
    return eta > 0.0f ? (uint32_t)(eta * 1e6f) : 0u;
}
