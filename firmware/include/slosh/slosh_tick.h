/*
 * slosh_tick.h - the controller tick API, float or fixed point at compile
 * time: define SLOSH_TICK_FIXED=1 for the fixed-point build (slosh_ctrl_q31.h,
 * integers only), leave it undefined for the float build (slosh_ctrl.h).
 * Application code (the MCU images) uses only these names:
 *
 *   slosh_tick_ctrl, slosh_tick_setpoint, slosh_tick_output, slosh_tick_session
 *   slosh_tick_step(ctrl, setpoint or NULL, &output) -> status
 *   slosh_tick_session_init(session, ctrl, timeout_ticks)
 *   slosh_tick_session_step(session, frame or NULL, &output) -> status
 *   slosh_tick_put_output(&output, tick, &frame)
 *   SLOSH_TICK_MOVING (flag)
 *
 * Both builds have the same fields, flags, status codes and wire layout; the
 * values are SI floats or the raw integers documented in slosh_ctrl_q31.h.
 */
#ifndef SLOSH_TICK_H
#define SLOSH_TICK_H

#if defined(SLOSH_TICK_FIXED) && SLOSH_TICK_FIXED
#include "slosh/slosh_session_q31.h"
typedef slosh_ctrl_q31 slosh_tick_ctrl;
typedef slosh_setpoint_q31 slosh_tick_setpoint;
typedef slosh_ctrl_q31_output slosh_tick_output;
typedef slosh_session_q31 slosh_tick_session;
#define slosh_tick_step slosh_ctrl_q31_step
#define slosh_tick_session_init slosh_session_q31_init
#define slosh_tick_session_step slosh_session_q31_tick
#define slosh_tick_put_output slosh_link_q31_put_output
#define SLOSH_TICK_BUILD "fixed"
#else
#include "slosh/slosh_session.h"
typedef slosh_ctrl slosh_tick_ctrl;
typedef slosh_setpoint slosh_tick_setpoint;
typedef slosh_ctrl_output slosh_tick_output;
typedef slosh_session slosh_tick_session;
#define slosh_tick_step slosh_ctrl_step
#define slosh_tick_session_init slosh_session_init
#define slosh_tick_session_step slosh_session_tick
#define slosh_tick_put_output slosh_link_put_output
#define SLOSH_TICK_BUILD "float"
#endif

#define SLOSH_TICK_MOVING SLOSH_CTRL_MOVING /* one flag set for both builds (slosh_ctrl_flags.h) */

#endif /* SLOSH_TICK_H */
