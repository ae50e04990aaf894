/*
 * controller_main.c - the controller image for the Cortex-M4F (QEMU
 * mps2-an386). SysTick interrupts at 1 kHz; every interrupt releases one
 * controller tick. The built-in scenario is the tilt paper's straight line:
 * the rotation centre (at the first-mode pendulum mass) moves 0.5 m along x
 * while the container turns 180 deg, with tilt compensation. After the move
 * and 0.5 s of rest the image exits through semihosting: code 0 if every
 * output stayed finite, the move ended at its target and no setpoint was
 * rejected, 1 otherwise. Built twice: float (slosh_controller.elf) and fixed
 * point (slosh_controller_q31.elf, SLOSH_TICK_FIXED, soft-float ABI).
 */
#include <stdint.h>

#include "scenario.h"
#include "semihosting.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define CORE_CLOCK_HZ 25000000u /* mps2-an386 system clock */
#define TICK_HZ 1000u

static volatile uint32_t pending_ticks;
static slosh_tick_ctrl ctrl; /* all controller state, statically allocated */

void SysTick_Handler(void) { pending_ticks++; }

int main(void)
{
    if (scenario_init(&ctrl) != SLOSH_OK) semihosting_exit(2);
    const slosh_tick_setpoint *sp = scenario_line();

    SYST_RVR = CORE_CLOCK_HZ / TICK_HZ - 1u;
    SYST_CVR = 0;
    SYST_CSR = 7u; /* processor clock, interrupt, enable */

    uint32_t ticks = 0, rest = 0, bad = 0, peak_pmd = 0, peak_pen = 0;
    slosh_tick_output out;
    while (rest < 500u && ticks < 20000u) {
        while (pending_ticks == 0u) __asm volatile("wfi");
        pending_ticks--;
        if (slosh_tick_step(&ctrl, ticks == 0u ? sp : 0, &out) != SLOSH_OK) bad++;
        if (!scenario_output_ok(&out)) bad++;
        const uint32_t pmd = scenario_eta_um(&out, 0), pen = scenario_eta_um(&out, 1);
        if (pmd > peak_pmd) peak_pmd = pmd;
        if (pen > peak_pen) peak_pen = pen;
        rest = (out.flags & SLOSH_TICK_MOVING) ? 0u : rest + 1u;
        ticks++;
    }
    SYST_CSR = 0;
    if (!scenario_at_target(&out)) bad++;
    semihosting_write0("slosh_controller (" SLOSH_TICK_BUILD "): ticks ");
    semihosting_write_uint(ticks);
    semihosting_write0(", peak eta PMD [um] ");
    semihosting_write_uint(peak_pmd);
    semihosting_write0(", PEN-tan [um] ");
    semihosting_write_uint(peak_pen);
    semihosting_write0(bad ? ", FAILED\n" : ", ok\n");
    semihosting_exit(bad ? 1 : 0);
}
