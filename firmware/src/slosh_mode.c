/* slosh_mode.c - generic moving-frame equation of motion of one mode. */
#include "slosh/slosh_mode.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

slosh_status slosh_mode_model_init(slosh_mode_model *m, const slosh_params *p, int n,
                                   slosh_model_kind kind, slosh_real alpha, int spring_order)
{
    if (m == NULL || p == NULL) return SLOSH_E_NULL;
    if (n < 0 || n >= p->n_modes) return SLOSH_E_RANGE;
    switch (kind) {
    case SLOSH_MODEL_PMSD:
    case SLOSH_MODEL_PMD:
    case SLOSH_MODEL_LMSD:
    case SLOSH_MODEL_PEN: break;
    default: return SLOSH_E_UNSUPPORTED;
    }
    const slosh_mode_params *mp = &p->mode[n];
    const slosh_real R = p->container.radius;
    m->kind = kind;
    m->length = mp->length;
    m->offset = SLOSH_R(0.5) * p->container.fill_height + mp->height;
    m->omega = mp->omega;
    m->zeta = mp->zeta;
    m->spring_coeff = SLOSH_R(0);
    m->spring_order = 1;
    if (kind == SLOSH_MODEL_PMSD) {
        if (!slosh_isfinite(alpha)) return SLOSH_E_NONFINITE;
        if (alpha < SLOSH_R(0) || spring_order < 1 || spring_order > SLOSH_SPRING_ORDER_MAX)
            return SLOSH_E_RANGE;
        slosh_real r_pow = SLOSH_R(1); /* R^(2w-2) */
        for (int i = 1; i < spring_order; ++i) r_pow *= R * R;
        m->spring_coeff = alpha * mp->omega * mp->omega / r_pow;
        m->spring_order = spring_order;
    } else if (kind == SLOSH_MODEL_LMSD) {
        m->spring_coeff = mp->omega * mp->omega;
    }
    return SLOSH_OK;
}

/* Geometry of the constraint: p, the Jacobian columns j0, j1, and J_d q_d. */
typedef struct {
    slosh_real p[3], j0[3], j1[3], jdqd[3];
} surface_eval;

static inline void eval_surface(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                                surface_eval *s)
{
    const slosh_real l = m->length;
    if (m->kind == SLOSH_MODEL_PEN) {
        slosh_real sy, cy, sx, cx;
        slosh_sincos(q[0], &sy, &cy);
        slosh_sincos(q[1], &sx, &cx);
        const slosh_real a = qd[0], b = qd[1];
        /* n = [-cx sy, sx, -cx cy] */
        s->p[0] = -l * cx * sy;
        s->p[1] = l * sx;
        s->p[2] = m->offset + l - l * cx * cy;
        s->j0[0] = -l * cx * cy; s->j0[1] = SLOSH_R(0); s->j0[2] = l * cx * sy;
        s->j1[0] = l * sx * sy;  s->j1[1] = l * cx;     s->j1[2] = l * sx * cy;
        /* second derivatives of n: d2/dy2 = [cx sy, 0, cx cy], d2/dydx = [sx cy, 0, -sx sy],
         * d2/dx2 = [cx sy, -sx, cx cy] */
        const slosh_real aa = a * a, ab2 = SLOSH_R(2) * a * b, bb = b * b;
        s->jdqd[0] = l * (cx * sy * (aa + bb) + sx * cy * ab2);
        s->jdqd[1] = -l * sx * bb;
        s->jdqd[2] = l * (cx * cy * (aa + bb) - sx * sy * ab2);
    } else {
        const slosh_real x = q[0], y = q[1];
        s->p[0] = x;
        s->p[1] = y;
        s->j0[0] = SLOSH_R(1); s->j0[1] = SLOSH_R(0);
        s->j1[0] = SLOSH_R(0); s->j1[1] = SLOSH_R(1);
        s->jdqd[0] = s->jdqd[1] = SLOSH_R(0);
        if (m->kind == SLOSH_MODEL_LMSD) {
            s->p[2] = m->offset;
            s->j0[2] = s->j1[2] = s->jdqd[2] = SLOSH_R(0);
        } else {
            const slosh_real il = SLOSH_R(1) / l;
            s->p[2] = m->offset + SLOSH_R(0.5) * il * (x * x + y * y);
            s->j0[2] = x * il;
            s->j1[2] = y * il;
            s->jdqd[2] = il * (qd[0] * qd[0] + qd[1] * qd[1]);
        }
    }
}

static void cross(const slosh_real a[3], const slosh_real b[3], slosh_real out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static slosh_real dot(const slosh_real a[3], const slosh_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Spring force gradient dV_e/dq per unit mass (surface models only). */
static void spring_gradient(const slosh_mode_model *m, const slosh_real q[2], slosh_real grad[2])
{
    grad[0] = grad[1] = SLOSH_R(0);
    if (m->spring_coeff == SLOSH_R(0) || m->kind == SLOSH_MODEL_PEN) return;
    const slosh_real r2 = q[0] * q[0] + q[1] * q[1];
    slosh_real k = m->spring_coeff;
    for (int i = 1; i < m->spring_order; ++i) k *= r2;
    grad[0] = k * q[0];
    grad[1] = k * q[1];
}

/* q_dd from an evaluated surface. */
static inline slosh_status accel_at(const slosh_mode_model *m, const surface_eval *s, const slosh_real q[2],
                                    const slosh_real qd[2], const slosh_excitation *e, slosh_real qdd[2])
{
    slosh_real vrel[3], t1[3], t2[3], t3[3], a[3];
    for (int i = 0; i < 3; ++i) vrel[i] = s->j0[i] * qd[0] + s->j1[i] * qd[1];
    cross(e->dw, s->p, t1);    /* dw x p */
    cross(e->w, s->p, t3);
    cross(e->w, t3, t2);      /* w x (w x p) */
    cross(e->w, vrel, t3);    /* w x v_rel */
    for (int i = 0; i < 3; ++i) a[i] = e->f[i] + t1[i] + t2[i] + SLOSH_R(2) * t3[i] + s->jdqd[i];
    const slosh_real m00 = dot(s->j0, s->j0), m01 = dot(s->j0, s->j1), m11 = dot(s->j1, s->j1);
    slosh_real grad[2];
    spring_gradient(m, q, grad);
    const slosh_real c = SLOSH_R(2) * m->zeta * m->omega;
    const slosh_real b0 = -dot(s->j0, a) - grad[0] - c * (m00 * qd[0] + m01 * qd[1]);
    const slosh_real b1 = -dot(s->j1, a) - grad[1] - c * (m01 * qd[0] + m11 * qd[1]);
    const slosh_real det = m00 * m11 - m01 * m01;
    const slosh_real trace = m00 + m11;
    if (!(det > SLOSH_R(1e-9) * trace * trace)) return SLOSH_E_SINGULAR;
    const slosh_real inv = SLOSH_R(1) / det;
    qdd[0] = (m11 * b0 - m01 * b1) * inv;
    qdd[1] = (m00 * b1 - m01 * b0) * inv;
    return SLOSH_OK;
}

slosh_status slosh_mode_accel(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                              const slosh_excitation *e, slosh_real qdd[2])
{
    surface_eval s;
    eval_surface(m, q, qd, &s);
    return accel_at(m, &s, q, qd, e, qdd);
}

void slosh_mode_forcing(const slosh_mode_model *m, const slosh_excitation *e, slosh_real g[2])
{
    const slosh_real c0 = m->offset;
    const slosh_real ax = e->f[0] + c0 * (e->dw[1] + e->w[2] * e->w[0]);
    const slosh_real ay = e->f[1] + c0 * (e->w[2] * e->w[1] - e->dw[0]);
    if (m->kind == SLOSH_MODEL_PEN) {
        const slosh_real il = SLOSH_R(1) / m->length;
        g[0] = ax * il;
        g[1] = -ay * il;
    } else {
        g[0] = -ax;
        g[1] = -ay;
    }
}

/* d q_dd / d dw = (J^T J)^-1 J^T [p]x from an evaluated surface. */
static void dw_gain_at(const surface_eval *s, slosh_real k[2][3])
{
    const slosh_real m00 = dot(s->j0, s->j0), m01 = dot(s->j0, s->j1), m11 = dot(s->j1, s->j1);
    const slosh_real inv = SLOSH_R(1) / (m00 * m11 - m01 * m01);
    /* (J^T J)^-1 J^T: rows r0, r1 */
    slosh_real r[2][3];
    for (int i = 0; i < 3; ++i) {
        r[0][i] = (m11 * s->j0[i] - m01 * s->j1[i]) * inv;
        r[1][i] = (m00 * s->j1[i] - m01 * s->j0[i]) * inv;
    }
    /* times [p]x = [[0, -p2, p1], [p2, 0, -p0], [-p1, p0, 0]] */
    for (int i = 0; i < 2; ++i) {
        k[i][0] = r[i][1] * s->p[2] - r[i][2] * s->p[1];
        k[i][1] = r[i][2] * s->p[0] - r[i][0] * s->p[2];
        k[i][2] = r[i][0] * s->p[1] - r[i][1] * s->p[0];
    }
}

void slosh_mode_dw_gain(const slosh_mode_model *m, const slosh_real q[2], slosh_real k[2][3])
{
    const slosh_real zero[2] = {0, 0};
    surface_eval s;
    eval_surface(m, q, zero, &s);
    dw_gain_at(&s, k);
}

slosh_status slosh_mode_accel_dw(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                                 const slosh_excitation *e, slosh_real qdd[2], slosh_real k[2][3])
{
    surface_eval s;
    eval_surface(m, q, qd, &s);
    const slosh_status st = accel_at(m, &s, q, qd, e, qdd);
    if (st != SLOSH_OK) return st;
    dw_gain_at(&s, k);
    return SLOSH_OK;
}

slosh_real slosh_mode_energy(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                             slosh_real g)
{
    surface_eval s;
    eval_surface(m, q, qd, &s);
    slosh_real v[3];
    for (int i = 0; i < 3; ++i) v[i] = s.j0[i] * qd[0] + s.j1[i] * qd[1];
    slosh_real e = SLOSH_R(0.5) * dot(v, v) + g * s.p[2];
    if (m->kind != SLOSH_MODEL_PEN && m->spring_coeff != SLOSH_R(0)) {
        const slosh_real r2 = q[0] * q[0] + q[1] * q[1];
        slosh_real pw = r2; /* (r^2)^w */
        for (int i = 1; i < m->spring_order; ++i) pw *= r2;
        e += m->spring_coeff / (SLOSH_R(2) * (slosh_real)m->spring_order) * pw;
    }
    return e;
}

void slosh_mode_position(const slosh_mode_model *m, const slosh_real q[2], slosh_real p[3])
{
    const slosh_real zero[2] = {0, 0};
    surface_eval s;
    eval_surface(m, q, zero, &s);
    p[0] = s.p[0];
    p[1] = s.p[1];
    p[2] = s.p[2];
}
