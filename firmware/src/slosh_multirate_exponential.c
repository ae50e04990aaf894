/* slosh_multirate_exponential.c - the multirate estimator's exponential method (see slosh_multirate.h). */
#include "slosh/slosh_multirate.h"

#include <stddef.h>

/* The exponential method's: the new state, accelerations, remainder, gain and sums. */
typedef struct {
    int phase;
    slosh_mode_state k, y;
    slosh_real r[2], zf[2][2], kdw[2][3];
} pending_exp;

/* Exponential method: the f and w terms of mode n's forcing (slosh_mode_forcing without dw). */
static void forcing_f(const slosh_multirate_linear *l, const slosh_excitation *e, slosh_real gf[2])
{
    gf[0] = l->gs[0] * (e->f[0] + l->c0 * e->w[2] * e->w[0]);
    gf[1] = l->gs[1] * (e->f[1] + l->c0 * e->w[2] * e->w[1]);
}

/* The step's forcing h = g_f + kdw dw (kdw, 2 x 3 row-major, frozen at the step's start). */
static void forcing(const slosh_real *kdw, const slosh_real gf[2], const slosh_excitation *e, slosh_real h[2])
{
    for (int i = 0; i < 2; ++i)
        h[i] = gf[i] + kdw[3 * i] * e->dw[0] + kdw[3 * i + 1] * e->dw[1] + kdw[3 * i + 2] * e->dw[2];
}

/* Exponential method: the forcing sums, and on the step's end sample the update
 * and its evaluation (the accelerations in k, the new remainder term in r). */
static slosh_status evaluate_exponential(const slosh_multirate *mr, int n, const slosh_excitation *e,
                                         const slosh_multirate_mode *m, const slosh_multirate_exp_state *x,
                                         pending_exp *p)
{
    const slosh_multirate_linear *l = &mr->lin[n];
    const int ratio = mr->schedule.ratio[n];
    p->phase = (m->phase + 1 == ratio) ? 0 : m->phase + 1;
    slosh_real gf[2], h[2];
    forcing_f(l, e, gf);
    forcing(&x->kdw[0][0], gf, e, h);
    if (p->phase != 0) {
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) p->zf[i][j] = x->zf[i][j] + l->w[p->phase][j] * h[i];
        return SLOSH_OK;
    }
    /* the remainder at the last step starts with this step's kdw: r_j - kdw dw_j */
    slosh_real rem[SLOSH_MULTIRATE_REMAINDER_ORDER][2];
    for (int j = 0; j < SLOSH_MULTIRATE_REMAINDER_ORDER; ++j)
        for (int i = 0; i < 2; ++i)
            rem[j][i] = x->r[j][i] - x->kdw[i][0] * x->dw[j][0] - x->kdw[i][1] * x->dw[j][1] - x->kdw[i][2] * x->dw[j][2];
    for (int i = 0; i < 2; ++i) {
        const slosh_real q = m->y.s[i], v = m->y.s[2 + i];
        for (int j = 0; j < 2; ++j) {
            slosh_real z = l->phi[j][0] * q + l->phi[j][1] * v + x->zf[i][j] + l->w[ratio][j] * h[i];
            for (int k = 0; k < SLOSH_MULTIRATE_REMAINDER_ORDER; ++k) z += l->rc[k][j] * rem[k][i];
            if (!slosh_isfinite(z)) return SLOSH_E_NONFINITE;
            p->y.s[2 * j + i] = z;
        }
    }
    slosh_real qdd[2];
    const slosh_status st = slosh_mode_accel_dw(&mr->est.mode[n], &p->y.s[0], &p->y.s[2], e, qdd, p->kdw);
    if (st != SLOSH_OK) return st;
    p->k.s[0] = p->y.s[2];
    p->k.s[1] = p->y.s[3];
    p->k.s[2] = qdd[0];
    p->k.s[3] = qdd[1];
    forcing(&p->kdw[0][0], gf, e, h);
    for (int i = 0; i < 2; ++i) {
        p->r[i] = p->k.s[2 + i] + l->omega2 * p->y.s[i] + l->c * p->y.s[2 + i] - gf[i];
        p->zf[i][0] = l->w[0][0] * h[i];
        p->zf[i][1] = l->w[0][1] * h[i];
    }
    return SLOSH_OK;
}

static void commit_exponential(const pending_exp *p, const slosh_excitation *e, slosh_multirate_mode *m,
                               slosh_multirate_exp_state *x)
{
    m->phase = p->phase;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) x->zf[i][j] = p->zf[i][j];
    if (p->phase != 0) return;
    m->y = p->y;
    m->qdd_prev[0] = m->k[0].s[2];
    m->qdd_prev[1] = m->k[0].s[3];
    m->k[0] = p->k;
    for (int h = SLOSH_MULTIRATE_REMAINDER_ORDER - 1; h > 0; --h)
        for (int i = 0; i < 3; ++i) {
            if (i < 2) x->r[h][i] = x->r[h - 1][i];
            x->dw[h][i] = x->dw[h - 1][i];
        }
    for (int i = 0; i < 3; ++i) {
        if (i < 2) x->r[0][i] = p->r[i];
        x->dw[0][i] = e->dw[i];
        x->kdw[0][i] = p->kdw[0][i];
        x->kdw[1][i] = p->kdw[1][i];
    }
}

/* The constants of mode n: the linear part and the forcing's factors. */
static slosh_status linear_init(const slosh_mode_model *mm, slosh_real dt, int ratio, slosh_multirate_linear *l)
{
    l->c0 = mm->offset;
    if (mm->kind == SLOSH_MODEL_PEN) {
        l->gs[0] = SLOSH_R(1) / mm->length;
        l->gs[1] = -l->gs[0];
    } else {
        l->gs[0] = l->gs[1] = SLOSH_R(-1);
    }
    return slosh_multirate_linear_design(mm->omega * mm->omega, SLOSH_R(2) * mm->zeta * mm->omega, dt, ratio, l);
}

/* The exponential method's start of mode n at rest under `initial` (y = 0, k[0] set). */
static slosh_status start(slosh_multirate *mr, int n, const slosh_excitation *initial)
{
    slosh_multirate_mode *m = &mr->mode[n];
    slosh_status st;
    slosh_multirate_linear *l = &mr->lin[n];
    slosh_multirate_exp_state *x = &mr->xs[n];
    if ((st = linear_init(&mr->est.mode[n], mr->est.dt, mr->schedule.ratio[n], l)) != SLOSH_OK) return st;
    slosh_mode_dw_gain(&mr->est.mode[n], &m->y.s[0], x->kdw);
    slosh_real gf[2], h[2];
    forcing_f(l, initial, gf);
    forcing(&x->kdw[0][0], gf, initial, h);
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < SLOSH_MULTIRATE_REMAINDER_ORDER; ++j) {
            x->r[j][i] = m->k[0].s[2 + i] - gf[i];
            x->dw[j][i] = initial->dw[i];
        }
        x->zf[i][0] = l->w[0][0] * h[i];
        x->zf[i][1] = l->w[0][1] * h[i];
    }
    for (int j = 0; j < SLOSH_MULTIRATE_REMAINDER_ORDER; ++j) x->dw[j][2] = initial->dw[2];
    return SLOSH_OK;
}

static slosh_status advance(slosh_multirate *mr, int n, const slosh_excitation *e)
{
    pending_exp p;
    slosh_multirate_mode *m = &mr->mode[n];
    slosh_multirate_exp_state *x = &mr->xs[n];
    const slosh_status st = evaluate_exponential(mr, n, e, m, x, &p);
    if (st == SLOSH_OK) commit_exponential(&p, e, m, x);
    return st;
}

/* One tick (the sample checked by slosh_multirate_step): every mode evaluated before any is written. */
static slosh_status step(slosh_multirate *mr, const slosh_excitation *next)
{
    const int nm = mr->est.params.n_modes;
    pending_exp p[SLOSH_MAX_MODES];
    for (int n = 0; n < nm; ++n) {
        const slosh_status st = evaluate_exponential(mr, n, next, &mr->mode[n], &mr->xs[n], &p[n]);
        if (st != SLOSH_OK) return st;
    }
    for (int n = 0; n < nm; ++n) commit_exponential(&p[n], next, &mr->mode[n], &mr->xs[n]);
    mr->est.last = *next;
    mr->est.steps++;
    return SLOSH_OK;
}


slosh_status slosh_multirate_exponential_init(slosh_multirate *mr, const slosh_params *params,
                                              const slosh_estimator_config *cfg, slosh_real dt,
                                              const slosh_multirate_schedule *schedule,
                                              const slosh_excitation *initial)
{
    if (mr == NULL || params == NULL || cfg == NULL || schedule == NULL || initial == NULL) return SLOSH_E_NULL;
    mr->ready = 0;
    slosh_status st = slosh_estimator_init(&mr->est, params, cfg, dt, initial);
    if (st != SLOSH_OK) return st;
    if ((st = slosh_multirate_schedule_check(schedule, params->n_modes)) != SLOSH_OK) return st;
    if (schedule->method != SLOSH_MULTIRATE_EXPONENTIAL) return SLOSH_E_UNSUPPORTED;
    mr->schedule = *schedule;
    for (int n = 0; n < params->n_modes; ++n) {
        /* at rest since before t = 0 under `initial`: a step ended at the cycle origin */
        slosh_multirate_mode *m = &mr->mode[n];
        for (int i = 0; i < 4; ++i) m->y.s[i] = SLOSH_R(0);
        slosh_real qdd[2];
        if ((st = slosh_mode_accel(&mr->est.mode[n], &m->y.s[0], &m->y.s[2], initial, qdd)) != SLOSH_OK) return st;
        m->k[0].s[0] = m->k[0].s[1] = SLOSH_R(0);
        m->k[0].s[2] = m->qdd_prev[0] = qdd[0];
        m->k[0].s[3] = m->qdd_prev[1] = qdd[1];
        m->phase = 0;
        if ((st = start(mr, n, initial)) != SLOSH_OK) return st;
        for (int k = 0; k < schedule->phase[n]; ++k)
            if ((st = advance(mr, n, initial)) != SLOSH_OK) return st;
    }
    mr->exponential_step = step;
    mr->ready = 1;
    return SLOSH_OK;
}
