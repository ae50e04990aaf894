/* slosh_limits_q31.c - limits in level formats (see header). */
#include "slosh/slosh_limits_q31.h"

#include <stddef.h>

slosh_status slosh_limits_q31_check(const slosh_limits_q31 *l)
{
    if (l == NULL) return SLOSH_E_NULL;
    if (l->vel <= 0 || l->acc <= 0 || l->jerk <= 0 || l->snap < 0) return SLOSH_E_RANGE;
    return SLOSH_OK;
}
