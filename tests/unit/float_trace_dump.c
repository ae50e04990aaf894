/*
 * float_trace_dump - runs the float (MCU) build of the estimator on a file of
 * excitation samples and writes the height trace, so that tests can compare
 * it with the double build without linking both into one program.
 *
 * usage: float_trace_dump MODEL FORMULA MODES RADIUS HEIGHT RATE_HZ IN OUT
 *   MODEL, FORMULA: the integer enum values; IN: 9 numbers per line
 *   (f[3] w[3] dw[3]); OUT: one height per line (metres).
 */
#include <stdio.h>
#include <stdlib.h>

#include "slosh/slosh_estimator.h"

int main(int argc, char **argv)
{
    if (argc != 9) {
        fprintf(stderr, "usage: float_trace_dump MODEL FORMULA MODES RADIUS HEIGHT RATE_HZ IN OUT\n");
        return 2;
    }
    slosh_estimator_config cfg;
    slosh_estimator_config_default(&cfg);
    cfg.model = (slosh_model_kind)atoi(argv[1]);
    cfg.formula = (slosh_height_formula)atoi(argv[2]);
    slosh_container c;
    slosh_container_water(&c, (float)atof(argv[4]), (float)atof(argv[5]));
    slosh_params p;
    if (slosh_params_compute(&c, atoi(argv[3]), &p) < 0) return 2;
    FILE *in = fopen(argv[7], "r"), *out = fopen(argv[8], "w");
    if (!in || !out) return 2;
    slosh_estimator est;
    int first = 1;
    for (;;) {
        double v[9];
        int got = 0;
        for (int i = 0; i < 9; ++i) got += fscanf(in, "%lf", &v[i]);
        if (got != 9) break;
        slosh_excitation e;
        for (int i = 0; i < 3; ++i) {
            e.f[i] = (float)v[i];
            e.w[i] = (float)v[3 + i];
            e.dw[i] = (float)v[6 + i];
        }
        slosh_status st = first ? slosh_estimator_init(&est, &p, &cfg, 1.0f / (float)atof(argv[6]), &e)
                                : slosh_estimator_step(&est, &e);
        first = 0;
        if (st != SLOSH_OK) return 1;
        float eta;
        if (slosh_estimator_height(&est, &eta, NULL) != SLOSH_OK) return 1;
        fprintf(out, "%.9g\n", (double)eta);
    }
    fclose(in);
    return fclose(out) == 0 ? 0 : 1;
}
