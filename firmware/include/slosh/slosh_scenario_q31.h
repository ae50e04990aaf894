/*
 * slosh_scenario_q31.h - data of the fixed-point images' built-in scenario,
 * designed on the host and written by `slosh fixed-config` into
 * firmware/generated/slosh_scenario_q31.c (regenerate, never edit).
 */
#ifndef SLOSH_SCENARIO_Q31_H
#define SLOSH_SCENARIO_Q31_H

#include "slosh/slosh_ctrl_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const slosh_ctrl_q31_config slosh_scenario_q31_config;
extern const slosh_setpoint_q31 slosh_scenario_q31_line;

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_SCENARIO_Q31_H */
