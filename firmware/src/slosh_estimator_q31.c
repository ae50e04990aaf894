/* slosh_estimator_q31.c - fixed-point RK4 of all modes and heights (see header). */
#include "slosh/slosh_estimator_q31.h"

#include <stddef.h>

#define ONE_SIXTH_Q31 357913941 /* round(2^31 / 6) */

static int within_range(int32_t v) { return v <= SLOSH_Q31_RANGE_LIMIT && v >= -SLOSH_Q31_RANGE_LIMIT; }

static int excitation_in_range(const slosh_excitation_q31 *e)
{
    for (int i = 0; i < 3; ++i)
        if (!within_range(e->f[i]) || !within_range(e->w[i]) || !within_range(e->dw[i])) return 0;
    return 1;
}

static slosh_status check_config(const slosh_estimator_q31_config *c)
{
    if (c->model != SLOSH_MODEL_PMD && c->model != SLOSH_MODEL_PEN) return SLOSH_E_UNSUPPORTED;
    const slosh_status st = slosh_height_check(c->model, c->formula);
    if (st != SLOSH_OK) return st;
    if (c->fmt.frac_bits != SLOSH_Q31_FRAC) return SLOSH_E_RANGE;
    if (c->fmt.rad_to_angle <= 0 || c->fmt.rad_to_angle_shift < 0 || c->fmt.rad_to_angle_shift > 62)
        return SLOSH_E_RANGE;
    if (c->step_shift < 0 || c->step_shift > 24) return SLOSH_E_RANGE;
    if (c->n_modes < 1 || c->n_modes > SLOSH_MAX_MODES) return SLOSH_E_RANGE;
    for (int n = 0; n < c->n_modes; ++n) {
        const slosh_mode_q31 *m = &c->mode[n];
        if (m->length <= 0 || m->inv_length <= 0 || m->damping < 0 || m->height_gain < 0) return SLOSH_E_RANGE;
    }
    if (c->vortex_gain < 0) return SLOSH_E_RANGE;
    return SLOSH_OK;
}

slosh_status slosh_estimator_q31_init(slosh_estimator_q31 *est, const slosh_estimator_q31_config *cfg,
                                      const slosh_excitation_q31 *initial)
{
    if (est == NULL || cfg == NULL || initial == NULL) return SLOSH_E_NULL;
    const slosh_status st = check_config(cfg);
    if (st != SLOSH_OK) return st;
    if (!excitation_in_range(initial)) return SLOSH_E_RANGE;
    est->cfg = *cfg;
    for (int n = 0; n < SLOSH_MAX_MODES; ++n)
        for (int i = 0; i < 4; ++i) est->state[n].s[i] = 0;
    est->last = *initial;
    est->steps = 0;
    const slosh_liquid_q31 with_container = {SLOSH_LIQUID_CONTAINER, 0, {0, 0}, {0, 0}, {0, 0}, 0};
    est->liquid = with_container;
    slosh_liquid_q31_start(&est->liquid, initial, &est->liquid_state);
    est->ready = 1;
    return SLOSH_OK;
}

slosh_status slosh_estimator_q31_set_liquid(slosh_estimator_q31 *est, const slosh_liquid_q31 *liquid)
{
    if (est == NULL || liquid == NULL) return SLOSH_E_NULL;
    if (!est->ready || est->steps != 0) return SLOSH_E_STATE;
    const slosh_status st = slosh_liquid_q31_check(liquid);
    if (st != SLOSH_OK) return st;
    est->liquid = *liquid;
    slosh_liquid_q31_start(&est->liquid, &est->last, &est->liquid_state);
    return SLOSH_OK;
}

static void excitation_midpoint(const slosh_excitation_q31 *a, const slosh_excitation_q31 *b,
                                slosh_excitation_q31 *mid)
{
    for (int i = 0; i < 3; ++i) {
        mid->f[i] = (int32_t)slosh_fx_asr64((int64_t)a->f[i] + b->f[i], 1);
        mid->w[i] = (int32_t)slosh_fx_asr64((int64_t)a->w[i] + b->w[i], 1);
        mid->dw[i] = (int32_t)slosh_fx_asr64((int64_t)a->dw[i] + b->dw[i], 1);
    }
}

static slosh_status derivative(const slosh_estimator_q31 *est, const slosh_mode_q31_state *state,
                               const slosh_excitation_q31 *e, slosh_mode_q31_state *ds)
{
    const slosh_estimator_q31_config *c = &est->cfg;
    for (int n = 0; n < c->n_modes; ++n) {
        int32_t qdd[2];
        const slosh_status st =
            slosh_mode_q31_accel(&c->mode[n], c->model, &c->fmt, &state[n].s[0], &state[n].s[2], e, qdd);
        if (st != SLOSH_OK) return st;
        ds[n].s[0] = state[n].s[2];
        ds[n].s[1] = state[n].s[3];
        ds[n].s[2] = qdd[0];
        ds[n].s[3] = qdd[1];
    }
    return SLOSH_OK;
}

slosh_status slosh_estimator_q31_step(slosh_estimator_q31 *est, const slosh_excitation_q31 *next)
{
    if (est == NULL || next == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    if (!excitation_in_range(next)) return SLOSH_E_RANGE;
    const int nm = est->cfg.n_modes, m = est->cfg.step_shift;
    slosh_excitation_q31 mid;
    excitation_midpoint(&est->last, next, &mid);
    /* The masses see the excitation in the liquid's frame (a copy when the
     * liquid turns with the container). */
    slosh_liquid_q31_state l_mid, l_end;
    const slosh_liquid_q31 *lq = &est->liquid;
    slosh_liquid_q31_advance(lq, &est->cfg.fmt, m, &est->liquid_state, est->last.w[2], next->w[2], 1, &l_mid);
    slosh_liquid_q31_advance(lq, &est->cfg.fmt, m, &est->liquid_state, est->last.w[2], next->w[2], 0, &l_end);
    slosh_excitation_q31 stage_e[3];
    slosh_liquid_q31_frame(lq, &est->liquid_state, &est->last, &stage_e[0]);
    slosh_liquid_q31_frame(lq, &l_mid, &mid, &stage_e[1]);
    slosh_liquid_q31_frame(lq, &l_end, next, &stage_e[2]);
    slosh_mode_q31_state k[4][SLOSH_MAX_MODES], tmp[SLOSH_MAX_MODES];
    /* Stage j evaluates at state + c_j h k[j-1]: c_j h = 2^-(m+1), 2^-(m+1), 2^-m. */
    static const int half_step[4] = {0, 1, 1, 0};
    for (int j = 0; j < 4; ++j) {
        const slosh_excitation_q31 *ej = (j == 0) ? &stage_e[0] : (j == 3) ? &stage_e[2] : &stage_e[1];
        const slosh_mode_q31_state *at = est->state;
        if (j > 0) {
            for (int n = 0; n < nm; ++n)
                for (int i = 0; i < 4; ++i)
                    tmp[n].s[i] = slosh_fx_sat32((int64_t)est->state[n].s[i] +
                                              slosh_fx_round_shift(k[j - 1][n].s[i], m + half_step[j]));
            at = tmp;
        }
        const slosh_status st = derivative(est, at, ej, k[j]);
        if (st != SLOSH_OK) return st;
    }
    for (int n = 0; n < nm; ++n)
        for (int i = 0; i < 4; ++i) {
            const int64_t sum = (int64_t)k[0][n].s[i] + 2 * ((int64_t)k[1][n].s[i] + k[2][n].s[i]) + k[3][n].s[i];
            /* |sum| <= 6 2^31, times 2^28.4: < 2^63 */
            const int64_t v = (int64_t)est->state[n].s[i] + slosh_fx_round_shift(sum * ONE_SIXTH_Q31, 31 + m);
            if (v > SLOSH_Q31_RANGE_LIMIT || v < -SLOSH_Q31_RANGE_LIMIT) return SLOSH_E_RANGE;
            tmp[n].s[i] = (int32_t)v;
        }
    for (int n = 0; n < nm; ++n) est->state[n] = tmp[n];
    est->liquid_state = l_end;
    est->last = *next;
    est->steps++;
    return SLOSH_OK;
}

slosh_status slosh_estimator_q31_height(const slosh_estimator_q31 *est, int32_t *eta, int32_t *eta_mode)
{
    if (est == NULL || eta == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    const slosh_estimator_q31_config *c = &est->cfg;
    const int sum = slosh_height_sums_modes(c->formula);
    int64_t total = 0;
    for (int n = 0; n < c->n_modes; ++n) {
        int32_t e;
        const slosh_status st = slosh_height_q31_mode(&c->mode[n], c->model, c->formula, &c->fmt,
                                                      &est->state[n].s[0], &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = e;
        if (sum || n == 0) total += e;
    }
    if (slosh_height_adds_vortex(c->formula, est->liquid.rotation)) {
        const int32_t gain = c->formula == SLOSH_HEIGHT_LP ? c->vortex_gain : est->liquid.vortex_gain;
        total += slosh_height_q31_vortex(gain, est->last.w[2]);
    }
    *eta = slosh_fx_sat32(total);
    return SLOSH_OK;
}
