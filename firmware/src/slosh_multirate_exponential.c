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

#define AUG 6 /* (q, q_d, u, u', u'', u''') */

/* o = a b. */
static void mul_aug(slosh_real a[AUG][AUG], slosh_real b[AUG][AUG], slosh_real o[AUG][AUG])
{
    for (int i = 0; i < AUG; ++i)
        for (int j = 0; j < AUG; ++j) {
            slosh_real v = SLOSH_R(0);
            for (int k = 0; k < AUG; ++k) v += a[i][k] * b[k][j];
            o[i][j] = v;
        }
}

/* e = exp(a): Taylor series of a / 2^s (max row sum <= 1/2) to order 14, squared s times. */
static void expm_aug(slosh_real a[AUG][AUG], slosh_real e[AUG][AUG])
{
    slosh_real norm = SLOSH_R(0);
    for (int i = 0; i < AUG; ++i) {
        slosh_real r = SLOSH_R(0);
        for (int j = 0; j < AUG; ++j) r += slosh_fabs(a[i][j]);
        if (r > norm) norm = r;
    }
    int s = 0;
    slosh_real scale = SLOSH_R(1);
    while (norm * scale > SLOSH_R(0.5) && s < 60) {
        scale *= SLOSH_R(0.5);
        ++s;
    }
    slosh_real x[AUG][AUG], term[AUG][AUG], t2[AUG][AUG];
    for (int i = 0; i < AUG; ++i)
        for (int j = 0; j < AUG; ++j) {
            x[i][j] = a[i][j] * scale;
            term[i][j] = e[i][j] = (i == j) ? SLOSH_R(1) : SLOSH_R(0);
        }
    for (int k = 1; k <= 14; ++k) {
        mul_aug(term, x, t2);
        for (int i = 0; i < AUG; ++i)
            for (int j = 0; j < AUG; ++j) {
                term[i][j] = t2[i][j] / (slosh_real)k;
                e[i][j] += term[i][j];
            }
    }
    for (; s > 0; --s) {
        mul_aug(e, e, t2);
        for (int i = 0; i < AUG; ++i)
            for (int j = 0; j < AUG; ++j) e[i][j] = t2[i][j];
    }
}

slosh_status slosh_multirate_linear_design(slosh_real omega2, slosh_real c, slosh_real dt, int ratio,
                                           slosh_multirate_linear *l)
{
    if (l == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(omega2) || !slosh_isfinite(c) || !slosh_isfinite(dt)) return SLOSH_E_NONFINITE;
    if (!(dt > SLOSH_R(0)) || omega2 < SLOSH_R(0) || c < SLOSH_R(0) || ratio < 1 || ratio > SLOSH_MULTIRATE_MAX_RATIO)
        return SLOSH_E_RANGE;
    l->omega2 = omega2;
    l->c = c;
    /* (q, q_d, u, u', u'', u'''): q_dd = -omega^2 q - c q_d + u, u a cubic in time */
    slosh_real a[AUG][AUG];
    for (int i = 0; i < AUG; ++i)
        for (int j = 0; j < AUG; ++j) a[i][j] = SLOSH_R(0);
    a[0][1] = dt;
    a[1][0] = -omega2 * dt;
    a[1][1] = -c * dt;
    for (int k = 1; k < AUG - 1; ++k) a[k][k + 1] = dt;
    slosh_real e1[AUG][AUG], eh[AUG][AUG], t[AUG][AUG];
    expm_aug(a, e1);
    /* one tick, u from u_a to u_b: z = Phi1 z + p0 u_a + p1 u_b */
    slosh_real p0[2], p1[2], pw[SLOSH_MULTIRATE_MAX_RATIO + 1][2][2];
    for (int j = 0; j < 2; ++j) {
        p1[j] = e1[j][3] / dt;
        p0[j] = e1[j][2] - p1[j];
    }
    /* pw[k] = Phi1^k, eh = e1^ratio */
    for (int i = 0; i < AUG; ++i)
        for (int j = 0; j < AUG; ++j) eh[i][j] = e1[i][j];
    for (int k = 1; k < ratio; ++k) {
        mul_aug(eh, e1, t);
        for (int i = 0; i < AUG; ++i)
            for (int j = 0; j < AUG; ++j) eh[i][j] = t[i][j];
    }
    pw[0][0][0] = pw[0][1][1] = SLOSH_R(1);
    pw[0][0][1] = pw[0][1][0] = SLOSH_R(0);
    for (int k = 1; k <= ratio; ++k)
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) pw[k][i][j] = e1[i][0] * pw[k - 1][0][j] + e1[i][1] * pw[k - 1][1][j];
    /* W_j = Phi1^(R-1-j) p0 (j < R) + Phi1^(R-j) p1 (j > 0) */
    for (int jj = 0; jj <= ratio; ++jj)
        for (int i = 0; i < 2; ++i) {
            slosh_real v = SLOSH_R(0);
            if (jj < ratio) v += pw[ratio - 1 - jj][i][0] * p0[0] + pw[ratio - 1 - jj][i][1] * p0[1];
            if (jj > 0) v += pw[ratio - jj][i][0] * p1[0] + pw[ratio - jj][i][1] * p1[1];
            l->w[jj][i] = v;
        }
    /* G_k = int_0^H Phi(H - s) B (s/H)^k ds = k! / H^k eh[.][2 + k]; the remainder through its
     * values at s = 0, -H, -2H, -3H in Newton's backward form, x = s/H:
     *   r0 + x D1 + x (x + 1) / 2 D2 + x (x + 1) (x + 2) / 6 D3 */
    const slosh_real H = (slosh_real)ratio * dt;
    for (int i = 0; i < 2; ++i) {
        l->phi[i][0] = eh[i][0];
        l->phi[i][1] = eh[i][1];
        const slosh_real G0 = eh[i][2], G1 = eh[i][3] / H, G2 = SLOSH_R(2) * eh[i][4] / (H * H),
                         G3 = SLOSH_R(6) * eh[i][5] / (H * H * H);
        slosh_real B[4] = {G0, G1, SLOSH_R(0.5) * (G2 + G1), (G3 + SLOSH_R(3) * G2 + SLOSH_R(2) * G1) / SLOSH_R(6)};
        for (int k = SLOSH_MULTIRATE_REMAINDER_ORDER; k < 4; ++k) B[k] = SLOSH_R(0);
        /* D1 = r0 - r1, D2 = r0 - 2 r1 + r2, D3 = r0 - 3 r1 + 3 r2 - r3 */
        const slosh_real rc[4] = {B[0] + B[1] + B[2] + B[3], -B[1] - SLOSH_R(2) * B[2] - SLOSH_R(3) * B[3],
                                  B[2] + SLOSH_R(3) * B[3], -B[3]};
        for (int h = 0; h < SLOSH_MULTIRATE_REMAINDER_ORDER; ++h) l->rc[h][i] = rc[h];
    }
    for (int i = 0; i < 2; ++i) {
        if (!slosh_isfinite(l->phi[i][0]) || !slosh_isfinite(l->phi[i][1])) return SLOSH_E_RANGE;
        for (int h = 0; h < SLOSH_MULTIRATE_REMAINDER_ORDER; ++h)
            if (!slosh_isfinite(l->rc[h][i])) return SLOSH_E_RANGE;
    }
    return SLOSH_OK;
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
slosh_status slosh_multirate_exponential_start(slosh_multirate *mr, int n, const slosh_excitation *initial)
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

slosh_status slosh_multirate_exponential_advance(slosh_multirate *mr, int n, const slosh_excitation *e)
{
    pending_exp p;
    slosh_multirate_mode *m = &mr->mode[n];
    slosh_multirate_exp_state *x = &mr->xs[n];
    const slosh_status st = evaluate_exponential(mr, n, e, m, x, &p);
    if (st == SLOSH_OK) commit_exponential(&p, e, m, x);
    return st;
}

/* Every mode evaluated before any is written. */
slosh_status slosh_multirate_exponential_step(slosh_multirate *mr, const slosh_excitation *next)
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

