/*
 * slosh_estimator.h - fixed-step sloshing-height estimator for any container
 * motion.
 *
 * Caller-owned, fixed-size state; no heap, no globals. Feed one excitation
 * sample per step (see slosh_excitation.h): the estimator integrates every
 * mode from the previous sample to the new one with classical 4th-order
 * Runge-Kutta, the excitation taken linearly between the two samples (its
 * midpoint value feeds the two half-step stages). The local error is O(dt^5)
 * in the state and O(dt^3) from the excitation interpolation; at 1 kHz on the
 * paper's motions the peak height differs from a tight adaptive reference by
 * far less than 0.5 % (tests/host/test_integration_accuracy.cpp).
 *
 * A step that meets a non-finite input or a singular state returns an error
 * and leaves the estimator exactly as it was.
 */
#ifndef SLOSH_ESTIMATOR_H
#define SLOSH_ESTIMATOR_H

#include "slosh/slosh_height.h"
#include "slosh/slosh_liquid.h"
#include "slosh/slosh_mode.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    slosh_model_kind model;
    slosh_height_formula formula;
    slosh_real spring_alpha; /* PMSD only, >= 0 */
    int spring_order;        /* PMSD only, 1..SLOSH_SPRING_ORDER_MAX */
} slosh_estimator_config;

/*
 * The calibrated estimator's terms (README, "Liquid rotation and the
 * calibrated estimator"; the constants of `--preset calibrated` are in
 * host_tools/lib/calibration.cpp). slosh_estimator_init selects
 * slosh_calibration_off (the published models, bit for bit);
 * slosh_estimator_set_calibration chooses others before the first step.
 *   spin_damping B     zeta_n + B |w_z| / omega_n over a step (w_z the
 *                      container's body rate about its axis, the mean of
 *                      |w_z| at the step's two samples)
 *   drag_damping D     + D |d eta_n/dt| / (omega_n R) at the step's start,
 *                      d eta_n/dt = g_n |q_d| with g_n the mode's height
 *                      factor (quadratic drag; surface model, PMSD map)
 *   static_correction  1: adds the quasi-static height of the modes above N,
 *                      (1 - sum_{n<=N} 2/(xi_n^2 - 1)) R f_perp / f_z along
 *                      -f_perp in the liquid's frame (surface model, PMSD
 *                      map); a height with f_z <= 0.1 g is SLOSH_E_RANGE
 *   axis_heights       1: the height at the four wall points on the liquid
 *                      frame's x and y axes, max(|sum g_n x_n + s_x|,
 *                      |sum g_n y_n + s_y|) (s the static correction), plus
 *                      what the map adds beyond the modes (surface model)
 *   height_gain G      eta -> G eta + c (and every mode's value times G)
 *   residual_height c  [m]
 * Constant over a step, the damping ratios enter all four RK4 stages.
 */
typedef struct {
    slosh_real spin_damping;    /* B >= 0 */
    slosh_real drag_damping;    /* D >= 0 */
    int static_correction;      /* 0 or 1 */
    int axis_heights;           /* 0 or 1 */
    slosh_real height_gain;     /* G > 0 */
    slosh_real residual_height; /* c >= 0 [m] */
} slosh_calibration;

/* B = D = 0, no correction, G = 1, c = 0: the published models. */
extern const slosh_calibration slosh_calibration_off;

/* The calibrated estimator's constants (`--preset calibrated`, fitted by
 * scripts/fit_calibration.py; host_tools/lib/calibration.cpp takes them from
 * here): B = 3, D = 0.8, static correction, axis heights, G = 1, c = 1.5 mm,
 * for PMD N = 3 with viscous dragging at t99 = R^2/nu. */
extern const slosh_calibration slosh_calibration_tick;

/* SLOSH_OK, or SLOSH_E_NULL, SLOSH_E_NONFINITE (a non-finite constant),
 * SLOSH_E_RANGE (B, D or c negative, G not positive, a flag not 0/1),
 * SLOSH_E_UNSUPPORTED (drag or static correction without a surface model
 * and the PMSD map, axis heights without a surface model). */
slosh_status slosh_calibration_check(const slosh_calibration *cal, const slosh_estimator_config *cfg);

/* 1 when cal is slosh_calibration_off's values. */
int slosh_calibration_is_off(const slosh_calibration *cal);

/* State of one mode: q0, q1, dq0, dq1. */
typedef struct {
    slosh_real s[4];
} slosh_mode_state;

typedef struct {
    slosh_params params;
    slosh_estimator_config config;
    slosh_mode_model mode[SLOSH_MAX_MODES];
    slosh_mode_state state[SLOSH_MAX_MODES];
    slosh_excitation last;                 /* excitation at the current time */
    slosh_real dt;
    unsigned long steps;
    int ready;
    slosh_liquid_model liquid;             /* rotation of the liquid (slosh_estimator_set_liquid) */
    slosh_liquid_state liquid_state;       /* at the current time */
    slosh_calibration cal;                 /* slosh_estimator_set_calibration */
    slosh_real height_factor[SLOSH_MAX_MODES]; /* g_n: the map's height per unit displacement */
    slosh_real static_share;               /* 1 - sum_{n<=N} 2/(xi_n^2 - 1) */
    int calibrated;                        /* cal is not slosh_calibration_off */
    int cal_damping;                       /* cal has a spin or drag damping */
} slosh_estimator;

/*
 * Initialises the estimator with the liquid at rest relative to the container
 * and `initial` as the excitation at t = 0. dt > 0 is the sample period [s].
 * Errors: SLOSH_E_NULL, SLOSH_E_NONFINITE, SLOSH_E_RANGE, SLOSH_E_UNSUPPORTED.
 */
slosh_status slosh_estimator_init(slosh_estimator *est, const slosh_params *params,
                                  const slosh_estimator_config *cfg, slosh_real dt,
                                  const slosh_excitation *initial);

/*
 * Chooses how the liquid turns about the container axis (slosh_liquid.h);
 * init selects SLOSH_LIQUID_CONTAINER (the published models). Allowed only
 * before the first step: SLOSH_E_STATE after it, and the errors of
 * slosh_liquid_model_init, with nothing changed.
 */
slosh_status slosh_estimator_set_liquid(slosh_estimator *est, const slosh_liquid_config *cfg);

/*
 * Chooses the calibrated terms (slosh_calibration above); init selects
 * slosh_calibration_off. Only before the first step: SLOSH_E_STATE after it,
 * and the errors of slosh_calibration_check, with nothing changed.
 */
slosh_status slosh_estimator_set_calibration(slosh_estimator *est, const slosh_calibration *cal);

/* The calibrated damping ratio of mode n over a step from the current state
 * to a sample with container spin wz_next (the estimator's own zeta_n when
 * the calibration has no damping term). */
slosh_real slosh_estimator_step_zeta(const slosh_estimator *est, int n, slosh_real wz_next);

/* Advances by dt to the sample `next`. */
slosh_status slosh_estimator_step(slosh_estimator *est, const slosh_excitation *next);

/*
 * Sloshing height now: total (per the formula) in *eta, and the per-mode map
 * values in eta_mode[0..n_modes-1] (eta_mode may be NULL).
 */
slosh_status slosh_estimator_height(const slosh_estimator *est, slosh_real *eta, slosh_real *eta_mode);

/* The calibrated height (slosh_calibration) from the modes' map values summed
 * as the formula sums them (`modes`), the map's total (`total`: modes plus
 * the vortex, if any) and the axis sums X = sum g_n q_n0, Y = sum g_n q_n1 of
 * the same modes, at the estimator's current excitation and liquid angle
 * (for the RK4 estimator and the tick's multirate one). SLOSH_E_RANGE for the
 * static correction with f_z <= 0.1 g; *eta unchanged then. */
slosh_status slosh_calibration_height(const slosh_estimator *est, slosh_real modes, slosh_real total, slosh_real X,
                                      slosh_real Y, slosh_real *eta);

/* Right-hand side of the state equation of all modes (for references and tests):
 * ds[n] = d/dt state[n] under excitation e, n < n_modes. e acts on the masses
 * directly: with a liquid rotation other than the container's, pass the
 * excitation in the liquid's frame (slosh_liquid_frame). */
slosh_status slosh_estimator_derivative(const slosh_estimator *est, const slosh_mode_state *state,
                                        const slosh_excitation *e, slosh_mode_state *ds);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_ESTIMATOR_H */
