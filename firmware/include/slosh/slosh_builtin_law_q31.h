/*
 * slosh_builtin_law_q31.h - the fixed-point images' built-in planned law: the
 * float law's table designed for the fixed tick (slosh_qdesign_law: knots in
 * the tick's level formats, segment multipliers, the brake) and that tick's
 * configuration (slosh_qdesign_ctrl of the float law's configuration), written
 * by `slosh law --c-source-q31` into firmware/generated/slosh_builtin_law_q31.c
 * (regenerate, never edit).
 */
#ifndef SLOSH_BUILTIN_LAW_Q31_H
#define SLOSH_BUILTIN_LAW_Q31_H

#include "slosh/slosh_ctrl_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const slosh_ctrl_q31_config slosh_builtin_law_q31_config;
extern const slosh_law_q31 slosh_builtin_law_q31;

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_BUILTIN_LAW_Q31_H */
