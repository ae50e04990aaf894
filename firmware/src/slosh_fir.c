/* slosh_fir.c - moving-average FIR cascade and its minimum-time design (see slosh_fir.h). */
#include "slosh/slosh_fir.h"

size_t slosh_fir_memory_size(const int *len, int n_stages, int dim)
{
    size_t total = 0;
    if (len == NULL || n_stages < 1 || n_stages > SLOSH_FIR_MAX_STAGES || dim < 1 || dim > SLOSH_FIR_MAX_DIM) return 0;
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
static const slosh_real *slot_read(const slosh_fir_stage *st, int j, int dim, int s)
{
    return s < st->filled ? st->buf + (size_t)s * (size_t)(j + 1) * (size_t)dim : st->rest;
}

static slosh_real *slot_write(const slosh_fir_stage *st, int j, int dim, int s)
{
    return st->buf + (size_t)s * (size_t)(j + 1) * (size_t)dim;
}

static void reset_stage(slosh_fir_stage *st, int j, int dim, const slosh_real *value)
{
    for (int l = 0; l <= j; ++l)
        for (int i = 0; i < dim; ++i) st->rest[l * dim + i] = (l == 0) ? value[i] : SLOSH_R(0);
    st->filled = 0;
    for (int l = 0; l <= j; ++l) /* the sums of levels 0..j (the only ones the stage uses) */
        for (int i = 0; i < dim; ++i) st->sum[l][i] = (l == 0) ? (slosh_real)st->len * value[i] : SLOSH_R(0);
    st->head = 0;
    st->quiet = st->len;
}

slosh_status slosh_fir_init(slosh_fir *f, int n_stages, int dim, const int *len, slosh_real dt,
                            slosh_real *memory, size_t capacity, const slosh_real *initial)
{
    if (f == NULL || len == NULL || memory == NULL || initial == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(dt)) return SLOSH_E_NONFINITE;
    if (!(dt > SLOSH_R(0))) return SLOSH_E_RANGE;
    const size_t need = slosh_fir_memory_size(len, n_stages, dim);
    if (need == 0 || need > capacity) return SLOSH_E_RANGE;
    for (int i = 0; i < dim; ++i)
        if (!slosh_isfinite(initial[i])) return SLOSH_E_NONFINITE;
    f->n_stages = n_stages;
    f->dim = dim;
    f->dt = dt;
    slosh_real *p = memory;
    for (int j = 0; j < n_stages; ++j) {
        slosh_fir_stage *st = &f->stage[j];
        st->len = len[j];
        st->buf = p;
        p += (size_t)len[j] * (size_t)(j + 1) * (size_t)dim;
        reset_stage(st, j, dim, initial);
    }
    for (int k = 0; k <= SLOSH_FIR_MAX_STAGES; ++k)
        for (int i = 0; i < SLOSH_FIR_MAX_DIM; ++i) f->out[k][i] = (k == 0 && i < dim) ? initial[i] : SLOSH_R(0);
    f->ready = 1;
    return SLOSH_OK;
}

const slosh_real *slosh_fir_oldest(const slosh_fir *f, int j, int level)
{
    if (f == NULL || j < 0 || j >= f->n_stages || level < 0 || level > j) return NULL;
    const slosh_fir_stage *st = &f->stage[j];
    return slot_read(st, j, f->dim, st->head) + (size_t)level * (size_t)f->dim;
}

int slosh_fir_at_rest(const slosh_fir *f)
{
    for (int j = 0; j < f->n_stages; ++j)
        if (f->stage[j].quiet < f->stage[j].len) return 0;
    return 1;
}

/* The soft-float build (the emulated-float comparison image, which must fit
 * the same flash budget) keeps the level loops as loops; the FPU build lets
 * the compiler peel them (faster, 1.5 KB more code). */
#if defined(__SOFTFP__)
#define FIR_LEVEL_LOOP _Pragma("GCC unroll 1")
#else
#define FIR_LEVEL_LOOP
#endif

/* Stage j on lv (levels 0..j of its input, replaced by its output levels
 * 0..j+1). Inlined, with dim a constant for one and three components,
 * so the component loops unroll; each element is read (newest, oldest)
 * before its slot is written, as the separate loops did (the newest and the
 * written slot are one when len = 1). */
static inline __attribute__((always_inline)) void step_stage(slosh_fir_stage *st, int j, int dim, slosh_real dt,
                                                             slosh_real (*lv)[SLOSH_FIR_MAX_DIM])
{
    const slosh_real inv_len = SLOSH_R(1) / (slosh_real)st->len;
    const slosh_real inv_t = SLOSH_R(1) / ((slosh_real)st->len * dt);
    /* Same input as the newest in the window (all levels)? */
    const slosh_real *newest = slot_read(st, j, dim, st->head == 0 ? st->len - 1 : st->head - 1);
    const slosh_real *old = slot_read(st, j, dim, st->head);
    slosh_real *put = slot_write(st, j, dim, st->head);
    /* Same input as the newest slot? While moving, level 0 already differs: the
     * other elements are not compared. */
    int same = 1;
    for (int l = 0; l <= j && same; ++l)
        for (int i = 0; i < dim && same; ++i) same = newest[l * dim + i] == lv[l][i];
    slosh_real top[SLOSH_FIR_MAX_DIM];
    FIR_LEVEL_LOOP
    for (int l = 0; l < j; ++l)
        for (int i = 0; i < dim; ++i) {
            const int x = l * dim + i;
            const slosh_real v = lv[l][i];
            const slosh_real d = v - old[x];
            st->sum[l][i] += d;
            put[x] = v;
        }
    for (int i = 0; i < dim; ++i) { /* the top level also makes the next derivative */
        const int x = j * dim + i;
        const slosh_real v = lv[j][i];
        const slosh_real d = v - old[x];
        top[i] = d * inv_t;
        st->sum[j][i] += d;
        put[x] = v;
    }
    if (st->filled < st->len) st->filled++;
    st->head = (st->head + 1 == st->len) ? 0 : st->head + 1;
    st->quiet = same ? (st->quiet < st->len ? st->quiet + 1 : st->len) : 1;
    if (st->quiet >= st->len) {
        /* Whole window identical: make the sums exact; the average is the input itself. */
        FIR_LEVEL_LOOP
        for (int l = 0; l <= j; ++l)
            for (int i = 0; i < dim; ++i) st->sum[l][i] = (slosh_real)st->len * lv[l][i];
    } else {
        FIR_LEVEL_LOOP
        for (int l = 0; l <= j; ++l)
            for (int i = 0; i < dim; ++i) lv[l][i] = st->sum[l][i] * inv_len;
    }
    for (int i = 0; i < dim; ++i) lv[j + 1][i] = top[i];
}

static inline __attribute__((always_inline)) void step_cascade(slosh_fir *f, int dim, const slosh_real *input)
{
    /* f->out is the working signal: levels 0..j enter stage j, 0..n_stages leave the last. */
    for (int i = 0; i < dim; ++i) f->out[0][i] = input[i];
    for (int j = 0; j < f->n_stages; ++j) step_stage(&f->stage[j], j, dim, f->dt, f->out);
}

/* Other component counts (no planner uses them): compiled for size. */
static __attribute__((noinline, cold)) void step_cascade_any(slosh_fir *f, int dim, const slosh_real *input)
{
    step_cascade(f, dim, input);
}

slosh_status slosh_fir_step(slosh_fir *f, const slosh_real *input)
{
    if (f == NULL || input == NULL) return SLOSH_E_NULL;
    if (!f->ready) return SLOSH_E_STATE;
    const int dim = f->dim;
    for (int i = 0; i < dim; ++i)
        if (!slosh_isfinite(input[i])) return SLOSH_E_NONFINITE;
    if (dim == 3) /* the translation planner: component loops unrolled */
        step_cascade(f, 3, input);
    else if (dim == 1) /* the rotation planner */
        step_cascade(f, 1, input);
    else
        step_cascade_any(f, dim, input);
    return SLOSH_OK;
}

/* Geometric mean of a block of `len` durations whose product is prod (a single duration as it is). */
static slosh_real block_mean(slosh_real prod, int len)
{
    return len == 1 ? prod : slosh_pow(prod, SLOSH_R(1) / (slosh_real)len);
}

slosh_status slosh_fir_design(slosh_real h, const slosh_real *limit, int n, slosh_real *duration)
{
    if (limit == NULL || duration == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(h)) return SLOSH_E_NONFINITE;
    if (h < SLOSH_R(0) || n < 1 || n > SLOSH_FIR_MAX_STAGES) return SLOSH_E_RANGE;
    for (int k = 0; k < n; ++k) {
        if (!slosh_isfinite(limit[k])) return SLOSH_E_NONFINITE;
        if (!(limit[k] > SLOSH_R(0))) return SLOSH_E_RANGE;
    }
    if (h == SLOSH_R(0)) {
        for (int k = 0; k < n; ++k) duration[k] = SLOSH_R(0);
        return SLOSH_OK;
    }
    /* Pool adjacent violators on log T_k so that T is non-increasing; a block
     * keeps the product of its durations (L_{a-1}/L_b) and takes its geometric mean. */
    slosh_real block_prod[SLOSH_FIR_MAX_STAGES];
    int block_len[SLOSH_FIR_MAX_STAGES];
    int nb = 0;
    for (int k = 0; k < n; ++k) {
        const slosh_real prev = (k == 0) ? h : limit[k - 1];
        block_prod[nb] = prev / limit[k];
        block_len[nb] = 1;
        ++nb;
        /* Merge while the new block's mean exceeds the previous block's mean. */
        while (nb > 1) {
            const slosh_real m_prev = block_mean(block_prod[nb - 2], block_len[nb - 2]);
            const slosh_real m_last = block_mean(block_prod[nb - 1], block_len[nb - 1]);
            if (m_last <= m_prev) break;
            block_prod[nb - 2] *= block_prod[nb - 1];
            block_len[nb - 2] += block_len[nb - 1];
            --nb;
        }
    }
    int k = 0;
    for (int b = 0; b < nb; ++b) {
        const slosh_real m = block_mean(block_prod[b], block_len[b]);
        for (int i = 0; i < block_len[b]; ++i) duration[k++] = m;
    }
    return SLOSH_OK;
}
