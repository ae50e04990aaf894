/* semihosting.c - Arm semihosting via BKPT 0xAB (Thumb). */
#include "semihosting.h"

#include <stdint.h>

static int semihost(int op, const void *arg)
{
    register int r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihosting_write0(const char *s) { (void)semihost(0x04, s); }

void semihosting_exit(int code)
{
    /* SYS_EXIT_EXTENDED (0x20): ADP_Stopped_ApplicationExit with the code. */
    const uint32_t block[2] = {0x20026u, (uint32_t)code};
    (void)semihost(0x20, block);
    for (;;) {
    }
}
