/*
 * slosh_planner_q31.h - fixed-point twin of slosh_planner.h: online targets,
 * FIR cascade (slosh_fir_q31.h) and the velocity/acceleration ball limiter.
 *
 * Values are in the cascade's level formats (slosh_fir_q31_format): targets
 * and positions in level 0, limits vel/acc/jerk/snap in levels 1..4.
 *
 * Rest-to-rest design in integers, the same rule as the float planner:
 * log2 T_k = log2 L_{k-1} - log2 L_k (L_{-1} = h, Q24 logarithms), adjacent
 * violators pooled on log T (geometric means), then N_k = the smallest sample
 * count with log2(N_k + 1e-4) >= log2(T_k f_s), i.e. ceil(T_k/dt - 1e-4) as
 * in the float build; with logarithms good to 2^-22 a length can still differ
 * by one sample when T_k/dt lies within about 3e-7 relative of that boundary.
 * The extra zero-placing stage has a length fixed at configuration.
 * Mid-motion targets go through the two-ball limiter of the float build with
 * integer geometry: exact integer square roots, 64-bit products, quotients
 * rounded to nearest.
 */
#ifndef SLOSH_PLANNER_Q31_H
#define SLOSH_PLANNER_Q31_H

#include "slosh/slosh_fir_q31.h"
#include "slosh/slosh_limits_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int dim;                  /* 1 or 3 */
    int order;                /* 3 or 4 stages from the limits */
    slosh_fir_q31_format fmt; /* level formats (levels 0..order + extra stage) */
    int zero_len;             /* samples of the extra stage (0: none) */
    int32_t range;            /* |level-0 value| allowed for targets (<= 2^30) */
    int32_t *memory;
    size_t capacity;
} slosh_planner_q31_config;

/* The logarithms a design needs besides the move's size (Q24): of the limits
 * `lim` (levels 1..order, SI units), of the sample rate and of 1 + 1e-4. A
 * planner keeps those of its last design so that a target with the same
 * limits takes no logarithm but the size's. */
typedef struct {
    slosh_limits_q31 lim;
    int64_t log_limit[4];
    int64_t log_rate, log_one;
    int valid;
} slosh_planner_q31_logs;

typedef struct {
    slosh_planner_q31_config cfg;
    slosh_fir_q31 fir;
    slosh_planner_q31_logs logs;
    slosh_limits_q31 active;
    int32_t target[SLOSH_FIR_Q31_MAX_DIM];
    int32_t input[SLOSH_FIR_Q31_MAX_DIM];
    uint32_t radius[2];       /* limiter radii of the move: v T0, a T0 T1 (level 0) */
    int n_stages;
    int ready;
} slosh_planner_q31;

/* Starts at rest at `initial` (level 0, |x| <= cfg->range) with limits for the first design.
 * Errors: SLOSH_E_NULL, SLOSH_E_RANGE (dim, order, range, limits, a format the cascade rejects). */
slosh_status slosh_planner_q31_init(slosh_planner_q31 *p, const slosh_planner_q31_config *cfg,
                                    const int32_t *initial, const slosh_limits_q31 *limits);

/* A checked target and, when the planner is at rest, the lengths of its move:
 * slosh_planner_q31_plan_target fills it, slosh_planner_q31_set_planned applies
 * it without designing again (a caller that must check several planners before
 * changing any designs each move once). */
typedef struct {
    int len[SLOSH_FIR_Q31_MAX_STAGES];
    int n;
    uint32_t h;  /* move size (level 0) */
    int design;  /* 1: the planner was at rest and the lengths apply */
    slosh_planner_q31_logs logs;
} slosh_planner_q31_plan;

/* slosh_planner_q31_check_target keeping the design in *plan. */
slosh_status slosh_planner_q31_plan_target(const slosh_planner_q31 *p, const int32_t *target,
                                           const slosh_limits_q31 *limits, slosh_planner_q31_plan *plan);

/* As slosh_planner_plan_starts_move. */
static inline int slosh_planner_q31_plan_starts_move(const slosh_planner_q31_plan *plan) { return plan->design && plan->h > 0; }

/* Applies a plan that slosh_planner_q31_plan_target accepted for this target and
 * these limits with the planner unchanged since (no step between the two calls). */
slosh_status slosh_planner_q31_set_planned(slosh_planner_q31 *p, const int32_t *target, const slosh_limits_q31 *limits,
                                           const slosh_planner_q31_plan *plan);

/* Whether slosh_planner_q31_set_target would accept this target (level 0) and these limits. */
slosh_status slosh_planner_q31_check_target(const slosh_planner_q31 *p, const int32_t *target,
                                            const slosh_limits_q31 *limits);

/* New target; at rest it designs the move (integer log-domain rule above). Errors change nothing. */
slosh_status slosh_planner_q31_set_target(slosh_planner_q31 *p, const int32_t *target, const slosh_limits_q31 *limits);

/* One sample through the limiter and the cascade: p->fir.out[k] is then the
 * k-th derivative in level k's format (k = 0..n_stages). */
slosh_status slosh_planner_q31_step(slosh_planner_q31 *p);

/* 1 while the output is not at rest at the target. */
int slosh_planner_q31_moving(const slosh_planner_q31 *p);

/* Stage lengths (longest first) the planner designs for a move of size h
 * (level-0 raw units); exposed for tests. */
slosh_status slosh_planner_q31_lengths(const slosh_planner_q31_config *cfg, uint32_t h, const slosh_limits_q31 *lim,
                                       int *len, int *n_out);

/* The design's stage length for a duration of 2^(target 2^-24) samples (target in
 * Q24): the smallest N >= 1 whose Q24 log2 of N + 105 2^-20 (slosh_fx_log2 of
 * N 2^20 + 105, less 20) reaches target (at most 2^30); -1 for targets of 30 2^24
 * and more. Exposed for tests. */
int slosh_planner_q31_samples_for(int64_t target);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_PLANNER_Q31_H */
