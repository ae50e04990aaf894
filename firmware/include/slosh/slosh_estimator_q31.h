/*
 * slosh_estimator_q31.h - fixed-point twin of slosh_estimator.h: PMD or PEN
 * modes (up to SLOSH_MAX_MODES; the controller uses N <= 3) integrated with
 * classical RK4, heights by any formula the model defines. Integers only.
 *
 * Units and format (designed on the host by slosh_qdesign_estimator):
 *   length unit  R, the container radius
 *   time unit    tau = dt 2^m: one step is exactly 2^-m time units, m chosen so
 *                that 1/tau is the power-of-two neighbour of omega_1 (the
 *                equations are then of order one)
 *   values       int32 QF (F = SLOSH_Q31_FRAC fractional bits), see slosh_mode_q31.h
 * RK4 as in the float build, the excitation linear between samples (midpoint
 * = floor of the mean). Stage states are s + k 2^-(m+1) and s + k 2^-m, the
 * update s + (k1 + 2 k2 + 2 k3 + k4) 2^-m / 6 with 1/6 as round(2^31/6) / 2^31,
 * all rounded half up and saturating.
 *
 * Range: excitations and states must stay within +-2^30 raw (half the int32
 * range, the designed headroom). A sample outside it, or a step whose result
 * would leave it, returns SLOSH_E_RANGE and leaves the estimator unchanged,
 * like a singular state (SLOSH_E_SINGULAR).
 */
#ifndef SLOSH_ESTIMATOR_Q31_H
#define SLOSH_ESTIMATOR_Q31_H

#include "slosh/slosh_height_q31.h"
#include "slosh/slosh_liquid_q31.h"
#include "slosh/slosh_mode_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_Q31_RANGE_LIMIT (1 << 30) /* |raw| allowed for states and excitations */

/* Everything the estimator needs, as integers (slosh_qdesign.h fills it). */
typedef struct {
    slosh_model_kind model;       /* SLOSH_MODEL_PMD or SLOSH_MODEL_PEN */
    slosh_height_formula formula; /* one the model defines */
    slosh_mode_q31_format fmt;
    int step_shift;               /* m: the step is 2^-m time units, 0..24 */
    int n_modes;                  /* 1..SLOSH_MAX_MODES */
    slosh_mode_q31 mode[SLOSH_MAX_MODES];
    int32_t vortex_gain;          /* LP formula's vortex factor (QF) */
} slosh_estimator_q31_config;

/*
 * The calibrated estimator's terms (slosh_calibration in slosh_estimator.h),
 * designed by slosh_qdesign_calibration; init selects all off (the published
 * models, bit for bit). Over a step, mode n's damping c_n = 2 zeta_n omega_n
 * [1/tau] becomes
 *   c_n + spin_gain |w_z| + drag_gain[n] |q_d|
 * (spin_gain = 2 B, drag_gain = 2 D g_n: B |w_z| / omega_n and
 * D g_n |q_d| / (omega_n R) in the float build; |w_z| the floor of the mean of
 * the step's two samples, |q_d| the exact integer root at the step's start).
 * Heights: the static correction -static_share (f_x, f_y) / f_z in the
 * liquid's frame (one 64-bit division each; f_z <= fz_min is SLOSH_E_RANGE),
 * the axis heights max(|sum g_n x_n + s_x|, |sum g_n y_n + s_y|), else
 * + |s| (exact root), then G eta + c. Products rounded half up, saturating.
 */
typedef struct {
    int32_t spin_gain;                  /* 2 B, QF */
    int32_t drag_gain[SLOSH_MAX_MODES]; /* 2 D g_n, QF */
    int static_correction;              /* 0 or 1 */
    int axis_heights;                   /* 0 or 1 */
    int32_t static_share;               /* 1 - sum_{n<=N} 2/(xi_n^2 - 1), QF */
    int32_t fz_min;                     /* 0.1 g, QF [R/tau^2] */
    int32_t height_gain;                /* G, QF */
    int32_t residual;                   /* c, QF [R] */
} slosh_calibration_q31;

/* State of one mode (q0, q1, dq0, dq1), QF. */
typedef struct {
    int32_t s[4];
} slosh_mode_q31_state;

typedef struct {
    slosh_estimator_q31_config cfg;
    slosh_mode_q31_state state[SLOSH_MAX_MODES];
    slosh_excitation_q31 last;
    unsigned long steps;
    int ready;
    slosh_liquid_q31 liquid;             /* rotation of the liquid (slosh_estimator_q31_set_liquid) */
    slosh_liquid_q31_state liquid_state; /* at the current time */
    slosh_calibration_q31 cal;           /* slosh_estimator_q31_set_calibration */
    int calibrated;                      /* cal is not all off */
} slosh_estimator_q31;

/* All terms off: gains 0, flags 0, G = 1 (2^F), c = 0. */
void slosh_calibration_q31_off(slosh_calibration_q31 *cal);

/*
 * Validates the configuration and starts with the liquid at rest, `initial`
 * the excitation at t = 0. Errors: SLOSH_E_NULL, SLOSH_E_RANGE (format,
 * modes, non-positive lengths, excitation beyond the range limit),
 * SLOSH_E_UNSUPPORTED (model or formula).
 */
slosh_status slosh_estimator_q31_init(slosh_estimator_q31 *est, const slosh_estimator_q31_config *cfg,
                                      const slosh_excitation_q31 *initial);

/* Chooses the liquid's rotation (slosh_liquid_q31.h, designed by
 * slosh_qdesign_liquid); init selects SLOSH_LIQUID_CONTAINER. Only before the
 * first step: SLOSH_E_STATE after it; SLOSH_E_RANGE / SLOSH_E_UNSUPPORTED for
 * bad constants, with nothing changed. */
slosh_status slosh_estimator_q31_set_liquid(slosh_estimator_q31 *est, const slosh_liquid_q31 *liquid);

/* Chooses the calibrated terms (designed by slosh_qdesign_calibration). Only
 * before the first step: SLOSH_E_STATE after it; SLOSH_E_RANGE for negative
 * gains, G not positive, flags not 0/1, fz_min not positive with the static
 * correction; SLOSH_E_UNSUPPORTED for the drag or the static correction
 * without PMD and the PMSD map, axis heights with PEN; nothing changed then. */
slosh_status slosh_estimator_q31_set_calibration(slosh_estimator_q31 *est, const slosh_calibration_q31 *cal);

/* The calibrated damping of mode n over a step with container spin |w_z| wz
 * (QF, 1/tau) and rates qd at its start: c_n + spin_gain wz + drag_gain[n] |qd|,
 * saturated (for the RK4 estimator and the tick's multirate one). */
int32_t slosh_calibration_q31_damping(const slosh_estimator_q31 *est, int n, int32_t wz, const int32_t qd[2]);

/* The calibrated height (QF) from the modes' map values summed as the formula
 * sums them (`modes`), the total with the vortex (`total`) and the axis sums
 * X = sum g_n q_n0, Y = sum g_n q_n1 (QF), at the estimator's last sample and
 * liquid angle. SLOSH_E_RANGE for the static correction with f_z <= fz_min. */
slosh_status slosh_calibration_q31_height(const slosh_estimator_q31 *est, int64_t modes, int64_t total, int64_t X,
                                          int64_t Y, int32_t *eta);

/* Advances one step to the sample `next`. */
slosh_status slosh_estimator_q31_step(slosh_estimator_q31 *est, const slosh_excitation_q31 *next);

/* Total height (QF, R units) per the formula, and per-mode values (eta_mode may be NULL). */
slosh_status slosh_estimator_q31_height(const slosh_estimator_q31 *est, int32_t *eta, int32_t *eta_mode);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_ESTIMATOR_Q31_H */
