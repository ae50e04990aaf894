/*
 * slosh_multirate_q31.h - fixed-point twin of slosh_multirate.h: the modes of
 * a slosh_estimator_q31 advanced every ratio[n] ticks by RK4, k3 and k4 on
 * samples matched to all the step's samples, the evaluations spread over the
 * ticks by the same schedule (slosh_multirate_schedule.h), heights on every
 * tick from coordinates extrapolated as in the float build. Integers only.
 *
 * Formats as slosh_estimator_q31.h (QF values, one tick = 2^-m time units,
 * a step H = ratio 2^-m). Stage states are y + k ratio 2^-(m+1) and
 * y + k ratio 2^-m, the update y + (k1 + 2 k2 + 2 k3 + k4) ratio 2^-m / 6 as
 * one rounded 64-bit division; the extrapolation
 *   q + qd p 2^-m + qdd p^2 2^-(2m+1) + (qdd - qdd_prev) p^3 / (6 ratio) 2^-2m
 * for the state's age p (ticks, 1..ratio; no cubic term on the update's tick)
 * as y + round(((C3 p + C2) p + C1) p / 2^22), saturated, with coefficients
 * in units of 2^-22 raw set when the state or qdd changes (on the update and
 * on k1): C1 = qd 2^(22-m) exact, C2 = qdd 2^(21-2m) (exact for m <= 10),
 * C3 = (qdd - qdd_prev) round(2^26 / (6 ratio)) / 2^(2m+4), both rounded half
 * up; |C3 p^3 + C2 p^2 + C1 p| < 2^62 for |qd| <= 2^30, |qdd| < 2^31 and
 * p <= 16, so a tick's heights take three 64 x 32-bit products and one
 * constant shift per coordinate. The matched samples are weighted sums of
 * the step's samples (the formulas of slosh_multirate.h expanded), kept in
 * 64-bit accumulators with weights round(2^26 W_j / R^2) that sum to 2^26
 * exactly: two multiply-accumulates per component and tick, one rounding
 * and the clamp to the excitation range when the step's end sample arrives.
 * Needs m <= 21.
 *
 * Range: as the estimator: a state beyond +-2^30 raw or an excitation outside
 * it returns SLOSH_E_RANGE, a singular pendulum SLOSH_E_SINGULAR, and the
 * tick changes nothing.
 */
#ifndef SLOSH_MULTIRATE_Q31_H
#define SLOSH_MULTIRATE_Q31_H

#include "slosh/slosh_estimator_q31.h"
#include "slosh/slosh_multirate_schedule.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    slosh_mode_q31_state y;      /* state at the last step's end */
    slosh_mode_q31_state k[3];   /* RK4 stages k1..k3 of the step in progress (k1: k4 on the update's tick) */
    int32_t qdd_prev[2];         /* k1's accelerations of the step before */
    int64_t ext[2][3];           /* the extrapolation's C1, C2, C3 per coordinate (see above) */
    slosh_excitation_q31 start;  /* sample at the step's start */
    slosh_excitation_q31 mid;    /* sample at its middle */
    slosh_excitation_q31 e4;     /* k4's matched sample, from the tick of the step's end */
    int64_t acc3[3][3], acc4[3][3]; /* the step's samples so far, weighted for k3's and k4's matched samples
                                     * ([f, w, dw][component], 2^-26 raw) */
    int phase;                   /* cycle position c, 0..ratio-1 (0: the step's end sample) */
    int32_t damping;             /* c_n of the step in progress (calibrated: set on the update) */
    int32_t wz_start;            /* |w_z| of the container at the step's start (QF) */
} slosh_multirate_q31_mode;

typedef struct {
    slosh_estimator_q31 est;     /* configuration and the last sample (its state is unused) */
    slosh_multirate_schedule schedule;
    slosh_multirate_q31_mode mode[SLOSH_MAX_MODES];
    int32_t match3[SLOSH_MAX_MODES][SLOSH_MULTIRATE_MAX_RATIO + 1]; /* the matched samples' weights per */
    int32_t match4[SLOSH_MAX_MODES][SLOSH_MULTIRATE_MAX_RATIO + 1]; /* sample of a step (2^26 = 1) */
    int ready;
} slosh_multirate_q31;

/* As slosh_estimator_q31_init, with the schedule. SLOSH_E_RANGE also for a
 * schedule slosh_multirate_schedule_check refuses or a step shift above 21. */
slosh_status slosh_multirate_q31_init(slosh_multirate_q31 *mr, const slosh_estimator_q31_config *cfg,
                                      const slosh_multirate_schedule *schedule, const slosh_excitation_q31 *initial);

/* The liquid's rotation and the calibrated terms (as slosh_multirate_set_liquid /
 * _set_calibration in slosh_multirate.h, designed by slosh_qdesign_liquid and
 * slosh_qdesign_calibration): only before the first tick, the estimator
 * setters' errors with nothing changed; the modes restart at rest. The
 * damping of a mode's step is slosh_calibration_q31_damping with |w_z| of the
 * step's start sample and the updated state's rates. */
slosh_status slosh_multirate_q31_set_liquid(slosh_multirate_q31 *mr, const slosh_liquid_q31 *liquid);
slosh_status slosh_multirate_q31_set_calibration(slosh_multirate_q31 *mr, const slosh_calibration_q31 *cal);

/* One tick: the sample `next` one tick after the previous one. */
slosh_status slosh_multirate_q31_step(slosh_multirate_q31 *mr, const slosh_excitation_q31 *next);

/* Heights now (as slosh_estimator_q31_height), from the extrapolated coordinates. */
slosh_status slosh_multirate_q31_height(const slosh_multirate_q31 *mr, int32_t *eta, int32_t *eta_mode);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_MULTIRATE_Q31_H */
