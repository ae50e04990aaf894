/* semihosting.h - the two Arm semihosting calls the controller image uses. */
#ifndef SLOSH_SEMIHOSTING_H
#define SLOSH_SEMIHOSTING_H

/* Writes a NUL-terminated string to the debugger's console (SYS_WRITE0). */
void semihosting_write0(const char *s);

/* Ends the run with an exit code (SYS_EXIT_EXTENDED); does not return. */
void semihosting_exit(int code) __attribute__((noreturn));

#endif
