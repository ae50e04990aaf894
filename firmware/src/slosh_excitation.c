/* slosh_excitation.c - body-frame excitation from container motion samples. */
#include "slosh/slosh_excitation.h"

#include "slosh/slosh_rotation.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

void slosh_excitation_rest(slosh_excitation *e, slosh_real g)
{
    if (e == NULL) return;
    for (int i = 0; i < 3; ++i) e->f[i] = e->w[i] = e->dw[i] = SLOSH_R(0);
    e->f[2] = g;
}

int slosh_excitation_is_finite(const slosh_excitation *e)
{
    for (int i = 0; i < 3; ++i)
        if (!slosh_isfinite(e->f[i]) || !slosh_isfinite(e->w[i]) || !slosh_isfinite(e->dw[i])) return 0;
    return 1;
}

void slosh_excitation_lerp(const slosh_excitation *a, const slosh_excitation *b, slosh_real s,
                           slosh_excitation *out)
{
    for (int i = 0; i < 3; ++i) {
        out->f[i] = a->f[i] + s * (b->f[i] - a->f[i]);
        out->w[i] = a->w[i] + s * (b->w[i] - a->w[i]);
        out->dw[i] = a->dw[i] + s * (b->dw[i] - a->dw[i]);
    }
}

static int finite3(const slosh_real v[3])
{
    return slosh_isfinite(v[0]) && slosh_isfinite(v[1]) && slosh_isfinite(v[2]);
}

slosh_status slosh_excitation_from_matrix(slosh_excitation *e, const slosh_real acc[3],
                                          const slosh_real rot[9], const slosh_real w[3],
                                          const slosh_real dw[3], slosh_real g)
{
    if (e == NULL || acc == NULL || rot == NULL || w == NULL || dw == NULL) return SLOSH_E_NULL;
    if (!finite3(acc) || !finite3(w) || !finite3(dw) || !slosh_isfinite(g)) return SLOSH_E_NONFINITE;
    for (int i = 0; i < 9; ++i)
        if (!slosh_isfinite(rot[i])) return SLOSH_E_NONFINITE;
    const slosh_real a[3] = {acc[0], acc[1], acc[2] + g};
    for (int i = 0; i < 3; ++i) {
        /* (R^T a)_i = sum_j R_ji a_j */
        e->f[i] = rot[0 * 3 + i] * a[0] + rot[1 * 3 + i] * a[1] + rot[2 * 3 + i] * a[2];
        e->w[i] = w[i];
        e->dw[i] = dw[i];
    }
    return SLOSH_OK;
}

slosh_status slosh_excitation_scara(slosh_excitation *e, const slosh_real acc[3], slosh_real theta,
                                    slosh_real dtheta, slosh_real ddtheta, slosh_real g)
{
    if (e == NULL || acc == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(theta)) return SLOSH_E_NONFINITE;
    slosh_real c, s;
    slosh_sincos(theta, &s, &c);
    const slosh_real rot[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    const slosh_real w[3] = {0, 0, dtheta};
    const slosh_real dw[3] = {0, 0, ddtheta};
    return slosh_excitation_from_matrix(e, acc, rot, w, dw, g);
}

slosh_status slosh_excitation_tilt(slosh_excitation *e, const slosh_real acc[3], slosh_real psi,
                                   slosh_real dpsi, slosh_real ddpsi, slosh_real g)
{
    if (e == NULL || acc == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(psi)) return SLOSH_E_NONFINITE;
    slosh_real c, s;
    slosh_sincos(psi, &s, &c);
    const slosh_real rot[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
    const slosh_real w[3] = {0, dpsi, 0};
    const slosh_real dw[3] = {0, ddpsi, 0};
    return slosh_excitation_from_matrix(e, acc, rot, w, dw, g);
}

slosh_status slosh_excitation_6dof(slosh_excitation *e, const slosh_real acc[3],
                                   const slosh_real quat[4], const slosh_real w[3],
                                   const slosh_real dw[3], slosh_real g)
{
    if (e == NULL || acc == NULL || quat == NULL) return SLOSH_E_NULL;
    for (int i = 0; i < 4; ++i)
        if (!slosh_isfinite(quat[i])) return SLOSH_E_NONFINITE;
    const slosh_real n2 = quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3];
    if (!(n2 > SLOSH_R(1e-12))) return SLOSH_E_RANGE;
    const slosh_real inv = SLOSH_R(1) / slosh_sqrt(n2);
    const slosh_real unit[4] = {quat[0] * inv, quat[1] * inv, quat[2] * inv, quat[3] * inv};
    slosh_real rot[9];
    slosh_rotation_from_quat(unit, rot);
    return slosh_excitation_from_matrix(e, acc, rot, w, dw, g);
}
