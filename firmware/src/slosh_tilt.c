/* slosh_tilt.c - tilt-compensation law with closed-form rates (see header). */
#include "slosh/slosh_tilt.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

static void quat_mul(const slosh_real a[4], const slosh_real b[4], slosh_real o[4])
{
    o[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    o[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    o[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    o[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* 2 vec(a (x) conj(q)) for unit q: the world angular rate of q when a = q_dot. */
static void rate_of(const slosh_real a[4], const slosh_real q[4], slosh_real out[3])
{
    const slosh_real qc[4] = {q[0], -q[1], -q[2], -q[3]};
    slosh_real p[4];
    quat_mul(a, qc, p);
    out[0] = 2 * p[1];
    out[1] = 2 * p[2];
    out[2] = 2 * p[3];
}

static slosh_real dot3(const slosh_real a[3], const slosh_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The law; alpha (one atan2) only when with_alpha, else 0. */
static slosh_status compute(int enable, const slosh_real acc[3], const slosh_real jerk[3], const slosh_real snap[3],
                            slosh_real gamma, slosh_real dgamma, slosh_real ddgamma, slosh_real g,
                            slosh_real beta_max, int with_alpha, slosh_tilt *out)
{
    if (acc == NULL || jerk == NULL || snap == NULL || out == NULL) return SLOSH_E_NULL;
    for (int i = 0; i < 3; ++i)
        if (!slosh_isfinite(acc[i]) || !slosh_isfinite(jerk[i]) || !slosh_isfinite(snap[i])) return SLOSH_E_NONFINITE;
    if (!slosh_isfinite(gamma) || !slosh_isfinite(dgamma) || !slosh_isfinite(ddgamma) || !slosh_isfinite(g) ||
        !slosh_isfinite(beta_max))
        return SLOSH_E_NONFINITE;
    if (!(beta_max > SLOSH_R(0)) || !(beta_max < SLOSH_R(1.5707963267948966))) return SLOSH_E_RANGE;
    slosh_real qg[4] = {0, 0, 0, 0};
    slosh_sincos(SLOSH_R(0.5) * gamma, &qg[3], &qg[0]);
    slosh_tilt t;
    t.saturated = 0;
    if (!enable) {
        t.alpha = t.beta = SLOSH_R(0);
        for (int i = 0; i < 4; ++i) t.quat[i] = qg[i];
        t.omega[0] = t.omega[1] = t.domega[0] = t.domega[1] = SLOSH_R(0);
        t.omega[2] = dgamma;
        t.domega[2] = ddgamma;
    } else {
        const slosh_real f[3] = {acc[0], acc[1], acc[2] + g};
        if (!(f[2] > SLOSH_R(0))) return SLOSH_E_RANGE;
        const slosh_real fh = slosh_sqrt(f[0] * f[0] + f[1] * f[1]);
        t.beta = slosh_atan2(fh, f[2]);
        t.alpha = with_alpha ? -gamma + ((fh > SLOSH_R(0)) ? slosh_atan2(f[1], f[0]) : SLOSH_R(0)) : SLOSH_R(0);
        /* Unit specific-force direction u and its first two derivatives. */
        const slosh_real n = slosh_sqrt(dot3(f, f));
        slosh_real u[3], ud[3], udd[3];
        for (int i = 0; i < 3; ++i) u[i] = f[i] / n;
        const slosh_real nd = dot3(u, jerk);
        for (int i = 0; i < 3; ++i) ud[i] = (jerk[i] - u[i] * nd) / n;
        const slosh_real ndd = dot3(ud, jerk) + dot3(u, snap);
        for (int i = 0; i < 3; ++i) udd[i] = (snap[i] - SLOSH_R(2) * ud[i] * nd - u[i] * ndd) / n;
        slosh_real us[3] = {u[0], u[1], u[2]};
        if (t.beta > beta_max) { /* scale the horizontal part down to beta_max */
            slosh_real sb, cb;
            slosh_sincos(beta_max, &sb, &cb);
            const slosh_real uh = slosh_sqrt(u[0] * u[0] + u[1] * u[1]);
            us[0] = u[0] / uh * sb;
            us[1] = u[1] / uh * sb;
            us[2] = cb;
            t.beta = beta_max;
            t.saturated = 1;
        }
        /* Shortest rotation e_z -> u: q = p/|p|, p = [1 + u_z, -u_y, u_x, 0], |p|^2 = 2 (1 + u_z). */
        const slosh_real m = slosh_sqrt(SLOSH_R(2) * (SLOSH_R(1) + us[2]));
        const slosh_real qt[4] = {(SLOSH_R(1) + us[2]) / m, -us[1] / m, us[0] / m, SLOSH_R(0)};
        /* Rates from the unsaturated direction. */
        const slosh_real mu = slosh_sqrt(SLOSH_R(2) * (SLOSH_R(1) + u[2]));
        const slosh_real md = ud[2] / mu, mdd = (udd[2] - md * md) / mu;
        const slosh_real p[4] = {SLOSH_R(1) + u[2], -u[1], u[0], 0};
        const slosh_real pd[4] = {ud[2], -ud[1], ud[0], 0};
        const slosh_real pdd[4] = {udd[2], -udd[1], udd[0], 0};
        slosh_real qu[4], qd[4], qdd[4];
        for (int i = 0; i < 4; ++i) {
            qu[i] = p[i] / mu;
            qd[i] = pd[i] / mu - p[i] * md / (mu * mu);
            qdd[i] = pdd[i] / mu - SLOSH_R(2) * pd[i] * md / (mu * mu) - p[i] * mdd / (mu * mu) +
                     SLOSH_R(2) * p[i] * md * md / (mu * mu * mu);
        }
        slosh_real wt[3], dwt[3];
        rate_of(qd, qu, wt);
        rate_of(qdd, qu, dwt);
        /* R = R_tilt Rz(gamma): omega = omega_tilt + gamma_d u, domega = domega_tilt + gamma_dd u + gamma_d u_d. */
        quat_mul(qt, qg, t.quat);
        for (int i = 0; i < 3; ++i) {
            t.omega[i] = wt[i] + dgamma * us[i];
            t.domega[i] = dwt[i] + ddgamma * us[i] + dgamma * ud[i];
        }
    }
    if (t.quat[0] < SLOSH_R(0))
        for (int i = 0; i < 4; ++i) t.quat[i] = -t.quat[i];
    slosh_rotation_from_quat(t.quat, t.rot);
    *out = t;
    return SLOSH_OK;
}

slosh_status slosh_tilt_compute(int enable, const slosh_real acc[3], const slosh_real jerk[3],
                                const slosh_real snap[3], slosh_real gamma, slosh_real dgamma,
                                slosh_real ddgamma, slosh_real g, slosh_real beta_max, slosh_tilt *out)
{
    return compute(enable, acc, jerk, snap, gamma, dgamma, ddgamma, g, beta_max, 1, out);
}

slosh_status slosh_tilt_compute_pose(int enable, const slosh_real acc[3], const slosh_real jerk[3],
                                     const slosh_real snap[3], slosh_real gamma, slosh_real dgamma,
                                     slosh_real ddgamma, slosh_real g, slosh_real beta_max, slosh_tilt *out)
{
    return compute(enable, acc, jerk, snap, gamma, dgamma, ddgamma, g, beta_max, 0, out);
}
