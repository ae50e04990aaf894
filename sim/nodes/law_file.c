/* law_file.c - the knot table of a planned law from its file (see header). */
#include "law_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SEGMENTS (1L << 20)

static int fail(char *why, size_t n, const char *text, FILE *f)
{
    if (why != NULL && n > 0) snprintf(why, n, "%s", text);
    if (f != NULL) fclose(f);
    return -1;
}

int slosh_law_file_read(const char *path, slosh_law_file *out, char *why, size_t why_size)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (f == NULL) return fail(why, why_size, "cannot open the law file", NULL);
    char magic[4];
    uint32_t version;
    if (fread(magic, 1, 4, f) != 4 || memcmp(magic, "SLAW", 4) != 0) return fail(why, why_size, "not a law file", f);
    if (fread(&version, sizeof version, 1, f) != 1 || version != 1) return fail(why, why_size, "unknown law file version", f);
    if (fread(&out->dt, sizeof out->dt, 1, f) != 1 || fread(&out->seg_sub, sizeof out->seg_sub, 1, f) != 1 ||
        fread(&out->n_seg, sizeof out->n_seg, 1, f) != 1)
        return fail(why, why_size, "law file truncated", f);
    if (!(out->dt > 0 && out->dt < 1) || out->n_seg < 1 || out->n_seg > MAX_SEGMENTS || out->seg_sub < 1)
        return fail(why, why_size, "law file sizes out of range", f);
    const size_t n = 16u * ((size_t)out->n_seg + 1u);
    out->knots = malloc(n * sizeof(double));
    if (out->knots == NULL) return fail(why, why_size, "out of memory", f);
    if (fread(out->knots, sizeof(double), n, f) != n) {
        slosh_law_file_free(out);
        return fail(why, why_size, "law file truncated", f);
    }
    if (fgetc(f) != EOF) {
        slosh_law_file_free(out);
        return fail(why, why_size, "bytes after the last knot", f);
    }
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(out->knots[i])) {
            slosh_law_file_free(out);
            return fail(why, why_size, "non-finite value in the law file", f);
        }
    fclose(f);
    return 0;
}

void slosh_law_file_free(slosh_law_file *f)
{
    free(f->knots);
    f->knots = NULL;
}
