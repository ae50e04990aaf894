/*
 * slosh_tilt_q31.h - fixed-point twin of slosh_tilt.h: the tilt-compensation
 * law (eqs. 12-15) with its closed-form angular velocity and acceleration, in
 * integers only (polynomial sin/cos, CORDIC atan2, exact integer square roots).
 *
 * Formats (slosh_tilt_q31_format, designed on the host):
 *   inputs   acc, jerk, snap of the rotation centre in the translation FIR's
 *            level-2..4 formats; gamma, gamma_d, gamma_dd in the rotation FIR's
 *            level-0..2 formats
 *   internal unit vectors, quaternions and their ratios in Q29 (|x| < 4: the
 *            shortest-rotation numerator 1 + u_z reaches 2)
 *   outputs  rot and quat in Q30 (1.0 exact, so an upright container is R = I
 *            exactly), omega in Q(omega_shift) rad/s, domega in
 *            Q(domega_shift) rad/s^2, alpha and beta as binary angles
 * Same formulas as the float law: u = f/|f|, u_d = j' - u (u.j'),
 * u_dd = s' - 2 u_d (u.j') - u (u_d.j' + u.s') with j' = jerk/|f|,
 * s' = snap/|f|; q = p/mu, p = [1 + u_z, -u_y, u_x, 0], mu = sqrt(2 (1 + u_z)),
 * q_d = (p_d - q mu_d)/mu, q_dd = (p_dd - q mu_dd - 2 mu_d q_d)/mu;
 * omega = 2 vec(q_d conj q) + gamma_d u, domega = 2 vec(q_dd conj q) +
 * gamma_dd u + gamma_d u_d. Products round half up and saturate; quotients
 * round to nearest (64-bit division).
 */
#ifndef SLOSH_TILT_Q31_H
#define SLOSH_TILT_Q31_H

#include <stdint.h>

#include "slosh/slosh_fx.h"
#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_Q30_ONE (1 << 30)

typedef struct {
    int acc_shift, jerk_shift, snap_shift;        /* fractional bits of the inputs */
    int gamma_shift, dgamma_shift, ddgamma_shift;
    int omega_shift, domega_shift;                /* fractional bits of the outputs */
    int32_t gravity;                              /* g in the acc format */
    slosh_angle beta_max;                         /* tilt bound, (0, pi/2) */
    int32_t gamma_to_angle;                       /* binary angle of gamma/2 = gamma_raw mul / 2^shift (mod 2 pi) */
    int gamma_to_angle_shift;
} slosh_tilt_q31_format;

typedef struct {
    slosh_angle alpha, beta; /* eqs. (13a), (13b) */
    int32_t rot[9];          /* Q30, row-major, container -> world */
    int32_t quat[4];         /* Q30 (w, x, y, z), w >= 0 */
    int32_t omega[3];        /* Q(omega_shift), world frame */
    int32_t domega[3];       /* Q(domega_shift), world frame */
    int saturated;
} slosh_tilt_q31;

/*
 * Same contract as slosh_tilt_compute: `enable` = 0 gives R = Rz(gamma).
 * Errors: SLOSH_E_NULL, SLOSH_E_RANGE (z_dd + g <= 0, beta_max outside
 * (0, pi/2), shifts outside 0..40).
 */
slosh_status slosh_tilt_q31_compute(int enable, const int32_t acc[3], const int32_t jerk[3], const int32_t snap[3],
                                    int32_t gamma, int32_t dgamma, int32_t ddgamma,
                                    const slosh_tilt_q31_format *fmt, slosh_tilt_q31 *out);

/* slosh_tilt_q31_compute without alpha (set to 0; one CORDIC atan2 less): the
 * orientation, the rates and beta are the same bits. What the tick uses. */
slosh_status slosh_tilt_q31_compute_pose(int enable, const int32_t acc[3], const int32_t jerk[3],
                                         const int32_t snap[3], int32_t gamma, int32_t dgamma, int32_t ddgamma,
                                         const slosh_tilt_q31_format *fmt, slosh_tilt_q31 *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_TILT_Q31_H */
