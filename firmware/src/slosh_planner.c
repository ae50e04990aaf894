/* slosh_planner.c - online target handling around the FIR cascade (see header). */
#include "slosh/slosh_planner.h"

static slosh_real dist(int dim, const slosh_real *a, const slosh_real *b)
{
    slosh_real s = SLOSH_R(0);
    for (int i = 0; i < dim; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return slosh_sqrt(s);
}

/* Nearest point of ball(c, r) to x. */
static void project_ball(int dim, const slosh_real *x, const slosh_real *c, slosh_real r, slosh_real *out)
{
    const slosh_real d = dist(dim, x, c);
    const slosh_real s = (d > r && d > SLOSH_R(0)) ? r / d : SLOSH_R(1);
    for (int i = 0; i < dim; ++i) out[i] = c[i] + s * (x[i] - c[i]);
}

void slosh_planner_project(int dim, const slosh_real *x, const slosh_real *c1, slosh_real r1,
                           const slosh_real *c2, slosh_real r2, slosh_real *out)
{
    const slosh_real tol = SLOSH_R(1e-9) * (r1 + r2) + SLOSH_R(1e-12);
    if (dist(dim, x, c1) <= r1 && dist(dim, x, c2) <= r2) {
        for (int i = 0; i < dim; ++i) out[i] = x[i];
        return;
    }
    slosh_real p[SLOSH_FIR_MAX_DIM];
    project_ball(dim, x, c1, r1, p);
    if (dist(dim, p, c2) <= r2 + tol) {
        for (int i = 0; i < dim; ++i) out[i] = p[i];
        return;
    }
    project_ball(dim, x, c2, r2, p);
    if (dist(dim, p, c1) <= r1 + tol) {
        for (int i = 0; i < dim; ++i) out[i] = p[i];
        return;
    }
    /* The nearest point lies on both spheres. */
    const slosh_real d = dist(dim, c1, c2);
    if (d <= tol) { /* concentric: the smaller ball is the intersection */
        project_ball(dim, x, r1 < r2 ? c1 : c2, r1 < r2 ? r1 : r2, out);
        return;
    }
    slosh_real n[SLOSH_FIR_MAX_DIM], cc[SLOSH_FIR_MAX_DIM], v[SLOSH_FIR_MAX_DIM];
    for (int i = 0; i < dim; ++i) n[i] = (c2[i] - c1[i]) / d;
    slosh_real a = (r1 * r1 - r2 * r2 + d * d) / (SLOSH_R(2) * d);
    if (a > r1) a = r1;
    if (a < -r1) a = -r1;
    const slosh_real rc = slosh_sqrt(r1 * r1 - a * a);
    for (int i = 0; i < dim; ++i) cc[i] = c1[i] + a * n[i];
    if (dim == 1) { /* intervals: the sphere "circle" is the single point cc */
        out[0] = cc[0];
        return;
    }
    slosh_real along = SLOSH_R(0);
    for (int i = 0; i < dim; ++i) along += (x[i] - cc[i]) * n[i];
    for (int i = 0; i < dim; ++i) v[i] = x[i] - cc[i] - along * n[i];
    slosh_real vn = SLOSH_R(0);
    for (int i = 0; i < dim; ++i) vn += v[i] * v[i];
    vn = slosh_sqrt(vn);
    if (!(vn > SLOSH_R(0))) { /* x on the axis: any point of the circle is nearest */
        for (int i = 0; i < dim; ++i) v[i] = SLOSH_R(0);
        v[(slosh_fabs(n[0]) < SLOSH_R(0.9)) ? 0 : 1] = SLOSH_R(1);
        along = SLOSH_R(0);
        for (int i = 0; i < dim; ++i) along += v[i] * n[i];
        for (int i = 0; i < dim; ++i) v[i] -= along * n[i];
        vn = SLOSH_R(0);
        for (int i = 0; i < dim; ++i) vn += v[i] * v[i];
        vn = slosh_sqrt(vn);
    }
    for (int i = 0; i < dim; ++i) out[i] = cc[i] + rc * v[i] / vn;
}

/* Stage lengths (longest first) for a move of size h; no side effects. */
static slosh_status plan_lengths(const slosh_planner_config *cfg, slosh_real h, const slosh_limits *lim, int *len,
                                 int *n_out)
{
    const slosh_real limits[4] = {lim->vel, lim->acc, lim->jerk, lim->snap};
    slosh_real T[SLOSH_FIR_MAX_STAGES];
    const slosh_status st = slosh_fir_design(h, limits, cfg->order, T);
    if (st != SLOSH_OK) return st;
    int n = cfg->order;
    if (cfg->zero_period > SLOSH_R(0)) T[n++] = cfg->zero_period;
    for (int j = 0; j < n; ++j) {
        /* Round up, so the peaks stay within the limits, but treat values within
         * 1e-4 of a sample as that sample: float and double then agree on N
         * (the peak exceeds its limit by at most 1e-4/N relative). */
        const slosh_real samples = T[j] / cfg->dt;
        /* Range first: the conversion below is defined only for values an int holds. */
        if (!(samples - SLOSH_R(1e-4) < (slosh_real)SLOSH_FIR_MAX_STAGE_SAMPLES)) return SLOSH_E_RANGE;
        int N = (int)(samples - SLOSH_R(1e-4));
        if ((slosh_real)N < samples - SLOSH_R(1e-4)) ++N;
        len[j] = N < 1 ? 1 : N;
    }
    /* Longest first: fewest levels in the biggest buffer. */
    for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && len[b] > len[b - 1]; --b) {
            const int t = len[b];
            len[b] = len[b - 1];
            len[b - 1] = t;
        }
    while (slosh_fir_memory_size(len, n, cfg->dim) > cfg->capacity) {
        if (len[0] <= len[1] || len[0] <= 1) return SLOSH_E_RANGE;
        const size_t over = slosh_fir_memory_size(len, n, cfg->dim) - cfg->capacity;
        const int cut = (int)((over + (size_t)cfg->dim - 1) / (size_t)cfg->dim);
        len[0] = (len[0] - cut > len[1]) ? len[0] - cut : len[1];
    }
    *n_out = n;
    return SLOSH_OK;
}

/* Designs the stage lengths for a move of size h and restarts the cascade at rest at `from`. */
static slosh_status apply_lengths(slosh_planner *p, const int *len, int n, const slosh_limits *lim,
                                  const slosh_real *from)
{
    /* slosh_fir_init writes nothing on an error: straight into p->fir */
    const slosh_status st =
        slosh_fir_init(&p->fir, n, p->cfg.dim, len, p->cfg.dt, p->cfg.memory, p->cfg.capacity, from);
    if (st != SLOSH_OK) return st;
    p->n_stages = n;
    p->active = *lim;
    return SLOSH_OK;
}

static slosh_status design(slosh_planner *p, slosh_real h, const slosh_limits *lim, const slosh_real *from)
{
    int len[SLOSH_FIR_MAX_STAGES], n;
    const slosh_status st = plan_lengths(&p->cfg, h, lim, len, &n);
    return st != SLOSH_OK ? st : apply_lengths(p, len, n, lim, from);
}

slosh_status slosh_planner_init(slosh_planner *p, const slosh_planner_config *cfg, const slosh_real *initial,
                                const slosh_limits *limits)
{
    if (p == NULL || cfg == NULL || initial == NULL || limits == NULL || cfg->memory == NULL) return SLOSH_E_NULL;
    if ((cfg->dim != 1 && cfg->dim != 3) || (cfg->order != 3 && cfg->order != 4)) return SLOSH_E_RANGE;
    if (!slosh_isfinite(cfg->dt) || !slosh_isfinite(cfg->zero_period)) return SLOSH_E_NONFINITE;
    if (!(cfg->dt > SLOSH_R(0)) || cfg->zero_period < SLOSH_R(0)) return SLOSH_E_RANGE;
    slosh_status st = slosh_limits_check(limits);
    if (st != SLOSH_OK) return st;
    if (cfg->order == 4 && !(limits->snap > SLOSH_R(0))) return SLOSH_E_RANGE;
    for (int i = 0; i < cfg->dim; ++i)
        if (!slosh_isfinite(initial[i])) return SLOSH_E_NONFINITE;
    p->cfg = *cfg;
    st = design(p, SLOSH_R(0), limits, initial);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < SLOSH_FIR_MAX_DIM; ++i) p->target[i] = p->input[i] = (i < cfg->dim) ? initial[i] : SLOSH_R(0);
    p->ready = 1;
    return SLOSH_OK;
}

int slosh_planner_moving(const slosh_planner *p)
{
    for (int i = 0; i < p->cfg.dim; ++i)
        if (p->input[i] != p->target[i]) return 1;
    return !slosh_fir_at_rest(&p->fir);
}

/* Everything slosh_planner_check_target checks except the stage lengths. */
static slosh_status check_target_input(const slosh_planner *p, const slosh_real *target, const slosh_limits *limits)
{
    if (p == NULL || target == NULL || limits == NULL) return SLOSH_E_NULL;
    if (!p->ready) return SLOSH_E_STATE;
    const slosh_status st = slosh_limits_check(limits);
    if (st != SLOSH_OK) return st;
    if (p->cfg.order == 4 && !(limits->snap > SLOSH_R(0))) return SLOSH_E_RANGE;
    for (int i = 0; i < p->cfg.dim; ++i)
        if (!slosh_isfinite(target[i])) return SLOSH_E_NONFINITE;
    return SLOSH_OK;
}

slosh_status slosh_planner_plan_target(const slosh_planner *p, const slosh_real *target, const slosh_limits *limits,
                                      slosh_planner_plan *plan)
{
    if (plan == NULL) return SLOSH_E_NULL;
    const slosh_status st = check_target_input(p, target, limits);
    if (st != SLOSH_OK) return st;
    plan->design = !slosh_planner_moving(p);
    plan->h = SLOSH_R(0);
    plan->n = 0;
    if (!plan->design) return SLOSH_OK;
    plan->h = dist(p->cfg.dim, target, p->fir.out[0]);
    return plan_lengths(&p->cfg, plan->h, limits, plan->len, &plan->n);
}

slosh_status slosh_planner_set_planned(slosh_planner *p, const slosh_real *target, const slosh_limits *limits,
                                      const slosh_planner_plan *plan)
{
    if (p == NULL || target == NULL || limits == NULL || plan == NULL) return SLOSH_E_NULL;
    if (slosh_planner_plan_starts_move(plan)) {
        slosh_real here[SLOSH_FIR_MAX_DIM];
        for (int i = 0; i < p->cfg.dim; ++i) here[i] = p->fir.out[0][i];
        const slosh_status st = apply_lengths(p, plan->len, plan->n, limits, here);
        if (st != SLOSH_OK) return st;
    }
    for (int i = 0; i < p->cfg.dim; ++i) p->target[i] = target[i];
    return SLOSH_OK;
}

slosh_status slosh_planner_check_target(const slosh_planner *p, const slosh_real *target, const slosh_limits *limits)
{
    slosh_planner_plan plan;
    return slosh_planner_plan_target(p, target, limits, &plan);
}

slosh_status slosh_planner_set_target(slosh_planner *p, const slosh_real *target, const slosh_limits *limits)
{
    /* The lengths are designed once: a refused design changes nothing. */
    slosh_planner_plan plan;
    const slosh_status st = slosh_planner_plan_target(p, target, limits, &plan);
    return st != SLOSH_OK ? st : slosh_planner_set_planned(p, target, limits, &plan);
}

slosh_status slosh_planner_step(slosh_planner *p)
{
    if (p == NULL) return SLOSH_E_NULL;
    if (!p->ready) return SLOSH_E_STATE;
    const int dim = p->cfg.dim;
    const slosh_real T0 = (slosh_real)p->fir.stage[0].len * p->cfg.dt;
    const slosh_real *u_old = slosh_fir_oldest(&p->fir, 0, 0);
    slosh_real c2[SLOSH_FIR_MAX_DIM], u[SLOSH_FIR_MAX_DIM];
    slosh_real r2 = SLOSH_R(1e30);
    for (int i = 0; i < dim; ++i) c2[i] = u_old[i];
    if (p->n_stages > 1) {
        const slosh_real T1 = (slosh_real)p->fir.stage[1].len * p->cfg.dt;
        const slosh_real *v_old = slosh_fir_oldest(&p->fir, 1, 1);
        for (int i = 0; i < dim; ++i) c2[i] += T0 * v_old[i];
        r2 = p->active.acc * T0 * T1;
    }
    slosh_planner_project(dim, p->target, u_old, p->active.vel * T0, c2, r2, u);
    const slosh_status st = slosh_fir_step(&p->fir, u);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < dim; ++i) p->input[i] = u[i];
    return SLOSH_OK;
}
