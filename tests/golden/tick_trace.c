/*
 * tick_trace - writes the controller tick's output on the MCU images' built-in
 * scenario (firmware/mcu/scenario_*.c: the paper container, the 0.5 m line
 * turning 180 deg with tilt compensation), one row every 10th tick, for the
 * golden-trace test. Built three times from this one source:
 *   golden_tick_f64  double build (SLOSH_REAL_DOUBLE=1), scenario_float.c
 *   golden_tick_f32  float build, scenario_float.c (what the float images run)
 *   golden_tick_q31  fixed build (SLOSH_TICK_FIXED=1), scenario_q31.c; raw integers
 * usage: golden_tick_* OUT
 */
#include <stdio.h>

#include "scenario.h"

#define TICKS 3000
#define EVERY 10

static slosh_tick_ctrl ctrl;

#if defined(SLOSH_TICK_FIXED) && SLOSH_TICK_FIXED
#define FMT "%ld"
#define VAL(x) ((long)(x))
#elif defined(SLOSH_REAL_DOUBLE) && SLOSH_REAL_DOUBLE
#define FMT "%.17g"
#define VAL(x) ((double)(x))
#else
#define FMT "%.9g"
#define VAL(x) ((double)(x))
#endif

static void put_names(FILE *f, const char *name, int n)
{
    const char *axis = (n == 4) ? "wxyz" : "xyz";
    for (int i = 0; i < n; ++i) fprintf(f, " %s_%c", name, axis[i]);
}

#if defined(SLOSH_TICK_FIXED) && SLOSH_TICK_FIXED
typedef int32_t value;
#else
typedef slosh_real value;
#endif

static void put_vals(FILE *f, const value *v, int n)
{
    for (int i = 0; i < n; ++i) fprintf(f, " " FMT, VAL(v[i]));
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s OUT\n", argv[0]);
        return 2;
    }
    if (scenario_init(&ctrl) != SLOSH_OK) {
        fprintf(stderr, "scenario_init failed\n");
        return 1;
    }
    FILE *f = fopen(argv[1], "w");
    if (f == NULL) {
        perror(argv[1]);
        return 2;
    }
    fprintf(f, "tick status flags");
    put_names(f, "pos", 3);
    put_names(f, "vel", 3);
    put_names(f, "acc", 3);
    put_names(f, "quat", 4);
    put_names(f, "omega", 3);
    put_names(f, "domega", 3);
    put_names(f, "centre", 3);
    fprintf(f, " gamma dgamma ddgamma tilt eta_pmd eta_pen\n");
    for (long k = 0; k < TICKS; ++k) {
        slosh_tick_output o;
        const slosh_status st = slosh_tick_step(&ctrl, k == 0 ? scenario_line() : NULL, &o);
        if (k % EVERY != 0 && st == SLOSH_OK) continue;
        fprintf(f, "%ld %d %u", k, (int)st, o.flags);
        put_vals(f, o.position, 3);
        put_vals(f, o.velocity, 3);
        put_vals(f, o.acceleration, 3);
        put_vals(f, o.quat, 4);
        put_vals(f, o.omega, 3);
        put_vals(f, o.domega, 3);
        put_vals(f, o.centre, 3);
        fprintf(f, " " FMT " " FMT " " FMT " " FMT " " FMT " " FMT "\n", VAL(o.gamma), VAL(o.dgamma),
                VAL(o.ddgamma), VAL(o.tilt), VAL(o.eta_pmd), VAL(o.eta_pen));
    }
    return fclose(f) == 0 ? 0 : 1;
}
