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

#include "slosh/slosh_status.h"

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
#define slosh_hypot hypot
#define slosh_expm1 expm1
#define slosh_floor floor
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
#define slosh_hypot hypotf
#define slosh_expm1 expm1f
#define slosh_floor floorf
#endif

/* Standard gravity [m/s^2]. */
#define SLOSH_G0 9.80665

static inline int slosh_isfinite(slosh_real x) { return isfinite(x) ? 1 : 0; }

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_TYPES_H */
