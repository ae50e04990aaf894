/* bench_parts_q31.c - parts of the fixed-point tick for bench_main.c (same inputs as the float parts). */
#include "bench_parts.h"
#include "scenario.h"

static slosh_ctrl_q31 ctrl;
static slosh_tick_output out;
static slosh_tilt_q31 tilt;
static slosh_excitation_q31 exc_pmd, exc_pen;

/* v / 10 in a format with `shift` fractional bits, v an integer. */
static int32_t tenths(int32_t v, int shift) { return (int32_t)(((int64_t)v << shift) / 10); }

static int prepare_tick(void) { return scenario_init(&ctrl) == SLOSH_OK ? 0 : 1; }
static void run_tick(int k) { slosh_ctrl_q31_step(&ctrl, k == 0 ? scenario_line() : 0, &out); }

/* The same move with moves from rest started on the tick after their setpoint. */
static int prepare_tick_next(void)
{
    return scenario_init(&ctrl) == SLOSH_OK && slosh_ctrl_q31_set_start_next_tick(&ctrl, 1) == SLOSH_OK ? 0 : 1;
}

static int prepare_planners(void)
{
    if (scenario_init(&ctrl) != SLOSH_OK) return 1;
    const slosh_setpoint_q31 *sp = scenario_line();
    slosh_planner_q31_set_target(&ctrl.lin, sp->target, &sp->lin);
    slosh_planner_q31_set_target(&ctrl.rot, &sp->gamma, &sp->rot);
    return 0;
}
static void run_planners(int k)
{
    (void)k;
    slosh_planner_q31_step(&ctrl.lin);
    slosh_planner_q31_step(&ctrl.rot);
}

/* acc (1.2, 0.3, 0.1) m/s^2, jerk (5, 1, 0), snap (20, 3, 1), gamma_d 1, gamma_dd 2 */
static void tilt_inputs(int32_t acc[3], int32_t jerk[3], int32_t snap[3], const slosh_tilt_q31_format *f)
{
    acc[0] = tenths(12, f->acc_shift), acc[1] = tenths(3, f->acc_shift), acc[2] = tenths(1, f->acc_shift);
    jerk[0] = tenths(50, f->jerk_shift), jerk[1] = tenths(10, f->jerk_shift), jerk[2] = 0;
    snap[0] = tenths(200, f->snap_shift), snap[1] = tenths(30, f->snap_shift), snap[2] = tenths(10, f->snap_shift);
}

static int prepare_tilt(void) { return scenario_init(&ctrl) == SLOSH_OK ? 0 : 1; }
static void run_tilt(int k)
{
    const slosh_tilt_q31_format *f = &ctrl.cfg.tilt;
    int32_t acc[3], jerk[3], snap[3];
    tilt_inputs(acc, jerk, snap, f);
    const int32_t gamma = (int32_t)(((int64_t)k << f->gamma_shift) / 1000);
    slosh_tilt_q31_compute_pose(1, acc, jerk, snap, gamma, (int32_t)1 << f->dgamma_shift, (int32_t)2 << f->ddgamma_shift,
                           f, &tilt);
}

static void excitation(const slosh_ctrl_q31_estimator_link *l, const int32_t fb[3], const int32_t w[3],
                       const int32_t dw[3], slosh_excitation_q31 *e)
{
    for (int i = 0; i < 3; ++i) {
        e->f[i] = slosh_fx_mul(fb[i], l->f_mul, l->f_shift);
        e->w[i] = slosh_fx_mul(w[i], l->w_mul, l->w_shift);
        e->dw[i] = slosh_fx_mul(dw[i], l->dw_mul, l->dw_shift);
    }
}

static int prepare_estimators(void)
{
    if (scenario_init(&ctrl) != SLOSH_OK) return 1;
    const slosh_tilt_q31_format *f = &ctrl.cfg.tilt;
    int32_t acc[3], jerk[3], snap[3];
    tilt_inputs(acc, jerk, snap, f);
    slosh_tilt_q31_compute(1, acc, jerk, snap, 0, (int32_t)1 << f->dgamma_shift, (int32_t)2 << f->ddgamma_shift, f,
                           &tilt);
    /* f = R^T (acc + g e_z), w = (0.1, 0.2, 1), dw = (1, 2, 3) */
    int32_t fw[3] = {acc[0], acc[1], acc[2] + f->gravity}, fb[3];
    for (int i = 0; i < 3; ++i) {
        const int32_t col[3] = {tilt.rot[i], tilt.rot[3 + i], tilt.rot[6 + i]};
        fb[i] = slosh_fx_dot3(col, fw, 30);
    }
    const int32_t w[3] = {tenths(1, f->omega_shift), tenths(2, f->omega_shift), tenths(10, f->omega_shift)};
    const int32_t dw[3] = {tenths(10, f->domega_shift), tenths(20, f->domega_shift), tenths(30, f->domega_shift)};
    excitation(&ctrl.cfg.pmd_link, fb, w, dw, &exc_pmd);
    excitation(&ctrl.cfg.pen_link, fb, w, dw, &exc_pen);
    return 0;
}
static int32_t eta_sink;
static void run_pmd(int k)
{
    (void)k;
    slosh_multirate_q31_step(&ctrl.pmd, &exc_pmd);
    slosh_multirate_q31_height(&ctrl.pmd, &eta_sink, 0);
}
static void run_pen(int k)
{
    (void)k;
    slosh_multirate_q31_step(&ctrl.pen, &exc_pen);
    slosh_multirate_q31_height(&ctrl.pen, &eta_sink, 0);
}

/* Primitives, on varying operands (the sink keeps the calls). */
static volatile int32_t sink;
static int prepare_none(void) { return 0; }
static void run_isqrt(int k) { sink = (int32_t)slosh_fx_isqrt64(((uint64_t)(uint32_t)(k + 12345) << 24) * 977u); }
static void run_atan2(int k) { sink = slosh_fx_atan2(k * 1000 + 17, 330000000 - k * 999); }
static void run_sincos(int k)
{
    slosh_q31 s, c;
    slosh_fx_sincos(k * 1234567, &s, &c);
    sink = s ^ c;
}
static void run_recip(int k)
{
    int sh;
    sink = (int32_t)slosh_fx_recip((uint32_t)(k * 7919 + 1000000), &sh);
}
static void run_div(int k) { sink = slosh_fx_div(k * 12345 - 7, 1000003 + k, 20); }
static void run_pmd_accel(int k)
{
    const int32_t q[2] = {k * 300, -k * 200}, qd[2] = {k * 500, k * 100};
    int32_t qdd[2];
    slosh_mode_q31_accel(&ctrl.cfg.pmd.mode[k % 3], SLOSH_MODEL_PMD, &ctrl.cfg.pmd.fmt, q, qd, &exc_pmd, qdd);
    sink = qdd[0] ^ qdd[1];
}
static void run_pen_accel(int k)
{
    const int32_t q[2] = {k * 300, -k * 200}, qd[2] = {k * 500, k * 100};
    int32_t qdd[2];
    slosh_mode_q31_accel(&ctrl.cfg.pen.mode[0], SLOSH_MODEL_PEN, &ctrl.cfg.pen.fmt, q, qd, &exc_pen, qdd);
    sink = qdd[0] ^ qdd[1];
}

const bench_part bench_parts[] = {
    {"full tick", prepare_tick, run_tick, 2},
    {"full tick, moves from rest started on the next tick", prepare_tick_next, run_tick, 2},
    {"FIR planners (3 axes + rotation)", prepare_planners, run_planners, 1},
    {"tilt law with rates", prepare_tilt, run_tilt, 1},
    {"PMD N=3 estimator (multirate tick with heights)", prepare_estimators, run_pmd, 1},
    {"PEN N=1 estimator (multirate tick with heights)", prepare_estimators, run_pen, 1},
    {"PMD mode acceleration (one evaluation)", prepare_estimators, run_pmd_accel, 0},
    {"PEN mode acceleration (one evaluation)", prepare_estimators, run_pen_accel, 0},
    {"primitive: exact 64-bit square root", prepare_none, run_isqrt, 0},
    {"primitive: CORDIC atan2", prepare_none, run_atan2, 0},
    {"primitive: polynomial sin and cos", prepare_none, run_sincos, 0},
    {"primitive: Newton reciprocal", prepare_none, run_recip, 0},
    {"primitive: 64-bit division (slosh_fx_div)", prepare_none, run_div, 0},
};
const int bench_part_count = (int)(sizeof bench_parts / sizeof bench_parts[0]);
