/* slosh_planner_q31.c - online targets around the fixed-point FIR cascade (see header). */
#include "slosh/slosh_planner_q31.h"

#define LOG_ONE ((int64_t)1 << SLOSH_LOG2_FRAC)
#define POS_LIMIT (1 << 30)

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    if (b == 1) return a; /* the common single-stage block: no 64-bit division */
    const int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* log2(N + 1e-4) in Q24: a sample count with the float build's tolerance of 1e-4 sample. */
static int64_t log2_count(uint32_t N)
{
    return (int64_t)slosh_fx_log2(((uint64_t)N << 20) + 105u) - 20 * LOG_ONE; /* 105 = 1e-4 2^20 */
}

/* 2^target in Q30 (target in Q24, 0 <= target < 30 2^24): 2^e times the degree-9
 * Taylor polynomial of 2^f = e^(f ln 2), f in [0, 1), in Q30. Relative error below
 * 2.8e-8: the remainder 2 (ln 2)^10 / 10! = 1.4e-8, the coefficients' rounding 5e-9
 * and the Horner steps' truncations 9e-9 (the polynomial is at least 1). */
static uint64_t exp2_q30(int64_t target)
{
    static const uint32_t c[10] = {1073741824u, 744261118u, 257941248u, 59597083u, 10327387u,
                                   1431680u,    165394u,    16377u,     1419u,     109u};
    const int e = (int)(target >> SLOSH_LOG2_FRAC);
    const uint32_t f = (uint32_t)(target & (LOG_ONE - 1)); /* Q24 */
    uint32_t p = c[9];
    for (int i = 8; i >= 0; --i) p = c[i] + (uint32_t)(((uint64_t)p * f) >> SLOSH_LOG2_FRAC); /* < 2^31 */
    return (uint64_t)p << e; /* < 2^60 */
}

/* Smallest N >= 1 with log2_count(N) >= target (target in log2 samples, Q24), i.e.
 * N = ceil(T/dt - 1e-4) as in the float build; -1 for targets of 30 2^24 and more
 * (below, N <= 2^30: log2_count(2^30) = 30 2^24). log2_one: log2_count(1). log2_count(N) >= target means that the Q24 log2 of
 * z = N 2^20 + 105 reaches target + 20 2^24; that log2 is within 2 units of
 * 2^24 log2(z) (its truncations lower it by at most 1.05), so it holds for sure
 * where z 2^10 >= A (1 + 8.3e-8) and fails for sure where z 2^10 < A (1 - 8.3e-8),
 * A = 2^target in Q30 (exp2_q30, within 2.8e-8). N is then the smallest count
 * past the first band (A 2^-22 wide, 2.4e-7), unless N - 1 is inside the band
 * too (a threshold within about 2.4e-7 N of a whole count): only there are the
 * logarithms taken, stepping from that N (log2_count is non-decreasing in N). */
static int samples_for(int64_t target, int64_t log2_one)
{
    if (log2_one >= target) return 1;
    if ((target >> SLOSH_LOG2_FRAC) >= 30) return -1; /* target > 0 here */
    const uint64_t A = exp2_q30(target), band = (A >> 22) + 1u, c = (uint64_t)105u << 10;
    const uint64_t hi = A + band, lo = A - band; /* A >= 2^30: lo > c */
    uint32_t N = (uint32_t)((hi - c + ((uint64_t)1 << 30) - 1u) >> 30); /* smallest N with N 2^30 + c >= hi */
    if (N < 2) N = 2; /* the answer is at least 2 here (log2_count(1) < target) */
    if (N <= ((uint32_t)1 << 30) && ((uint64_t)(N - 1u) << 30) + c < lo) return (int)N;
    if (N > ((uint32_t)1 << 30)) N = (uint32_t)1 << 30; /* a target just below 30 2^24 */
    while (N > 1 && log2_count(N - 1) >= target) --N;
    while (log2_count(N) < target) ++N;
    return (int)N;
}

int slosh_planner_q31_samples_for(int64_t target) { return samples_for(target, log2_count(1)); }

static int same_limits(const slosh_limits_q31 *a, const slosh_limits_q31 *b)
{
    return a->vel == b->vel && a->acc == b->acc && a->jerk == b->jerk && a->snap == b->snap;
}

/* The logarithms a design takes from the configuration and the limits (Q24);
 * those of `known` where it holds them for these limits. */
static slosh_status design_logs(const slosh_planner_q31_config *cfg, const slosh_limits_q31 *lim,
                                const slosh_planner_q31_logs *known, slosh_planner_q31_logs *out)
{
    if (known != NULL && known->valid && same_limits(&known->lim, lim)) {
        *out = *known;
        return SLOSH_OK;
    }
    const int32_t L[4] = {lim->vel, lim->acc, lim->jerk, lim->snap};
    for (int k = 0; k < cfg->order; ++k) {
        if (L[k] <= 0) return SLOSH_E_RANGE;
        out->log_limit[k] = (int64_t)slosh_fx_log2((uint64_t)L[k]) - cfg->fmt.level_shift[k + 1] * LOG_ONE;
    }
    if (known != NULL && known->valid) {
        out->log_rate = known->log_rate;
        out->log_one = known->log_one;
    } else {
        out->log_rate = (int64_t)slosh_fx_log2(cfg->fmt.rate_mul) - cfg->fmt.rate_shift * LOG_ONE;
        out->log_one = log2_count(1);
    }
    out->lim = *lim;
    out->valid = 1;
    return SLOSH_OK;
}

/* slosh_planner_q31_lengths with the logarithms kept in *logs (and taken from it when it has them). */
static slosh_status lengths_logged(const slosh_planner_q31_config *cfg, uint32_t h, const slosh_limits_q31 *lim,
                                   slosh_planner_q31_logs *logs, int *len, int *n_out)
{
    const int order = cfg->order;
    int n = order;
    if (h == 0) {
        for (int j = 0; j < order; ++j) len[j] = 1;
    } else {
        slosh_planner_q31_logs d;
        const slosh_status st = design_logs(cfg, lim, logs, &d);
        if (st != SLOSH_OK) return st;
        *logs = d;
        int64_t logL[5]; /* log2 of h and the limits in SI units, Q24 */
        logL[0] = (int64_t)slosh_fx_log2(h) - cfg->fmt.level_shift[0] * LOG_ONE;
        for (int k = 0; k < order; ++k) logL[k + 1] = d.log_limit[k];
        /* pool adjacent violators on log T (float build: geometric means) */
        int64_t bsum[SLOSH_FIR_Q31_MAX_STAGES];
        int blen[SLOSH_FIR_Q31_MAX_STAGES], nb = 0;
        for (int k = 0; k < order; ++k) {
            bsum[nb] = logL[k] - logL[k + 1];
            blen[nb] = 1;
            ++nb;
            while (nb > 1 && floor_div(bsum[nb - 1], blen[nb - 1]) > floor_div(bsum[nb - 2], blen[nb - 2])) {
                bsum[nb - 2] += bsum[nb - 1];
                blen[nb - 2] += blen[nb - 1];
                --nb;
            }
        }
        const int64_t log_rate = d.log_rate, log2_one = d.log_one;
        int k = 0;
        for (int b = 0; b < nb; ++b) {
            const int N = samples_for(floor_div(bsum[b], blen[b]) + log_rate, log2_one);
            if (N < 0) return SLOSH_E_RANGE;
            for (int i = 0; i < blen[b]; ++i) len[k++] = N;
        }
    }
    if (cfg->zero_len > 0) len[n++] = cfg->zero_len;
    for (int a = 1; a < n; ++a) /* longest first */
        for (int b = a; b > 0 && len[b] > len[b - 1]; --b) {
            const int t = len[b];
            len[b] = len[b - 1];
            len[b - 1] = t;
        }
    while (slosh_fir_q31_memory_size(len, n, cfg->dim) > cfg->capacity) {
        if (n < 2 || len[0] <= len[1] || len[0] <= 1) return SLOSH_E_RANGE;
        const size_t over = slosh_fir_q31_memory_size(len, n, cfg->dim) - cfg->capacity;
        const int cut = (int)((over + (size_t)cfg->dim - 1) / (size_t)cfg->dim);
        len[0] = (len[0] - cut > len[1]) ? len[0] - cut : len[1];
    }
    *n_out = n;
    return SLOSH_OK;
}

slosh_status slosh_planner_q31_lengths(const slosh_planner_q31_config *cfg, uint32_t h, const slosh_limits_q31 *lim,
                                       int *len, int *n_out)
{
    if (cfg == NULL || lim == NULL || len == NULL || n_out == NULL) return SLOSH_E_NULL;
    slosh_planner_q31_logs none;
    none.valid = 0;
    return lengths_logged(cfg, h, lim, &none, len, n_out);
}

/* |a - b| (level-0 raw), exact floor of the integer root; values within +-2^30.
 * Radii come from slosh_fx_scale_div and are at most 2^31 - 1, so every
 * product below (difference <= 2^31 times radius <= 2^31) stays within 2^62. */
static uint32_t dist(int dim, const int32_t *a, const int32_t *b)
{
    uint64_t s = 0;
    for (int i = 0; i < dim; ++i) {
        const int64_t d = (int64_t)a[i] - b[i];
        s += (uint64_t)(d * d); /* <= 2^62 each, three < 2^64 */
    }
    return slosh_fx_isqrt64(s);
}

/* |a - b|^2 (exact, < 2^64 for values within +-2^30). */
static uint64_t dist2(int dim, const int32_t *a, const int32_t *b)
{
    uint64_t s = 0;
    for (int i = 0; i < dim; ++i) {
        const int64_t d = (int64_t)a[i] - b[i];
        s += (uint64_t)(d * d);
    }
    return s;
}

/* floor(sqrt(d2)) <= r exactly when d2 <= (r + 1)^2 - 1: the test without a root. */
static int within(uint64_t d2, uint64_t r) { return d2 <= (r + 1u) * (r + 1u) - 1u; }

static int32_t clamp_pos(int64_t v) { return v > POS_LIMIT ? POS_LIMIT : (v < -POS_LIMIT ? -POS_LIMIT : (int32_t)v); }

/* round(num / den) for den > 0 (64-bit). */
static int64_t div_round(int64_t num, int64_t den)
{
    return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
}

static void project_ball(int dim, const int32_t *x, const int32_t *c, uint32_t r, int32_t *out)
{
    const uint64_t d2 = dist2(dim, x, c);
    if (within(d2, r)) {
        for (int i = 0; i < dim; ++i) out[i] = x[i];
        return;
    }
    const uint32_t d = slosh_fx_isqrt64(d2); /* > r >= 0 here */
    for (int i = 0; i < dim; ++i) out[i] = clamp_pos((int64_t)c[i] + div_round(((int64_t)x[i] - c[i]) * (int64_t)r, d));
}

/* Nearest point to x inside ball(c1, r1) and ball(c2, r2) (the float build's slosh_planner_project). */
static void project(int dim, const int32_t *x, const int32_t *c1, uint32_t r1, const int32_t *c2, uint32_t r2,
                    int32_t *out)
{
    const uint32_t tol = 2u + (uint32_t)(((uint64_t)r1 + r2) >> 28);
    if (within(dist2(dim, x, c1), r1) && within(dist2(dim, x, c2), r2)) {
        for (int i = 0; i < dim; ++i) out[i] = x[i];
        return;
    }
    int32_t p[SLOSH_FIR_Q31_MAX_DIM];
    project_ball(dim, x, c1, r1, p);
    if (within(dist2(dim, p, c2), (uint64_t)r2 + tol)) {
        for (int i = 0; i < dim; ++i) out[i] = p[i];
        return;
    }
    project_ball(dim, x, c2, r2, p);
    if (within(dist2(dim, p, c1), (uint64_t)r1 + tol)) {
        for (int i = 0; i < dim; ++i) out[i] = p[i];
        return;
    }
    const uint32_t d = dist(dim, c1, c2);
    if (d <= tol) {
        project_ball(dim, x, r1 < r2 ? c1 : c2, r1 < r2 ? r1 : r2, out);
        return;
    }
    /* unit axis n (Q30), the circle's centre cc and radius rc */
    int32_t n[SLOSH_FIR_Q31_MAX_DIM], cc[SLOSH_FIR_Q31_MAX_DIM], v[SLOSH_FIR_Q31_MAX_DIM];
    for (int i = 0; i < dim; ++i) n[i] = (int32_t)div_round(((int64_t)c2[i] - c1[i]) * ((int64_t)1 << 30), d);
    /* a = (r1^2 - r2^2) / (2 d) + d / 2, clamped to [-r1, r1] */
    int64_t a = div_round((int64_t)r1 * r1 - (int64_t)r2 * r2, 2 * (int64_t)d) + (int64_t)d / 2;
    if (a > (int64_t)r1) a = r1;
    if (a < -(int64_t)r1) a = -(int64_t)r1;
    const uint32_t rc = slosh_fx_isqrt64((uint64_t)((int64_t)r1 * r1 - a * a));
    for (int i = 0; i < dim; ++i) cc[i] = clamp_pos((int64_t)c1[i] + slosh_fx_round_shift(a * n[i], 30));
    if (dim == 1) {
        out[0] = cc[0];
        return;
    }
    int32_t rel[SLOSH_FIR_Q31_MAX_DIM] = {0, 0, 0};
    for (int i = 0; i < dim; ++i) rel[i] = slosh_fx_sat32((int64_t)x[i] - cc[i]);
    int32_t along = slosh_fx_dot3(rel, n, 30);
    for (int i = 0; i < dim; ++i) v[i] = slosh_fx_sat32((int64_t)rel[i] - slosh_fx_mul(along, n[i], 30));
    const int32_t zero[SLOSH_FIR_Q31_MAX_DIM] = {0, 0, 0};
    uint32_t vn = dist(dim, v, zero);
    if (vn == 0) { /* x on the axis: any point of the circle is nearest */
        for (int i = 0; i < dim; ++i) v[i] = 0;
        v[(n[0] < 966367642 && n[0] > -966367642) ? 0 : 1] = 1 << 30; /* |n_x| < 0.9 */
        along = slosh_fx_dot3(v, n, 30);
        for (int i = 0; i < dim; ++i) v[i] = slosh_fx_sat32((int64_t)v[i] - slosh_fx_mul(along, n[i], 30));
        vn = dist(dim, v, zero);
        if (vn == 0) vn = 1;
    }
    for (int i = 0; i < dim; ++i) out[i] = clamp_pos((int64_t)cc[i] + div_round((int64_t)rc * v[i], vn));
}

/* Restarts the cascade at rest at `from` with designed lengths; errors change nothing. */
static slosh_status apply_lengths(slosh_planner_q31 *p, const int *len, int n, const slosh_limits_q31 *lim,
                                  const int32_t *from)
{
    /* slosh_fir_q31_init writes nothing on an error: straight into p->fir */
    const slosh_status st =
        slosh_fir_q31_init(&p->fir, n, p->cfg.dim, len, &p->cfg.fmt, p->cfg.memory, p->cfg.capacity, from);
    if (st != SLOSH_OK) return st;
    p->n_stages = n;
    p->active = *lim;
    /* Limiter radii of this move (slosh_planner_q31_step): r1 = v T0 and r2 = a T0 T1,
     * the limits brought down to level 0 through the stages' scalings. */
    const slosh_fir_q31_stage *s0 = &p->fir.stage[0];
    const int32_t r1 = slosh_fx_scale_div(lim->vel, s0->diff_shift, s0->diff_mul);
    p->radius[0] = r1 > 0 ? (uint32_t)r1 : 0u;
    p->radius[1] = (uint32_t)INT32_MAX; /* one stage: no second ball (concentric and larger) */
    if (n > 1) {
        const slosh_fir_q31_stage *s1 = &p->fir.stage[1];
        const int32_t a_t1 = slosh_fx_scale_div(lim->acc, s1->diff_shift, s1->diff_mul);
        const int32_t r2 = slosh_fx_scale_div(a_t1, s0->diff_shift, s0->diff_mul);
        p->radius[1] = r2 > 0 ? (uint32_t)r2 : 0u;
    }
    return SLOSH_OK;
}

static slosh_status design(slosh_planner_q31 *p, uint32_t h, const slosh_limits_q31 *lim, const int32_t *from)
{
    int len[SLOSH_FIR_Q31_MAX_STAGES], n;
    const slosh_status st = slosh_planner_q31_lengths(&p->cfg, h, lim, len, &n);
    return st != SLOSH_OK ? st : apply_lengths(p, len, n, lim, from);
}

static int in_range(const slosh_planner_q31_config *cfg, const int32_t *x)
{
    for (int i = 0; i < cfg->dim; ++i)
        if (x[i] > cfg->range || x[i] < -cfg->range) return 0;
    return 1;
}

slosh_status slosh_planner_q31_init(slosh_planner_q31 *p, const slosh_planner_q31_config *cfg,
                                    const int32_t *initial, const slosh_limits_q31 *limits)
{
    if (p == NULL || cfg == NULL || initial == NULL || limits == NULL || cfg->memory == NULL) return SLOSH_E_NULL;
    if ((cfg->dim != 1 && cfg->dim != 3) || (cfg->order != 3 && cfg->order != 4) || cfg->zero_len < 0 ||
        cfg->range <= 0 || cfg->range > POS_LIMIT)
        return SLOSH_E_RANGE;
    slosh_status st = slosh_limits_q31_check(limits);
    if (st != SLOSH_OK) return st;
    if (cfg->order == 4 && limits->snap <= 0) return SLOSH_E_RANGE;
    if (!in_range(cfg, initial)) return SLOSH_E_RANGE;
    p->cfg = *cfg;
    st = design(p, 0, limits, initial);
    if (st != SLOSH_OK) return st;
    if ((st = design_logs(cfg, limits, NULL, &p->logs)) != SLOSH_OK) return st;
    for (int i = 0; i < SLOSH_FIR_Q31_MAX_DIM; ++i) p->target[i] = p->input[i] = (i < cfg->dim) ? initial[i] : 0;
    p->ready = 1;
    return SLOSH_OK;
}

int slosh_planner_q31_moving(const slosh_planner_q31 *p)
{
    for (int i = 0; i < p->cfg.dim; ++i)
        if (p->input[i] != p->target[i]) return 1;
    return !slosh_fir_q31_at_rest(&p->fir);
}

/* Everything slosh_planner_q31_check_target checks except the stage lengths. */
static slosh_status check_target_input(const slosh_planner_q31 *p, const int32_t *target, const slosh_limits_q31 *limits)
{
    if (p == NULL || target == NULL || limits == NULL) return SLOSH_E_NULL;
    if (!p->ready) return SLOSH_E_STATE;
    const slosh_status st = slosh_limits_q31_check(limits);
    if (st != SLOSH_OK) return st;
    if (p->cfg.order == 4 && limits->snap <= 0) return SLOSH_E_RANGE;
    if (!in_range(&p->cfg, target)) return SLOSH_E_RANGE;
    return SLOSH_OK;
}

slosh_status slosh_planner_q31_plan_target(const slosh_planner_q31 *p, const int32_t *target,
                                           const slosh_limits_q31 *limits, slosh_planner_q31_plan *plan)
{
    if (plan == NULL) return SLOSH_E_NULL;
    const slosh_status st = check_target_input(p, target, limits);
    if (st != SLOSH_OK) return st;
    plan->design = !slosh_planner_q31_moving(p);
    plan->h = 0;
    plan->n = 0;
    if (!plan->design) return SLOSH_OK;
    plan->h = dist(p->cfg.dim, target, p->fir.out[0]);
    plan->logs = p->logs;
    return lengths_logged(&p->cfg, plan->h, limits, &plan->logs, plan->len, &plan->n);
}

slosh_status slosh_planner_q31_set_planned(slosh_planner_q31 *p, const int32_t *target, const slosh_limits_q31 *limits,
                                           const slosh_planner_q31_plan *plan)
{
    if (p == NULL || target == NULL || limits == NULL || plan == NULL) return SLOSH_E_NULL;
    if (slosh_planner_q31_plan_starts_move(plan)) {
        int32_t here[SLOSH_FIR_Q31_MAX_DIM];
        for (int i = 0; i < p->cfg.dim; ++i) here[i] = p->fir.out[0][i];
        const slosh_status st = apply_lengths(p, plan->len, plan->n, limits, here);
        if (st != SLOSH_OK) return st;
        p->logs = plan->logs; /* those of the limits just designed with */
    }
    for (int i = 0; i < p->cfg.dim; ++i) p->target[i] = target[i];
    return SLOSH_OK;
}

slosh_status slosh_planner_q31_check_target(const slosh_planner_q31 *p, const int32_t *target,
                                            const slosh_limits_q31 *limits)
{
    slosh_planner_q31_plan plan;
    return slosh_planner_q31_plan_target(p, target, limits, &plan);
}

slosh_status slosh_planner_q31_set_target(slosh_planner_q31 *p, const int32_t *target, const slosh_limits_q31 *limits)
{
    /* The lengths are designed once: a refused design changes nothing. */
    slosh_planner_q31_plan plan;
    const slosh_status st = slosh_planner_q31_plan_target(p, target, limits, &plan);
    return st != SLOSH_OK ? st : slosh_planner_q31_set_planned(p, target, limits, &plan);
}

slosh_status slosh_planner_q31_step(slosh_planner_q31 *p)
{
    if (p == NULL) return SLOSH_E_NULL;
    if (!p->ready) return SLOSH_E_STATE;
    const int dim = p->cfg.dim;
    const slosh_fir_q31_stage *s0 = &p->fir.stage[0];
    const int32_t *u_old = slosh_fir_q31_oldest(&p->fir, 0, 0);
    int32_t c2[SLOSH_FIR_Q31_MAX_DIM], u[SLOSH_FIR_Q31_MAX_DIM];
    for (int i = 0; i < dim; ++i) c2[i] = u_old[i];
    if (p->n_stages > 1) {
        const int32_t *v_old = slosh_fir_q31_oldest(&p->fir, 1, 1);
        for (int i = 0; i < dim; ++i)
            c2[i] = clamp_pos((int64_t)u_old[i] + slosh_fx_scale_div(v_old[i], s0->diff_shift, s0->diff_mul));
    }
    const uint32_t r1 = p->radius[0], r2 = p->radius[1];
    project(dim, p->target, u_old, r1, c2, r2, u);
    const slosh_status st = slosh_fir_q31_step(&p->fir, u);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < dim; ++i) p->input[i] = u[i];
    return SLOSH_OK;
}
