/* slosh_estimator.c - RK4 integration of all modes and height output. */
#include "slosh/slosh_estimator.h"

#include <stddef.h>

slosh_status slosh_estimator_init(slosh_estimator *est, const slosh_params *params,
                                  const slosh_estimator_config *cfg, slosh_real dt,
                                  const slosh_excitation *initial)
{
    if (est == NULL || params == NULL || cfg == NULL || initial == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(dt) || !slosh_excitation_is_finite(initial)) return SLOSH_E_NONFINITE;
    if (!(dt > SLOSH_R(0))) return SLOSH_E_RANGE;
    if (params->n_modes < 1 || params->n_modes > SLOSH_MAX_MODES) return SLOSH_E_RANGE;
    slosh_status st = slosh_height_check(cfg->model, cfg->formula);
    if (st != SLOSH_OK) return st;
    slosh_mode_model modes[SLOSH_MAX_MODES];
    for (int n = 0; n < params->n_modes; ++n) {
        st = slosh_mode_model_init(&modes[n], params, n, cfg->model, cfg->spring_alpha, cfg->spring_order);
        if (st != SLOSH_OK) return st;
    }
    est->params = *params;
    est->config = *cfg;
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) {
        if (n < params->n_modes) est->mode[n] = modes[n];
        for (int i = 0; i < 4; ++i) est->state[n].s[i] = SLOSH_R(0);
    }
    est->last = *initial;
    est->dt = dt;
    est->steps = 0;
    const slosh_liquid_config with_container = {SLOSH_LIQUID_CONTAINER, SLOSH_R(0)};
    st = slosh_liquid_model_init(&est->liquid, &with_container, params, dt);
    if (st != SLOSH_OK) return st;
    slosh_liquid_start(&est->liquid, initial, &est->liquid_state);
    est->ready = 1;
    return SLOSH_OK;
}

slosh_status slosh_estimator_set_liquid(slosh_estimator *est, const slosh_liquid_config *cfg)
{
    if (est == NULL || cfg == NULL) return SLOSH_E_NULL;
    if (!est->ready || est->steps != 0) return SLOSH_E_STATE;
    slosh_liquid_model m;
    const slosh_status st = slosh_liquid_model_init(&m, cfg, &est->params, est->dt);
    if (st != SLOSH_OK) return st;
    est->liquid = m;
    slosh_liquid_start(&est->liquid, &est->last, &est->liquid_state);
    return SLOSH_OK;
}

slosh_status slosh_estimator_derivative(const slosh_estimator *est, const slosh_mode_state *state,
                                        const slosh_excitation *e, slosh_mode_state *ds)
{
    if (est == NULL || state == NULL || e == NULL || ds == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    for (int n = 0; n < est->params.n_modes; ++n) {
        slosh_real qdd[2];
        const slosh_status st = slosh_mode_accel(&est->mode[n], &state[n].s[0], &state[n].s[2], e, qdd);
        if (st != SLOSH_OK) return st;
        ds[n].s[0] = state[n].s[2];
        ds[n].s[1] = state[n].s[3];
        ds[n].s[2] = qdd[0];
        ds[n].s[3] = qdd[1];
    }
    return SLOSH_OK;
}

slosh_status slosh_estimator_step(slosh_estimator *est, const slosh_excitation *next)
{
    if (est == NULL || next == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    if (!slosh_excitation_is_finite(next)) return SLOSH_E_NONFINITE;
    slosh_excitation mid;
    slosh_excitation_lerp(&est->last, next, SLOSH_R(0.5), &mid);
    /* The masses see the excitation in the liquid's frame (a copy when the
     * liquid turns with the container). */
    slosh_liquid_state l_mid, l_end;
    slosh_liquid_advance(&est->liquid, &est->liquid_state, est->last.w[2], next->w[2], 1, &l_mid);
    slosh_liquid_advance(&est->liquid, &est->liquid_state, est->last.w[2], next->w[2], 0, &l_end);
    if (!slosh_isfinite(l_end.angle) || !slosh_isfinite(l_end.rate)) return SLOSH_E_NONFINITE;
    slosh_excitation stage_e[3];
    slosh_liquid_frame(&est->liquid, &est->liquid_state, &est->last, &stage_e[0]);
    slosh_liquid_frame(&est->liquid, &l_mid, &mid, &stage_e[1]);
    slosh_liquid_frame(&est->liquid, &l_end, next, &stage_e[2]);
    const slosh_real h = est->dt;
    const int nm = est->params.n_modes;
    slosh_mode_state k[4][SLOSH_MAX_MODES], tmp[SLOSH_MAX_MODES];
    /* Stage j evaluates at state + c_j h k[j-1], with the excitation at c_j. */
    static const slosh_real c_stage[4] = {0, 0.5, 0.5, 1};
    for (int j = 0; j < 4; ++j) {
        const slosh_excitation *ej = (j == 0) ? &stage_e[0] : (j == 3) ? &stage_e[2] : &stage_e[1];
        const slosh_mode_state *at = est->state;
        if (j > 0) {
            const slosh_real ch = c_stage[j] * h;
            for (int n = 0; n < nm; ++n)
                for (int i = 0; i < 4; ++i) tmp[n].s[i] = est->state[n].s[i] + ch * k[j - 1][n].s[i];
            at = tmp;
        }
        const slosh_status st = slosh_estimator_derivative(est, at, ej, k[j]);
        if (st != SLOSH_OK) return st;
    }
    const slosh_real h6 = h / SLOSH_R(6);
    for (int n = 0; n < nm; ++n)
        for (int i = 0; i < 4; ++i) {
            tmp[n].s[i] = est->state[n].s[i] +
                          h6 * (k[0][n].s[i] + SLOSH_R(2) * (k[1][n].s[i] + k[2][n].s[i]) + k[3][n].s[i]);
            if (!slosh_isfinite(tmp[n].s[i])) return SLOSH_E_NONFINITE;
        }
    for (int n = 0; n < nm; ++n) est->state[n] = tmp[n];
    est->liquid_state = l_end;
    est->last = *next;
    est->steps++;
    return SLOSH_OK;
}

slosh_status slosh_estimator_height(const slosh_estimator *est, slosh_real *eta, slosh_real *eta_mode)
{
    if (est == NULL || eta == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    const slosh_height_formula f = est->config.formula;
    const int sum = slosh_height_sums_modes(f);
    slosh_real total = SLOSH_R(0);
    for (int n = 0; n < est->params.n_modes; ++n) {
        slosh_real e;
        const slosh_status st = slosh_height_mode(&est->params, n, f, &est->state[n].s[0], &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = e;
        if (sum || n == 0) total += e;
    }
    if (slosh_height_adds_vortex(f, est->liquid.rotation)) total += slosh_height_vortex(&est->params, est->last.w[2]);
    if (!slosh_isfinite(total)) return SLOSH_E_SINGULAR; /* a sum of finite modes can still overflow */
    *eta = total;
    return SLOSH_OK;
}
