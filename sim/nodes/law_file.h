/*
 * law_file.h - reading the knot table of a planned law (the "SLAW" file
 * `slosh sim --scenario law` writes from a planner law.csv; format in
 * host_tools/lib/law_table.hpp) for the controller node.
 */
#ifndef SLOSH_SIM_LAW_FILE_H
#define SLOSH_SIM_LAW_FILE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 16 doubles per knot: p[4], v[4], a[4], d[4] (x, y, z, gamma). */
typedef struct {
    double dt;
    int32_t seg_sub;
    int32_t n_seg;
    double *knots; /* malloc'd, 16 (n_seg + 1) values; free with slosh_law_file_free */
} slosh_law_file;

/* 0 on success; -1 with the reason in why (unreadable, wrong magic or
 * version, sizes out of range, truncated, non-finite values). */
int slosh_law_file_read(const char *path, slosh_law_file *out, char *why, size_t why_size);
void slosh_law_file_free(slosh_law_file *f);

#ifdef __cplusplus
}
#endif
#endif /* SLOSH_SIM_LAW_FILE_H */
