/*
 * slosh_watchdog.h - the board-independent part of restarting a stalled
 * controller loop: the reload value of a down-counting watchdog (the CMSDK
 * APB watchdog of the MPS2 boards counts WDOGCLK cycles), a software watchdog
 * for boards without one (a periodic interrupt counts, the loop kicks), and
 * the boot record that survives a reset in RAM the startup code leaves
 * alone, so the next boot can report why it happened.
 *
 * The loop kicks once per completed tick; a loop that stops completing ticks
 * (a hang, an endless fault, the HIL image's test stall) is restarted when
 * the count expires.
 */
#ifndef SLOSH_WATCHDOG_H
#define SLOSH_WATCHDOG_H

#include <stdint.h>

#include "slosh/slosh_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reload value of a watchdog counting clock_hz that expires after timeout_us:
 * clock_hz * timeout_us / 1e6 - 1 cycles, computed exactly in 64 bits.
 * SLOSH_E_NULL, or SLOSH_E_RANGE when the count is below 1 or above 2^32 - 1. */
slosh_status slosh_watchdog_load(uint32_t clock_hz, uint32_t timeout_us, uint32_t *load);

/* Software watchdog: `limit` periods without a kick expire it. */
typedef struct {
    uint32_t limit; /* periods; 0 disables */
    uint32_t count; /* periods since the last kick */
    uint32_t expired;
} slosh_soft_watchdog;

void slosh_soft_watchdog_init(slosh_soft_watchdog *w, uint32_t limit);
/* The loop completed a tick. */
void slosh_soft_watchdog_kick(slosh_soft_watchdog *w);
/* One period passed (from the periodic interrupt); 1 when this period expires
 * the watchdog (once, until the next kick), 0 otherwise. */
int slosh_soft_watchdog_period(slosh_soft_watchdog *w);

/* Why a boot happened. */
typedef enum {
    SLOSH_BOOT_POWER_ON = 0, /* no valid record: first boot, or the RAM lost its contents */
    SLOSH_BOOT_WATCHDOG = 1, /* the (hardware or software) watchdog restarted a stalled loop */
    SLOSH_BOOT_RESET = 2     /* a reset nobody recorded (debugger, reset pin, SYSRESETREQ) */
} slosh_boot_cause;

#define SLOSH_BOOT_MAGIC 0x534C4F42u /* "SLOB" */

/* Lives in RAM that no startup code clears (the caller places it). */
typedef struct {
    uint32_t magic;   /* SLOSH_BOOT_MAGIC when the rest is valid */
    uint32_t boots;   /* boots since the record became valid (1: the first) */
    uint32_t cause;   /* slosh_boot_cause of this boot */
    uint32_t pending; /* cause recorded just before a deliberate reset, 0xFFFFFFFF: none */
    uint32_t check;   /* ~(magic ^ boots ^ cause ^ pending) */
} slosh_boot_record;

/* At boot: validates the record (an invalid one starts over at boot 1,
 * SLOSH_BOOT_POWER_ON), counts this boot, sets its cause (the pending one, or
 * SLOSH_BOOT_RESET when none was recorded) and clears the pending cause.
 * Returns this boot's cause. */
slosh_boot_cause slosh_boot_record_start(slosh_boot_record *r);

/* Just before a deliberate reset (the watchdog's interrupt handler). */
void slosh_boot_record_arm(slosh_boot_record *r, slosh_boot_cause cause);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_WATCHDOG_H */
