/* slosh_multirate.c - multirate RK4 of the tick's estimators (see header). */
#include "slosh/slosh_multirate.h"

#include <stddef.h>

/* ds = d/dt s for mode n under e, with the damping ratio zeta of the step in progress. */
static slosh_status derivative(const slosh_estimator *est, int n, slosh_real zeta, const slosh_mode_state *s,
                               const slosh_excitation *e, slosh_mode_state *ds)
{
    slosh_real qdd[2];
    slosh_mode_model calibrated;
    const slosh_mode_model *mm = &est->mode[n];
    if (est->cal_damping) { /* the calibrated damping (slosh_calibration) */
        calibrated = *mm;
        calibrated.zeta = zeta;
        mm = &calibrated;
    }
    const slosh_status st = slosh_mode_accel(mm, &s->s[0], &s->s[2], e, qdd);
    if (st != SLOSH_OK) return st;
    ds->s[0] = s->s[2];
    ds->s[1] = s->s[3];
    ds->s[2] = qdd[0];
    ds->s[3] = qdd[1];
    return SLOSH_OK;
}

/* y + c k */
static void along(const slosh_mode_state *y, slosh_real c, const slosh_mode_state *k, slosh_mode_state *o)
{
    for (int i = 0; i < 4; ++i) o->s[i] = y->s[i] + c * k->s[i];
}

/* What mode n's tick computes before anything is written: the action, the new
 * stage (k) or the update (y, with k4 in k), and k4's matched sample (K3). */
typedef struct {
    slosh_multirate_action action;
    int phase;
    slosh_mode_state k, y;
    slosh_excitation e4;
} pending;

/* Mode n's work on a tick with sample e, reading *m only (errors change nothing). */
static slosh_status evaluate(const slosh_multirate *mr, int n, const slosh_excitation *e, const slosh_multirate_mode *m,
                             pending *p)
{
    const int ratio = mr->schedule.ratio[n];
    const slosh_real H = (slosh_real)ratio * mr->est.dt;
    p->phase = (m->phase + 1 == ratio) ? 0 : m->phase + 1;
    p->action = slosh_multirate_action_at(ratio, p->phase);
    slosh_mode_state t;
    switch (p->action) {
    case SLOSH_MULTIRATE_K3: { /* phase 0: the sums hold the step's interior samples */
        /* e3 - e_mid = (R^2 e3 - R^2 e_mid) / R^2, e4 - e_R likewise over R (see header):
         *   R^2 (e3 - e_mid) = (3R - 1 - R^2) e_0 + 6 sum2 + e_R - 2 R^2 e_mid
         *   R (e4 - e_R) = (3 - R) (e_0 + e_R) + 6 sum - 4 R e_mid - 2 R (e3 - e_mid) */
        const slosh_real R = (slosh_real)ratio, a0 = SLOSH_R(3) * R - SLOSH_R(1) - R * R, b0 = SLOSH_R(3) - R;
        const slosh_real iR = SLOSH_R(1) / R, iR2 = iR * iR;
        slosh_excitation e3;
        const slosh_real *x0[3] = {m->start.f, m->start.w, m->start.dw}, *xm[3] = {m->mid.f, m->mid.w, m->mid.dw},
                         *xr[3] = {e->f, e->w, e->dw}, *s1[3] = {m->sum.f, m->sum.w, m->sum.dw},
                         *s2[3] = {m->sum2.f, m->sum2.w, m->sum2.dw};
        slosh_real *o3[3] = {e3.f, e3.w, e3.dw}, *o4[3] = {p->e4.f, p->e4.w, p->e4.dw};
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) {
                const slosh_real d3 =
                    (a0 * x0[j][i] + SLOSH_R(6) * s2[j][i] + xr[j][i] - SLOSH_R(2) * R * R * xm[j][i]) * iR2;
                o3[j][i] = xm[j][i] + d3;
                o4[j][i] = xr[j][i] + (b0 * (x0[j][i] + xr[j][i]) + SLOSH_R(6) * s1[j][i] -
                                       SLOSH_R(4) * R * xm[j][i] - SLOSH_R(2) * R * d3) * iR;
            }
        along(&m->y, SLOSH_R(0.5) * H, &m->k[1], &t);
        return derivative(&mr->est, n, m->zeta, &t, &e3, &p->k);
    }
    case SLOSH_MULTIRATE_K4: {
        slosh_status st;
        along(&m->y, H, &m->k[2], &t);
        if ((st = derivative(&mr->est, n, m->zeta, &t, &m->e4, &p->k)) != SLOSH_OK) return st;
        for (int i = 0; i < 4; ++i) {
            p->y.s[i] = m->y.s[i] + H / SLOSH_R(6) * (m->k[0].s[i] + SLOSH_R(2) * (m->k[1].s[i] + m->k[2].s[i]) + p->k.s[i]);
            if (!slosh_isfinite(p->y.s[i])) return SLOSH_E_NONFINITE;
        }
        return SLOSH_OK;
    }
    case SLOSH_MULTIRATE_K1: return derivative(&mr->est, n, m->zeta, &m->y, &m->start, &p->k);
    case SLOSH_MULTIRATE_K2: /* with the middle sample, this tick's when it is the middle */
        along(&m->y, SLOSH_R(0.5) * H, &m->k[0], &t);
        return derivative(&mr->est, n, m->zeta, &t, p->phase == ratio / 2 ? e : &m->mid, &p->k);
    default: return SLOSH_OK;
    }
}

/* The calibrated damping ratio of mode n over a step from state y, the
 * container's spin |w_z| wz at the step's start (slosh_calibration; as the RK4
 * estimator's slosh_estimator_step_zeta with the spin of the step's start). */
static slosh_real step_zeta(const slosh_estimator *est, int n, const slosh_mode_state *y, slosh_real wz)
{
    if (!est->cal_damping) return est->mode[n].zeta;
    const slosh_calibration *c = &est->cal;
    const slosh_mode_params *mp = &est->params.mode[n];
    const slosh_real rate = est->height_factor[n] * slosh_hypot(y->s[2], y->s[3]);
    return mp->zeta + c->spin_damping * wz / mp->omega + c->drag_damping * rate / (mp->omega * est->params.container.radius);
}

/* Writes an evaluated tick into the mode (cannot fail); wz = |w_z| of the
 * container at this tick's sample. */
static void commit(const slosh_multirate *mr, int n, const slosh_excitation *e, slosh_real wz, const pending *p,
                   slosh_multirate_mode *m)
{
    const int ratio = mr->schedule.ratio[n];
    m->phase = p->phase;
    if (m->phase != 0)
        for (int i = 0; i < 3; ++i) {
            m->sum2.f[i] += (m->sum.f[i] += e->f[i]);
            m->sum2.w[i] += (m->sum.w[i] += e->w[i]);
            m->sum2.dw[i] += (m->sum.dw[i] += e->dw[i]);
        }
    if (m->phase == ratio / 2) m->mid = *e;
    switch (p->action) {
    case SLOSH_MULTIRATE_K3:
        m->k[2] = p->k;
        m->e4 = p->e4;
        m->start = *e;
        m->wz_start = wz;
        for (int i = 0; i < 3; ++i) m->sum.f[i] = m->sum.w[i] = m->sum.dw[i] = SLOSH_R(0);
        m->sum2 = m->sum;
        break;
    case SLOSH_MULTIRATE_K4:
        m->y = p->y;
        m->qdd_prev[0] = m->k[0].s[2];
        m->qdd_prev[1] = m->k[0].s[3];
        m->k[0] = p->k; /* k4: the extrapolation's accelerations until k1 */
        m->zeta = step_zeta(&mr->est, n, &m->y, m->wz_start); /* for the step that starts at y */
        break;
    case SLOSH_MULTIRATE_K1: m->k[0] = p->k; break;
    case SLOSH_MULTIRATE_K2: m->k[1] = p->k; break;
    default: break;
    }
}

static slosh_status advance(const slosh_multirate *mr, int n, const slosh_excitation *e, slosh_real wz,
                            slosh_multirate_mode *m)
{
    pending p;
    const slosh_status st = evaluate(mr, n, e, m, &p);
    if (st == SLOSH_OK) commit(mr, n, e, wz, &p, m);
    return st;
}

/* Every mode at rest since before t = 0 under `initial` (in the liquid's frame),
 * the container spinning at wz: a step ended at the mode's cycle origin (its k3
 * done); its ticks run up to t = 0 on the initial sample. */
static slosh_status start_modes(slosh_multirate *mr, const slosh_excitation *initial, slosh_real wz)
{
    slosh_status st;
    for (int n = 0; n < mr->est.params.n_modes; ++n) {
        slosh_multirate_mode *m = &mr->mode[n];
        for (int i = 0; i < 4; ++i) m->y.s[i] = SLOSH_R(0);
        m->wz_start = wz;
        m->zeta = step_zeta(&mr->est, n, &m->y, wz);
        if ((st = derivative(&mr->est, n, m->zeta, &m->y, initial, &m->k[0])) != SLOSH_OK) return st;
        m->k[1] = m->k[2] = m->k[0];
        m->qdd_prev[0] = m->k[0].s[2];
        m->qdd_prev[1] = m->k[0].s[3];
        m->start = m->mid = m->e4 = *initial;
        for (int i = 0; i < 3; ++i) m->sum.f[i] = m->sum.w[i] = m->sum.dw[i] = SLOSH_R(0);
        m->sum2 = m->sum;
        m->phase = 0;
        for (int k = 0; k < mr->schedule.phase[n]; ++k)
            if ((st = advance(mr, n, initial, wz, m)) != SLOSH_OK) return st;
    }
    return SLOSH_OK;
}

slosh_status slosh_multirate_init(slosh_multirate *mr, const slosh_params *params, const slosh_estimator_config *cfg,
                                  slosh_real dt, const slosh_multirate_schedule *schedule,
                                  const slosh_excitation *initial)
{
    if (mr == NULL || params == NULL || cfg == NULL || schedule == NULL || initial == NULL) return SLOSH_E_NULL;
    mr->ready = 0;
    slosh_status st = slosh_estimator_init(&mr->est, params, cfg, dt, initial);
    if (st != SLOSH_OK) return st;
    if ((st = slosh_multirate_schedule_check(schedule, params->n_modes)) != SLOSH_OK) return st;
    if (schedule->method != SLOSH_MULTIRATE_RK4) return SLOSH_E_UNSUPPORTED;
    mr->schedule = *schedule;
    mr->exponential_step = NULL;
    if ((st = start_modes(mr, initial, slosh_fabs(initial->w[2]))) != SLOSH_OK) return st;
    mr->ready = 1;
    return SLOSH_OK;
}

/* After a setter: the modes restarted at rest under the initial sample in the new liquid frame. */
static slosh_status restart(slosh_multirate *mr)
{
    slosh_excitation e0;
    slosh_liquid_frame(&mr->est.liquid, &mr->est.liquid_state, &mr->est.last, &e0);
    return start_modes(mr, &e0, slosh_fabs(mr->est.last.w[2]));
}

slosh_status slosh_multirate_set_liquid(slosh_multirate *mr, const slosh_liquid_config *cfg)
{
    if (mr == NULL || cfg == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    if (mr->exponential_step != NULL) /* the published model only */
        return cfg->rotation == SLOSH_LIQUID_CONTAINER ? SLOSH_OK : SLOSH_E_UNSUPPORTED;
    const slosh_estimator saved = mr->est;
    slosh_status st = slosh_estimator_set_liquid(&mr->est, cfg);
    if (st == SLOSH_OK && (st = restart(mr)) != SLOSH_OK) mr->est = saved; /* (cannot fail at rest) */
    return st;
}

slosh_status slosh_multirate_set_calibration(slosh_multirate *mr, const slosh_calibration *cal)
{
    if (mr == NULL || cal == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    if (mr->exponential_step != NULL) /* the published model only */
        return slosh_calibration_is_off(cal) ? SLOSH_OK : SLOSH_E_UNSUPPORTED;
    const slosh_estimator saved = mr->est;
    slosh_status st = slosh_estimator_set_calibration(&mr->est, cal);
    if (st == SLOSH_OK && (st = restart(mr)) != SLOSH_OK) mr->est = saved;
    return st;
}

slosh_status slosh_multirate_step(slosh_multirate *mr, const slosh_excitation *next)
{
    if (mr == NULL || next == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    if (!slosh_excitation_is_finite(next)) return SLOSH_E_NONFINITE;
    if (mr->exponential_step != NULL) return mr->exponential_step(mr, next);
    const int nm = mr->est.params.n_modes;
    /* the masses see the sample in the liquid's frame (the sample itself when the
     * liquid turns with the container) */
    const slosh_excitation *e = next;
    slosh_excitation in_liquid;
    slosh_liquid_state l_end;
    if (mr->est.liquid.rotation != SLOSH_LIQUID_CONTAINER) {
        slosh_liquid_advance(&mr->est.liquid, &mr->est.liquid_state, mr->est.last.w[2], next->w[2], 0, &l_end);
        if (!slosh_isfinite(l_end.angle) || !slosh_isfinite(l_end.rate)) return SLOSH_E_NONFINITE;
        slosh_liquid_frame(&mr->est.liquid, &l_end, next, &in_liquid);
        e = &in_liquid;
    }
    pending p[SLOSH_MAX_MODES]; /* every mode evaluated before any is written */
    for (int n = 0; n < nm; ++n) {
        const slosh_status st = evaluate(mr, n, e, &mr->mode[n], &p[n]);
        if (st != SLOSH_OK) return st;
    }
    const slosh_real wz = slosh_fabs(next->w[2]);
    for (int n = 0; n < nm; ++n) commit(mr, n, e, wz, &p[n], &mr->mode[n]);
    if (e != next) mr->est.liquid_state = l_end;
    mr->est.last = *next;
    mr->est.steps++;
    return SLOSH_OK;
}

slosh_status slosh_multirate_height(const slosh_multirate *mr, slosh_real *eta, slosh_real *eta_mode)
{
    if (mr == NULL || eta == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    const slosh_estimator *est = &mr->est;
    const slosh_height_formula f = est->config.formula;
    const int sum = slosh_height_sums_modes(f);
    const int calibrated = est->calibrated;
    slosh_real total = SLOSH_R(0), X = SLOSH_R(0), Y = SLOSH_R(0);
    for (int n = 0; n < est->params.n_modes; ++n) {
        const slosh_multirate_mode *m = &mr->mode[n];
        slosh_real q[2] = {m->y.s[0], m->y.s[1]};
        /* RK4: the state is that of the cycle's start, updated on c = 1: age c, or ratio on c = 0.
         * Exponential: updated on c = 0, age c. */
        const int ratio = mr->schedule.ratio[n], rk4 = mr->schedule.method == SLOSH_MULTIRATE_RK4;
        const slosh_real tau = (slosh_real)(m->phase == 0 && rk4 ? ratio : m->phase) * est->dt;
        const slosh_real j6 =
            (m->phase == 1 && rk4) ? SLOSH_R(0) : SLOSH_R(1) / (SLOSH_R(6) * (slosh_real)ratio * est->dt);
        for (int i = 0; i < 2; ++i)
            q[i] += tau * (m->y.s[2 + i] +
                           tau * (SLOSH_R(0.5) * m->k[0].s[2 + i] + tau * (m->k[0].s[2 + i] - m->qdd_prev[i]) * j6));
        slosh_real e;
        const slosh_status st = slosh_height_mode(&est->params, n, f, q, &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = calibrated ? est->cal.height_gain * e : e;
        if (sum || n == 0) {
            total += e;
            if (calibrated) {
                X += est->height_factor[n] * q[0];
                Y += est->height_factor[n] * q[1];
            }
        }
    }
    if (!calibrated) {
        if (f == SLOSH_HEIGHT_LP) total += slosh_height_vortex(&est->params, est->last.w[2]);
    } else {
        const slosh_real modes = total;
        if (slosh_height_adds_vortex(f, est->liquid.rotation)) total += slosh_height_vortex(&est->params, est->last.w[2]);
        const slosh_status st = slosh_calibration_height(est, modes, total, X, Y, &total);
        if (st != SLOSH_OK) return st;
    }
    if (!slosh_isfinite(total)) return SLOSH_E_SINGULAR;
    *eta = total;
    return SLOSH_OK;
}
