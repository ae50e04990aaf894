/* bench_parts_float.c - parts of the float tick for bench_main.c. */
#include "bench_parts.h"
#include "scenario.h"

#define BENCH_G 9.80665f

static slosh_ctrl ctrl;
static slosh_tick_output out;
static slosh_tilt tilt;
static slosh_excitation exc;

static int prepare_tick(void) { return scenario_init(&ctrl) == SLOSH_OK ? 0 : 1; }
static void run_tick(int k) { slosh_ctrl_step(&ctrl, k == 0 ? scenario_line() : 0, &out); }

/* The same move with moves from rest started on the tick after their setpoint. */
static int prepare_tick_next(void)
{
    return scenario_init(&ctrl) == SLOSH_OK && slosh_ctrl_set_start_next_tick(&ctrl, 1) == SLOSH_OK ? 0 : 1;
}

static int prepare_planners(void)
{
    if (scenario_init(&ctrl) != SLOSH_OK) return 1;
    const slosh_setpoint *sp = scenario_line();
    slosh_planner_set_target(&ctrl.lin, sp->target, &sp->lin);
    slosh_planner_set_target(&ctrl.rot, &sp->gamma, &sp->rot);
    return 0;
}
static void run_planners(int k)
{
    (void)k;
    slosh_planner_step(&ctrl.lin);
    slosh_planner_step(&ctrl.rot);
}

static int prepare_none(void) { return 0; }
static void run_tilt(int k)
{
    static const float acc[3] = {1.2f, 0.3f, 0.1f}, jerk[3] = {5.0f, 1.0f, 0.0f}, snap[3] = {20.0f, 3.0f, 1.0f};
    slosh_tilt_compute_pose(1, acc, jerk, snap, 1e-3f * (float)k, 1.0f, 2.0f, BENCH_G, 0.6f, &tilt);
}

static int prepare_estimators(void)
{
    static const float acc[3] = {1.2f, 0.3f, 0.1f}, jerk[3] = {5.0f, 1.0f, 0.0f}, snap[3] = {20.0f, 3.0f, 1.0f};
    static const float w[3] = {0.1f, 0.2f, 1.0f}, dw[3] = {1.0f, 2.0f, 3.0f};
    slosh_tilt_compute(1, acc, jerk, snap, 0.3f, 1.0f, 2.0f, BENCH_G, 0.6f, &tilt);
    slosh_excitation_from_matrix(&exc, acc, tilt.rot, w, dw, BENCH_G);
    return scenario_init(&ctrl) == SLOSH_OK ? 0 : 1;
}
static float eta_sink;
static void run_pmd(int k)
{
    (void)k;
    slosh_multirate_step(&ctrl.pmd, &exc);
    slosh_multirate_height(&ctrl.pmd, &eta_sink, 0);
}
static void run_pen(int k)
{
    (void)k;
    slosh_multirate_step(&ctrl.pen, &exc);
    slosh_multirate_height(&ctrl.pen, &eta_sink, 0);
}

/* The exponential method (slosh_multirate.h) on the same estimators and inputs. */
static slosh_multirate pmd_exp, pen_exp;
static int prepare_exponential(void)
{
    if (prepare_estimators() != 0) return 1;
    const slosh_multirate *pm = &ctrl.pmd, *pn = &ctrl.pen;
    if (slosh_multirate_exponential_init(&pmd_exp, &pm->est.params, &pm->est.config, pm->est.dt,
                                         &slosh_multirate_tick_pmd_exponential, &exc) != SLOSH_OK)
        return 1;
    return slosh_multirate_exponential_init(&pen_exp, &pn->est.params, &pn->est.config, pn->est.dt,
                                            &slosh_multirate_tick_pen_exponential, &exc) == SLOSH_OK
               ? 0
               : 1;
}
static void run_pmd_exp(int k)
{
    (void)k;
    slosh_multirate_step(&pmd_exp, &exc);
    slosh_multirate_height(&pmd_exp, &eta_sink, 0);
}
static void run_pen_exp(int k)
{
    (void)k;
    slosh_multirate_step(&pen_exp, &exc);
    slosh_multirate_height(&pen_exp, &eta_sink, 0);
}

const bench_part bench_parts[] = {
    {"full tick", prepare_tick, run_tick, 2},
    {"full tick, moves from rest started on the next tick", prepare_tick_next, run_tick, 2},
    {"FIR planners (3 axes + rotation)", prepare_planners, run_planners, 1},
    {"tilt law with rates", prepare_none, run_tilt, 1},
    {"PMD N=3 estimator (multirate tick with heights)", prepare_estimators, run_pmd, 1},
    {"PEN N=1 estimator (multirate tick with heights)", prepare_estimators, run_pen, 1},
    {"PMD N=3 estimator (exponential method with heights)", prepare_exponential, run_pmd_exp, 1},
    {"PEN N=1 estimator (exponential method with heights)", prepare_exponential, run_pen_exp, 1},
};
const int bench_part_count = (int)(sizeof bench_parts / sizeof bench_parts[0]);
