/* slosh_height.c - sloshing-height formulations (see header). */
#include "slosh/slosh_height.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

/* sqrt(a^2 + b^2): the plain root where the squares do not overflow (the
 * tick's case, and cheaper than hypot), hypot where they do. */
static slosh_real norm2(slosh_real a, slosh_real b)
{
    const slosh_real s = a * a + b * b;
    return slosh_isfinite(s) ? slosh_sqrt(s) : slosh_hypot(a, b);
}

static slosh_status height_of_mode(const slosh_params *p, int n, slosh_height_formula formula,
                                   const slosh_real q[2], slosh_real *eta)
{
    if (p == NULL || q == NULL || eta == NULL) return SLOSH_E_NULL;
    if (n < 0 || n >= p->n_modes) return SLOSH_E_RANGE;
    const slosh_mode_params *m = &p->mode[n];
    const slosh_real R = p->container.radius, h = p->container.fill_height;
    const slosh_real xi2m1 = m->xi * m->xi - SLOSH_R(1);
    const slosh_real r = norm2(q[0], q[1]);
    switch (formula) {
    case SLOSH_HEIGHT_PMSD:
        *eta = SLOSH_R(2) * R * m->omega * m->omega / (p->container.gravity * xi2m1) * r;
        return SLOSH_OK;
    case SLOSH_HEIGHT_NL:
        *eta = m->xi * m->xi * h * m->mass / (p->liquid_mass * R) * r;
        return SLOSH_OK;
    case SLOSH_HEIGHT_L:
    case SLOSH_HEIGHT_LP:
        *eta = SLOSH_R(4) * h * m->mass / (p->liquid_mass * R) * r;
        return SLOSH_OK;
    default: break;
    }
    slosh_real sy, cy, sx, cx;
    slosh_sincos(q[0], &sy, &cy);
    slosh_sincos(q[1], &sx, &cx);
    switch (formula) {
    case SLOSH_HEIGHT_PEN_RAD:
        *eta = SLOSH_R(2) * R / xi2m1 * slosh_sqrt(sy * sy * cx * cx + sx * sx);
        return SLOSH_OK;
    case SLOSH_HEIGHT_PEN_VERT: {
        /* 1 - cx cy = 2 sin^2 via half angles would be more accurate near 0;
         * use the identity 1 - cos a cos b = (1 - cos a) + cos a (1 - cos b). */
        slosh_real hx, hy, unused;
        slosh_sincos(SLOSH_R(0.5) * q[1], &hx, &unused);
        slosh_sincos(SLOSH_R(0.5) * q[0], &hy, &unused);
        const slosh_real one_minus = SLOSH_R(2) * hx * hx + cx * SLOSH_R(2) * hy * hy;
        *eta = SLOSH_R(2) * R / xi2m1 * slosh_sqrt(SLOSH_R(2) * (one_minus > 0 ? one_minus : 0));
        return SLOSH_OK;
    }
    case SLOSH_HEIGHT_PEN_TAN: {
        const slosh_real c = slosh_fabs(cx * cy);
        if (!(c > SLOSH_R(1e-6))) return SLOSH_E_SINGULAR;
        /* sin^2 beta = 1 - cx^2 cy^2 = sx^2 + cx^2 sy^2 */
        *eta = R * slosh_sqrt(sx * sx + cx * cx * sy * sy) / c;
        return SLOSH_OK;
    }
    case SLOSH_HEIGHT_PEN_TAN_XY: {
        if (!(slosh_fabs(cx) > SLOSH_R(1e-6)) || !(slosh_fabs(cy) > SLOSH_R(1e-6))) return SLOSH_E_SINGULAR;
        *eta = R * norm2(sx / cx, sy / cy);
        return SLOSH_OK;
    }
    default: break;
    }
    return SLOSH_E_UNSUPPORTED;
}

slosh_status slosh_height_mode(const slosh_params *p, int n, slosh_height_formula formula,
                               const slosh_real q[2], slosh_real *eta)
{
    slosh_real e;
    const slosh_status st = height_of_mode(p, n, formula, q, &e);
    if (st != SLOSH_OK) return st;
    /* A finite state can still map beyond the number range (x ~ 1e30 in float):
     * such a state is far outside every model, and no infinity leaves here. */
    if (!slosh_isfinite(e)) return SLOSH_E_SINGULAR;
    *eta = e;
    return SLOSH_OK;
}

slosh_real slosh_height_limit(const slosh_params *p, slosh_real rim_height)
{
    const slosh_real h = p->container.fill_height;
    const slosh_real freeboard = rim_height - h;
    return (rim_height > SLOSH_R(0) && freeboard < h) ? freeboard : h;
}

slosh_real slosh_height_vortex(const slosh_params *p, slosh_real w_z)
{
    const slosh_real R = p->container.radius;
    return R * R * w_z * w_z / (SLOSH_R(4) * p->container.gravity);
}
