/* slosh_multirate.c - multirate RK4 of the tick's estimators (see header). */
#include "slosh/slosh_multirate.h"

#include <stddef.h>

/* ds = d/dt s for mode n under e. */
static slosh_status derivative(const slosh_estimator *est, int n, const slosh_mode_state *s, const slosh_excitation *e,
                               slosh_mode_state *ds)
{
    slosh_real qdd[2];
    const slosh_status st = slosh_mode_accel(&est->mode[n], &s->s[0], &s->s[2], e, qdd);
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

/* Mode n's work on a tick with sample e, into *m (a copy: committed by the caller). */
static slosh_status advance(const slosh_multirate *mr, int n, const slosh_excitation *e, slosh_multirate_mode *m)
{
    const int ratio = mr->schedule.ratio[n];
    const slosh_real H = (slosh_real)ratio * mr->est.dt;
    m->phase = (m->phase + 1 == ratio) ? 0 : m->phase + 1;
    slosh_mode_state t, k4;
    slosh_status st = SLOSH_OK;
    switch (slosh_multirate_action_at(ratio, m->phase)) {
    case SLOSH_MULTIRATE_END:
        along(&m->y, H, &m->k[2], &t);
        if ((st = derivative(&mr->est, n, &t, e, &k4)) != SLOSH_OK) return st;
        for (int i = 0; i < 4; ++i) {
            t.s[i] = m->y.s[i] + H / SLOSH_R(6) * (m->k[0].s[i] + SLOSH_R(2) * (m->k[1].s[i] + m->k[2].s[i]) + k4.s[i]);
            if (!slosh_isfinite(t.s[i])) return SLOSH_E_NONFINITE;
        }
        m->y = t;
        m->start = *e;
        break;
    case SLOSH_MULTIRATE_START:
        m->qdd_prev[0] = m->k[0].s[2];
        m->qdd_prev[1] = m->k[0].s[3];
        st = derivative(&mr->est, n, &m->y, &m->start, &m->k[0]);
        break;
    case SLOSH_MULTIRATE_MID1:
        m->mid = *e;
        along(&m->y, SLOSH_R(0.5) * H, &m->k[0], &t);
        st = derivative(&mr->est, n, &t, e, &m->k[1]);
        break;
    case SLOSH_MULTIRATE_MID2:
        along(&m->y, SLOSH_R(0.5) * H, &m->k[1], &t);
        st = derivative(&mr->est, n, &t, &m->mid, &m->k[2]);
        break;
    default: break;
    }
    return st;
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
    mr->schedule = *schedule;
    for (int n = 0; n < params->n_modes; ++n) {
        /* At rest since before t = 0 under `initial`: a step ended at the mode's
         * phase origin; run its ticks up to t = 0 on the initial sample. */
        slosh_multirate_mode *m = &mr->mode[n];
        for (int i = 0; i < 4; ++i) m->y.s[i] = SLOSH_R(0);
        if ((st = derivative(&mr->est, n, &m->y, initial, &m->k[0])) != SLOSH_OK) return st;
        m->k[1] = m->k[2] = m->k[0];
        m->qdd_prev[0] = m->k[0].s[2];
        m->qdd_prev[1] = m->k[0].s[3];
        m->start = m->mid = *initial;
        m->phase = 0;
        for (int k = 0; k < schedule->phase[n]; ++k)
            if ((st = advance(mr, n, initial, m)) != SLOSH_OK) return st;
    }
    mr->ready = 1;
    return SLOSH_OK;
}

slosh_status slosh_multirate_step(slosh_multirate *mr, const slosh_excitation *next)
{
    if (mr == NULL || next == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    if (!slosh_excitation_is_finite(next)) return SLOSH_E_NONFINITE;
    const int nm = mr->est.params.n_modes;
    slosh_multirate_mode m[SLOSH_MAX_MODES];
    for (int n = 0; n < nm; ++n) {
        m[n] = mr->mode[n];
        const slosh_status st = advance(mr, n, next, &m[n]);
        if (st != SLOSH_OK) return st;
    }
    for (int n = 0; n < nm; ++n) mr->mode[n] = m[n];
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
    slosh_real total = SLOSH_R(0);
    for (int n = 0; n < est->params.n_modes; ++n) {
        const slosh_multirate_mode *m = &mr->mode[n];
        slosh_real q[2] = {m->y.s[0], m->y.s[1]};
        if (m->phase > 0) { /* the first stage of this step is known from the tick after its start */
            const slosh_real tau = (slosh_real)m->phase * est->dt;
            const slosh_real H = (slosh_real)mr->schedule.ratio[n] * est->dt;
            for (int i = 0; i < 2; ++i)
                q[i] += tau * (m->y.s[2 + i] +
                               tau * (SLOSH_R(0.5) * m->k[0].s[2 + i] +
                                      tau * (m->k[0].s[2 + i] - m->qdd_prev[i]) / (SLOSH_R(6) * H)));
        }
        slosh_real e;
        const slosh_status st = slosh_height_mode(&est->params, n, f, q, &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = e;
        if (sum || n == 0) total += e;
    }
    if (f == SLOSH_HEIGHT_LP) total += slosh_height_vortex(&est->params, est->last.w[2]);
    if (!slosh_isfinite(total)) return SLOSH_E_SINGULAR;
    *eta = total;
    return SLOSH_OK;
}
