/* scenario_law_float.c - the float images' built-in law (see scenario_law.h). */
#include "scenario_law.h"

#include "slosh/slosh_builtin_law_f32.h"

static slosh_law_bounds bounds;
static int checked;

slosh_status scenario_law_check(void)
{
    const slosh_status st = slosh_law_check(&slosh_builtin_law_f32, &bounds);
    checked = st == SLOSH_OK;
    return st;
}

slosh_status scenario_law_init(slosh_tick_ctrl *c) { return slosh_ctrl_init(c, &slosh_builtin_law_f32_config); }

slosh_status scenario_law_play(slosh_tick_ctrl *c)
{
    if (!checked) return SLOSH_E_STATE;
    return slosh_ctrl_play_checked_law(c, &slosh_builtin_law_f32, &bounds);
}
