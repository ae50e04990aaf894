/*
 * slosh_height_q31.h - fixed-point twin of slosh_height.h.
 *
 * Heights are QF in units of the container radius R (slosh_mode_q31.h).
 * The per-mode factor of each map is the mode's height_gain (QF, designed on
 * the host from the float formulas in slosh_height.h):
 *   PMSD, L, NL, LP   eta_n = gain_n r_n,  r_n = sqrt(x^2 + y^2) (exact integer sqrt)
 *   PEN_TAN           eta_n = gain_n sqrt(sx^2 + cx^2 sy^2) / |cx cy|        (gain 1)
 *   PEN_TAN_XY        eta_n = gain_n sqrt(tan^2 phi_y + tan^2 phi_x)         (gain 1)
 *   PEN_RAD           eta_n = gain_n sqrt(sy^2 cx^2 + sx^2)                  (gain 2/(xi^2-1))
 *   PEN_VERT          eta_n = gain_n sqrt(2 (1 - cx cy)), 1 - cx cy from half angles
 *   LP vortex         vortex_gain w_z^2
 * Sines and cosines are Q31 (slosh_fx_sincos); square roots are floors of exact
 * integer roots; quotients round to nearest; results saturate at the QF range.
 */
#ifndef SLOSH_HEIGHT_Q31_H
#define SLOSH_HEIGHT_Q31_H

#include "slosh/slosh_mode_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Height contribution (QF, R units) of one mode with coordinates q (QF).
 * SLOSH_E_SINGULAR where a tangent formula meets cos < 1e-6 (as the float
 * build); SLOSH_E_UNSUPPORTED for a formula the model does not define.
 */
slosh_status slosh_height_q31_mode(const slosh_mode_q31 *m, slosh_model_kind kind, slosh_height_formula formula,
                                   const slosh_mode_q31_format *fmt, const int32_t q[2], int32_t *eta);

/* Forced-vortex height vortex_gain * w_z^2 (QF). */
int32_t slosh_height_q31_vortex(int32_t vortex_gain, int32_t w_z);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_HEIGHT_Q31_H */
