/*
 * slosh_status.h - status codes shared by the float and the fixed-point
 * builds (no floating-point types here, so fixed-point modules can include it).
 */
#ifndef SLOSH_STATUS_H
#define SLOSH_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes: 0 = success, negative = error (nothing was changed),
 * positive = success with a warning. */
typedef enum {
    SLOSH_OK = 0,
    SLOSH_WARN_UNVALIDATED_RANGE = 1, /* h/R outside the experimentally validated 0.6..1.6 */
    SLOSH_E_NULL = -1,                /* a required pointer is NULL */
    SLOSH_E_NONFINITE = -2,           /* an input is NaN or infinite */
    SLOSH_E_RANGE = -3,               /* an input is outside its allowed range */
    SLOSH_E_UNSUPPORTED = -4,         /* model / height formula combination not defined */
    SLOSH_E_SINGULAR = -5,            /* state left the model's valid region (e.g. pendulum at 90 deg) */
    SLOSH_E_STATE = -6                /* object used before a successful init */
} slosh_status;

/* Short human-readable text for a status code (static storage, never NULL). */
const char *slosh_status_str(slosh_status s);

/* Maximum number of sloshing modes handled by one estimator. */
#define SLOSH_MAX_MODES 5

/* Longest FIR stage either planner designs, in samples (12.4 days at 1 kHz):
 * a move whose stages would be longer is refused with SLOSH_E_RANGE before
 * any conversion to an integer length. */
#define SLOSH_FIR_MAX_STAGE_SAMPLES (1L << 30)

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_STATUS_H */
