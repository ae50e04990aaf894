/*
 * slosh_multirate.h - the estimator the controller tick runs: the modes of a
 * slosh_estimator advanced at a multiple of the tick period, the work spread
 * evenly over the ticks, heights on every tick.
 *
 * Mode n steps H = ratio[n] dt with classical RK4 whose stages take the
 * tick's own samples at the start, middle and end of the step (no
 * interpolation); its four evaluations fall on four different ticks
 * (slosh_multirate_schedule.h), so a tick costs a few mode evaluations
 * instead of 4 N. On a tick between two steps the mode's coordinates are
 * extrapolated from its last state (time t_s, tau = t - t_s < H):
 *   q(t) = q + qd tau + qdd tau^2 / 2 + (qdd - qdd_prev) / H tau^3 / 6
 * with qdd the first RK4 stage at t_s and qdd_prev that of the step before.
 * The heights are the estimator's height maps at those coordinates.
 *
 * Against the RK4 estimator at the tick rate (slosh_estimator.h, the
 * reference the host tools run), on the paper's paths and the measured
 * motions, the heights differ by far less than 0.05 mm at the peak and
 * 0.1 mm anywhere (tests/host/test_multirate.cpp prints the figures).
 *
 * A tick whose evaluations fail (non-finite input, singular state) returns
 * the error and changes nothing; the step in progress then waits for the
 * next tick's sample.
 */
#ifndef SLOSH_MULTIRATE_H
#define SLOSH_MULTIRATE_H

#include "slosh/slosh_estimator.h"
#include "slosh/slosh_multirate_schedule.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One mode's integrator. */
typedef struct {
    slosh_mode_state y;       /* state at the last step's end */
    slosh_mode_state k[3];    /* RK4 stages k1..k3 of the step in progress */
    slosh_real qdd_prev[2];   /* k1's accelerations of the step before */
    slosh_excitation start;   /* sample at the step's start */
    slosh_excitation mid;     /* sample at its middle */
    int phase;                /* ticks since the step's start, 0..ratio-1 */
} slosh_multirate_mode;

typedef struct {
    slosh_estimator est;      /* parameters, configuration, mode models (its state is unused) */
    slosh_multirate_schedule schedule;
    slosh_multirate_mode mode[SLOSH_MAX_MODES];
    int ready;
} slosh_multirate;

/* As slosh_estimator_init, with the schedule: the liquid at rest and `initial`
 * the excitation at t = 0 and before. Errors: those of slosh_estimator_init,
 * SLOSH_E_RANGE for a schedule slosh_multirate_schedule_check refuses. */
slosh_status slosh_multirate_init(slosh_multirate *mr, const slosh_params *params, const slosh_estimator_config *cfg,
                                  slosh_real dt, const slosh_multirate_schedule *schedule,
                                  const slosh_excitation *initial);

/* One tick: the sample `next` one dt after the previous one. */
slosh_status slosh_multirate_step(slosh_multirate *mr, const slosh_excitation *next);

/* Heights now (as slosh_estimator_height), from the extrapolated coordinates. */
slosh_status slosh_multirate_height(const slosh_multirate *mr, slosh_real *eta, slosh_real *eta_mode);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_MULTIRATE_H */
