/*
 * slosh_height.h - sloshing height at the container wall from mode states.
 *
 * Per-mode maps (R radius, l_n, xi_n, m_n, m_F as in slosh_params.h):
 *   PMSD      eta_n = 2 R omega_n^2 /(g (xi_n^2 - 1)) sqrt(x_n^2 + y_n^2)     Table 1, eq. (21)
 *   PEN_RAD   eta_n = 2R/(xi_n^2 - 1) sqrt(sin^2 phi_y cos^2 phi_x + sin^2 phi_x)      eq. (34)
 *   PEN_VERT  eta_n = 2R/(xi_n^2 - 1) sqrt(2 (1 - cos phi_x cos phi_y))                 eq. (38)
 *   PEN_TAN   eta_n = R tan beta_n, beta_n = arccos|cos phi_x cos phi_y|           eqs. (30, 32)
 *   PEN_TAN_XY eta_n = R sqrt(tan^2 phi_y + tan^2 phi_x)  (what the authors' code computes)
 *   NL        eta_n = xi_n^2 h m_n /(m_F R) sqrt(x^2 + y^2)      thesis (2.18), = PMSD map
 *   L         eta_n = 4 h m_n /(m_F R) sqrt(x^2 + y^2)           thesis (2.19)
 *   LP        L map, plus the forced-vortex term R^2 w_z^2 /(4 g) on the total  thesis (2.35, 2.39)
 * Totals: PMSD, PEN_RAD and PEN_VERT sum all modes (eq. 9); PEN_TAN,
 * PEN_TAN_XY, NL, L and LP use mode 1 only, as their sources do.
 * PMSD/NL/L/LP need a surface model (PMSD, PMD, LMSD); PEN_* need PEN.
 */
#ifndef SLOSH_HEIGHT_H
#define SLOSH_HEIGHT_H

#include "slosh/slosh_mode.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Height contribution of mode n (0-based) with coordinates q.
 * SLOSH_E_SINGULAR where a tangent formula meets a 90 deg pendulum, or where
 * the state is so far out that its height is not a finite number; *eta is
 * then left unchanged.
 */
slosh_status slosh_height_mode(const slosh_params *p, int n, slosh_height_formula formula,
                               const slosh_real q[2], slosh_real *eta);

/*
 * Largest wall height an estimate stands for: the fill height h, since above
 * it the tilted free surface would uncover the base at the opposite wall (for
 * a planar surface the two wall heights are +-eta), which none of the
 * equivalent mechanical models represents; and, when the container's wall
 * height rim_height (> h, measured from the base) is known, the freeboard
 * rim_height - h if that is smaller: above it the liquid spills. rim_height
 * 0 means unknown. Heights above the limit are reported as out of range.
 */
slosh_real slosh_height_limit(const slosh_params *p, slosh_real rim_height);

/* Forced-vortex height R^2 w_z^2 / (4 g) of a liquid spinning at w_z. */
slosh_real slosh_height_vortex(const slosh_params *p, slosh_real w_z);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_HEIGHT_H */
