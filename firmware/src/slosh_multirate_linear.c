/* slosh_multirate_linear.c - the exponential method's constants of a mode
 * (slosh_multirate.h): exp of the linear part with a cubic input over one tick,
 * the step's transition, the samples' and the remainders' responses. Init
 * only: compiled for size. */
#include "slosh/slosh_multirate.h"

#include <stddef.h>

#define AUG 6 /* (q, q_d, u, u', u'', u''') */
#define AUG2 (AUG * AUG)

/* o = a b, n x n row-major (n a parameter: a compact loop, not unrolled; init only). */
static void mat_mul(int n, const slosh_real *a, const slosh_real *b, slosh_real *o)
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            slosh_real v = SLOSH_R(0);
            for (int k = 0; k < n; ++k) v += a[i * n + k] * b[k * n + j];
            o[i * n + j] = v;
        }
}

static void mat_copy(int n2, const slosh_real *a, slosh_real *o)
{
    for (int i = 0; i < n2; ++i) o[i] = a[i];
}

/* e = exp(a), n x n: Taylor series of a / 2^s (max row sum <= 1/2) to order 14, squared s times. */
static void mat_exp(int n, const slosh_real *a, slosh_real *e)
{
    slosh_real norm = SLOSH_R(0);
    for (int i = 0; i < n; ++i) {
        slosh_real r = SLOSH_R(0);
        for (int j = 0; j < n; ++j) r += slosh_fabs(a[i * n + j]);
        if (r > norm) norm = r;
    }
    int s = 0;
    slosh_real scale = SLOSH_R(1);
    while (norm * scale > SLOSH_R(0.5) && s < 60) {
        scale *= SLOSH_R(0.5);
        ++s;
    }
    slosh_real x[AUG2], term[AUG2], t2[AUG2];
    for (int i = 0; i < n * n; ++i) {
        x[i] = a[i] * scale;
        term[i] = e[i] = (i % (n + 1) == 0) ? SLOSH_R(1) : SLOSH_R(0);
    }
    for (int k = 1; k <= 14; ++k) {
        mat_mul(n, term, x, t2);
        for (int i = 0; i < n * n; ++i) {
            term[i] = t2[i] / (slosh_real)k;
            e[i] += term[i];
        }
    }
    for (; s > 0; --s) {
        mat_mul(n, e, e, t2);
        mat_copy(n * n, t2, e);
    }
}

slosh_status slosh_multirate_linear_design(slosh_real omega2, slosh_real c, slosh_real dt, int ratio,
                                           slosh_multirate_linear *l)
{
    if (l == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(omega2) || !slosh_isfinite(c) || !slosh_isfinite(dt)) return SLOSH_E_NONFINITE;
    if (!(dt > SLOSH_R(0)) || omega2 < SLOSH_R(0) || c < SLOSH_R(0) || ratio < 1 || ratio > SLOSH_MULTIRATE_MAX_RATIO)
        return SLOSH_E_RANGE;
    l->omega2 = omega2;
    l->c = c;
    /* (q, q_d, u, u', u'', u'''): q_dd = -omega^2 q - c q_d + u, u a cubic in time */
    const int n = AUG;
    slosh_real a[AUG2], e1[AUG2], eh[AUG2], t[AUG2];
    for (int i = 0; i < AUG2; ++i) a[i] = SLOSH_R(0);
    a[0 * n + 1] = dt;
    a[1 * n + 0] = -omega2 * dt;
    a[1 * n + 1] = -c * dt;
    for (int k = 1; k < n - 1; ++k) a[k * n + k + 1] = dt;
    mat_exp(n, a, e1);
    /* one tick, u from u_a to u_b: z = Phi1 z + p0 u_a + p1 u_b */
    slosh_real p0[2], p1[2], pw[SLOSH_MULTIRATE_MAX_RATIO + 1][2][2];
    for (int j = 0; j < 2; ++j) {
        p1[j] = e1[j * n + 3] / dt;
        p0[j] = e1[j * n + 2] - p1[j];
    }
    /* pw[k] = Phi1^k, eh = e1^ratio */
    mat_copy(AUG2, e1, eh);
    for (int k = 1; k < ratio; ++k) {
        mat_mul(n, eh, e1, t);
        mat_copy(AUG2, t, eh);
    }
    pw[0][0][0] = pw[0][1][1] = SLOSH_R(1);
    pw[0][0][1] = pw[0][1][0] = SLOSH_R(0);
    for (int k = 1; k <= ratio; ++k)
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) pw[k][i][j] = e1[i * n] * pw[k - 1][0][j] + e1[i * n + 1] * pw[k - 1][1][j];
    /* W_j = Phi1^(R-1-j) p0 (j < R) + Phi1^(R-j) p1 (j > 0) */
    for (int jj = 0; jj <= ratio; ++jj)
        for (int i = 0; i < 2; ++i) {
            slosh_real v = SLOSH_R(0);
            if (jj < ratio) v += pw[ratio - 1 - jj][i][0] * p0[0] + pw[ratio - 1 - jj][i][1] * p0[1];
            if (jj > 0) v += pw[ratio - jj][i][0] * p1[0] + pw[ratio - jj][i][1] * p1[1];
            l->w[jj][i] = v;
        }
    /* G_k = int_0^H Phi(H - s) B (s/H)^k ds = k! / H^k eh[.][2 + k]; the remainder through its
     * values at s = 0, -H, -2H, -3H in Newton's backward form, x = s/H:
     *   r0 + x D1 + x (x + 1) / 2 D2 + x (x + 1) (x + 2) / 6 D3 */
    const slosh_real H = (slosh_real)ratio * dt;
    for (int i = 0; i < 2; ++i) {
        l->phi[i][0] = eh[i * n];
        l->phi[i][1] = eh[i * n + 1];
        const slosh_real G0 = eh[i * n + 2], G1 = eh[i * n + 3] / H, G2 = SLOSH_R(2) * eh[i * n + 4] / (H * H),
                         G3 = SLOSH_R(6) * eh[i * n + 5] / (H * H * H);
        slosh_real B[4] = {G0, G1, SLOSH_R(0.5) * (G2 + G1), (G3 + SLOSH_R(3) * G2 + SLOSH_R(2) * G1) / SLOSH_R(6)};
        for (int k = SLOSH_MULTIRATE_REMAINDER_ORDER; k < 4; ++k) B[k] = SLOSH_R(0);
        /* D1 = r0 - r1, D2 = r0 - 2 r1 + r2, D3 = r0 - 3 r1 + 3 r2 - r3 */
        const slosh_real rc[4] = {B[0] + B[1] + B[2] + B[3], -B[1] - SLOSH_R(2) * B[2] - SLOSH_R(3) * B[3],
                                  B[2] + SLOSH_R(3) * B[3], -B[3]};
        for (int h = 0; h < SLOSH_MULTIRATE_REMAINDER_ORDER; ++h) l->rc[h][i] = rc[h];
    }
    for (int i = 0; i < 2; ++i) {
        if (!slosh_isfinite(l->phi[i][0]) || !slosh_isfinite(l->phi[i][1])) return SLOSH_E_RANGE;
        for (int h = 0; h < SLOSH_MULTIRATE_REMAINDER_ORDER; ++h)
            if (!slosh_isfinite(l->rc[h][i])) return SLOSH_E_RANGE;
    }
    return SLOSH_OK;
}

