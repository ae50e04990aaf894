/*
 * slosh_builtin_law_f32.h - the float images' built-in planned law: a knot
 * table (slosh_law.h) and the controller configuration it is played with
 * (rotation centre at the base centre, limits and workspace around the law's
 * bounds, starting where the law starts), written by `slosh law --c-source`
 * into firmware/generated/slosh_builtin_law_f32.c (regenerate, never edit).
 * Exact in the double build as well. The PIL image plays it
 * (`slosh pil --scenario law`).
 */
#ifndef SLOSH_BUILTIN_LAW_F32_H
#define SLOSH_BUILTIN_LAW_F32_H

#include "slosh/slosh_ctrl.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const slosh_ctrl_config slosh_builtin_law_f32_config;
extern const slosh_law slosh_builtin_law_f32;

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_BUILTIN_LAW_F32_H */
