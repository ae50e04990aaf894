/* scenario_float.c - built-in scenario of the float images (see scenario.h). */
#include "scenario.h"

static const slosh_setpoint line = {
    {0.5f, 0.0f, 0.0f}, 3.14159265f, {1.0f, 3.0f, 30.0f, 0.0f}, {6.0f, 20.0f, 300.0f, 0.0f}, 1};

slosh_status scenario_init(slosh_tick_ctrl *c)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049f, 0.078f);
    slosh_ctrl_config_default(&cfg, &water);
    return slosh_ctrl_init(c, &cfg);
}

const slosh_tick_setpoint *scenario_line(void) { return &line; }

int scenario_output_ok(const slosh_tick_output *o)
{
    const float *p = &o->position[0];
    const float *end = &o->eta_pen + 1;
    for (; p < end; ++p)
        if (!slosh_isfinite(*p)) return 0;
    return 1;
}

int scenario_at_target(const slosh_tick_output *o)
{
    const float err = o->centre[0] - line.target[0];
    return err < 1e-5f && err > -1e-5f;
}

uint32_t scenario_eta_um(const slosh_tick_output *o, int pen)
{
    const float eta = pen ? o->eta_pen : o->eta_pmd;
    return eta > 0.0f ? (uint32_t)(eta * 1e6f) : 0u;
}
