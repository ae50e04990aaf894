/* slosh_multirate_schedule.c - the multirate estimators' schedules (see header). */
#include "slosh/slosh_multirate_schedule.h"

#include <stddef.h>

/* Ticks (mod 6) of the evaluations: PMD mode 1 {0, 1, 2, 3}, mode 2 {4, 5, 0, 1},
 * PEN mode 1 {2, 3, 4, 5}: two per tick; PMD mode 3 one on every tick. */
const slosh_multirate_schedule slosh_multirate_tick_pmd = {{6, 6, 4, 4, 4}, {0, 2, 0, 1, 2}, SLOSH_MULTIRATE_RK4};
const slosh_multirate_schedule slosh_multirate_tick_pen = {{6, 6, 4, 4, 4}, {4, 0, 2, 1, 3}, SLOSH_MULTIRATE_RK4};

/* A mode at phase p updates on the ticks k with (k + p) mod ratio = 0: PMD modes 1 and 3
 * on even ticks, PMD mode 2 and the pendulum on odd ones, two evaluations on every tick. */
const slosh_multirate_schedule slosh_multirate_tick_pmd_exponential = {{2, 2, 2, 2, 2}, {0, 1, 0, 1, 0},
                                                                       SLOSH_MULTIRATE_EXPONENTIAL};
const slosh_multirate_schedule slosh_multirate_tick_pen_exponential = {{2, 2, 2, 2, 2}, {1, 0, 1, 0, 1},
                                                                       SLOSH_MULTIRATE_EXPONENTIAL};

slosh_status slosh_multirate_schedule_check(const slosh_multirate_schedule *s, int n_modes)
{
    if (s == NULL) return SLOSH_E_NULL;
    if (n_modes < 1 || n_modes > SLOSH_MULTIRATE_MAX_MODES) return SLOSH_E_RANGE;
    if (s->method != SLOSH_MULTIRATE_RK4 && s->method != SLOSH_MULTIRATE_EXPONENTIAL) return SLOSH_E_RANGE;
    const int rk4 = s->method == SLOSH_MULTIRATE_RK4;
    for (int n = 0; n < n_modes; ++n) {
        const int k = s->ratio[n];
        if (k < (rk4 ? 4 : 1) || k > SLOSH_MULTIRATE_MAX_RATIO || (rk4 && (k & 1)) || s->phase[n] < 0 ||
            s->phase[n] >= k)
            return SLOSH_E_RANGE;
    }
    return SLOSH_OK;
}

slosh_multirate_action slosh_multirate_action_at(int ratio, int c)
{
    if (c == 0) return SLOSH_MULTIRATE_K3;
    if (c == 1) return SLOSH_MULTIRATE_K4;
    if (c == 2) return SLOSH_MULTIRATE_K1;
    if (c == (ratio / 2 > 3 ? ratio / 2 : 3)) return SLOSH_MULTIRATE_K2;
    return SLOSH_MULTIRATE_IDLE;
}
