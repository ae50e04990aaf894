/* scenario_law_q31.c - the fixed-point PIL image's built-in law (see scenario_law.h). */
#include "scenario_law.h"

#include "slosh/slosh_builtin_law_q31.h"

slosh_status scenario_law_init(slosh_tick_ctrl *c) { return slosh_ctrl_q31_init(c, &slosh_builtin_law_q31_config); }

slosh_status scenario_law_play(slosh_tick_ctrl *c) { return slosh_ctrl_q31_play_law(c, &slosh_builtin_law_q31); }
