/* slosh_fir_q31.c - fixed-point moving-average FIR cascade (see header). */
#include "slosh/slosh_fir_q31.h"

size_t slosh_fir_q31_memory_size(const int *len, int n_stages, int dim)
{
    size_t total = 0;
    if (len == NULL || n_stages < 1 || n_stages > SLOSH_FIR_Q31_MAX_STAGES || dim < 1 || dim > SLOSH_FIR_Q31_MAX_DIM)
        return 0;
    for (int j = 0; j < n_stages; ++j) {
        if (len[j] < 1) return 0;
        total += (size_t)len[j] * (size_t)(j + 1) * (size_t)dim;
    }
    return total;
}

/* Levels 0..j of sample s in stage j (level l, component i at [l dim + i]).
 * A slot not written since the reset holds the rest value: the reset writes
 * no buffer (O(1), so a move can start within one tick), and slots are
 * written in index order from 0, so slot s is written once s < filled. */
static const int32_t *slot_read(const slosh_fir_q31_stage *st, int j, int dim, int s)
{
    return s < st->filled ? st->buf + (size_t)s * (size_t)(j + 1) * (size_t)dim : st->rest;
}

static int32_t *slot_write(const slosh_fir_q31_stage *st, int j, int dim, int s)
{
    return st->buf + (size_t)s * (size_t)(j + 1) * (size_t)dim;
}

static int bit_length(uint32_t v) { return v ? 32 - __builtin_clz(v) : 0; }

/* round(num 2^k / den) for num, den >= 1 and 0 <= k <= 62 (results >= 2^32 are not needed). */
static uint64_t rounded_quotient(uint32_t num, uint32_t den, int k)
{
    /* quotients of 2^32 or more are reported as 2^32; below, 32-bit-quotient divisions */
    if (k <= 31) {
        const uint64_t n = ((uint64_t)num << k) + den / 2u;
        return (n >> 32) >= den ? (uint64_t)1 << 32 : slosh_fx_udiv64_32(n, den, NULL);
    }
    const uint64_t n = (uint64_t)num << 31;
    if ((n >> 32) >= den) return (uint64_t)1 << 32;
    uint32_t r0;
    const uint64_t q0 = slosh_fx_udiv64_32(n, den, &r0);
    const int e = k - 31; /* r0 < den, e <= 31: r0 2^e < 2^63, and that over den is < 2^31 */
    if (q0 >> (32 - e)) return (uint64_t)1 << 32; /* >= 2^32 */
    return (q0 << e) + slosh_fx_udiv64_32(((uint64_t)r0 << e) + den / 2u, den, NULL);
}

/* Mantissa in [2^31, 2^32) and shift k with mant / 2^k = num / den (rounded);
 * -1 if k would exceed 62. Integer-only, used at init. */
static int scaled_quotient(uint32_t num, uint32_t den, uint32_t *mant)
{
    const int bn = bit_length(num);
    int k = 31 + bit_length(den) - bn - 1;
    if (k < 0) k = 0;
    /* The first k with rounded_quotient(num, den, k) >= 2^31, found without
     * dividing: floor((num 2^k + floor(den/2)) / den) >= 2^31 exactly when
     * num 2^k >= 2^31 den - floor(den/2) (< 2^63; num 2^k >= 2^63 when bn + k > 63). */
    const uint64_t bound = ((uint64_t)den << 31) - den / 2u;
    while (k <= 62 && bn + k <= 63 && ((uint64_t)num << k) < bound) ++k;
    if (k > 62) return -1;
    const uint64_t q = rounded_quotient(num, den, k);
    if (q >= ((uint64_t)1 << 32)) return -1; /* only when num/den >= 2^32: not representable */
    *mant = (uint32_t)q;
    return k;
}

static void reset_stage(slosh_fir_q31_stage *st, int j, int dim, const int32_t *value)
{
    /* level 0 (the first dim values) holds the value, levels 1..j (the only others the stage uses) zero */
    for (int i = 0; i < dim; ++i) {
        st->rest[i] = value[i];
        st->sum[i] = (int64_t)st->len * value[i];
    }
    for (int k = dim; k < (j + 1) * dim; ++k) {
        st->rest[k] = 0;
        st->sum[k] = 0;
    }
    st->filled = 0;
    st->head = 0;
    st->quiet = st->len;
}

slosh_status slosh_fir_q31_init(slosh_fir_q31 *f, int n_stages, int dim, const int *len,
                                const slosh_fir_q31_format *fmt, int32_t *memory, size_t capacity,
                                const int32_t *initial)
{
    if (f == NULL || len == NULL || fmt == NULL || memory == NULL || initial == NULL) return SLOSH_E_NULL;
    const size_t need = slosh_fir_q31_memory_size(len, n_stages, dim);
    if (need == 0 || need > capacity) return SLOSH_E_RANGE;
    if (fmt->rate_mul == 0 || fmt->rate_shift < 0 || fmt->rate_shift > 31) return SLOSH_E_RANGE;
    for (int k = 0; k <= n_stages; ++k)
        if (fmt->level_shift[k] < 0 || fmt->level_shift[k] > 40) return SLOSH_E_RANGE;
    /* The stages' scalings first (nothing is written on an error). */
    uint32_t avg_mul[SLOSH_FIR_Q31_MAX_STAGES], diff_mul[SLOSH_FIR_Q31_MAX_STAGES];
    int avg_shift[SLOSH_FIR_Q31_MAX_STAGES], diff_shift[SLOSH_FIR_Q31_MAX_STAGES];
    for (int j = 0; j < n_stages; ++j) {
        if (len[j] == 1) {
            avg_mul[j] = 0;
            avg_shift[j] = 0;
        } else {
            avg_shift[j] = scaled_quotient(1u, (uint32_t)len[j], &avg_mul[j]);
            if (avg_shift[j] < 0) return SLOSH_E_RANGE;
        }
        /* factor 2^(s_{j+1} - s_j) rate / N_j = M 2^-(k + rate_shift - ds) */
        const int k = scaled_quotient(fmt->rate_mul, (uint32_t)len[j], &diff_mul[j]);
        if (k < 0) return SLOSH_E_RANGE;
        diff_shift[j] = k + fmt->rate_shift - (fmt->level_shift[j + 1] - fmt->level_shift[j]);
        if (diff_shift[j] < 0 || diff_shift[j] > 62) return SLOSH_E_RANGE;
    }
    f->n_stages = n_stages;
    f->dim = dim;
    f->fmt = *fmt;
    int32_t *p = memory;
    for (int j = 0; j < n_stages; ++j) {
        slosh_fir_q31_stage *st = &f->stage[j];
        st->len = len[j];
        st->avg_mul = avg_mul[j];
        st->avg_shift = avg_shift[j];
        st->diff_mul = diff_mul[j];
        st->diff_shift = diff_shift[j];
        st->buf = p;
        p += (size_t)len[j] * (size_t)(j + 1) * (size_t)dim;
        reset_stage(&f->stage[j], j, dim, initial);
    }
    for (int i = 0; i < SLOSH_FIR_Q31_MAX_DIM; ++i) f->out[0][i] = (i < dim) ? initial[i] : 0;
    for (int k = 1; k <= SLOSH_FIR_Q31_MAX_STAGES; ++k)
        for (int i = 0; i < SLOSH_FIR_Q31_MAX_DIM; ++i) f->out[k][i] = 0;
    f->ready = 1;
    return SLOSH_OK;
}

const int32_t *slosh_fir_q31_oldest(const slosh_fir_q31 *f, int j, int level)
{
    if (f == NULL || j < 0 || j >= f->n_stages || level < 0 || level > j) return NULL;
    const slosh_fir_q31_stage *st = &f->stage[j];
    return slot_read(st, j, f->dim, st->head) + (size_t)level * (size_t)f->dim;
}

int slosh_fir_q31_at_rest(const slosh_fir_q31 *f)
{
    for (int j = 0; j < f->n_stages; ++j)
        if (f->stage[j].quiet < f->stage[j].len) return 0;
    return 1;
}

/* The cascade on lv (level l component i at [l dim + i], the layout of a slot
 * and of the sums, so each stage is one flat loop); inlined with dim a
 * constant at each call site of slosh_fir_q31_step. Each element is compared
 * with the newest slot and read from the oldest before its slot is written,
 * as separate loops would (the newest and the written slot are one when len = 1). */
static inline __attribute__((always_inline)) void step_cascade(slosh_fir_q31 *f, int dim, const int32_t *input)
{
    int32_t lv[(SLOSH_FIR_Q31_MAX_STAGES + 1) * SLOSH_FIR_Q31_MAX_DIM];
    for (int i = 0; i < dim; ++i) lv[i] = input[i];
    for (int j = 0; j < f->n_stages; ++j) {
        slosh_fir_q31_stage *st = &f->stage[j];
        const int n = (j + 1) * dim, top0 = j * dim; /* values of a slot; where level j starts */
        const int32_t *newest = slot_read(st, j, dim, st->head == 0 ? st->len - 1 : st->head - 1);
        const int32_t *old = slot_read(st, j, dim, st->head);
        int32_t *put = slot_write(st, j, dim, st->head);
        /* Same input as the newest slot? While moving, level 0 already differs: the
         * other elements are not compared. */
        int same = 1;
        for (int k = 0; k < n && same; ++k) same = newest[k] == lv[k];
        int64_t *sum = st->sum;
        for (int k = 0; k < top0; ++k) {
            sum[k] += (int64_t)lv[k] - old[k]; /* |sum| <= N 2^31: exact */
            put[k] = lv[k];
        }
        /* The scalings' shifts are the stage's: where the 64-bit rounding shift is
         * below 32 bits (and the sums below 2^46) the short form, checked once here. */
        const uint32_t diff_mul = st->diff_mul, avg_mul = st->avg_mul;
        const int diff_shift = st->diff_shift, avg_shift = st->avg_shift, len = st->len;
        const int diff_low = diff_shift >= 17 && diff_shift <= 47; /* |diff| < 2^33 */
        for (int k = top0; k < n; ++k) { /* level j also makes level j + 1 */
            const int64_t diff = (int64_t)lv[k] - old[k];
            lv[dim + k] = diff_low ? slosh_fx_mul64_low(diff, diff_mul, diff_shift)
                                   : slosh_fx_mul64(diff, diff_mul, diff_shift);
            sum[k] += diff;
            put[k] = lv[k];
        }
        if (st->filled < len) st->filled++;
        st->head = (st->head + 1 == len) ? 0 : st->head + 1;
        st->quiet = same ? (st->quiet < len ? st->quiet + 1 : len) : 1;
        if (st->quiet < len && len > 1) {
            if (avg_shift >= 17 && avg_shift <= 47 && len <= (1 << 14)) /* |sum| <= N 2^31 < 2^46 */
                for (int k = 0; k < n; ++k) lv[k] = slosh_fx_mul64_low(sum[k], avg_mul, avg_shift);
            else
                for (int k = 0; k < n; ++k) lv[k] = slosh_fx_mul64(sum[k], avg_mul, avg_shift);
        }
        /* else: a uniform window (or N = 1) averages to the input itself */
    }
    for (int k = 0; k <= f->n_stages; ++k)
        for (int i = 0; i < dim; ++i) f->out[k][i] = lv[k * dim + i];
}

slosh_status slosh_fir_q31_step(slosh_fir_q31 *f, const int32_t *input)
{
    if (f == NULL || input == NULL) return SLOSH_E_NULL;
    if (!f->ready) return SLOSH_E_STATE;
    if (f->dim == 3)
        step_cascade(f, 3, input);
    else if (f->dim == 1)
        step_cascade(f, 1, input);
    else
        step_cascade(f, f->dim, input);
    return SLOSH_OK;
}
