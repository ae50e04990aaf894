/*
 * slosh_fir_q31.h - fixed-point twin of slosh_fir.h: the moving-average FIR
 * cascade with derivative levels, in integers only.
 *
 * Formats: level k (the k-th derivative, k = 0..n_stages) is an int32 with
 * level_shift[k] fractional bits in SI units (m, m/s, ... or rad, rad/s, ...),
 * designed on the host from the workspace and the limits (slosh_fir_q31_design
 * in slosh_qdesign.h). The sample rate is rate_mul / 2^rate_shift Hz.
 *
 * Arithmetic per stage j of length N_j (same structure as the float build):
 *   running sums   int64, exact (sums of int32 samples; no drift, no rounding)
 *   average        round(sum * R_j / 2^A_j), R_j = round(2^A_j / N_j) in
 *                  [2^31, 2^32) (relative error < 2^-31), 96-bit product
 *   new level j+1  round((newest - oldest) * M_j / 2^S_j): the difference of
 *                  two int32 samples times 2^(s_{j+1} - s_j) f_s / N_j, M_j in
 *                  [2^31, 2^32)
 * R_j, M_j, S_j are computed exactly in integers when the stage lengths are
 * set (init), so the planner can change lengths online. All results saturate;
 * a window holding one value outputs that value exactly with zero
 * derivatives, as in the float build.
 */
#ifndef SLOSH_FIR_Q31_H
#define SLOSH_FIR_Q31_H

#include <stddef.h>
#include <stdint.h>

#include "slosh/slosh_fx.h"
#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_FIR_Q31_MAX_STAGES 6
#define SLOSH_FIR_Q31_MAX_DIM 3

typedef struct {
    int level_shift[SLOSH_FIR_Q31_MAX_STAGES + 1]; /* fractional bits of level k, 0..40 */
    uint32_t rate_mul;                             /* sample rate = rate_mul / 2^rate_shift [Hz] */
    int rate_shift;                                /* 0..31 */
} slosh_fir_q31_format;

typedef struct {
    int len, head, quiet;
    int filled;                                              /* slots written since the reset (<= len) */
    int32_t *buf;                                            /* len * levels * dim, caller-owned */
    int32_t rest[SLOSH_FIR_Q31_MAX_STAGES * SLOSH_FIR_Q31_MAX_DIM]; /* the slot every unwritten one holds */
    int64_t sum[SLOSH_FIR_Q31_MAX_STAGES * SLOSH_FIR_Q31_MAX_DIM]; /* running sums, level l component i at [l dim + i] */
    uint32_t avg_mul;                                        /* R_j */
    int avg_shift;                                           /* A_j */
    uint32_t diff_mul;                                       /* M_j */
    int diff_shift;                                          /* S_j */
} slosh_fir_q31_stage;

typedef struct {
    int n_stages, dim;
    slosh_fir_q31_format fmt;
    slosh_fir_q31_stage stage[SLOSH_FIR_Q31_MAX_STAGES];
    /* out[k][i]: k-th derivative of component i in level k's format. */
    int32_t out[SLOSH_FIR_Q31_MAX_STAGES + 1][SLOSH_FIR_Q31_MAX_DIM];
    int ready;
} slosh_fir_q31;

/* int32 values the buffers of stages with these lengths need (0 if invalid). */
size_t slosh_fir_q31_memory_size(const int *len, int n_stages, int dim);

/*
 * At rest at `initial` (dim level-0 values). Errors: SLOSH_E_NULL,
 * SLOSH_E_RANGE (sizes, lengths, memory, a format whose scale factors do not
 * fit the shifts), with *f unchanged.
 */
slosh_status slosh_fir_q31_init(slosh_fir_q31 *f, int n_stages, int dim, const int *len,
                                const slosh_fir_q31_format *fmt, int32_t *memory, size_t capacity,
                                const int32_t *initial);

/* Pushes one level-0 sample (dim values) and updates f->out. */
slosh_status slosh_fir_q31_step(slosh_fir_q31 *f, const int32_t *input);

/* Oldest value of `level` in stage j's window (the one the next step removes). */
const int32_t *slosh_fir_q31_oldest(const slosh_fir_q31 *f, int j, int level);

/* 1 if every stage holds a constant input with zero derivatives. */
int slosh_fir_q31_at_rest(const slosh_fir_q31 *f);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_FIR_Q31_H */
