/*
 * slosh_limits.h - limits on a motion's derivatives, as the planners and the
 * tick take them (float build; slosh_limits_q31.h is the fixed-point twin).
 */
#ifndef SLOSH_LIMITS_H
#define SLOSH_LIMITS_H

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Limits on the derivatives (norms for vectors). vel, acc, jerk > 0; snap is
 * used by planners of order 4 (> 0 there) and may be 0 for order 3. */
typedef struct {
    slosh_real vel, acc, jerk, snap;
} slosh_limits;

/* SLOSH_OK if vel, acc, jerk are finite and positive and snap finite and >= 0. */
slosh_status slosh_limits_check(const slosh_limits *l);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LIMITS_H */
