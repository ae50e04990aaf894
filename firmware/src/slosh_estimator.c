/* slosh_estimator.c - RK4 integration of all modes and height output. */
#include "slosh/slosh_estimator.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

const slosh_calibration slosh_calibration_off = {SLOSH_R(0), SLOSH_R(0), 0, 0, SLOSH_R(1), SLOSH_R(0)};
const slosh_calibration slosh_calibration_tick = {SLOSH_R(3), SLOSH_R(0.8), 1, 1, SLOSH_R(1), SLOSH_R(1.5e-3)};

int slosh_calibration_is_off(const slosh_calibration *c)
{
    return c->spin_damping == SLOSH_R(0) && c->drag_damping == SLOSH_R(0) && c->static_correction == 0 &&
           c->axis_heights == 0 && c->height_gain == SLOSH_R(1) && c->residual_height == SLOSH_R(0);
}

slosh_status slosh_calibration_check(const slosh_calibration *c, const slosh_estimator_config *cfg)
{
    if (c == NULL || cfg == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(c->spin_damping) || !slosh_isfinite(c->drag_damping) || !slosh_isfinite(c->height_gain) ||
        !slosh_isfinite(c->residual_height))
        return SLOSH_E_NONFINITE;
    if (!(c->spin_damping >= SLOSH_R(0)) || !(c->drag_damping >= SLOSH_R(0)) || !(c->height_gain > SLOSH_R(0)) ||
        !(c->residual_height >= SLOSH_R(0)))
        return SLOSH_E_RANGE;
    if ((c->static_correction != 0 && c->static_correction != 1) || (c->axis_heights != 0 && c->axis_heights != 1))
        return SLOSH_E_RANGE;
    const int surface = cfg->model != SLOSH_MODEL_PEN;
    if ((c->drag_damping > SLOSH_R(0) || c->static_correction) && !(surface && cfg->formula == SLOSH_HEIGHT_PMSD))
        return SLOSH_E_UNSUPPORTED;
    if (c->axis_heights && !surface) return SLOSH_E_UNSUPPORTED;
    return SLOSH_OK;
}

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
    est->cal = slosh_calibration_off;
    est->calibrated = est->cal_damping = 0;
    /* the modes' height factors (the map of a unit displacement) and the share of
     * the quasi-static height the modes leave out (the shares sum to 1 over all modes) */
    slosh_real share = SLOSH_R(0);
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) {
        est->height_factor[n] = SLOSH_R(0);
        if (n >= params->n_modes) continue;
        share += SLOSH_R(2) / (params->mode[n].xi * params->mode[n].xi - SLOSH_R(1));
        if (slosh_height_sums_modes(cfg->formula) || n == 0) {
            const slosh_real unit[2] = {SLOSH_R(1), SLOSH_R(0)};
            if (slosh_height_mode(params, n, cfg->formula, unit, &est->height_factor[n]) != SLOSH_OK)
                est->height_factor[n] = SLOSH_R(0);
        }
    }
    est->static_share = SLOSH_R(1) - share;
    est->ready = 1;
    return SLOSH_OK;
}

slosh_status slosh_estimator_set_calibration(slosh_estimator *est, const slosh_calibration *cal)
{
    if (est == NULL || cal == NULL) return SLOSH_E_NULL;
    if (!est->ready || est->steps != 0) return SLOSH_E_STATE;
    const slosh_status st = slosh_calibration_check(cal, &est->config);
    if (st != SLOSH_OK) return st;
    est->cal = *cal;
    est->calibrated = !slosh_calibration_is_off(cal);
    est->cal_damping = cal->spin_damping != SLOSH_R(0) || cal->drag_damping != SLOSH_R(0);
    return SLOSH_OK;
}

slosh_real slosh_estimator_step_zeta(const slosh_estimator *est, int n, slosh_real wz_next)
{
    const slosh_calibration *c = &est->cal;
    const slosh_mode_params *mp = &est->params.mode[n];
    if (!est->cal_damping) return est->mode[n].zeta;
    const slosh_real wz = SLOSH_R(0.5) * (slosh_fabs(est->last.w[2]) + slosh_fabs(wz_next));
    const slosh_real *q = est->state[n].s;
    const slosh_real rate = est->height_factor[n] * slosh_hypot(q[2], q[3]);
    return mp->zeta + c->spin_damping * wz / mp->omega + c->drag_damping * rate / (mp->omega * est->params.container.radius);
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

static slosh_status derivative(const slosh_estimator *est, const slosh_mode_model *modes,
                               const slosh_mode_state *state, const slosh_excitation *e, slosh_mode_state *ds)
{
    for (int n = 0; n < est->params.n_modes; ++n) {
        slosh_real qdd[2];
        const slosh_status st = slosh_mode_accel(&modes[n], &state[n].s[0], &state[n].s[2], e, qdd);
        if (st != SLOSH_OK) return st;
        ds[n].s[0] = state[n].s[2];
        ds[n].s[1] = state[n].s[3];
        ds[n].s[2] = qdd[0];
        ds[n].s[3] = qdd[1];
    }
    return SLOSH_OK;
}

slosh_status slosh_estimator_derivative(const slosh_estimator *est, const slosh_mode_state *state,
                                        const slosh_excitation *e, slosh_mode_state *ds)
{
    if (est == NULL || state == NULL || e == NULL || ds == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    return derivative(est, est->mode, state, e, ds);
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
    /* the calibrated damping over this step (the published modes otherwise) */
    slosh_mode_model cal_modes[SLOSH_MAX_MODES];
    const slosh_mode_model *modes = est->mode;
    if (est->cal_damping) {
        for (int n = 0; n < nm; ++n) {
            cal_modes[n] = est->mode[n];
            cal_modes[n].zeta = slosh_estimator_step_zeta(est, n, next->w[2]);
        }
        modes = cal_modes;
    }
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
        const slosh_status st = derivative(est, modes, at, ej, k[j]);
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

slosh_status slosh_calibration_height(const slosh_estimator *est, slosh_real modes, slosh_real total, slosh_real X,
                                      slosh_real Y, slosh_real *eta)
{
    const slosh_calibration *c = &est->cal;
    /* the static correction: the quasi-static height of the modes above N along
     * -f_perp (the coordinates point where the surface rises) in the liquid's frame */
    slosh_real sx = SLOSH_R(0), sy = SLOSH_R(0);
    if (c->static_correction) {
        const slosh_excitation *e = &est->last;
        slosh_real cd, sd;
        slosh_sincos(est->liquid_state.angle, &sd, &cd);
        const slosh_real fx = cd * e->f[0] + sd * e->f[1], fy = -sd * e->f[0] + cd * e->f[1];
        /* the flat surface's tilt needs the liquid pressed onto the base */
        if (!(e->f[2] > SLOSH_R(0.1) * est->params.container.gravity)) return SLOSH_E_RANGE;
        const slosh_real k = est->static_share * est->params.container.radius / e->f[2];
        sx = -k * fx;
        sy = -k * fy;
    }
    if (c->axis_heights) {
        const slosh_real ax = slosh_fabs(X + sx), ay = slosh_fabs(Y + sy);
        total = (ax < ay ? ay : ax) + (total - modes);
    } else {
        total += slosh_hypot(sx, sy);
    }
    *eta = c->height_gain * total + c->residual_height;
    return SLOSH_OK;
}

slosh_status slosh_estimator_height(const slosh_estimator *est, slosh_real *eta, slosh_real *eta_mode)
{
    if (est == NULL || eta == NULL) return SLOSH_E_NULL;
    if (!est->ready) return SLOSH_E_STATE;
    const slosh_height_formula f = est->config.formula;
    const int sum = slosh_height_sums_modes(f);
    const slosh_calibration *c = &est->cal;
    slosh_real total = SLOSH_R(0), X = SLOSH_R(0), Y = SLOSH_R(0);
    for (int n = 0; n < est->params.n_modes; ++n) {
        slosh_real e;
        const slosh_status st = slosh_height_mode(&est->params, n, f, &est->state[n].s[0], &e);
        if (st != SLOSH_OK) return st;
        if (eta_mode != NULL) eta_mode[n] = c->height_gain * e;
        if (sum || n == 0) {
            total += e;
            X += est->height_factor[n] * est->state[n].s[0];
            Y += est->height_factor[n] * est->state[n].s[1];
        }
    }
    const slosh_real modes = total;
    if (slosh_height_adds_vortex(f, est->liquid.rotation)) total += slosh_height_vortex(&est->params, est->last.w[2]);
    if (est->calibrated) {
        const slosh_status st = slosh_calibration_height(est, modes, total, X, Y, &total);
        if (st != SLOSH_OK) return st;
    }
    if (!slosh_isfinite(total)) return SLOSH_E_SINGULAR; /* a sum of finite modes can still overflow */
    *eta = total;
    return SLOSH_OK;
}
