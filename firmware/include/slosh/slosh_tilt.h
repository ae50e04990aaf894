/*
 * slosh_tilt.h - tilt-compensation law (slosh-free tilt paper, eqs. 12-15).
 *
 * With the planned acceleration a = [x_dd, y_dd, z_dd] of the rotation centre
 * and the imposed rotation gamma about z:
 *   alpha = -gamma + atan2(y_dd, x_dd)                       (13a)
 *   beta  = atan(sqrt(x_dd^2 + y_dd^2) / (z_dd + g))         (13b)
 *   R     = Rz(gamma) Rz(alpha) Ry(beta) Rz(-alpha)          (14, 15)
 * which aligns the container axis with the specific force f = a + g e_z
 * (equivalently R = [shortest rotation taking e_z to f/|f|] Rz(gamma)).
 * The angular velocity and acceleration follow in closed form from the jerk
 * and snap of the planned path and from gamma_d, gamma_dd: they are
 * continuous when the acceleration is C^1 and the jerk C^0 (at least four FIR
 * stages).
 */
#ifndef SLOSH_TILT_H
#define SLOSH_TILT_H

#include "slosh/slosh_rotation.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    slosh_real alpha, beta; /* eqs. (13a), (13b) [rad] (alpha = -gamma with no horizontal acceleration) */
    slosh_real rot[9];      /* R, row-major, container -> world */
    slosh_real quat[4];     /* the same as a unit quaternion (w, x, y, z), w >= 0 */
    slosh_real omega[3];    /* angular velocity, world frame [rad/s] */
    slosh_real domega[3];   /* angular acceleration, world frame [rad/s^2] */
    int saturated;          /* 1 if beta was limited to beta_max */
} slosh_tilt;

/*
 * acc, jerk, snap: the planned path's 2nd..4th derivatives (world); gamma and
 * its derivatives; beta_max in (0, pi/2). With `enable` = 0 the law is off:
 * R = Rz(gamma). Errors: SLOSH_E_NULL, SLOSH_E_NONFINITE, SLOSH_E_RANGE
 * (z_dd + g <= 0, or beta_max outside (0, pi/2)). When beta would exceed
 * beta_max the horizontal specific force is scaled down to reach exactly
 * beta_max, `saturated` is set, and the rates are those of the unsaturated law.
 */
slosh_status slosh_tilt_compute(int enable, const slosh_real acc[3], const slosh_real jerk[3],
                                const slosh_real snap[3], slosh_real gamma, slosh_real dgamma,
                                slosh_real ddgamma, slosh_real g, slosh_real beta_max, slosh_tilt *out);

/* slosh_tilt_compute without alpha (set to 0; one atan2 less): the same
 * orientation, rates and beta. What the tick uses. */
slosh_status slosh_tilt_compute_pose(int enable, const slosh_real acc[3], const slosh_real jerk[3],
                                     const slosh_real snap[3], slosh_real gamma, slosh_real dgamma,
                                     slosh_real ddgamma, slosh_real g, slosh_real beta_max, slosh_tilt *out);


#ifdef __cplusplus
}
#endif

#endif /* SLOSH_TILT_H */
