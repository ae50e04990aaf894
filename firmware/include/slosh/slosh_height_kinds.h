/*
 * slosh_height_kinds.h - model kinds and height formulations, shared by the float
 * and the fixed-point builds (no floating-point types here).
 * The formulas themselves are documented in slosh_height.h.
 */
#ifndef SLOSH_HEIGHT_KINDS_H
#define SLOSH_HEIGHT_KINDS_H

#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SLOSH_MODEL_PMSD = 0, /* paraboloidal mass-spring-damper */
    SLOSH_MODEL_PMD = 1,  /* paraboloidal mass-damper (alpha = 0) */
    SLOSH_MODEL_LMSD = 2, /* linear (planar) mass-spring-damper */
    SLOSH_MODEL_PEN = 3,  /* spherical pendulum */
    SLOSH_MODEL_KIND_INT32 = 0x7FFFFFFF /* not a model: makes the type 32 bits wide under short enums as well (Cortex-M EABI), so configurations have one layout on host and board */
} slosh_model_kind;

typedef enum {
    SLOSH_HEIGHT_PMSD = 0,
    SLOSH_HEIGHT_PEN_TAN = 1,
    SLOSH_HEIGHT_PEN_TAN_XY = 2,
    SLOSH_HEIGHT_PEN_RAD = 3,
    SLOSH_HEIGHT_PEN_VERT = 4,
    SLOSH_HEIGHT_L = 5,
    SLOSH_HEIGHT_NL = 6,
    SLOSH_HEIGHT_LP = 7,
    SLOSH_HEIGHT_FORMULA_INT32 = 0x7FFFFFFF /* not a formula: 32 bits wide everywhere (see SLOSH_MODEL_KIND_INT32) */
} slosh_height_formula;

/*
 * How the liquid turns about the container axis (thesis section 2.3; see
 * slosh_liquid.h): with the container (theta_l = theta_0, the published
 * models), dragged by a viscous torque (NL_vd / L_vd), or not at all with
 * the forced-vortex term added to the height (parabolic superposition,
 * NL_p / L_p).
 */
typedef enum {
    SLOSH_LIQUID_CONTAINER = 0,
    SLOSH_LIQUID_VISCOUS = 1,
    SLOSH_LIQUID_NONE = 2,
    SLOSH_LIQUID_INT32 = 0x7FFFFFFF /* not a rotation model: 32 bits wide everywhere (see SLOSH_MODEL_KIND_INT32) */
} slosh_liquid_rotation;

/* 1 if the total height adds the forced-vortex term R^2 w_z^2 / (4 g):
 * the LP formula, or any formula with SLOSH_LIQUID_NONE. */
int slosh_height_adds_vortex(slosh_height_formula formula, slosh_liquid_rotation rotation);

/* SLOSH_OK if the formula is defined for the model kind, else SLOSH_E_UNSUPPORTED. */
slosh_status slosh_height_check(slosh_model_kind kind, slosh_height_formula formula);

/* 1 if the total uses every mode, 0 if only mode 1. */
int slosh_height_sums_modes(slosh_height_formula formula);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_HEIGHT_KINDS_H */
