/*
 * slosh_multirate.h - the estimator the controller tick runs: the modes of a
 * slosh_estimator advanced at a multiple of the tick period, the work spread
 * evenly over the ticks, heights on every tick.
 *
 * Mode n steps H = ratio[n] dt with classical RK4; its four evaluations
 * fall on four different ticks (slosh_multirate_schedule.h), so a tick costs
 * a few mode evaluations instead of 4 N. k1 takes the step's start sample and
 * k2 its middle sample; k3 and k4 take samples matched to all the step's
 * samples, so that the step integrates the excitation as the RK4 estimator at
 * the tick rate does (piecewise linear between the samples): with S0 and S1
 * the integral and the first moment about the step's end of that piecewise
 * linear excitation (tick units, R = ratio),
 *   e3 = 6 S1 / R^2 - e_0 - e_mid,   e4 = 6 S0 / R - e_0 - 2 e_mid - 2 e3,
 * which makes the step exact for a free particle under any sampled
 * excitation and gives e3 = e_mid, e4 = e_R for one linear in time. (Sampling
 * the stages directly costs O(H) at a jump of the excitation between two
 * samples, e.g. of the angular acceleration where a jerk-limited profile
 * switches stage.) Since k3 needs the end sample, the update lands one tick
 * after the step's end.
 *
 * Between updates the coordinates are extrapolated from the last state
 * (time t_s, tau = t - t_s <= H):
 *   q(t) = q + qd tau + qdd tau^2 / 2 + (qdd - qdd_prev) / H tau^3 / 6
 * with qdd the step's k1 and qdd_prev that of the step before; on the tick
 * of the update (k1 not yet known) q + qd tau + qdd4 tau^2 / 2 with k4's
 * accelerations. The heights are the estimator's height maps at those
 * coordinates.
 *
 * Against the RK4 estimator at the tick rate (slosh_estimator.h, the
 * reference the host tools run), on the paper's paths and the measured
 * motions, the heights differ by far less than 0.05 mm at the peak and
 * 0.1 mm anywhere (tests/host/test_multirate.cpp prints the figures).
 *
 * Exponential method (schedule.method = SLOSH_MULTIRATE_EXPONENTIAL). Each
 * coordinate of mode n is written
 *   q_dd = -omega^2 q - c q_d + h(t) + r,   c = 2 zeta omega,
 * h = g_f(e) + K dw: g_f the f and w terms of the accelerations at the zero
 * state (slosh_mode_forcing without its dw terms) and K = d q_dd / d dw at
 * the step's start state (slosh_mode_dw_gain), frozen over the step; r the
 * remainder (nonlinear, rotation and tilt terms, smooth: the angular
 * acceleration, which jumps where a jerk-limited profile switches stage, is
 * all in h). Over a step z = (q, q_d) advances exactly for the linear part and
 * for h taken linear between the tick samples:
 *   z(H) = Phi z(0) + sum_j W_j h_j + sum_k C_k r_k,
 * Phi = exp(L H), W_j the responses to the samples' hat functions, r_k the
 * remainder at the last four step starts (with this step's K), C_k its
 * fourth-order Adams-Bashforth weights for the exact linear part. The
 * constants come from exp of the 6x6 system (z, u, u', u'', u''') over one
 * tick, computed at init (slosh_multirate_linear_design). One evaluation per
 * step, on the tick of its end sample, where the update lands: its
 * accelerations give the next remainder and the extrapolation's qdd (the
 * cubic above, age c ticks, c = 0 on the update). Against the same reference
 * it meets the same bounds with every mode stepping every 2 ticks
 * (slosh_multirate_tick_pmd_exponential, _pen_exponential): two evaluations per
 * tick for the tick's four modes instead of RK4's three plus the matched
 * samples, but with K, the remainder history and the forcing sums it measures
 * dearer than RK4 on the Cortex-M4F (README), so the tick keeps RK4. Started
 * by slosh_multirate_exponential_init. Float build only (the fixed twin
 * refuses it: SLOSH_E_UNSUPPORTED).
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

/* Exponential method: the remainder is the polynomial through its values at
 * the last this many step starts (Adams-Bashforth of this order, 1..4). */
#define SLOSH_MULTIRATE_REMAINDER_ORDER 4

/* One mode's integrator. */
typedef struct {
    slosh_mode_state y;       /* state at the last step's end */
    slosh_mode_state k[3];    /* RK4 stages k1..k3 of the step in progress (k1: k4 on the update's tick) */
    slosh_real qdd_prev[2];   /* k1's accelerations of the step before */
    slosh_excitation start;   /* sample at the step's start */
    slosh_excitation mid;     /* sample at its middle */
    slosh_excitation e4;      /* k4's matched sample, from the tick of the step's end */
    slosh_excitation sum, sum2; /* interior samples: their sum, the sum of the running sums */
    int phase;                /* cycle position c, 0..ratio-1 (0: the step's end sample) */
    slosh_real zeta;          /* damping ratio of the step in progress (calibrated: set on the update) */
    slosh_real wz_start;      /* |w_z| of the container at the step's start */
} slosh_multirate_mode;

/* The exponential method's further state of one mode (y, k[0]: the
 * accelerations at y, qdd_prev and phase are in slosh_multirate_mode). */
typedef struct {
    slosh_real r[SLOSH_MULTIRATE_REMAINDER_ORDER][2];  /* a + omega^2 q + c q_d - g_f at the last step starts */
    slosh_real dw[SLOSH_MULTIRATE_REMAINDER_ORDER][3]; /* dw there (newest first) */
    slosh_real kdw[2][3];     /* d q_dd / d dw at y (slosh_mode_dw_gain) */
    slosh_real zf[2][2];      /* sum_j W_j h_j so far: [coordinate][q, q_d] */
} slosh_multirate_exp_state;

/* The exponential method's constants of one mode (init). */
typedef struct {
    slosh_real phi[2][2];     /* exp(L H) */
    slosh_real rc[SLOSH_MULTIRATE_REMAINDER_ORDER][2]; /* responses to those remainders (Adams-Bashforth) */
    slosh_real w[SLOSH_MULTIRATE_MAX_RATIO + 1][2]; /* W_j, j = 0..ratio */
    slosh_real omega2, c;     /* the linear part */
    slosh_real gs[2], c0;     /* g = (gs0 A0_x, gs1 A0_y), A0 with the rest height c0 */
} slosh_multirate_linear;

typedef struct slosh_multirate_s {
    slosh_estimator est;      /* parameters, configuration, mode models (its state is unused) */
    slosh_multirate_schedule schedule;
    slosh_multirate_mode mode[SLOSH_MAX_MODES];
    slosh_multirate_linear lin[SLOSH_MAX_MODES]; /* exponential method only */
    slosh_multirate_exp_state xs[SLOSH_MAX_MODES]; /* exponential method only */
    /* the exponential method's tick (slosh_multirate_exponential_init), NULL for RK4: an
     * image that never starts the method does not link it */
    slosh_status (*exponential_step)(struct slosh_multirate_s *mr, const slosh_excitation *next);
    int ready;
} slosh_multirate;

/* The exponential method's constants for the linear part q_dd = -omega2 q - c q_d
 * (+ u) stepped ratio ticks of dt (phi, rc, w, omega2, c; for the float init and
 * the fixed-point design). SLOSH_E_RANGE / SLOSH_E_NONFINITE for bad values. */
slosh_status slosh_multirate_linear_design(slosh_real omega2, slosh_real c, slosh_real dt, int ratio,
                                           slosh_multirate_linear *l);

/* As slosh_estimator_init, with the schedule: the liquid at rest and `initial`
 * the excitation at t = 0 and before. Errors: those of slosh_estimator_init,
 * SLOSH_E_RANGE for a schedule slosh_multirate_schedule_check refuses,
 * SLOSH_E_UNSUPPORTED for the exponential method (its own init below). */
slosh_status slosh_multirate_init(slosh_multirate *mr, const slosh_params *params, const slosh_estimator_config *cfg,
                                  slosh_real dt, const slosh_multirate_schedule *schedule,
                                  const slosh_excitation *initial);

/* As slosh_multirate_init for a schedule with the exponential method
 * (slosh_multirate_exponential.c; step and height are the common functions).
 * Errors as slosh_multirate_init, SLOSH_E_UNSUPPORTED for an RK4 schedule. */
slosh_status slosh_multirate_exponential_init(slosh_multirate *mr, const slosh_params *params,
                                              const slosh_estimator_config *cfg, slosh_real dt,
                                              const slosh_multirate_schedule *schedule,
                                              const slosh_excitation *initial);

/* The liquid's rotation (slosh_liquid.h) and the calibrated terms
 * (slosh_calibration, slosh_estimator.h), as the RK4 estimator's setters: only
 * before the first tick (SLOSH_E_STATE after it), the RK4 method only
 * (the exponential one accepts the published choice and refuses any other
 * with SLOSH_E_UNSUPPORTED), the estimator setters'
 * errors with nothing changed; the modes restart at rest. Each tick's sample
 * is taken into the liquid's frame (advanced exactly over the tick as in
 * slosh_estimator_step) before the stages use it. A mode's damping ratio is
 * fixed for each of its steps on the update that starts it: zeta_n +
 * B |w_z| / omega_n + D g_n |q_d| / (omega_n R) with w_z the container's spin
 * at the step's start sample and q_d the updated state's (the RK4 estimator
 * takes the mean |w_z| of its tick). The heights add the static correction,
 * the axis heights, G and c on the extrapolated coordinates
 * (slosh_calibration_height). */
slosh_status slosh_multirate_set_liquid(slosh_multirate *mr, const slosh_liquid_config *cfg);
slosh_status slosh_multirate_set_calibration(slosh_multirate *mr, const slosh_calibration *cal);

/* One tick: the sample `next` one dt after the previous one. */
slosh_status slosh_multirate_step(slosh_multirate *mr, const slosh_excitation *next);

/* Heights now (as slosh_estimator_height), from the extrapolated coordinates. */
slosh_status slosh_multirate_height(const slosh_multirate *mr, slosh_real *eta, slosh_real *eta_mode);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_MULTIRATE_H */
