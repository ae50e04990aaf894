/* slosh_trig.c - the float build's sine and cosine of one angle (see slosh_trig.h). */
#include "slosh/slosh_trig.h"

#include <float.h>

/* sin r and cos r on |r| <= pi/4 (Taylor to r^9 and r^10). */
static inline void kernel(float r, float *sr, float *cr)
{
    const float r2 = r * r;
    *sr = r + r * r2 * (-1.66666672e-1f + r2 * (8.33333377e-3f + r2 * (-1.98412701e-4f + r2 * 2.75573188e-6f)));
    *cr = 1.0f + r2 * (-0.5f + r2 * (4.16666679e-2f + r2 * (-1.38888892e-3f + r2 * (2.48015876e-5f + r2 * -2.75573188e-7f))));
}

void slosh_sincosf_fast(float x, float *s, float *c)
{
    if (fabsf(x) <= 0.785398163f) { /* k = 0 (the pendulum's angles, half turns of small rotations) */
        kernel(x, s, c);
        return;
    }
    if (!(fabsf(x) <= SLOSH_SINCOS_FAST_MAX)) {
        if (!(fabsf(x) <= FLT_MAX)) { /* infinite or NaN: NaN */
            *s = *c = x - x;
            return;
        }
        /* The exact remainder by 2 pi rounded to float (6.28318548, 1.75e-7 above 2 pi):
         * off by |x| 2.8e-8, under half an ulp of x itself. */
        x = fmodf(x, 6.28318548f);
    }
    const float t = x * 0.636619772f; /* 2/pi */
    const int k = (int)(t + (t >= 0.0f ? 0.5f : -0.5f));
    const float kf = (float)k;
    const float r = ((x - kf * 0x1.92p+0f) - kf * 0x1.fb4p-12f) - kf * 0x1.4442d2p-24f;
    float sr, cr;
    kernel(r, &sr, &cr);
    switch (k & 3) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}
