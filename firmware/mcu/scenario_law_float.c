/* scenario_law_float.c - the float PIL image's built-in law (see scenario_law.h). */
#include "scenario_law.h"

#include "slosh/slosh_builtin_law_f32.h"

slosh_status scenario_law_init(slosh_tick_ctrl *c) { return slosh_ctrl_init(c, &slosh_builtin_law_f32_config); }

slosh_status scenario_law_play(slosh_tick_ctrl *c) { return slosh_ctrl_play_law(c, &slosh_builtin_law_f32); }
