/* slosh_limits.c - limits on a motion's derivatives (see header). */
#include "slosh/slosh_limits.h"

#include <stddef.h>

slosh_status slosh_limits_check(const slosh_limits *l)
{
    if (l == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(l->vel) || !slosh_isfinite(l->acc) || !slosh_isfinite(l->jerk) || !slosh_isfinite(l->snap))
        return SLOSH_E_NONFINITE;
    if (!(l->vel > SLOSH_R(0)) || !(l->acc > SLOSH_R(0)) || !(l->jerk > SLOSH_R(0)) || l->snap < SLOSH_R(0))
        return SLOSH_E_RANGE;
    return SLOSH_OK;
}
