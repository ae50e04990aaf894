/*
 * scenario.h - the MCU images' built-in configuration and scenario, for the
 * float build (scenario_float.c) and the fixed build (scenario_q31.c, whose
 * data come from firmware/generated/slosh_scenario_q31.c): a container of
 * radius 49 mm filled 78 mm, rotation centre at the first-mode pendulum
 * mass, and the tilt paper's straight line (0.5 m along x while turning
 * 180 deg, limits 1 m/s, 3 m/s^2, 30 m/s^3 and 6 rad/s, 20 rad/s^2,
 * 300 rad/s^3, tilt compensation on).
 */
#ifndef SLOSH_MCU_SCENARIO_H
#define SLOSH_MCU_SCENARIO_H

#include <stdint.h>

#include "slosh/slosh_tick.h"

/* Initialises the controller with the built-in configuration. */
slosh_status scenario_init(slosh_tick_ctrl *c);

/* The line move's setpoint. */
const slosh_tick_setpoint *scenario_line(void);

/* 1 if every output value is finite (always, in the fixed build). */
int scenario_output_ok(const slosh_tick_output *o);

/* 1 if the rotation centre is within 10 um of the line's end. */
int scenario_at_target(const slosh_tick_output *o);

/* Predicted heights in micrometres (PMD, PEN-tan). */
uint32_t scenario_eta_um(const slosh_tick_output *o, int pen);

#endif /* SLOSH_MCU_SCENARIO_H */
