/*
 * slosh_multirate_schedule.h - when a multirate estimator advances each mode
 * (type-free: shared by the float and the fixed build, slosh_multirate.h and
 * slosh_multirate_q31.h).
 *
 * Mode n steps H = ratio[n] ticks with classical RK4 on the tick's own
 * excitation samples, so ratio[n] is even and at least 4. The four
 * evaluations of a step fall on four ticks of the mode's cycle c = 0..ratio-1
 * (c = 0: the tick that brings the step's end sample): k3 on c = 0 (its
 * sample, and k4's, are set from all the step's samples, see
 * slosh_multirate.h), k4 and the update on c = 1, k1 of the next step on
 * c = 2, k2 on c = max(ratio/2, 3) (with the sample of the step's middle);
 * the mode's phase shifts that pattern by phase[n] ticks, so that modes of
 * one or several estimators can share the evaluations out evenly.
 *
 * With the exponential method (SLOSH_MULTIRATE_EXPONENTIAL, see
 * slosh_multirate.h) a step makes one evaluation, on the tick of its end
 * sample (c = 0), and ratio[n] may be any value 1..SLOSH_MULTIRATE_MAX_RATIO.
 */
#ifndef SLOSH_MULTIRATE_SCHEDULE_H
#define SLOSH_MULTIRATE_SCHEDULE_H

#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_MULTIRATE_MAX_MODES 5  /* = SLOSH_MAX_MODES */
#define SLOSH_MULTIRATE_MAX_RATIO 16

/* How a step advances a mode. */
typedef enum {
    SLOSH_MULTIRATE_RK4 = 0,        /* classical RK4, four evaluations per step (the default) */
    SLOSH_MULTIRATE_EXPONENTIAL = 1 /* exact linear part, excitation integrated exactly, the rest
                                     * by second-order Adams-Bashforth: one evaluation per step */
} slosh_multirate_method;

typedef struct {
    int ratio[SLOSH_MULTIRATE_MAX_MODES]; /* ticks per step: RK4 even, 4..MAX_RATIO; exponential 1..MAX_RATIO */
    int phase[SLOSH_MULTIRATE_MAX_MODES]; /* 0..ratio-1 */
    slosh_multirate_method method;        /* zero (an initialiser without it): RK4 */
} slosh_multirate_schedule;

/* The controller tick's schedules for its PMD (N = 3) and PEN (N = 1)
 * estimators: ratios 6, 6, 4 (the third mode, the fastest, every 4 ms), and
 * phases such that every tick makes three mode evaluations (the first two PMD
 * modes and the pendulum, each busy on 4 ticks of 6, share two per tick, the
 * third PMD mode takes one).
 * Modes 4 and 5 (host runs only) step every 4 ticks. */
extern const slosh_multirate_schedule slosh_multirate_tick_pmd;
extern const slosh_multirate_schedule slosh_multirate_tick_pen;

/* The exponential method for the same estimators: every mode steps every 2
 * ticks (longer steps fail the accuracy guard of tests/host/test_multirate.cpp
 * on the paper's paths Sc and Tc), phased so that every tick makes two of the
 * four modes' evaluations. */
extern const slosh_multirate_schedule slosh_multirate_tick_pmd_exponential;
extern const slosh_multirate_schedule slosh_multirate_tick_pen_exponential;

/* SLOSH_OK when the first n_modes entries are usable, else SLOSH_E_RANGE. */
slosh_status slosh_multirate_schedule_check(const slosh_multirate_schedule *s, int n_modes);

/* What mode n does on the tick at cycle position c (0..ratio-1). */
typedef enum {
    SLOSH_MULTIRATE_IDLE = 0,
    SLOSH_MULTIRATE_K3, /* the step's end sample: k3 with the matched middle sample */
    SLOSH_MULTIRATE_K4, /* k4 with the matched end sample, the RK4 update */
    SLOSH_MULTIRATE_K1, /* k1 of the next step at the updated state */
    SLOSH_MULTIRATE_K2  /* k2 with the step's middle sample */
} slosh_multirate_action;

slosh_multirate_action slosh_multirate_action_at(int ratio, int c);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_MULTIRATE_SCHEDULE_H */
