/* slosh_watchdog.c - watchdog reload value, software watchdog, boot record (see header). */
#include "slosh/slosh_watchdog.h"

#include <stddef.h>

#define NO_CAUSE 0xFFFFFFFFu

slosh_status slosh_watchdog_load(uint32_t clock_hz, uint32_t timeout_us, uint32_t *load)
{
    if (load == NULL) return SLOSH_E_NULL;
    const uint64_t cycles = (uint64_t)clock_hz * timeout_us / 1000000u;
    if (cycles < 2u || cycles - 1u > 0xFFFFFFFFu) return SLOSH_E_RANGE;
    *load = (uint32_t)(cycles - 1u);
    return SLOSH_OK;
}

void slosh_soft_watchdog_init(slosh_soft_watchdog *w, uint32_t limit)
{
    if (w == NULL) return;
    w->limit = limit;
    w->count = 0;
    w->expired = 0;
}

void slosh_soft_watchdog_kick(slosh_soft_watchdog *w)
{
    w->count = 0;
    w->expired = 0;
}

int slosh_soft_watchdog_period(slosh_soft_watchdog *w)
{
    if (w->limit == 0u || w->expired) return 0;
    if (++w->count < w->limit) return 0;
    w->expired = 1;
    return 1;
}

static uint32_t check_of(const slosh_boot_record *r) { return ~(r->magic ^ r->boots ^ r->cause ^ r->pending); }

slosh_boot_cause slosh_boot_record_start(slosh_boot_record *r)
{
    if (r == NULL) return SLOSH_BOOT_POWER_ON;
    const int valid = r->magic == SLOSH_BOOT_MAGIC && r->check == check_of(r) && r->boots != 0xFFFFFFFFu &&
                      (r->pending == NO_CAUSE || r->pending <= (uint32_t)SLOSH_BOOT_RESET);
    if (!valid) {
        r->magic = SLOSH_BOOT_MAGIC;
        r->boots = 1;
        r->cause = SLOSH_BOOT_POWER_ON;
    } else {
        r->boots++;
        r->cause = r->pending == NO_CAUSE ? (uint32_t)SLOSH_BOOT_RESET : r->pending;
    }
    r->pending = NO_CAUSE;
    r->check = check_of(r);
    return (slosh_boot_cause)r->cause;
}

void slosh_boot_record_arm(slosh_boot_record *r, slosh_boot_cause cause)
{
    if (r == NULL) return;
    r->pending = (uint32_t)cause;
    r->check = check_of(r);
}
