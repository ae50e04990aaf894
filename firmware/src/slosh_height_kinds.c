/* slosh_height_kinds.c - which height formula goes with which model (see slosh_height_kinds.h). */
#include "slosh/slosh_height_kinds.h"

slosh_status slosh_height_check(slosh_model_kind kind, slosh_height_formula formula)
{
    const int pen = (kind == SLOSH_MODEL_PEN);
    switch (formula) {
    case SLOSH_HEIGHT_PMSD:
    case SLOSH_HEIGHT_L:
    case SLOSH_HEIGHT_NL:
    case SLOSH_HEIGHT_LP: return pen ? SLOSH_E_UNSUPPORTED : SLOSH_OK;
    case SLOSH_HEIGHT_PEN_TAN:
    case SLOSH_HEIGHT_PEN_TAN_XY:
    case SLOSH_HEIGHT_PEN_RAD:
    case SLOSH_HEIGHT_PEN_VERT: return pen ? SLOSH_OK : SLOSH_E_UNSUPPORTED;
    case SLOSH_HEIGHT_FORMULA_INT32: break;
    }
    return SLOSH_E_UNSUPPORTED;
}

int slosh_height_sums_modes(slosh_height_formula formula)
{
    return formula == SLOSH_HEIGHT_PMSD || formula == SLOSH_HEIGHT_PEN_RAD ||
           formula == SLOSH_HEIGHT_PEN_VERT;
}

int slosh_height_adds_vortex(slosh_height_formula formula, slosh_liquid_rotation rotation)
{
    return formula == SLOSH_HEIGHT_LP || rotation == SLOSH_LIQUID_NONE;
}
