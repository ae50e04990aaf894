/*
 * slosh_excitation.h - the container motion as the sloshing modes feel it.
 *
 * With the container motion prescribed, every mode is driven only by three
 * body-frame vectors (see slosh_mode.h):
 *   f  = R^T (S_dd + g e_z)   specific force of the base centre (includes gravity)
 *   w  = body angular velocity
 *   dw = body angular acceleration
 * where S is the container base-centre position in the world frame (z up) and
 * R the container orientation (body -> world). Builders below turn SCARA,
 * tilting and general 6-DOF motion samples into this form.
 */
#ifndef SLOSH_EXCITATION_H
#define SLOSH_EXCITATION_H

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    slosh_real f[3];  /* specific force in the container frame [m/s^2] */
    slosh_real w[3];  /* body angular velocity [rad/s] */
    slosh_real dw[3]; /* body angular acceleration [rad/s^2] */
} slosh_excitation;

/* Container at rest, upright: f = [0, 0, g]. */
void slosh_excitation_rest(slosh_excitation *e, slosh_real g);

/* SCARA motion: R = Rz(theta), w = [0, 0, dtheta]. acc = world S_dd. */
slosh_status slosh_excitation_scara(slosh_excitation *e, const slosh_real acc[3], slosh_real theta,
                                    slosh_real dtheta, slosh_real ddtheta, slosh_real g);

/* Tilting about the world y axis: R = Ry(psi), w = [0, dpsi, 0]. */
slosh_status slosh_excitation_tilt(slosh_excitation *e, const slosh_real acc[3], slosh_real psi,
                                   slosh_real dpsi, slosh_real ddpsi, slosh_real g);

/* General 6-DOF: unit quaternion quat = [qw, qx, qy, qz] (body -> world, it is
 * normalised here; a zero or non-finite quaternion is rejected), body-frame
 * angular velocity w and acceleration dw. */
slosh_status slosh_excitation_6dof(slosh_excitation *e, const slosh_real acc[3],
                                   const slosh_real quat[4], const slosh_real w[3],
                                   const slosh_real dw[3], slosh_real g);

/* General form with a rotation matrix (row-major, body -> world). */
slosh_status slosh_excitation_from_matrix(slosh_excitation *e, const slosh_real acc[3],
                                          const slosh_real rot[9], const slosh_real w[3],
                                          const slosh_real dw[3], slosh_real g);

/* 1 if all nine components are finite. */
int slosh_excitation_is_finite(const slosh_excitation *e);

/* out = a + s (b - a), component-wise. */
void slosh_excitation_lerp(const slosh_excitation *a, const slosh_excitation *b, slosh_real s,
                           slosh_excitation *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_EXCITATION_H */
