/*
 * slosh_limits_q31.h - fixed-point twin of slosh_limits.h: the limits in the
 * FIR level formats of the planner that takes them.
 */
#ifndef SLOSH_LIMITS_Q31_H
#define SLOSH_LIMITS_Q31_H

#include <stdint.h>

#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Limits in the level formats: vel (level 1), acc (2), jerk (3), snap (4). */
typedef struct {
    int32_t vel, acc, jerk, snap;
} slosh_limits_q31;

/* SLOSH_OK if vel, acc, jerk > 0 and snap >= 0. */
slosh_status slosh_limits_q31_check(const slosh_limits_q31 *l);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LIMITS_Q31_H */
