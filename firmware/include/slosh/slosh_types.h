/*
 * slosh_types.h - scalar type, status codes and small math helpers shared by
 * every firmware module.
 *
 * The scalar type `slosh_real` is chosen at compile time:
 *   - default:            float  (the MCU build, single-precision FPU)
 *   - SLOSH_REAL_DOUBLE:  double (the host reference build)
 * A fixed-point twin of the core uses its own types and lives in *_q31 files.
 */
#ifndef SLOSH_TYPES_H
#define SLOSH_TYPES_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(SLOSH_REAL_DOUBLE) && SLOSH_REAL_DOUBLE
typedef double slosh_real;
#define SLOSH_R(x) ((double)(x))
#define slosh_sqrt sqrt
#define slosh_sin sin
#define slosh_cos cos
#define slosh_tan tan
#define slosh_tanh tanh
#define slosh_sinh sinh
#define slosh_cosh cosh
#define slosh_fabs fabs
#define slosh_pow pow
#define slosh_atan2 atan2
#else
typedef float slosh_real;
#define SLOSH_R(x) ((float)(x))
#define slosh_sqrt sqrtf
#define slosh_sin sinf
#define slosh_cos cosf
#define slosh_tan tanf
#define slosh_tanh tanhf
#define slosh_sinh sinhf
#define slosh_cosh coshf
#define slosh_fabs fabsf
#define slosh_pow powf
#define slosh_atan2 atan2f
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

/* Standard gravity [m/s^2]. */
#define SLOSH_G0 9.80665

static inline int slosh_isfinite(slosh_real x) { return isfinite(x) ? 1 : 0; }

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_TYPES_H */
