/*
 * slosh_ctrl_q31.h - fixed-point twin of slosh_ctrl.h: the same 1 kHz tick
 * (planners -> tilt law -> base pose -> PMD N = 3 and PEN-tan estimators, the
 * PMD one calibrated or published as designed, slosh_ctrl_estimator) in
 * integers only. Field names, flags, status codes and the order of
 * operations are those of the float tick; values are raw integers in the
 * formats of slosh_ctrl_q31_config:
 *   positions, heights        translation FIR level 0 (lin_fmt.level_shift[0]) [m]
 *   velocities                level 1 [m/s]
 *   accelerations             level 2 [m/s^2]
 *   gamma and its derivatives rotation FIR levels 0..2 [rad, rad/s, rad/s^2]
 *   rot, quat                 Q30
 *   omega, domega             tilt.omega_shift, tilt.domega_shift [rad/s, rad/s^2]
 *   tilt                      binary angle (slosh_fx.h)
 *   limits                    slosh_limits_q31 (FIR levels 1..4)
 * The configuration is designed on the host from a float slosh_ctrl_config
 * (slosh_qdesign_ctrl in slosh_qdesign.h) and, for an MCU image,
 * written out as generated C. Setpoints whose limits exceed the designed
 * ceilings are rejected with SLOSH_E_RANGE (the formats only hold those).
 */
#ifndef SLOSH_CTRL_Q31_H
#define SLOSH_CTRL_Q31_H

#include "slosh/slosh_ctrl_flags.h"
#include "slosh/slosh_law_q31.h"
#include "slosh/slosh_multirate_q31.h"
#include "slosh/slosh_planner_q31.h"
#include "slosh/slosh_tilt_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SLOSH_CTRL_Q31_LIN_CAPACITY
#define SLOSH_CTRL_Q31_LIN_CAPACITY 16384 /* int32 values for the translation cascade */
#endif
#ifndef SLOSH_CTRL_Q31_ROT_CAPACITY
#define SLOSH_CTRL_Q31_ROT_CAPACITY 4096
#endif

/* Tick formats -> estimator units: value_est = round(value mul / 2^shift). */
typedef struct {
    int32_t f_mul, w_mul, dw_mul; /* specific force (level 2), omega, domega */
    int f_shift, w_shift, dw_shift;
    int32_t eta_mul; /* estimator height (QF, R units) -> level 0 [m] */
    int eta_shift;
} slosh_ctrl_q31_estimator_link;

typedef struct {
    slosh_fir_q31_format lin_fmt, rot_fmt;
    int lin_order;                   /* 3 or 4 */
    int lin_zero_len;                /* samples of the zero-placing stage (0: none) */
    int32_t workspace_min[3], workspace_max[3];
    int32_t gamma_max;
    slosh_limits_q31 lin_ceiling, rot_ceiling;
    int32_t tilt_acc_limit;          /* g sin(tilt_max): largest lin.acc limit accepted (level 2) */
    int32_t centre_height;           /* d (level 0) */
    int32_t initial_position[3], initial_gamma;
    slosh_limits_q31 lin, rot;       /* limits until the first setpoint */
    slosh_tilt_q31_format tilt;
    slosh_estimator_q31_config pmd, pen;
    slosh_ctrl_q31_estimator_link pmd_link, pen_link;
    int32_t eta_limit;               /* slosh_height_limit (level 0): higher heights set HEIGHT_RANGE */
    slosh_ctrl_estimator estimator;  /* the PMD estimator's preset (slosh_ctrl.h) */
    slosh_liquid_q31 pmd_liquid;     /* its liquid rotation and calibrated terms, designed for pmd */
    slosh_calibration_q31 pmd_cal;   /* (slosh_qdesign_liquid, _calibration); unused when published */
} slosh_ctrl_q31_config;

typedef struct {
    int32_t target[3];
    int32_t gamma;
    slosh_limits_q31 lin, rot;
    int tilt;
} slosh_setpoint_q31;

typedef struct {
    int32_t position[3], velocity[3], acceleration[3];
    int32_t rot[9], quat[4];
    int32_t omega[3], domega[3];
    int32_t centre[3], centre_vel[3], centre_acc[3];
    int32_t gamma, dgamma, ddgamma;
    slosh_angle tilt;
    int32_t eta_pmd, eta_pen;
    unsigned flags; /* SLOSH_CTRL_* (slosh_ctrl_flags.h), as the float tick */
    slosh_limits_q31 lin_active, rot_active;
} slosh_ctrl_q31_output;

typedef struct {
    slosh_ctrl_q31_config cfg;
    slosh_planner_q31 lin, rot;
    slosh_multirate_q31 pmd, pen; /* the schedules slosh_multirate_tick_pmd/_pen, as the float tick */
    int32_t eta_pmd, eta_pen;
    int tilt_active, tilt_requested;
    int pen_excitation_shared; /* the PEN's link gives the PMD's excitation: converted once per tick */
    int start_next_tick;      /* slosh_ctrl_set_start_next_tick */
    /* with it: a planner's accepted move from rest, started by the next tick */
    int start_pending[2];      /* translation, rotation */
    int32_t pending_target[4]; /* x, y, z; gamma */
    slosh_limits_q31 pending_limits[2];
    slosh_planner_q31_plan pending_plan[2];
    unsigned long ticks;
    int ready;
    slosh_law_q31_player law;  /* a precomputed law in play (slosh_ctrl_q31_play_law) */
    int32_t lin_mem[SLOSH_CTRL_Q31_LIN_CAPACITY];
    int32_t rot_mem[SLOSH_CTRL_Q31_ROT_CAPACITY];
} slosh_ctrl_q31;

/* Validates the (designed) configuration and starts at rest, the liquid at
 * rest. Errors: SLOSH_E_NULL, SLOSH_E_RANGE (a format or link the tick cannot
 * combine, initial pose or limits outside the configuration, an estimator
 * that is not a preset), and those of the planners and estimators (for the
 * calibrated preset those of slosh_multirate_q31_set_liquid / _set_calibration
 * with pmd_liquid and pmd_cal). */
slosh_status slosh_ctrl_q31_init(slosh_ctrl_q31 *c, const slosh_ctrl_q31_config *cfg);

/* What slosh_ctrl_q31_step would reject: targets outside the workspace, |gamma|
 * beyond gamma_max, limits not positive or above the ceilings, lin.acc above
 * tilt_acc_limit, tilt not 0 or 1 (SLOSH_E_RANGE). */
slosh_status slosh_ctrl_q31_check_setpoint(const slosh_ctrl_q31 *c, const slosh_setpoint_q31 *sp);

/* One tick, as slosh_ctrl_step: sp may be NULL; returns the setpoint's status;
 * the tick always runs and fills *out (integers: always defined); after
 * slosh_ctrl_q31_set_start_next_tick a move from rest starts on the next tick,
 * as there. */
slosh_status slosh_ctrl_q31_step(slosh_ctrl_q31 *c, const slosh_setpoint_q31 *sp, slosh_ctrl_q31_output *out);

/* As slosh_ctrl_set_start_next_tick. */
slosh_status slosh_ctrl_q31_set_start_next_tick(slosh_ctrl_q31 *c, int on);

/* The stop setpoint of slosh_ctrl_stop_setpoint in integers: target
 * x + v |v| / (2 a) per axis (|v| the exact integer square root of the 64-bit
 * sum of squares, the quotient truncated, then shifted from levels 1 and 2 to
 * level 0 with saturation), clamped to the workspace; gamma likewise, clamped
 * to gamma_max; active limits and tilt mode unchanged. */
slosh_status slosh_ctrl_q31_stop_setpoint(const slosh_ctrl_q31 *c, slosh_setpoint_q31 *out);

/* Largest distance between a law's first knot and where the planners rest,
 * in level-0 LSB of either planner, for slosh_ctrl_q31_play_law. */
#define SLOSH_CTRL_Q31_LAW_START_TOL 2

/* slosh_ctrl_play_law in fixed point (slosh_law_q31.h, designed for this
 * configuration's formats by slosh_qdesign_law): the same rules, flags and
 * statuses; the stop setpoint and any accepted setpoint brake the law with
 * the brake designed into the table (refused when its design limits exceed
 * the active ones). */
slosh_status slosh_ctrl_q31_play_law(slosh_ctrl_q31 *c, const slosh_law_q31 *law);

/* slosh_ctrl_play_checked_law in fixed point: `bounds` from
 * slosh_law_q31_check of this unchanged table for this configuration's
 * formats (lin_fmt.level_shift, rot_fmt.level_shift), O(1). */
slosh_status slosh_ctrl_q31_play_checked_law(slosh_ctrl_q31 *c, const slosh_law_q31 *law,
                                             const slosh_law_q31_bounds *bounds);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_CTRL_Q31_H */
