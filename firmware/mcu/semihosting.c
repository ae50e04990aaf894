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

void semihosting_write_uint(uint32_t v)
{
    char buf[12];
    int i = 11;
    buf[i] = 0;
    do {
        buf[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v && i > 0);
    semihosting_write0(&buf[i]);
}

int semihosting_open(const char *path, int mode)
{
    int len = 0;
    while (path[len]) ++len;
    const uint32_t block[3] = {(uint32_t)(uintptr_t)path, (uint32_t)mode, (uint32_t)len};
    return semihost(0x01, block);
}

int semihosting_read(int fd, void *buf, int n)
{
    const uint32_t block[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)n};
    const int not_read = semihost(0x06, block);
    return (not_read < 0 || not_read > n) ? -1 : n - not_read;
}

int semihosting_write(int fd, const void *buf, int n)
{
    const uint32_t block[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)n};
    return semihost(0x05, block);
}

int semihosting_get_cmdline(char *buf, int size)
{
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)size};
    if (size < 1 || semihost(0x15, block) != 0 || block[1] >= (uint32_t)size) return -1;
    buf[block[1]] = 0;
    return (int)block[1];
}

void semihosting_exit(int code)
{
    /* SYS_EXIT_EXTENDED (0x20): ADP_Stopped_ApplicationExit with the code. */
    const uint32_t block[2] = {0x20026u, (uint32_t)code};
    (void)semihost(0x20, block);
    for (;;) {
    }
}
