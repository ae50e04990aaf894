/* scenario_law_q31.c - the fixed-point images' built-in law (see scenario_law.h). */
#include "scenario_law.h"

#include "slosh/slosh_builtin_law_q31.h"

static slosh_law_q31_bounds bounds;
static int checked;

slosh_status scenario_law_check(void)
{
    const slosh_ctrl_q31_config *cfg = &slosh_builtin_law_q31_config;
    const slosh_status st =
        slosh_law_q31_check(&slosh_builtin_law_q31, cfg->lin_fmt.level_shift, cfg->rot_fmt.level_shift, &bounds);
    checked = st == SLOSH_OK;
    return st;
}

slosh_status scenario_law_init(slosh_tick_ctrl *c) { return slosh_ctrl_q31_init(c, &slosh_builtin_law_q31_config); }

slosh_status scenario_law_play(slosh_tick_ctrl *c)
{
    if (!checked) return SLOSH_E_STATE;
    return slosh_ctrl_q31_play_checked_law(c, &slosh_builtin_law_q31, &bounds);
}
