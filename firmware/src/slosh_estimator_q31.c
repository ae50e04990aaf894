/* slosh_estimator_q31.c - fixed-point RK4 of all modes and heights (see header). */
#include "slosh/slosh_estimator_q31.h"

#include <stddef.h>

#define ONE_SIXTH_Q31 357913941 /* round(2^31 / 6) */

static int64_t abs64(int32_t v) { return v < 0 ? -(int64_t)v : (int64_t)v; }

/* floor(sqrt(a^2 + b^2)) for QF a, b: QF (exact integer root of the 64-bit sum). */
static int32_t hypot_fx(int32_t a, int32_t b)
{
    const uint64_t s = (uint64_t)((int64_t)a * a) + (uint64_t)((int64_t)b * b); /* < 2^63 */
    const uint32_t r = slosh_fx_isqrt64(s);
    return r > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)r;
}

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
    slosh_calibration_q31_off(&est->cal);
    est->calibrated = 0;
    est->ready = 1;
    return SLOSH_OK;
}

void slosh_calibration_q31_off(slosh_calibration_q31 *cal)
{
    cal->spin_gain = 0;
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) cal->drag_gain[n] = 0;
    cal->static_correction = cal->axis_heights = 0;
    cal->static_share = cal->fz_min = 0;
    cal->height_gain = (int32_t)1 << SLOSH_Q31_FRAC;
    cal->residual = 0;
}

static int calibration_is_off(const slosh_calibration_q31 *c, int n_modes)
{
    for (int n = 0; n < n_modes; ++n)
        if (c->drag_gain[n] != 0) return 0;
    return c->spin_gain == 0 && !c->static_correction && !c->axis_heights &&
           c->height_gain == ((int32_t)1 << SLOSH_Q31_FRAC) && c->residual == 0;
}

slosh_status slosh_estimator_q31_set_calibration(slosh_estimator_q31 *est, const slosh_calibration_q31 *cal)
{
    if (est == NULL || cal == NULL) return SLOSH_E_NULL;
    if (!est->ready || est->steps != 0) return SLOSH_E_STATE;
    const slosh_estimator_q31_config *c = &est->cfg;
    int drag = 0;
    for (int n = 0; n < c->n_modes; ++n) {
        if (cal->drag_gain[n] < 0) return SLOSH_E_RANGE;
        drag |= cal->drag_gain[n] != 0;
    }
    if (cal->spin_gain < 0 || cal->height_gain <= 0 || cal->residual < 0 || cal->static_share < 0) return SLOSH_E_RANGE;
    if ((cal->static_correction != 0 && cal->static_correction != 1) ||
        (cal->axis_heights != 0 && cal->axis_heights != 1))
        return SLOSH_E_RANGE;
    if (cal->static_correction && cal->fz_min <= 0) return SLOSH_E_RANGE;
    if ((drag || cal->static_correction) && !(c->model == SLOSH_MODEL_PMD && c->formula == SLOSH_HEIGHT_PMSD))
        return SLOSH_E_UNSUPPORTED;
    if (cal->axis_heights && c->model == SLOSH_MODEL_PEN) return SLOSH_E_UNSUPPORTED;
    est->cal = *cal;
    est->calibrated = !calibration_is_off(cal, c->n_modes);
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

int32_t slosh_calibration_q31_damping(const slosh_estimator_q31 *est, int n, int32_t wz, const int32_t qd[2])
{
    const slosh_calibration_q31 *cal = &est->cal;
    int64_t d = (int64_t)est->cfg.mode[n].damping + slosh_fx_mul(cal->spin_gain, wz, SLOSH_Q31_FRAC);
    if (cal->drag_gain[n] != 0) d += slosh_fx_mul(cal->drag_gain[n], hypot_fx(qd[0], qd[1]), SLOSH_Q31_FRAC);
    return slosh_fx_sat32(d);
}

static slosh_status derivative(const slosh_estimator_q31 *est, const slosh_mode_q31 *modes,
                               const slosh_mode_q31_state *state, const slosh_excitation_q31 *e,
                               slosh_mode_q31_state *ds)
{
    const slosh_estimator_q31_config *c = &est->cfg;
    for (int n = 0; n < c->n_modes; ++n) {
        int32_t qdd[2];
        const slosh_status st =
            slosh_mode_q31_accel(&modes[n], c->model, &c->fmt, &state[n].s[0], &state[n].s[2], e, qdd);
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
    /* the calibrated damping over this step (the published modes otherwise) */
    slosh_mode_q31 cal_modes[SLOSH_MAX_MODES];
    const slosh_mode_q31 *modes = est->cfg.mode;
    if (est->calibrated) {
        const int32_t wz = (int32_t)slosh_fx_asr64(abs64(est->last.w[2]) + abs64(next->w[2]), 1);
        for (int n = 0; n < nm; ++n) {
            cal_modes[n] = est->cfg.mode[n];
            cal_modes[n].damping = slosh_calibration_q31_damping(est, n, wz, &est->state[n].s[2]);
        }
        modes = cal_modes;
    }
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
        const slosh_status st = derivative(est, modes, at, ej, k[j]);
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

slosh_status slosh_calibration_q31_height(const slosh_estimator_q31 *est, int64_t modes, int64_t total, int64_t X,
                                          int64_t Y, int32_t *eta)
{
    const slosh_calibration_q31 *cal = &est->cal;
    const int F = SLOSH_Q31_FRAC;
    /* the static correction along -f_perp in the liquid's frame */
    int32_t sx = 0, sy = 0;
    if (cal->static_correction) {
        slosh_excitation_q31 fl;
        slosh_liquid_q31_frame(&est->liquid, &est->liquid_state, &est->last, &fl);
        if (fl.f[2] <= cal->fz_min) return SLOSH_E_RANGE;
        sx = slosh_fx_neg(slosh_fx_mul(cal->static_share, slosh_fx_div(fl.f[0], fl.f[2], F), F));
        sy = slosh_fx_neg(slosh_fx_mul(cal->static_share, slosh_fx_div(fl.f[1], fl.f[2], F), F));
    }
    if (cal->axis_heights) {
        const int64_t ax = X + sx < 0 ? -(X + sx) : X + sx, ay = Y + sy < 0 ? -(Y + sy) : Y + sy;
        total = (ax < ay ? ay : ax) + (total - modes);
    } else {
        total += hypot_fx(sx, sy);
    }
    total = (int64_t)slosh_fx_mul(cal->height_gain, slosh_fx_sat32(total), F) + cal->residual;
    *eta = slosh_fx_sat32(total);
    return SLOSH_OK;
}

slosh_status slosh_estimator_q31_height(const slosh_estimator_q31 *est, int32_t *eta, int32_t *eta_mode)
{
    if (est == NULL || eta == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    const slosh_estimator_q31_config *c = &est->cfg;
    const slosh_calibration_q31 *cal = &est->cal;
    const int F = SLOSH_Q31_FRAC;
    const int sum = slosh_height_sums_modes(c->formula);
    int64_t total = 0, X = 0, Y = 0;
    for (int n = 0; n < c->n_modes; ++n) {
        int32_t e;
        const slosh_status st = slosh_height_q31_mode(&c->mode[n], c->model, c->formula, &c->fmt,
                                                      &est->state[n].s[0], &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = est->calibrated ? slosh_fx_mul(cal->height_gain, e, F) : e;
        if (sum || n == 0) {
            total += e;
            if (cal->axis_heights) {
                X += slosh_fx_mul(c->mode[n].height_gain, est->state[n].s[0], F);
                Y += slosh_fx_mul(c->mode[n].height_gain, est->state[n].s[1], F);
            }
        }
    }
    const int64_t modes = total;
    if (slosh_height_adds_vortex(c->formula, est->liquid.rotation)) {
        const int32_t gain = c->formula == SLOSH_HEIGHT_LP ? c->vortex_gain : est->liquid.vortex_gain;
        total += slosh_height_q31_vortex(gain, est->last.w[2]);
    }
    if (est->calibrated) return slosh_calibration_q31_height(est, modes, total, X, Y, eta);
    *eta = slosh_fx_sat32(total);
    return SLOSH_OK;
}
