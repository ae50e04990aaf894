/* slosh_params.c - model parameters from container geometry (see header). */
#include "slosh/slosh_params.h"

#include <stddef.h>

/* Roots of J1'(x) = 0 (Abramowitz & Stegun, Table 9.5, j'_{1,s}). */
static const double k_j1p_roots[SLOSH_MAX_MODES] = {
    1.8411837813, 5.3314427735, 8.5363163663, 11.7060049025, 14.8635886339};

void slosh_container_water(slosh_container *c, slosh_real radius, slosh_real fill_height)
{
    if (c == NULL) return;
    c->radius = radius;
    c->fill_height = fill_height;
    c->density = SLOSH_R(SLOSH_WATER_DENSITY);
    c->kinematic_viscosity = SLOSH_R(SLOSH_WATER_KINEMATIC_VISCOSITY);
    c->gravity = SLOSH_R(SLOSH_G0);
}

static int within(slosh_real x, double lo, double hi) { return x >= (slosh_real)lo && x <= (slosh_real)hi; }

slosh_status slosh_params_compute(const slosh_container *c, int n_modes, slosh_params *out)
{
    if (c == NULL || out == NULL) return SLOSH_E_NULL;
    const slosh_real vals[5] = {c->radius, c->fill_height, c->density, c->kinematic_viscosity,
                                c->gravity};
    for (int i = 0; i < 5; ++i)
        if (!slosh_isfinite(vals[i])) return SLOSH_E_NONFINITE;
    if (!within(c->radius, SLOSH_RADIUS_MIN, SLOSH_RADIUS_MAX) ||
        !within(c->density, SLOSH_DENSITY_MIN, SLOSH_DENSITY_MAX) ||
        !within(c->kinematic_viscosity, SLOSH_KINEMATIC_VISCOSITY_MIN, SLOSH_KINEMATIC_VISCOSITY_MAX) ||
        !within(c->gravity, SLOSH_GRAVITY_MIN, SLOSH_GRAVITY_MAX))
        return SLOSH_E_RANGE;
    if (n_modes < 1 || n_modes > SLOSH_MAX_MODES) return SLOSH_E_RANGE;
    const slosh_real R = c->radius, h = c->fill_height, g = c->gravity;
    const slosh_real ratio = h / R;
    if (!(ratio >= SLOSH_R(SLOSH_FILL_RATIO_MIN) && ratio <= SLOSH_R(SLOSH_FILL_RATIO_MAX)))
        return SLOSH_E_RANGE;

    slosh_params p;
    p.container = *c;
    p.liquid_mass = c->density * SLOSH_R(3.14159265358979323846) * R * R * h;
    p.n_modes = n_modes;
    const slosh_real visc = SLOSH_R(0.92) * slosh_sqrt(c->kinematic_viscosity / slosh_sqrt(g * R * R * R));
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) {
        slosh_mode_params *m = &p.mode[n];
        if (n >= n_modes) {
            m->xi = m->omega = m->length = m->mass = m->height = m->zeta = SLOSH_R(0);
            continue;
        }
        const slosh_real xi = (slosh_real)k_j1p_roots[n];
        const slosh_real arg = xi * ratio;
        const slosh_real th = slosh_tanh(arg);
        m->xi = xi;
        m->omega = slosh_sqrt(g * xi / R * th);
        m->length = g / (m->omega * m->omega);
        m->mass = p.liquid_mass * SLOSH_R(2) * R * th / (xi * h * (xi * xi - SLOSH_R(1)));
        m->height = SLOSH_R(0.5) * h * (SLOSH_R(1) - SLOSH_R(2) * R * th / (xi * h));
        m->zeta = visc * (SLOSH_R(1) + SLOSH_R(0.318) / slosh_sinh(arg) *
                                           (SLOSH_R(1) + (SLOSH_R(1) - ratio) / slosh_cosh(arg)));
    }
    *out = p;
    if (ratio < SLOSH_R(SLOSH_FILL_RATIO_VALIDATED_MIN) || ratio > SLOSH_R(SLOSH_FILL_RATIO_VALIDATED_MAX))
        return SLOSH_WARN_UNVALIDATED_RANGE;
    return SLOSH_OK;
}
