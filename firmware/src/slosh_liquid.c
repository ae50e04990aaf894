/* slosh_liquid.c - liquid rotation about the container axis (see header). */
#include "slosh/slosh_liquid.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

#define LN_100 SLOSH_R(4.605170185988091)

slosh_real slosh_liquid_spin_up_time(const slosh_params *p)
{
    const slosh_real R = p->container.radius;
    return R * R / p->container.kinematic_viscosity;
}

/* phi1(x) = (1 - e^-x) / x and phi2(x) = (x - 1 + e^-x) / x^2, x >= 0: their
 * series sum_k (-x)^k / (k+1)! and sum_k (-x)^k / (k+2)! where the closed
 * forms cancel (x < 0.1, twelve terms: truncation below 1e-20). */
static void phi(slosh_real x, slosh_real *p1, slosh_real *p2)
{
    if (x < SLOSH_R(0.1)) {
        slosh_real s1 = SLOSH_R(0), s2 = SLOSH_R(0), term = SLOSH_R(1); /* (-x)^k / k! */
        for (int k = 0; k < 12; ++k) {
            s1 += term / (slosh_real)(k + 1);
            s2 += term / (slosh_real)((k + 1) * (k + 2));
            term *= -x / (slosh_real)(k + 1);
        }
        *p1 = s1;
        *p2 = s2;
        return;
    }
    const slosh_real em1 = slosh_expm1(-x); /* e^-x - 1 */
    *p1 = -em1 / x;
    *p2 = (x + em1) / (x * x);
}

slosh_status slosh_liquid_model_init(slosh_liquid_model *m, const slosh_liquid_config *cfg, const slosh_params *p,
                                     slosh_real h)
{
    if (m == NULL || cfg == NULL || p == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(h) || !slosh_isfinite(cfg->spin_up_time)) return SLOSH_E_NONFINITE;
    if (!(h > SLOSH_R(0))) return SLOSH_E_RANGE;
    switch (cfg->rotation) {
    case SLOSH_LIQUID_CONTAINER:
    case SLOSH_LIQUID_VISCOUS:
    case SLOSH_LIQUID_NONE: break;
    default: return SLOSH_E_UNSUPPORTED;
    }
    slosh_liquid_model r;
    r.rotation = cfg->rotation;
    r.h = h;
    const slosh_real t99 = cfg->spin_up_time > SLOSH_R(0) ? cfg->spin_up_time : slosh_liquid_spin_up_time(p);
    if (!(t99 > SLOSH_R(0)) || !slosh_isfinite(t99)) return SLOSH_E_RANGE;
    r.rate = cfg->rotation == SLOSH_LIQUID_VISCOUS ? LN_100 / t99 : SLOSH_R(0);
    for (int i = 0; i < 2; ++i) {
        const slosh_real tau = i == 0 ? h : SLOSH_R(0.5) * h;
        const slosh_real x = r.rate * tau;
        slosh_real p1, p2;
        phi(x, &p1, &p2);
        r.decay[i] = SLOSH_R(1) - x * p1; /* e^-x */
        r.g1[i] = tau * p1;
        r.g2[i] = tau * tau * p2;
        /* A spin-up time so short that the rate overflows gives no finite step. */
        if (!slosh_isfinite(r.decay[i]) || !slosh_isfinite(r.g1[i]) || !slosh_isfinite(r.g2[i])) return SLOSH_E_RANGE;
    }
    if (!slosh_isfinite(r.rate)) return SLOSH_E_RANGE;
    *m = r;
    return SLOSH_OK;
}

void slosh_liquid_start(const slosh_liquid_model *m, const slosh_excitation *e0, slosh_liquid_state *s)
{
    s->angle = SLOSH_R(0);
    s->rate = m->rotation == SLOSH_LIQUID_NONE ? -e0->w[2] : SLOSH_R(0);
}

/* The angle within half a turn of zero: a container that keeps turning one
 * way (the rotation-free model follows its whole turn) keeps the angle's precision. */
static slosh_real wrapped(slosh_real a)
{
    const slosh_real turn = SLOSH_R(6.283185307179586);
    if (a > SLOSH_R(0.5) * turn || a < SLOSH_R(-0.5) * turn) a -= turn * slosh_floor(a / turn + SLOSH_R(0.5));
    return a;
}

void slosh_liquid_advance(const slosh_liquid_model *m, const slosh_liquid_state *s, slosh_real wz0, slosh_real wz1,
                          int half, slosh_liquid_state *out)
{
    const int i = half ? 1 : 0;
    const slosh_real b = (wz1 - wz0) / m->h; /* slope of w_z */
    switch (m->rotation) {
    case SLOSH_LIQUID_VISCOUS:
        out->rate = s->rate * m->decay[i] - b * m->g1[i];
        out->angle = wrapped(s->angle + s->rate * m->g1[i] - b * m->g2[i]);
        return;
    case SLOSH_LIQUID_NONE: {
        const slosh_real tau = half ? SLOSH_R(0.5) * m->h : m->h;
        out->rate = -(wz0 + b * tau);
        out->angle = wrapped(s->angle - (wz0 + SLOSH_R(0.5) * b * tau) * tau);
        return;
    }
    default: *out = *s; return;
    }
}

/* out = Rz(angle)^T v given c = cos(angle), s = sin(angle). */
static void turn_back(slosh_real c, slosh_real s, const slosh_real v[3], slosh_real out[3])
{
    out[0] = c * v[0] + s * v[1];
    out[1] = -s * v[0] + c * v[1];
    out[2] = v[2];
}

void slosh_liquid_frame(const slosh_liquid_model *m, const slosh_liquid_state *s, const slosh_excitation *e,
                        slosh_excitation *out)
{
    if (m->rotation == SLOSH_LIQUID_CONTAINER) {
        *out = *e;
        return;
    }
    /* u = d(delta)/dt and du: -w_z and -dw_z without rotation, else from the drag. */
    const slosh_real u = m->rotation == SLOSH_LIQUID_NONE ? -e->w[2] : s->rate;
    const slosh_real du = m->rotation == SLOSH_LIQUID_NONE ? -e->dw[2] : -m->rate * u - e->dw[2];
    slosh_real c, sn;
    slosh_sincos(s->angle, &sn, &c);
    const slosh_real w[3] = {e->w[0], e->w[1], e->w[2] + u};
    /* dw + du e_z - u e_z x w, e_z x w = (-w_y, w_x, 0) */
    const slosh_real dw[3] = {e->dw[0] + u * e->w[1], e->dw[1] - u * e->w[0], e->dw[2] + du};
    turn_back(c, sn, e->f, out->f);
    turn_back(c, sn, w, out->w);
    turn_back(c, sn, dw, out->dw);
}
