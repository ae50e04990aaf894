/* bench_parts.h - what bench_main.c times: the full tick and its parts, per build. */
#ifndef SLOSH_BENCH_PARTS_H
#define SLOSH_BENCH_PARTS_H

typedef struct {
    const char *name;
    int (*prepare)(void); /* 0 on success */
    void (*run)(int k);   /* call k of TICKS */
    int worst;            /* 1: also report the worst single call; 2: and the worst after call 0 (the setpoint) */
} bench_part;

extern const bench_part bench_parts[];
extern const int bench_part_count;

#endif /* SLOSH_BENCH_PARTS_H */
