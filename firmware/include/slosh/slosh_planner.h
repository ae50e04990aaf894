/*
 * slosh_planner.h - online trajectory planner: a target that may change at
 * any sample, an FIR cascade that smooths it, and an input limiter that keeps
 * velocity and acceleration within their limits when the target changes
 * mid-motion.
 *
 * Rest-to-rest moves: when a new target arrives with the cascade at rest, the
 * stage durations are designed for that displacement h from the limits
 * (slosh_fir_design: T1 = h/v, T2 = v/a, T3 = a/j, with order 4 also
 * T4 = j/snap), plus an optional stage of
 * duration `zero_period` (k 2 pi/omega_1: zeros on the first sloshing mode);
 * the step then passes the limiter unchanged and the output is exactly the
 * FIR minimum-time profile. Vectors are filtered as vectors, so a move is a
 * straight line and the limits bound the Euclidean norms.
 *
 * Mid-motion targets: stage lengths and limits stay those of the move in
 * progress (new limits apply from the next rest). The cascade input u is the
 * point nearest the target inside two balls:
 *   |u[k] - u[k-N0]|            <= v T0       (velocity after stage 0)
 *   |u[k] - u[k-N0] - T0 v1[k-N1]| <= a T0 T1  (acceleration after stage 1)
 * Since later stages only average, the output keeps |v| <= v_max and
 * |a| <= a_max, and stays C^(n-1) as a linear filter of a bounded input.
 * If the longest stage would not fit in the caller's memory it is shortened;
 * the limiter then spreads the move out, still within the limits. A target
 * whose other stages do not fit, or any of whose stages would exceed
 * SLOSH_FIR_MAX_STAGE_SAMPLES, is refused (SLOSH_E_RANGE) by
 * slosh_planner_check_target before any length is converted to an integer.
 */
#ifndef SLOSH_PLANNER_H
#define SLOSH_PLANNER_H

#include "slosh/slosh_fir.h"
#include "slosh/slosh_limits.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int dim;                /* 1 (rotation) or 3 (translation) */
    int order;              /* design stages from limits: 3 (v, a, j) or 4 (v, a, j, snap) */
    slosh_real dt;          /* sample period [s] */
    slosh_real zero_period; /* duration of the extra stage [s]; 0 for none */
    slosh_real *memory;     /* FIR ring buffers, caller-owned */
    size_t capacity;        /* number of slosh_real values in memory */
} slosh_planner_config;

typedef struct {
    slosh_planner_config cfg;
    slosh_fir fir;
    slosh_limits active;     /* limits of the move in progress */
    slosh_real target[SLOSH_FIR_MAX_DIM];
    slosh_real input[SLOSH_FIR_MAX_DIM]; /* last cascade input */
    int n_stages;
    int ready;
} slosh_planner;

/* Starts at rest at `initial` with limits used for the first design. */
slosh_status slosh_planner_init(slosh_planner *p, const slosh_planner_config *cfg, const slosh_real *initial,
                                const slosh_limits *limits);

/* A checked target and, when the planner is at rest, the lengths of its move
 * (as slosh_planner_q31_plan): slosh_planner_plan_target fills it,
 * slosh_planner_set_planned applies it without designing again. */
typedef struct {
    int len[SLOSH_FIR_MAX_STAGES];
    int n;
    slosh_real h; /* move size */
    int design;   /* 1: the planner was at rest and the lengths apply */
} slosh_planner_plan;

/* slosh_planner_check_target keeping the design in *plan. */
slosh_status slosh_planner_plan_target(const slosh_planner *p, const slosh_real *target, const slosh_limits *limits,
                                      slosh_planner_plan *plan);

/* 1 when applying the plan restarts the cascade for a move from rest (the
 * planner was at rest and the target is away from it), 0 when it only sets
 * the target. */
static inline int slosh_planner_plan_starts_move(const slosh_planner_plan *plan) { return plan->design && plan->h > SLOSH_R(0); }

/* Applies a plan that slosh_planner_plan_target accepted for this target and
 * these limits with the planner unchanged since (no step between the two calls). */
slosh_status slosh_planner_set_planned(slosh_planner *p, const slosh_real *target, const slosh_limits *limits,
                                      const slosh_planner_plan *plan);

/* Whether slosh_planner_set_target would accept this target; no side effects. */
slosh_status slosh_planner_check_target(const slosh_planner *p, const slosh_real *target, const slosh_limits *limits);

/* New target (dim values). Errors leave the planner unchanged. */
slosh_status slosh_planner_set_target(slosh_planner *p, const slosh_real *target, const slosh_limits *limits);

/* One sample: after it, p->fir.out[k] holds the k-th derivative (k = 0..n_stages). */
slosh_status slosh_planner_step(slosh_planner *p);

/* 1 while the output is not at rest at the target. */
int slosh_planner_moving(const slosh_planner *p);

/* Point nearest to x inside ball(c1, r1) and ball(c2, r2), dim 1..3, given
 * |c2 - c1| <= r1 (so the intersection is not empty). Exposed for tests. */
void slosh_planner_project(int dim, const slosh_real *x, const slosh_real *c1, slosh_real r1,
                           const slosh_real *c2, slosh_real r2, slosh_real *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_PLANNER_H */
