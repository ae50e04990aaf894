/* slosh_multirate_q31.c - multirate RK4 of the tick's estimators in fixed point (see header). */
#include "slosh/slosh_multirate_q31.h"

#include <stddef.h>

static int within_range(int64_t v) { return v <= SLOSH_Q31_RANGE_LIMIT && v >= -SLOSH_Q31_RANGE_LIMIT; }

static int excitation_in_range(const slosh_excitation_q31 *e)
{
    for (int i = 0; i < 3; ++i)
        if (!within_range(e->f[i]) || !within_range(e->w[i]) || !within_range(e->dw[i])) return 0;
    return 1;
}

/* ds = d/dt s for mode n under e, with the damping of the step in progress. */
static slosh_status derivative(const slosh_estimator_q31_config *c, int n, int32_t damping,
                               const slosh_mode_q31_state *s, const slosh_excitation_q31 *e, slosh_mode_q31_state *ds)
{
    int32_t qdd[2];
    slosh_mode_q31 calibrated;
    const slosh_mode_q31 *mm = &c->mode[n];
    if (damping != mm->damping) { /* the calibrated damping (slosh_calibration_q31) */
        calibrated = *mm;
        calibrated.damping = damping;
        mm = &calibrated;
    }
    const slosh_status st = slosh_mode_q31_accel(mm, c->model, &c->fmt, &s->s[0], &s->s[2], e, qdd);
    if (st != SLOSH_OK) return st;
    ds->s[0] = s->s[2];
    ds->s[1] = s->s[3];
    ds->s[2] = qdd[0];
    ds->s[3] = qdd[1];
    return SLOSH_OK;
}

/* y + k ratio 2^-shift, rounded, saturated (0 <= shift <= 22). The product is
 * formed as k (ratio 2^(22 - shift)) / 2^22, the same rational number, so the
 * rounding is the same; the constant shift costs a few instructions where a
 * shift known only at run time costs some twenty on a Cortex-M. */
static void along(const slosh_mode_q31_state *y, int ratio, int shift, const slosh_mode_q31_state *k,
                  slosh_mode_q31_state *o)
{
    const int32_t mul = (int32_t)((uint32_t)ratio << (22 - shift)); /* <= 16 2^22 */
    for (int i = 0; i < 4; ++i)
        o->s[i] = slosh_fx_sat32((int64_t)y->s[i] + slosh_fx_round_shift((int64_t)k->s[i] * mul, 22));
}

/* round(v / 2^s) for |v| < 2^62 and 1 <= s <= 62, not saturated (once per step). */
static int64_t round_shift64(int64_t v, int s) { return slosh_fx_asr64(v + ((int64_t)1 << (s - 1)), s); }

/* The coefficients of mode m's extrapolation in units of 2^-EXT_SHIFT raw per
 * tick^k (see the header), from its state: C1 = qd 2^(22 - m) exactly,
 * C2 = qdd 2^(21 - 2m) and C3 = (qdd - qdd_prev) / (6 ratio) 2^(22 - 2m) rounded
 * (the last as a product with round(2^26 / (6 ratio))); C3 = 0 when `cubic` is 0
 * (the update's tick, where qdd is k4's). */
#define EXT_SHIFT 22
static void set_extrapolation(slosh_multirate_q31_mode *m, int ratio, int sh, int cubic)
{
    const int32_t inv6r = (int32_t)((((uint32_t)1 << 26) + 3u * (uint32_t)ratio) / (6u * (uint32_t)ratio));
    for (int i = 0; i < 2; ++i) {
        const int64_t qdd = m->k[0].s[2 + i];
        m->ext[i][0] = (int64_t)m->y.s[2 + i] * ((int64_t)1 << (EXT_SHIFT - sh));
        m->ext[i][1] = 2 * sh <= EXT_SHIFT - 1 ? qdd * ((int64_t)1 << (EXT_SHIFT - 1 - 2 * sh))
                                               : round_shift64(qdd, 2 * sh + 1 - EXT_SHIFT);
        /* |jerk| < 2^32, times inv6r < 2^22: < 2^54; shifted by 2m + 4 >= 4 */
        m->ext[i][2] = cubic ? round_shift64((qdd - m->qdd_prev[i]) * inv6r, 2 * sh + 4) : 0;
    }
}

/* floor(x / (d 2^s)) for x >= 0, d >= 1: floor(floor(x / 2^s) / d), in 32 bits when it fits. */
static int64_t floor_div_scaled(int64_t x, uint32_t d, int s)
{
    const uint64_t q = (uint64_t)x >> s;
    return (q >> 32) == 0 ? (int64_t)((uint32_t)q / d) : (int64_t)(q / d);
}

/* round(num / (d 2^s)) half up, without a 64-bit division where the quotient fits 32 bits. */
static int64_t div_round_scaled(int64_t num, uint32_t d, int s)
{
    const int64_t den = (int64_t)d << s;
    return num >= 0 ? floor_div_scaled(num + den / 2, d, s) : -floor_div_scaled(-num + den / 2 - 1, d, s);
}

static int32_t clamp_range(int64_t v)
{
    return (int32_t)(v > SLOSH_Q31_RANGE_LIMIT ? SLOSH_Q31_RANGE_LIMIT : v < -SLOSH_Q31_RANGE_LIMIT ? -SLOSH_Q31_RANGE_LIMIT : v);
}

/* k3's and k4's matched samples (slosh_multirate.h) as weighted sums of the
 * step's samples e_0..e_R (R = ratio), the formulas expanded:
 *   R^2 e3 = sum_j A_j e_j,   R^2 e4 = sum_j B_j e_j,
 *   A_0 = 3R - 1 - R^2,  A_j = 6 (R - j) for 0 < j < R,  A_R = 1,  and -R^2 more at j = R/2;
 *   B_j = R^2 [j = R] + R (3 - R) [j = 0 or R] + 6R [0 < j < R] - 2 R^2 [j = R/2] - 2 A_j
 * (sum_j A_j = sum_j B_j = R^2). Each weight is kept as round(2^26 W_j / R^2),
 * the rounding residue added to j = 0 so that the weights sum to 2^26 exactly
 * (a constant excitation is matched exactly); |weights| sum to less than 5 2^26
 * for R <= 16, so an accumulator of samples within +-2^30 stays below 2^59. */
#define MATCH_SHIFT 26
static void matched_weights(int ratio, int32_t w3[], int32_t w4[])
{
    const int32_t R = ratio, R2 = R * R, mid = R / 2;
    int32_t s3 = 0, s4 = 0;
    for (int32_t j = 0; j <= R; ++j) {
        int32_t a = j == 0 ? 3 * R - 1 - R2 : j == R ? 1 : 6 * (R - j);
        if (j == mid) a -= R2;
        const int32_t b = (j == R ? R2 : 0) + (j == 0 || j == R ? R * (3 - R) : 6 * R) - (j == mid ? 2 * R2 : 0) - 2 * a;
        w3[j] = (int32_t)div_round_scaled((int64_t)a * ((int64_t)1 << MATCH_SHIFT), (uint32_t)R2, 0); /* |.| < 2^30 */
        w4[j] = (int32_t)div_round_scaled((int64_t)b * ((int64_t)1 << MATCH_SHIFT), (uint32_t)R2, 0);
        s3 += w3[j];
        s4 += w4[j];
    }
    w3[0] += ((int32_t)1 << MATCH_SHIFT) - s3;
    w4[0] += ((int32_t)1 << MATCH_SHIFT) - s4;
}

/* a3 = a3 + a x, a4 = a4 + b x over three components (restarted when `restart`). */
static inline __attribute__((always_inline)) void accumulate3(int restart, int32_t a, int32_t b, const int32_t x[3],
                                                              int64_t a3[3], int64_t a4[3])
{
    for (int i = 0; i < 3; ++i) {
        a3[i] = (restart ? 0 : a3[i]) + (int64_t)a * x[i];
        a4[i] = (restart ? 0 : a4[i]) + (int64_t)b * x[i];
    }
}

/* The running sums of mode m with the sample e at weight index j: restarted (j = 0) or added to. */
static void accumulate(const int32_t *w3, const int32_t *w4, int j, const slosh_excitation_q31 *e,
                       slosh_multirate_q31_mode *m)
{
    const int32_t a = w3[j], b = w4[j];
    if (j == 0) {
        accumulate3(1, a, b, e->f, m->acc3[0], m->acc4[0]);
        accumulate3(1, a, b, e->w, m->acc3[1], m->acc4[1]);
        accumulate3(1, a, b, e->dw, m->acc3[2], m->acc4[2]);
    } else {
        accumulate3(0, a, b, e->f, m->acc3[0], m->acc4[0]);
        accumulate3(0, a, b, e->w, m->acc3[1], m->acc4[1]);
        accumulate3(0, a, b, e->dw, m->acc3[2], m->acc4[2]);
    }
}

/* k3's and k4's matched samples at the step's end sample e, clamped to the excitation range. */
static void matched_samples(const int32_t *w3, const int32_t *w4, int ratio, const slosh_multirate_q31_mode *m,
                            const slosh_excitation_q31 *e, slosh_excitation_q31 *e3, slosh_excitation_q31 *e4)
{
    const int32_t a = w3[ratio], b = w4[ratio];
    const int32_t *x[3] = {e->f, e->w, e->dw};
    int32_t *o3[3] = {e3->f, e3->w, e3->dw}, *o4[3] = {e4->f, e4->w, e4->dw};
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            o3[k][i] = clamp_range(round_shift64(m->acc3[k][i] + (int64_t)a * x[k][i], MATCH_SHIFT));
            o4[k][i] = clamp_range(round_shift64(m->acc4[k][i] + (int64_t)b * x[k][i], MATCH_SHIFT));
        }
}

/* What mode n's tick computes before anything is written: the action, the new
 * stage (k) or the update (y, with k4 in k), and k4's matched sample (K3). */
typedef struct {
    slosh_multirate_action action;
    int phase;
    slosh_mode_q31_state k, y;
    slosh_excitation_q31 e4;
} pending;

/* Mode n's work on a tick with sample e, reading *m only (errors change nothing). */
static slosh_status evaluate(const slosh_multirate_q31 *mr, int n, const slosh_excitation_q31 *e,
                             const slosh_multirate_q31_mode *m, pending *p)
{
    const slosh_estimator_q31_config *c = &mr->est.cfg;
    const int ratio = mr->schedule.ratio[n], sh = c->step_shift;
    p->phase = (m->phase + 1 == ratio) ? 0 : m->phase + 1;
    p->action = slosh_multirate_action_at(ratio, p->phase);
    slosh_mode_q31_state t;
    switch (p->action) {
    case SLOSH_MULTIRATE_K3: { /* phase 0: the sums hold the step's interior samples */
        slosh_excitation_q31 e3;
        matched_samples(mr->match3[n], mr->match4[n], ratio, m, e, &e3, &p->e4);
        along(&m->y, ratio, sh + 1, &m->k[1], &t);
        return derivative(c, n, m->damping, &t, &e3, &p->k);
    }
    case SLOSH_MULTIRATE_K4: {
        slosh_status st;
        along(&m->y, ratio, sh, &m->k[2], &t);
        if ((st = derivative(c, n, m->damping, &t, &m->e4, &p->k)) != SLOSH_OK) return st;
        for (int i = 0; i < 4; ++i) {
            const int64_t sum = (int64_t)m->k[0].s[i] + 2 * ((int64_t)m->k[1].s[i] + m->k[2].s[i]) + p->k.s[i];
            /* |sum| <= 6 2^31, times ratio <= 16: < 2^38 */
            const int64_t v = (int64_t)m->y.s[i] + div_round_scaled(sum * ratio, 6u, sh);
            if (!within_range(v)) return SLOSH_E_RANGE;
            p->y.s[i] = (int32_t)v;
        }
        return SLOSH_OK;
    }
    case SLOSH_MULTIRATE_K1: return derivative(c, n, m->damping, &m->y, &m->start, &p->k);
    case SLOSH_MULTIRATE_K2: /* with the middle sample, this tick's when it is the middle */
        along(&m->y, ratio, sh + 1, &m->k[0], &t);
        return derivative(c, n, m->damping, &t, p->phase == ratio / 2 ? e : &m->mid, &p->k);
    default: return SLOSH_OK;
    }
}

/* The damping of mode n over a step from state y with the container's spin |w_z| wz at its start. */
static int32_t step_damping(const slosh_estimator_q31 *est, int n, const slosh_mode_q31_state *y, int32_t wz)
{
    return est->calibrated ? slosh_calibration_q31_damping(est, n, wz, &y->s[2]) : est->cfg.mode[n].damping;
}

/* Writes an evaluated tick into the mode (cannot fail); wz = |w_z| of the
 * container at this tick's sample. */
static void commit(const slosh_multirate_q31 *mr, int n, const slosh_excitation_q31 *e, int32_t wz, const pending *p,
                   slosh_multirate_q31_mode *m)
{
    const int ratio = mr->schedule.ratio[n];
    m->phase = p->phase;
    accumulate(mr->match3[n], mr->match4[n], m->phase, e, m); /* the end sample (phase 0) starts the next step */
    if (m->phase == ratio / 2) m->mid = *e;
    switch (p->action) {
    case SLOSH_MULTIRATE_K3:
        m->k[2] = p->k;
        m->e4 = p->e4;
        m->start = *e;
        m->wz_start = wz;
        break;
    case SLOSH_MULTIRATE_K4:
        m->y = p->y;
        m->qdd_prev[0] = m->k[0].s[2];
        m->qdd_prev[1] = m->k[0].s[3];
        m->k[0] = p->k; /* k4: the extrapolation's accelerations until k1 */
        m->damping = step_damping(&mr->est, n, &m->y, m->wz_start); /* for the step that starts at y */
        set_extrapolation(m, ratio, mr->est.cfg.step_shift, 0);
        break;
    case SLOSH_MULTIRATE_K1:
        m->k[0] = p->k;
        set_extrapolation(m, ratio, mr->est.cfg.step_shift, 1);
        break;
    case SLOSH_MULTIRATE_K2: m->k[1] = p->k; break;
    default: break;
    }
}

static slosh_status advance(const slosh_multirate_q31 *mr, int n, const slosh_excitation_q31 *e, int32_t wz,
                            slosh_multirate_q31_mode *m)
{
    pending p;
    const slosh_status st = evaluate(mr, n, e, m, &p);
    if (st == SLOSH_OK) commit(mr, n, e, wz, &p, m);
    return st;
}

static int32_t abs32(int32_t v) { return v < 0 ? slosh_fx_neg(v) : v; }

/* Every mode at rest since before t = 0 under `initial` (liquid frame), the
 * container spinning at |w_z| wz; its ticks run up to t = 0 on that sample. */
static slosh_status start_modes(slosh_multirate_q31 *mr, const slosh_excitation_q31 *initial, int32_t wz)
{
    const slosh_estimator_q31_config *cfg = &mr->est.cfg;
    slosh_status st;
    for (int n = 0; n < cfg->n_modes; ++n) {
        slosh_multirate_q31_mode *m = &mr->mode[n];
        for (int i = 0; i < 4; ++i) m->y.s[i] = 0;
        m->wz_start = wz;
        m->damping = step_damping(&mr->est, n, &m->y, wz);
        if ((st = derivative(cfg, n, m->damping, &m->y, initial, &m->k[0])) != SLOSH_OK) return st;
        m->k[1] = m->k[2] = m->k[0];
        m->qdd_prev[0] = m->k[0].s[2];
        m->qdd_prev[1] = m->k[0].s[3];
        m->start = m->mid = m->e4 = *initial;
        m->phase = 0;
        accumulate(mr->match3[n], mr->match4[n], 0, initial, m);
        set_extrapolation(m, mr->schedule.ratio[n], cfg->step_shift, 1);
        for (int k = 0; k < mr->schedule.phase[n]; ++k)
            if ((st = advance(mr, n, initial, wz, m)) != SLOSH_OK) return st;
    }
    return SLOSH_OK;
}

slosh_status slosh_multirate_q31_init(slosh_multirate_q31 *mr, const slosh_estimator_q31_config *cfg,
                                      const slosh_multirate_schedule *schedule, const slosh_excitation_q31 *initial)
{
    if (mr == NULL || cfg == NULL || schedule == NULL || initial == NULL) return SLOSH_E_NULL;
    mr->ready = 0;
    slosh_status st = slosh_estimator_q31_init(&mr->est, cfg, initial);
    if (st != SLOSH_OK) return st;
    if ((st = slosh_multirate_schedule_check(schedule, cfg->n_modes)) != SLOSH_OK) return st;
    if (schedule->method != SLOSH_MULTIRATE_RK4) return SLOSH_E_UNSUPPORTED;
    if (cfg->step_shift > 21) return SLOSH_E_RANGE;
    mr->schedule = *schedule;
    for (int n = 0; n < cfg->n_modes; ++n) matched_weights(schedule->ratio[n], mr->match3[n], mr->match4[n]);
    if ((st = start_modes(mr, initial, abs32(initial->w[2]))) != SLOSH_OK) return st;
    mr->ready = 1;
    return SLOSH_OK;
}

/* After a setter: the modes restarted at rest under the initial sample in the new liquid frame. */
static slosh_status restart(slosh_multirate_q31 *mr)
{
    slosh_excitation_q31 e0;
    slosh_liquid_q31_frame(&mr->est.liquid, &mr->est.liquid_state, &mr->est.last, &e0);
    return start_modes(mr, &e0, abs32(mr->est.last.w[2]));
}

slosh_status slosh_multirate_q31_set_liquid(slosh_multirate_q31 *mr, const slosh_liquid_q31 *liquid)
{
    if (mr == NULL || liquid == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    const slosh_estimator_q31 saved = mr->est;
    slosh_status st = slosh_estimator_q31_set_liquid(&mr->est, liquid);
    if (st == SLOSH_OK && (st = restart(mr)) != SLOSH_OK) mr->est = saved;
    return st;
}

slosh_status slosh_multirate_q31_set_calibration(slosh_multirate_q31 *mr, const slosh_calibration_q31 *cal)
{
    if (mr == NULL || cal == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    const slosh_estimator_q31 saved = mr->est;
    slosh_status st = slosh_estimator_q31_set_calibration(&mr->est, cal);
    if (st == SLOSH_OK && (st = restart(mr)) != SLOSH_OK) mr->est = saved;
    return st;
}

slosh_status slosh_multirate_q31_step(slosh_multirate_q31 *mr, const slosh_excitation_q31 *next)
{
    if (mr == NULL || next == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    if (!excitation_in_range(next)) return SLOSH_E_RANGE;
    const int nm = mr->est.cfg.n_modes;
    /* the masses see the sample in the liquid's frame (the sample itself when the
     * liquid turns with the container) */
    const slosh_excitation_q31 *e = next;
    slosh_excitation_q31 in_liquid;
    slosh_liquid_q31_state l_end;
    if (mr->est.liquid.rotation != SLOSH_LIQUID_CONTAINER) {
        slosh_liquid_q31_advance(&mr->est.liquid, &mr->est.cfg.fmt, mr->est.cfg.step_shift, &mr->est.liquid_state,
                                 mr->est.last.w[2], next->w[2], 0, &l_end);
        slosh_liquid_q31_frame(&mr->est.liquid, &l_end, next, &in_liquid);
        e = &in_liquid;
    }
    pending p[SLOSH_MAX_MODES]; /* every mode evaluated before any is written */
    for (int n = 0; n < nm; ++n) {
        const slosh_status st = evaluate(mr, n, e, &mr->mode[n], &p[n]);
        if (st != SLOSH_OK) return st;
    }
    const int32_t wz = abs32(next->w[2]);
    for (int n = 0; n < nm; ++n) commit(mr, n, e, wz, &p[n], &mr->mode[n]);
    if (e != next) mr->est.liquid_state = l_end;
    mr->est.last = *next;
    mr->est.steps++;
    return SLOSH_OK;
}

slosh_status slosh_multirate_q31_height(const slosh_multirate_q31 *mr, int32_t *eta, int32_t *eta_mode)
{
    if (mr == NULL || eta == NULL) return SLOSH_E_NULL;
    if (!mr->ready) return SLOSH_E_STATE;
    const slosh_estimator_q31_config *c = &mr->est.cfg;
    const int sum = slosh_height_sums_modes(c->formula);
    const int calibrated = mr->est.calibrated, F = SLOSH_Q31_FRAC;
    int64_t total = 0, X = 0, Y = 0;
    for (int n = 0; n < c->n_modes; ++n) {
        const slosh_multirate_q31_mode *m = &mr->mode[n];
        /* The state is that of the cycle's start, updated on c = 1: age c, or ratio on c = 0. */
        const int32_t p = m->phase == 0 ? mr->schedule.ratio[n] : m->phase;
        int32_t q[2];
        for (int i = 0; i < 2; ++i) { /* ((C3 p + C2) p + C1) p: |.| < 2^62 (header) */
            const int64_t v = ((m->ext[i][2] * p + m->ext[i][1]) * p + m->ext[i][0]) * p;
            q[i] = slosh_fx_sat32((int64_t)m->y.s[i] + slosh_fx_round_shift(v, EXT_SHIFT));
        }
        int32_t e;
        const slosh_status st = slosh_height_q31_mode(&c->mode[n], c->model, c->formula, &c->fmt, q, &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = calibrated ? slosh_fx_mul(mr->est.cal.height_gain, e, F) : e;
        if (sum || n == 0) {
            total += e;
            if (calibrated && mr->est.cal.axis_heights) {
                X += slosh_fx_mul(c->mode[n].height_gain, q[0], F);
                Y += slosh_fx_mul(c->mode[n].height_gain, q[1], F);
            }
        }
    }
    if (!calibrated) {
        if (c->formula == SLOSH_HEIGHT_LP) total += slosh_height_q31_vortex(c->vortex_gain, mr->est.last.w[2]);
        *eta = slosh_fx_sat32(total);
        return SLOSH_OK;
    }
    const int64_t modes = total;
    if (slosh_height_adds_vortex(c->formula, mr->est.liquid.rotation)) {
        const int32_t gain = c->formula == SLOSH_HEIGHT_LP ? c->vortex_gain : mr->est.liquid.vortex_gain;
        total += slosh_height_q31_vortex(gain, mr->est.last.w[2]);
    }
    return slosh_calibration_q31_height(&mr->est, modes, total, X, Y, eta);
}
