/*
 * slosh_scenario_f32.h - data of the float images' built-in scenario, written
 * by `slosh fixed-config --float-out` from the one definition of the scenario
 * (host_tools/lib/line_scenario.cpp) into firmware/generated/slosh_scenario_f32.c
 * (regenerate, never edit). Exact in the double build as well.
 */
#ifndef SLOSH_SCENARIO_F32_H
#define SLOSH_SCENARIO_F32_H

#include "slosh/slosh_ctrl.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const slosh_ctrl_config slosh_scenario_f32_config;
extern const slosh_setpoint slosh_scenario_f32_line;

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SCENARIO_F32_H */
