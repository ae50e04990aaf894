/*
 * slosh_mode_q31.h - fixed-point twin of slosh_mode.h for the PMD and PEN
 * modes: the same moving-frame equation of motion, solved for q_dd in
 * closed form, in integers only.
 *
 * Number format ("QF"): every length, velocity, acceleration, angle and rate
 * is an int32 with F = SLOSH_Q31_FRAC fractional bits (value = raw 2^-F) in
 * the estimator's units: length unit = container radius R, time unit tau
 * (see slosh_estimator_q31.h), angles in radians. Sines and cosines are Q31.
 * F is a compile-time constant so that every product's shift is too (on a
 * Cortex-M4 that makes a rounded product a few instructions); the host
 * designs the units and constants for it and refuses containers or motions
 * whose magnitudes would not fit (slosh_qdesign.h). F = 23 holds values up
 * to 256 in R and tau units: with the designed headroom of 8, up to 32, where
 * the largest in practice is 1/l_3 ~ xi_3 = 8.5 (three modes).
 *
 * Closed forms (equal to slosh_mode.c's J^T J q_dd = ... by algebra):
 *   PMD  u = q / l, A = f + dw x p + w x (w x p) + 2 w x v_rel + J_d q_d,
 *        J^T A = A_xy + u A_z and (I + u u^T)^-1 by Sherman-Morrison give
 *        q_dd = -A_xy + u (u.A_xy - A_z)/(1 + |u|^2) - c q_d
 *        (no intermediate larger than A, even on a steep paraboloid)
 *   PEN  q = (phi_y, phi_x):
 *        q_dd0 = (cy A_x - sy A_z) / (l cx) - c q_d0
 *        q_dd1 = -(sx sy A_x + cx A_y + sx cy A_z) / l - c q_d1
 * with c = 2 zeta omega. The divisions (by 1 + |u|^2 and by cx) use a Newton
 * reciprocal (slosh_fx_recip). Products are 32x32 -> 64 bit, rounded half up and
 * saturated to int32 (slosh_fx.h); sums are formed in 64 bits and
 * saturated; there is no wrap-around and no undefined behaviour for any
 * int32 input. Accuracy is what the design range allows: states and
 * excitations within +-2^30 raw (the estimator enforces it).
 */
#ifndef SLOSH_MODE_Q31_H
#define SLOSH_MODE_Q31_H

#include <stdint.h>

#include "slosh/slosh_fx.h"
#include "slosh/slosh_height_kinds.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Body-frame excitation (see slosh_excitation.h), QF in estimator units. */
typedef struct {
    int32_t f[3];  /* specific force incl. gravity [R / tau^2] */
    int32_t w[3];  /* angular velocity [1 / tau] */
    int32_t dw[3]; /* angular acceleration [1 / tau^2] */
} slosh_excitation_q31;

/* Constants of one mode, QF (designed on the host). */
typedef struct {
    int32_t length;      /* l_n [R] */
    int32_t inv_length;  /* 1 / l_n [1/R] */
    int32_t offset;      /* c0 = h/2 + h_n [R] */
    int32_t damping;     /* c = 2 zeta_n omega_n [1/tau] */
    int32_t height_gain; /* factor of the height map (slosh_height_q31.h) */
} slosh_mode_q31;

#ifndef SLOSH_Q31_FRAC
#define SLOSH_Q31_FRAC 23
#endif

/* Number format shared by the estimator's modules. */
typedef struct {
    int frac_bits;              /* F: must equal SLOSH_Q31_FRAC (checked at init) */
    int32_t rad_to_angle;       /* binary angle = round(phi_raw rad_to_angle / 2^rad_to_angle_shift) */
    int rad_to_angle_shift;     /* 0..62 */
} slosh_mode_q31_format;

/* Binary angle (slosh_fx.h) of a QF angle in radians; saturates beyond +-pi. */
slosh_angle slosh_mode_q31_angle(const slosh_mode_q31_format *fmt, int32_t phi);

/*
 * q_dd (QF) of one PMD or PEN mode for state (q, q_d) under excitation e.
 * SLOSH_E_SINGULAR when a pendulum reaches cos(phi_x) < 3e-5 (horizontal);
 * SLOSH_E_UNSUPPORTED for other model kinds.
 */
slosh_status slosh_mode_q31_accel(const slosh_mode_q31 *m, slosh_model_kind kind, const slosh_mode_q31_format *fmt,
                                  const int32_t q[2], const int32_t qd[2], const slosh_excitation_q31 *e,
                                  int32_t qdd[2]);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_MODE_Q31_H */
