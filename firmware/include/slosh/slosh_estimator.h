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

/* Advances by dt to the sample `next`. */
slosh_status slosh_estimator_step(slosh_estimator *est, const slosh_excitation *next);

/*
 * Sloshing height now: total (per the formula) in *eta, and the per-mode map
 * values in eta_mode[0..n_modes-1] (eta_mode may be NULL).
 */
slosh_status slosh_estimator_height(const slosh_estimator *est, slosh_real *eta, slosh_real *eta_mode);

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
