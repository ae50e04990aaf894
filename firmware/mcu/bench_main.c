/*
 * bench_main.c - instruction counts per controller tick on the Cortex-M4F.
 *
 * Run under qemu-system-arm -M mps2-an386 -icount shift=0,sleep=off: every
 * instruction then takes 1 ns of virtual time, and SysTick (25 MHz system
 * clock, free-running, no interrupt) advances once per 40 instructions. The
 * image times the full tick and each part over the straight-line move and
 * prints the mean instructions per call. (The DWT cycle counter is not
 * emulated; SysTick deltas are the instrument.)
 */
#include <stdint.h>

#include "semihosting.h"
#include "slosh/slosh_ctrl.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSNS_PER_COUNT 40u /* 1 GHz virtual instruction clock / 25 MHz SysTick */
#define TICKS 2000

static slosh_ctrl ctrl;

void SysTick_Handler(void) {}

static uint32_t now(void) { return SYST_CVR; } /* counts down */

/* 1000 NOPs (plus a call and a return) for the calibration. */
__attribute__((noinline)) static void nops_1000(void) { __asm volatile(".rept 1000\n nop\n .endr" ::: "memory"); }

static void report(const char *name, uint64_t counts, uint32_t calls)
{
    semihosting_write0(name);
    semihosting_write0(": ");
    semihosting_write_uint((uint32_t)((counts * INSNS_PER_COUNT + calls / 2u) / calls));
    semihosting_write0(" instructions per call\n");
}

/* Elapsed SysTick counts between two readings of the down-counter (< 2^24). */
static uint32_t elapsed(uint32_t t0, uint32_t t1) { return (t0 - t1) & 0x00FFFFFFu; }

int main(void)
{
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* processor clock, no interrupt, enable */
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, 0.049f, 0.078f);
    const slosh_setpoint sp = {{0.5f, 0.0f, 0.0f}, 3.14159265f, {1.0f, 3.0f, 30.0f, 0.0f}, {6.0f, 20.0f, 300.0f, 0.0f}, 1};
    slosh_ctrl_output out;
    uint64_t full = 0, fir = 0, tilt = 0, pmd = 0, pen = 0, empty = 0;

    /* Overhead of a reading pair. */
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        const uint32_t t1 = now();
        empty += elapsed(t0, t1);
    }
    /* Calibration: a block of 1000 NOPs should read as about 1000 instructions. */
    uint64_t nops = 0;
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        nops_1000();
        nops += elapsed(t0, now());
    }
    if (slosh_ctrl_init(&ctrl, &cfg) != SLOSH_OK) semihosting_exit(2);
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        slosh_ctrl_step(&ctrl, k == 0 ? &sp : 0, &out);
        full += elapsed(t0, now());
    }
    slosh_ctrl_init(&ctrl, &cfg);
    slosh_planner_set_target(&ctrl.lin, sp.target, &sp.lin);
    slosh_planner_set_target(&ctrl.rot, &sp.gamma, &sp.rot);
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        slosh_planner_step(&ctrl.lin);
        slosh_planner_step(&ctrl.rot);
        fir += elapsed(t0, now());
    }
    const float acc[3] = {1.2f, 0.3f, 0.1f}, jerk[3] = {5.0f, 1.0f, 0.0f}, snap[3] = {20.0f, 3.0f, 1.0f};
    slosh_tilt t;
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        slosh_tilt_compute(1, acc, jerk, snap, 1e-3f * (float)k, 1.0f, 2.0f, 9.80665f, 0.6f, &t);
        tilt += elapsed(t0, now());
    }
    slosh_excitation e;
    const float a3[3] = {1.2f, 0.3f, 0.1f}, w[3] = {0.1f, 0.2f, 1.0f}, dw[3] = {1.0f, 2.0f, 3.0f};
    slosh_excitation_from_matrix(&e, a3, t.rot, w, dw, 9.80665f);
    slosh_ctrl_init(&ctrl, &cfg);
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        slosh_estimator_step(&ctrl.pmd, &e);
        pmd += elapsed(t0, now());
    }
    for (int k = 0; k < TICKS; ++k) {
        const uint32_t t0 = now();
        slosh_estimator_step(&ctrl.pen, &e);
        pen += elapsed(t0, now());
    }
    full -= empty;
    fir -= empty;
    tilt -= empty;
    pmd -= empty;
    pen -= empty;
    semihosting_write0("float build, Cortex-M4F (QEMU -icount shift=0), mean over 2000 calls:\n");
    report("calibration (1000 nops)", nops - empty, TICKS);
    report("full tick", full, TICKS);
    report("FIR planners (3 axes + rotation)", fir, TICKS);
    report("tilt law with rates", tilt, TICKS);
    report("PMD N=3 estimator step", pmd, TICKS);
    report("PEN N=1 estimator step", pen, TICKS);
    semihosting_exit(0);
}
