/*
 * slosh_liquid_q31.h - fixed-point twin of slosh_liquid.h: the liquid's
 * rotation about the container axis and the excitation in its frame, in
 * integers only.
 *
 * Units as the estimator's (slosh_estimator_q31.h): rates QF in 1/tau, the
 * step h = 2^-m tau. The relative angle delta is a binary angle (slosh_fx.h:
 * wraps at +-pi like the angle, 1.5e-9 rad resolution), so a liquid left
 * behind by many turns of the container keeps its resolution. Per step
 * (db = the change of w_z over the step, QF):
 *   viscous  u'     = u decay - db G1
 *            delta' = delta + (u G1 - db G2) 2^-m        (radians -> binary angle)
 *   none     u'     = -(w_z0 + db c),  delta' = delta - (w_z0 c + db c^2 / 2) 2^-m
 * with c = 1 (whole step) or 1/2 (half step), decay = e^(-kappa tau'),
 * G1 = phi1(kappa tau') tau'/h, G2 = phi2(kappa tau') (tau'/h)^2 (Q31) for
 * tau' = h, h/2. The increment is formed in 64 bits and rounded once to the
 * binary angle; the frame products are rounded half up and saturating.
 */
#ifndef SLOSH_LIQUID_Q31_H
#define SLOSH_LIQUID_Q31_H

#include <stdint.h>

#include "slosh/slosh_height_kinds.h"
#include "slosh/slosh_mode_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Constants of one rotation model (slosh_qdesign_liquid fills them). */
typedef struct {
    slosh_liquid_rotation rotation;
    int32_t rate;       /* kappa QF [1/tau] (viscous) */
    int32_t decay[2];   /* Q31, tau' = h, h/2 */
    int32_t g1[2];      /* Q31 */
    int32_t g2[2];      /* Q31 */
    int32_t vortex_gain; /* the forced-vortex factor of "none" (as the LP formula's, QF) */
} slosh_liquid_q31;

/* delta (binary angle) and u = d(delta)/dt (QF, 1/tau). */
typedef struct {
    slosh_angle angle;
    int32_t rate;
} slosh_liquid_q31_state;

/* SLOSH_OK, or SLOSH_E_UNSUPPORTED / SLOSH_E_RANGE for constants out of their ranges. */
slosh_status slosh_liquid_q31_check(const slosh_liquid_q31 *m);

void slosh_liquid_q31_start(const slosh_liquid_q31 *m, const slosh_excitation_q31 *e0, slosh_liquid_q31_state *s);

/* Half (half = 1) or whole step after s; step_shift = m; fmt converts radians to binary angles. */
void slosh_liquid_q31_advance(const slosh_liquid_q31 *m, const slosh_mode_q31_format *fmt, int step_shift,
                              const slosh_liquid_q31_state *s, int32_t wz0, int32_t wz1, int half,
                              slosh_liquid_q31_state *out);

/* The excitation in the liquid's frame (a copy for SLOSH_LIQUID_CONTAINER); out may not alias e. */
void slosh_liquid_q31_frame(const slosh_liquid_q31 *m, const slosh_liquid_q31_state *s, const slosh_excitation_q31 *e,
                            slosh_excitation_q31 *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LIQUID_Q31_H */
