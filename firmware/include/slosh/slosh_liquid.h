/*
 * slosh_liquid.h - the liquid's rotation about the container axis, and the
 * excitation of the sloshing masses in the frame of the liquid.
 *
 * The modes ride on a liquid "disk" (thesis section 2.3) whose frame L is
 * the container frame B turned by delta about the container axis z (the
 * origin stays at the base centre, the constraint surfaces are symmetric
 * about z, so they are the same in L). With u = d(delta)/dt, the body-frame
 * excitation in L follows from R_L = R_B Rz(delta):
 *
 *   f_L  = Rz(delta)^T f
 *   w_L  = Rz(delta)^T (w + u e_z)
 *   dw_L = Rz(delta)^T (dw + du e_z - u e_z x w)
 *
 * The liquid's spin about the axis is Omega_l = w_z + u: the component of
 * the angular velocity along the container axis, the only rotation the
 * liquid can lag (the walls carry it through any rotation about a
 * horizontal axis, so w_x and w_y are followed exactly). For a SCARA motion
 * (w = theta_0_d e_z) this is theta_l = theta_0 + delta, and f_L, w_L, dw_L
 * are the thesis' cos/sin(theta_l), theta_l_d, theta_l_dd terms of eqs.
 * (2.16)/(2.26).
 *
 *   container  delta = u = 0: L = B (theta_l = theta_0), the published models.
 *   viscous    J dOmega_l/dt = k_vd (w_z - Omega_l)  (eq. 2.24), i.e.
 *              du/dt = -kappa u - dw_z with kappa = k_vd / J. A container
 *              starting from rest to a constant spin Omega has
 *              Omega_l = Omega (1 - exp(-kappa t)), which reaches 99 % at
 *              t99 = ln(100) / kappa; with t99 = R^2 / nu (eq. 2.25),
 *              kappa = ln(100) nu / R^2 and k_vd = J ln(100) nu / R^2
 *              (J = m_F R^2 / 2 for the liquid cylinder: k_vd = m_F nu ln(100) / 2).
 *              The liquid starts at rest relative to the container (u = 0).
 *   none       Omega_l = 0 (u = -w_z): translation-only equations (eqs. 2.36,
 *              2.38, theta_l = 0 for a SCARA motion); the height adds the
 *              forced vortex R^2 w_z^2 / (4 g) (eq. 2.35) of the container's spin.
 *
 * Between two samples w_z is linear in time (as the excitation the
 * estimator interpolates), and delta and u are advanced exactly:
 *   u(t)     = u0 e^(-kappa t) - b t phi1(kappa t)
 *   delta(t) = delta0 + u0 t phi1(kappa t) - b t^2 phi2(kappa t)
 * with b the slope of w_z, phi1(x) = (1 - e^-x) / x, phi2(x) = (x - 1 + e^-x) / x^2
 * (viscous), and u = -w_z, delta(t) = delta0 - w_z0 t - b t^2 / 2 (none).
 *
 * Height maps that use the coordinates' direction (PEN-tan-xy) see them in
 * L; the radial ones (PMSD, PEN-tan, PEN-rad, PEN-vert, L, NL) do not change.
 */
#ifndef SLOSH_LIQUID_H
#define SLOSH_LIQUID_H

#include "slosh/slosh_excitation.h"
#include "slosh/slosh_height_kinds.h"
#include "slosh/slosh_params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The rotation model and, for the viscous one, its spin-up time. */
typedef struct {
    slosh_liquid_rotation rotation;
    slosh_real spin_up_time; /* t99 [s] (viscous); <= 0: R^2 / nu (eq. 2.25) */
} slosh_liquid_config;

/* Constants of one rotation model at a fixed step h. */
typedef struct {
    slosh_liquid_rotation rotation;
    slosh_real rate;      /* kappa = k_vd / J = ln(100) / t99 [1/s] (viscous) */
    slosh_real decay[2];  /* e^(-kappa tau) for tau = h, h/2 */
    slosh_real g1[2];     /* tau phi1(kappa tau) */
    slosh_real g2[2];     /* tau^2 phi2(kappa tau) */
    slosh_real h;
} slosh_liquid_model;

/* delta [rad] and u = d(delta)/dt [rad/s]. */
typedef struct {
    slosh_real angle, rate;
} slosh_liquid_state;

/* t99 = R^2 / nu of the container's liquid [s] (eq. 2.25). */
slosh_real slosh_liquid_spin_up_time(const slosh_params *p);

/* Errors: SLOSH_E_NULL, SLOSH_E_NONFINITE, SLOSH_E_RANGE (h not positive),
 * SLOSH_E_UNSUPPORTED (unknown rotation). */
slosh_status slosh_liquid_model_init(slosh_liquid_model *m, const slosh_liquid_config *cfg, const slosh_params *p,
                                     slosh_real h);

/* The state at the start: at rest relative to the container (viscous), u = -w_z (none). */
void slosh_liquid_start(const slosh_liquid_model *m, const slosh_excitation *e0, slosh_liquid_state *s);

/* The state half a step (half = 1) or a whole step after s, w_z going
 * linearly from wz0 to wz1 over the whole step. */
void slosh_liquid_advance(const slosh_liquid_model *m, const slosh_liquid_state *s, slosh_real wz0, slosh_real wz1,
                          int half, slosh_liquid_state *out);

/* The excitation e of the container seen in the liquid's frame (the header's
 * formulas); a copy for SLOSH_LIQUID_CONTAINER. out may not alias e. */
void slosh_liquid_frame(const slosh_liquid_model *m, const slosh_liquid_state *s, const slosh_excitation *e,
                        slosh_excitation *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LIQUID_H */
