/*
 * bench_main.c - instruction counts per controller tick on the Cortex-M4F.
 *
 * Run under qemu-system-arm -M mps2-an386 -icount shift=0,sleep=off: every
 * instruction then takes 1 ns of virtual time, and SysTick (25 MHz system
 * clock, free-running, no interrupt) advances once per 40 instructions. The
 * image times the full tick and each part over the straight-line move and
 * prints the mean instructions per call and, for the parts that run the
 * tick's work, the worst single call ("<part> worst: N instructions (call
 * K)"): a 1 kHz tick must fit its period every time, not on average. One
 * call's reading is good to one SysTick count (40 instructions), the mean to
 * a fraction of one. (The DWT cycle counter is not
 * emulated; SysTick deltas are the instrument.) The parts come from
 * bench_parts_float.c or bench_parts_q31.c (the fixed-point image).
 */
#include <stdint.h>

#include "bench_parts.h"
#include "slosh/slosh_tick.h"
#include "semihosting.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSNS_PER_COUNT 40u /* 1 GHz virtual instruction clock / 25 MHz SysTick */
#define TICKS 2000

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

static void report_worst(const char *name, uint32_t counts, uint64_t empty_total, int call)
{
    const uint64_t insns = (uint64_t)counts * INSNS_PER_COUNT;
    const uint64_t empty = (empty_total * INSNS_PER_COUNT + TICKS / 2u) / TICKS; /* one reading pair */
    semihosting_write0(name);
    semihosting_write0(" worst: ");
    semihosting_write_uint((uint32_t)(insns > empty ? insns - empty : 0u));
    semihosting_write0(" instructions (call ");
    semihosting_write_uint((uint32_t)call);
    semihosting_write0(")\n");
}

/* Elapsed SysTick counts between two readings of the down-counter (< 2^24). */
static uint32_t elapsed(uint32_t t0, uint32_t t1) { return (t0 - t1) & 0x00FFFFFFu; }

int main(void)
{
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* processor clock, no interrupt, enable */
    uint64_t empty = 0;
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
#if defined(SLOSH_BENCH_SOFT_FLOAT) && SLOSH_BENCH_SOFT_FLOAT
    semihosting_write0("float build, emulated float (soft-float ABI, an FPU-less core), Cortex-M4 (QEMU -icount shift=0), "
                       "mean over 2000 calls:\n");
#else
    semihosting_write0(SLOSH_TICK_BUILD " build, Cortex-M4F (QEMU -icount shift=0), mean over 2000 calls:\n");
#endif
    report("calibration (1000 nops)", nops - empty, TICKS);
    for (int p = 0; p < bench_part_count; ++p) {
        const bench_part *part = &bench_parts[p];
        if (part->prepare() != 0) semihosting_exit(2);
        uint64_t total = 0;
        uint32_t worst = 0, worst_later = 0;
        int worst_call = 0, worst_later_call = 1;
        for (int k = 0; k < TICKS; ++k) {
            const uint32_t t0 = now();
            part->run(k);
            const uint32_t counts = elapsed(t0, now());
            total += counts;
            if (counts > worst) {
                worst = counts;
                worst_call = k;
            }
            if (k > 0 && counts > worst_later) {
                worst_later = counts;
                worst_later_call = k;
            }
        }
        report(part->name, total - empty, TICKS);
        if (part->worst) report_worst(part->name, worst, empty, worst_call);
        if (part->worst == 2) { /* call 0 takes the setpoint: the worst of the ticks that follow it */
            semihosting_write0("(after the setpoint) ");
            report_worst(part->name, worst_later, empty, worst_later_call);
        }
    }
    semihosting_exit(0);
}
