/* semihosting.h - the Arm semihosting calls the controller images use. */
#ifndef SLOSH_SEMIHOSTING_H
#define SLOSH_SEMIHOSTING_H

#include <stdint.h>

/* Writes a NUL-terminated string to the debugger's console (SYS_WRITE0). */
void semihosting_write0(const char *s);

/* Writes an unsigned decimal number to the console. */
void semihosting_write_uint(uint32_t v);

/* Opens a host file (SYS_OPEN); mode 1 = "rb", 5 = "wb". Returns a handle or -1. */
int semihosting_open(const char *path, int mode);

/* Reads up to n bytes (SYS_READ); returns the number of bytes read (0 at end of file). */
int semihosting_read(int fd, void *buf, int n);

/* Writes n bytes (SYS_WRITE); returns 0 on success. */
int semihosting_write(int fd, const void *buf, int n);

/* Copies the command line (SYS_GET_CMDLINE: QEMU's -semihosting-config
 * arg=... values joined by spaces) into buf, NUL-terminated; returns its
 * length, or -1 when there is none or it does not fit. */
int semihosting_get_cmdline(char *buf, int size);

/* Ends the run with an exit code (SYS_EXIT_EXTENDED); does not return. */
void semihosting_exit(int code) __attribute__((noreturn));

#endif
