/*
 * float_trace_dump - runs the float (MCU) build of the estimator on a file of
 * excitation samples and writes the height trace, so that tests can compare
 * it with the double build without linking both into one program.
 *
 * usage: float_trace_dump MODEL FORMULA MODES RADIUS HEIGHT RATE_HZ IN OUT [LIQUID T99 [B D STATIC AXES G C]]
 *   MODEL, FORMULA (, LIQUID): the integer enum values, T99 the spin-up time
 *   (slosh_liquid.h); B D STATIC AXES G C the calibration (slosh_calibration
 *   in slosh_estimator.h: spin and drag damping, the two flags, gain,
 *   residual height [m]); IN: 9 numbers per line
 *   (f[3] w[3] dw[3]); OUT: one height per line (metres).
 * usage: float_trace_dump ctrl TILT CENTRE_AT_PENDULUM OUT
 *   runs the controller tick on the straight line (0.5 m, 180 deg) and writes
 *   per tick: centre x y z, base x y z, quaternion w x y z, eta_pmd, eta_pen.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_estimator.h"

static slosh_ctrl ctrl;

static int run_ctrl(int tilt, int centre, const char *path)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049f, 0.078f);
    slosh_ctrl_config_default(&cfg, &water);
    cfg.centre_at_pendulum = centre;
    if (slosh_ctrl_init(&ctrl, &cfg) != SLOSH_OK) return 2;
    const slosh_setpoint sp = {{0.5f, 0.0f, 0.0f}, 3.14159265358979f, {1.0f, 3.0f, 30.0f, 0.0f}, {6.0f, 20.0f, 300.0f, 0.0f}, tilt};
    FILE *out = fopen(path, "w");
    if (!out) return 2;
    for (int k = 0; k < 2500; ++k) {
        slosh_ctrl_output o;
        if (slosh_ctrl_step(&ctrl, k == 0 ? &sp : NULL, &o) != SLOSH_OK) return 1;
        fprintf(out, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", (double)o.centre[0],
                (double)o.centre[1], (double)o.centre[2], (double)o.position[0], (double)o.position[1],
                (double)o.position[2], (double)o.quat[0], (double)o.quat[1], (double)o.quat[2], (double)o.quat[3],
                (double)o.eta_pmd, (double)o.eta_pen);
    }
    return fclose(out) == 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc == 5 && strcmp(argv[1], "ctrl") == 0) return run_ctrl(atoi(argv[2]), atoi(argv[3]), argv[4]);
    if (argc != 9 && argc != 11 && argc != 17) {
        fprintf(stderr, "usage: float_trace_dump MODEL FORMULA MODES RADIUS HEIGHT RATE_HZ IN OUT [LIQUID T99 [B D STATIC AXES G C]]\n"
                        "       float_trace_dump ctrl TILT CENTRE_AT_PENDULUM OUT\n");
        return 2;
    }
    slosh_estimator_config cfg;
    cfg.spring_alpha = 0.0f;
    cfg.spring_order = 1;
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
        if (first && st == SLOSH_OK && argc >= 11) {
            const slosh_liquid_config lc = {(slosh_liquid_rotation)atoi(argv[9]), (float)atof(argv[10])};
            st = slosh_estimator_set_liquid(&est, &lc);
            if (st == SLOSH_OK && argc == 17) {
                const slosh_calibration cal = {(float)atof(argv[11]), (float)atof(argv[12]), atoi(argv[13]),
                                               atoi(argv[14]), (float)atof(argv[15]), (float)atof(argv[16])};
                st = slosh_estimator_set_calibration(&est, &cal);
            }
        }
        first = 0;
        if (st != SLOSH_OK) return 1;
        float eta;
        if (slosh_estimator_height(&est, &eta, NULL) != SLOSH_OK) return 1;
        fprintf(out, "%.9g\n", (double)eta);
    }
    fclose(in);
    return fclose(out) == 0 ? 0 : 1;
}
