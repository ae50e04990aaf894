/*
 * slosh_mode.h - one sloshing mode as a particle on a constraint surface
 * fixed to a moving container.
 *
 * The mode mass sits at p(q) in the container frame (origin at the base
 * centre, z along the container axis). Lagrange's equations with the
 * container motion prescribed give, per unit mass,
 *
 *   J^T J q_dd = -J^T [ f + dw x p + w x (w x p) + 2 w x (J q_d) + J_d q_d ]
 *                - dV_e/dq - 2 zeta omega J^T J q_d
 *
 * with J = dp/dq and (f, w, dw) the body-frame excitation. Surfaces:
 *   PMSD: q = (x, y), p = [x, y, c0 + (x^2 + y^2)/(2 l)], c0 = h/2 + h_n,
 *         spring V_e/m = alpha omega^2 /(2 w R^(2w-2)) (x^2 + y^2)^w
 *   PMD:  PMSD with alpha = 0
 *   LMSD: q = (x, y), p = [x, y, c0], linear spring (alpha = w = 1)
 *   PEN:  q = (phi_y, phi_x), p = [0, 0, c0 + l] + l Ry(phi_y) Rx(phi_x) [0, 0, -1]
 * The paper's special-case equations (55), (57), (59), (62) are this
 * equation written out for SCARA and tilting motions; the tests check that.
 */
#ifndef SLOSH_MODE_H
#define SLOSH_MODE_H

#include "slosh/slosh_excitation.h"
#include "slosh/slosh_height_kinds.h"
#include "slosh/slosh_params.h"

#ifdef __cplusplus
extern "C" {
#endif


/* Largest nonlinear-spring order accepted for PMSD. */
#define SLOSH_SPRING_ORDER_MAX 6

/* Constants of one mode's equation of motion, derived from slosh_params. */
typedef struct {
    slosh_model_kind kind;
    slosh_real length;       /* l_n [m] */
    slosh_real offset;       /* c0: rest height of the mass (pivot minus l for PEN) above the base [m] */
    slosh_real omega;        /* [rad/s] */
    slosh_real zeta;         /* damping ratio */
    slosh_real spring_coeff; /* alpha omega^2 / R^(2w-2) (0 for PMD and PEN) */
    int spring_order;        /* w >= 1 */
} slosh_mode_model;

/*
 * Builds mode n (0-based) of the given model kind from the parameters.
 * alpha (>= 0) and spring_order (1..SLOSH_SPRING_ORDER_MAX) are used by PMSD
 * only; LMSD forces alpha = w = 1, PMD and PEN ignore them.
 */
slosh_status slosh_mode_model_init(slosh_mode_model *m, const slosh_params *p, int n,
                                   slosh_model_kind kind, slosh_real alpha, int spring_order);

/* Mass position p(q) in the container frame. */
void slosh_mode_position(const slosh_mode_model *m, const slosh_real q[2], slosh_real p[3]);

/*
 * Generalised accelerations q_dd for state (q, q_d) under excitation e.
 * Returns SLOSH_E_SINGULAR where J^T J is singular (pendulum at 90 deg).
 */
slosh_status slosh_mode_accel(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                              const slosh_excitation *e, slosh_real qdd[2]);

/*
 * The accelerations at q = q_d = 0 (the mode's forcing by the excitation):
 * with A0 = f + dw x p0 + w x (w x p0), p0 = [0, 0, c0] the rest position,
 *   surfaces: -A0_xy;  PEN: (A0_x / l, -A0_y / l);
 * A0_xy = (f_x + c0 (dw_y + w_z w_x), f_y + c0 (w_z w_y - dw_x)).
 * Equal to slosh_mode_accel at the zero state.
 */
void slosh_mode_forcing(const slosh_mode_model *m, const slosh_excitation *e, slosh_real g[2]);

/*
 * d q_dd / d dw at q (q_dd is affine in the angular acceleration):
 * k = (J^T J)^-1 J^T [p]x, so that the dw terms of q_dd are k dw.
 */
void slosh_mode_dw_gain(const slosh_mode_model *m, const slosh_real q[2], slosh_real k[2][3]);

/* slosh_mode_accel and slosh_mode_dw_gain at one state, the surface evaluated once. */
slosh_status slosh_mode_accel_dw(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                                 const slosh_excitation *e, slosh_real qdd[2], slosh_real k[2][3]);

/*
 * Mechanical energy per unit mass in the container frame for a container at
 * rest (f = [0,0,g], w = 0): 0.5 |J q_d|^2 + g p_z + V_e/m. Conserved by the
 * undamped free motion.
 */
slosh_real slosh_mode_energy(const slosh_mode_model *m, const slosh_real q[2], const slosh_real qd[2],
                             slosh_real g);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_MODE_H */
