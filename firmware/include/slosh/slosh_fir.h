/*
 * slosh_fir.h - cascade of moving-average FIR stages (Biagiotti & Melchiorri's
 * FIR trajectory generator) for vectors of up to 3 components.
 *
 * A moving average of duration T = N dt has transfer (1 - e^{-sT})/(sT): a
 * cascade of n stages turns a step of size h into a C^{n-1} motion whose k-th
 * derivative peaks at most at h/(T_1...T_k) (durations sorted, longest
 * first), exactly that when T_k >= T_{k+1} + ... + T_n, and puts zeros at
 * multiples of 2 pi / T_i.
 *
 * Every stage is a running sum over a caller-owned ring buffer (O(1) per
 * sample). Stage j keeps its input's derivative levels 0..j, so the cascade
 * outputs the position and its first n derivatives exactly as the discrete
 * filter defines them: a level is averaged by each later stage, and stage j
 * creates level j+1 as (newest - oldest of level j) / T_j. Derivatives are
 * thus long-baseline differences, not sample-to-sample ones, which keeps
 * them accurate in single precision. When a stage has seen the same input for
 * a whole window its running sums are reset exactly, so a cascade at rest
 * outputs its input exactly and with zero derivatives.
 */
#ifndef SLOSH_FIR_H
#define SLOSH_FIR_H

#include <stddef.h>

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_FIR_MAX_STAGES 6
#define SLOSH_FIR_MAX_DIM 3

typedef struct {
    int len;            /* N_j samples */
    int head;           /* next write index */
    int quiet;          /* consecutive identical inputs seen */
    int filled;         /* slots written since the reset (<= len) */
    slosh_real *buf;    /* len * levels * dim values, caller-owned */
    slosh_real rest[SLOSH_FIR_MAX_STAGES * SLOSH_FIR_MAX_DIM]; /* the slot every unwritten one holds */
    slosh_real sum[SLOSH_FIR_MAX_STAGES][SLOSH_FIR_MAX_DIM]; /* running sums per level */
} slosh_fir_stage;

typedef struct {
    int n_stages;
    int dim;
    slosh_real dt;
    slosh_fir_stage stage[SLOSH_FIR_MAX_STAGES];
    /* Output: out[k][i] is the k-th time derivative of component i, k = 0..n_stages. */
    slosh_real out[SLOSH_FIR_MAX_STAGES + 1][SLOSH_FIR_MAX_DIM];
    int ready;
} slosh_fir;

/* Number of slosh_real values the buffers of stages with these lengths need. */
size_t slosh_fir_memory_size(const int *len, int n_stages, int dim);

/*
 * Initialises the cascade at rest at `initial` (dim values) with stage
 * lengths len[0..n_stages-1] (>= 1 each; any order works, longest first uses
 * the least memory). memory holds `capacity` values.
 * Errors: SLOSH_E_NULL, SLOSH_E_RANGE (sizes, lengths, dt), SLOSH_E_NONFINITE, with *f unchanged.
 */
slosh_status slosh_fir_init(slosh_fir *f, int n_stages, int dim, const int *len, slosh_real dt,
                            slosh_real *memory, size_t capacity, const slosh_real *initial);

/* Pushes one input sample (dim values) and updates f->out. */
slosh_status slosh_fir_step(slosh_fir *f, const slosh_real *input);

/* Oldest value of level `level` in stage j's window: the one the next step
 * removes (level <= j). Used by the online limiter. */
const slosh_real *slosh_fir_oldest(const slosh_fir *f, int j, int level);

/* 1 if every stage holds a constant input with zero derivatives. */
int slosh_fir_at_rest(const slosh_fir *f);

/*
 * Stage durations for a move of size h under limits on the first n
 * derivatives (limit[0] = velocity, limit[1] = acceleration, ...): the
 * minimum-time FIR profile when the durations also satisfy
 * T_k >= T_{k+1} + ... + T_n, otherwise the limits hold with margin:
 * T_k = limit[k-1]/limit[k] (limit[-1] = h), made non-increasing by pooling
 * adjacent violators into their geometric mean (then the lower-derivative
 * limit is not reached, as in the short-move cases of the FIR method).
 * Errors: SLOSH_E_RANGE for h < 0, n outside 1..SLOSH_FIR_MAX_STAGES, or
 * non-positive limits; h = 0 gives zero durations.
 */
slosh_status slosh_fir_design(slosh_real h, const slosh_real *limit, int n, slosh_real *duration);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_FIR_H */
