/*
 * controller_main.c - the controller image for the Cortex-M4F (QEMU
 * mps2-an386). SysTick interrupts at 1 kHz; every interrupt releases one
 * controller tick. The built-in scenario is the tilt paper's straight line:
 * the rotation centre (at the first-mode pendulum mass) moves 0.5 m along x
 * while the container turns 180 deg, with tilt compensation. After the move
 * and 0.5 s of rest the image exits through semihosting: code 0 if every
 * output stayed finite, the move ended at its target and no setpoint was
 * rejected, 1 otherwise.
 */
#include <stdint.h>

#include "semihosting.h"
#include "slosh/slosh_ctrl.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define CORE_CLOCK_HZ 25000000u /* mps2-an386 system clock */
#define TICK_HZ 1000u

static volatile uint32_t pending_ticks;
static slosh_ctrl ctrl; /* all controller state, statically allocated */

void SysTick_Handler(void) { pending_ticks++; }

static int finite_output(const slosh_ctrl_output *o)
{
    const float *p = &o->position[0];
    const float *end = &o->eta_pen + 1;
    for (; p < end; ++p)
        if (!slosh_isfinite(*p)) return 0;
    return 1;
}

int main(void)
{
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, 0.049f, 0.078f);
    if (slosh_ctrl_init(&ctrl, &cfg) != SLOSH_OK) semihosting_exit(2);
    const slosh_setpoint sp = {{0.5f, 0.0f, 0.0f}, 3.14159265f, {1.0f, 3.0f, 30.0f, 0.0f}, {6.0f, 20.0f, 300.0f, 0.0f}, 1};

    SYST_RVR = CORE_CLOCK_HZ / TICK_HZ - 1u;
    SYST_CVR = 0;
    SYST_CSR = 7u; /* processor clock, interrupt, enable */

    uint32_t ticks = 0, rest = 0, bad = 0;
    float peak_pmd = 0.0f, peak_pen = 0.0f;
    slosh_ctrl_output out;
    while (rest < 500u && ticks < 20000u) {
        while (pending_ticks == 0u) __asm volatile("wfi");
        pending_ticks--;
        if (slosh_ctrl_step(&ctrl, ticks == 0u ? &sp : 0, &out) != SLOSH_OK) bad++;
        if (!finite_output(&out)) bad++;
        if (out.eta_pmd > peak_pmd) peak_pmd = out.eta_pmd;
        if (out.eta_pen > peak_pen) peak_pen = out.eta_pen;
        rest = (out.flags & SLOSH_CTRL_MOVING) ? 0u : rest + 1u;
        ticks++;
    }
    SYST_CSR = 0;
    const float err = out.centre[0] - 0.5f;
    if (!(err < 1e-5f && err > -1e-5f)) bad++;
    semihosting_write0("slosh_controller: ticks ");
    semihosting_write_uint(ticks);
    semihosting_write0(", peak eta PMD [um] ");
    semihosting_write_uint((uint32_t)(peak_pmd * 1e6f));
    semihosting_write0(", PEN-tan [um] ");
    semihosting_write_uint((uint32_t)(peak_pen * 1e6f));
    semihosting_write0(bad ? ", FAILED\n" : ", ok\n");
    semihosting_exit(bad ? 1 : 0);
}
