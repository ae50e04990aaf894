/* slosh_ctrl_q31.c - the controller tick in fixed point (see header). */
#include "slosh/slosh_ctrl_q31.h"

#include <stddef.h>

static int limits_within(const slosh_limits_q31 *l, const slosh_limits_q31 *ceiling)
{
    return l->vel <= ceiling->vel && l->acc <= ceiling->acc && l->jerk <= ceiling->jerk && l->snap <= ceiling->snap;
}

slosh_status slosh_ctrl_q31_check_setpoint(const slosh_ctrl_q31 *c, const slosh_setpoint_q31 *sp)
{
    if (c == NULL || sp == NULL) return SLOSH_E_NULL;
    const slosh_ctrl_q31_config *cfg = &c->cfg;
    slosh_status st = slosh_limits_q31_check(&sp->lin);
    if (st != SLOSH_OK) return st;
    st = slosh_limits_q31_check(&sp->rot);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < 3; ++i)
        if (sp->target[i] < cfg->workspace_min[i] || sp->target[i] > cfg->workspace_max[i]) return SLOSH_E_RANGE;
    if (sp->gamma > cfg->gamma_max || sp->gamma < -cfg->gamma_max) return SLOSH_E_RANGE;
    if (sp->tilt != 0 && sp->tilt != 1) return SLOSH_E_RANGE;
    if (sp->lin.acc > cfg->tilt_acc_limit) return SLOSH_E_RANGE;
    if (!limits_within(&sp->lin, &cfg->lin_ceiling) || !limits_within(&sp->rot, &cfg->rot_ceiling))
        return SLOSH_E_RANGE;
    return SLOSH_OK;
}

/* The products of the base-pose step need shifts in 2..62. */
static int pose_shifts_ok(const slosh_ctrl_q31_config *cfg)
{
    const int s0 = cfg->lin_fmt.level_shift[0], s1 = cfg->lin_fmt.level_shift[1], s2 = cfg->lin_fmt.level_shift[2];
    const int W = cfg->tilt.omega_shift, D = cfg->tilt.domega_shift;
    const int sh[3] = {W + s0 - s1, W + s1 - s2, D + s0 - s2};
    for (int i = 0; i < 3; ++i)
        if (sh[i] < 2 || sh[i] > 62) return 0;
    return 1;
}

static int link_ok(const slosh_ctrl_q31_estimator_link *l)
{
    const int sh[4] = {l->f_shift, l->w_shift, l->dw_shift, l->eta_shift};
    for (int i = 0; i < 4; ++i)
        if (sh[i] < 0 || sh[i] > 62) return 0;
    return l->f_mul > 0 && l->w_mul > 0 && l->dw_mul > 0 && l->eta_mul > 0;
}

/* Estimator excitation at rest, upright: f = [0, 0, g] in the estimator's units. */
static void rest_excitation(const slosh_ctrl_q31_config *cfg, const slosh_ctrl_q31_estimator_link *l,
                            slosh_excitation_q31 *e)
{
    for (int i = 0; i < 3; ++i) e->f[i] = e->w[i] = e->dw[i] = 0;
    e->f[2] = slosh_fx_mul(cfg->tilt.gravity, l->f_mul, l->f_shift);
}

/* Two links that give the same excitation (the PMD's and the PEN's, for one container). */
static int same_excitation(const slosh_ctrl_q31_estimator_link *a, const slosh_ctrl_q31_estimator_link *b)
{
    return a->f_mul == b->f_mul && a->f_shift == b->f_shift && a->w_mul == b->w_mul && a->w_shift == b->w_shift &&
           a->dw_mul == b->dw_mul && a->dw_shift == b->dw_shift;
}

slosh_status slosh_ctrl_q31_init(slosh_ctrl_q31 *c, const slosh_ctrl_q31_config *cfg)
{
    if (c == NULL || cfg == NULL) return SLOSH_E_NULL;
    c->ready = 0;
    if ((cfg->lin_order != 3 && cfg->lin_order != 4) || cfg->lin_zero_len < 0 || cfg->gamma_max <= 0 ||
        cfg->tilt_acc_limit <= 0 || cfg->centre_height < 0 || cfg->eta_limit <= 0 || !pose_shifts_ok(cfg) || !link_ok(&cfg->pmd_link) ||
        !link_ok(&cfg->pen_link) ||
        (cfg->estimator != SLOSH_CTRL_ESTIMATOR_PUBLISHED && cfg->estimator != SLOSH_CTRL_ESTIMATOR_CALIBRATED))
        return SLOSH_E_RANGE;
    for (int i = 0; i < 3; ++i)
        if (!(cfg->workspace_min[i] <= cfg->initial_position[i] && cfg->initial_position[i] <= cfg->workspace_max[i]))
            return SLOSH_E_RANGE;
    if (cfg->initial_gamma > cfg->gamma_max || cfg->initial_gamma < -cfg->gamma_max) return SLOSH_E_RANGE;
    if (slosh_limits_q31_check(&cfg->lin) != SLOSH_OK || slosh_limits_q31_check(&cfg->rot) != SLOSH_OK ||
        cfg->lin.acc > cfg->tilt_acc_limit)
        return SLOSH_E_RANGE;
    c->cfg = *cfg;
    const slosh_planner_q31_config lin_cfg = {3, cfg->lin_order, cfg->lin_fmt, cfg->lin_zero_len, 1 << 30,
                                              c->lin_mem, SLOSH_CTRL_Q31_LIN_CAPACITY};
    const slosh_planner_q31_config rot_cfg = {1, 3, cfg->rot_fmt, 0, 1 << 30, c->rot_mem, SLOSH_CTRL_Q31_ROT_CAPACITY};
    slosh_status st;
    if ((st = slosh_planner_q31_init(&c->lin, &lin_cfg, cfg->initial_position, &cfg->lin)) != SLOSH_OK) return st;
    if ((st = slosh_planner_q31_init(&c->rot, &rot_cfg, &cfg->initial_gamma, &cfg->rot)) != SLOSH_OK) return st;
    slosh_excitation_q31 rest;
    rest_excitation(cfg, &cfg->pmd_link, &rest);
    if ((st = slosh_multirate_q31_init(&c->pmd, &cfg->pmd, &slosh_multirate_tick_pmd, &rest)) != SLOSH_OK) return st;
    if (cfg->estimator == SLOSH_CTRL_ESTIMATOR_CALIBRATED && /* published: the init's choice, untouched */
        ((st = slosh_multirate_q31_set_liquid(&c->pmd, &cfg->pmd_liquid)) != SLOSH_OK ||
         (st = slosh_multirate_q31_set_calibration(&c->pmd, &cfg->pmd_cal)) != SLOSH_OK))
        return st;
    rest_excitation(cfg, &cfg->pen_link, &rest);
    if ((st = slosh_multirate_q31_init(&c->pen, &cfg->pen, &slosh_multirate_tick_pen, &rest)) != SLOSH_OK) return st;
    c->eta_pmd = c->eta_pen = 0;
    c->tilt_active = c->tilt_requested = 1;
    c->start_next_tick = 0;
    c->start_pending[0] = c->start_pending[1] = 0;
    c->ticks = 0;
    slosh_law_q31_player_reset(&c->law);
    c->pen_excitation_shared = same_excitation(&cfg->pmd_link, &cfg->pen_link);
    c->ready = 1;
    return SLOSH_OK;
}

/* A setpoint while a law plays: checked as usual; an accepted one brakes the
 * law instead of becoming a target. Returns NULL (nothing left for the planners). */
static const slosh_setpoint_q31 *law_setpoint(slosh_ctrl_q31 *c, const slosh_setpoint_q31 *sp, slosh_status *st,
                                              unsigned *flags)
{
    *st = slosh_ctrl_q31_check_setpoint(c, sp);
    if (*st == SLOSH_OK)
        slosh_law_q31_player_brake(&c->law);
    else
        *flags |= SLOSH_CTRL_REJECTED;
    return NULL;
}

/* One tick of the law in play (as the float tick's law_tick). */
static void law_tick(slosh_ctrl_q31 *c, int32_t C[3], int32_t Cd[3], int32_t Cdd[3], int32_t jerk[3],
                     int32_t snap[3], int32_t *gam, int32_t *dgam, int32_t *ddgam, unsigned *flags)
{
    slosh_law_q31_sample s;
    const int rest = slosh_law_q31_player_step(&c->law, &s);
    for (int i = 0; i < 3; ++i) {
        C[i] = s.p[i];
        Cd[i] = s.v[i];
        Cdd[i] = s.a[i];
        jerk[i] = s.j[i];
        snap[i] = c->lin.fir.n_stages >= 4 ? s.s[i] : 0;
    }
    *gam = s.p[3];
    *dgam = s.v[3];
    *ddgam = s.a[3];
    *flags |= SLOSH_CTRL_LAW;
    if (rest == 1) {
        const slosh_limits_q31 lin = c->lin.active, rot = c->rot.active;
        const slosh_planner_q31_config lcfg = c->lin.cfg, rcfg = c->rot.cfg;
        slosh_planner_q31_init(&c->lin, &lcfg, s.p, &lin); /* cannot fail: the same configuration and limits */
        slosh_planner_q31_init(&c->rot, &rcfg, &s.p[3], &rot);
    }
}

static int within(int32_t a, int32_t b, int32_t tol)
{
    const int64_t d = (int64_t)a - b;
    return d <= tol && d >= -tol;
}

/* A law may start: at rest, none in play. */
static int law_may_start(const slosh_ctrl_q31 *c)
{
    return c->ready && !slosh_law_q31_player_active(&c->law) && !slosh_planner_q31_moving(&c->lin) &&
           !slosh_planner_q31_moving(&c->rot) && !c->start_pending[0] && !c->start_pending[1];
}

/* Sets planner k's accepted target now, or with start_next_tick keeps a move
 * from rest (the plan restarts the cascade) for the next tick (as slosh_ctrl.c). */
static void take_target(slosh_ctrl_q31 *c, int k, const int32_t *target, const slosh_limits_q31 *limits,
                        const slosh_planner_q31_plan *plan)
{
    slosh_planner_q31 *p = k == 0 ? &c->lin : &c->rot;
    if (c->start_next_tick && slosh_planner_q31_plan_starts_move(plan)) {
        c->start_pending[k] = 1;
        for (int i = 0; i < p->cfg.dim; ++i) c->pending_target[3 * k + i] = target[i];
        c->pending_limits[k] = *limits;
        c->pending_plan[k] = *plan;
        return;
    }
    slosh_planner_q31_set_planned(p, target, limits, plan);
}

slosh_status slosh_ctrl_q31_set_start_next_tick(slosh_ctrl_q31 *c, int on)
{
    if (c == NULL) return SLOSH_E_NULL;
    if (!c->ready || c->start_pending[0] || c->start_pending[1]) return SLOSH_E_STATE;
    if (on != 0 && on != 1) return SLOSH_E_RANGE;
    c->start_next_tick = on;
    return SLOSH_OK;
}

/* The moves that waited for this tick start (the planners have rested since their design). */
static void start_pending(slosh_ctrl_q31 *c)
{
    for (int k = 0; k < 2; ++k)
        if (c->start_pending[k]) {
            slosh_planner_q31_set_planned(k == 0 ? &c->lin : &c->rot, &c->pending_target[3 * k],
                                          &c->pending_limits[k], &c->pending_plan[k]);
            c->start_pending[k] = 0;
        }
}

slosh_status slosh_ctrl_q31_play_law(slosh_ctrl_q31 *c, const slosh_law_q31 *law)
{
    if (c == NULL || law == NULL) return SLOSH_E_NULL;
    if (!law_may_start(c)) return SLOSH_E_STATE;
    slosh_law_q31_bounds b;
    const slosh_status st = slosh_law_q31_check(law, c->cfg.lin_fmt.level_shift, c->cfg.rot_fmt.level_shift, &b);
    if (st != SLOSH_OK) return st;
    return slosh_ctrl_q31_play_checked_law(c, law, &b);
}

slosh_status slosh_ctrl_q31_play_checked_law(slosh_ctrl_q31 *c, const slosh_law_q31 *law,
                                             const slosh_law_q31_bounds *bounds)
{
    if (c == NULL || law == NULL || bounds == NULL) return SLOSH_E_NULL;
    if (!law_may_start(c)) return SLOSH_E_STATE;
    const slosh_ctrl_q31_config *cfg = &c->cfg;
    slosh_law_q31_player p;
    slosh_law_q31_player_reset(&p);
    const slosh_status st =
        slosh_law_q31_player_start_checked(&p, law, bounds, &c->lin.active, &c->rot.active, cfg->lin_order == 4);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < 3; ++i)
        if (!within(p.last.p[i], c->lin.fir.out[0][i], SLOSH_CTRL_Q31_LAW_START_TOL) ||
            p.bounds.lo[i] < cfg->workspace_min[i] || p.bounds.hi[i] > cfg->workspace_max[i])
            return SLOSH_E_RANGE;
    if (!within(p.last.p[3], c->rot.fir.out[0][0], SLOSH_CTRL_Q31_LAW_START_TOL) ||
        p.bounds.lo[3] < -cfg->gamma_max || p.bounds.hi[3] > cfg->gamma_max)
        return SLOSH_E_RANGE;
    c->law = p;
    c->tilt_active = c->tilt_requested;
    return SLOSH_OK;
}

/* o = a x b: a with A, b with B fractional bits, o with A + B - s. */
static void cross_fx(const int32_t a[3], const int32_t b[3], int s, int32_t o[3])
{
    o[0] = slosh_fx_dot2(a[1], b[2], slosh_fx_neg(a[2]), b[1], s);
    o[1] = slosh_fx_dot2(a[2], b[0], slosh_fx_neg(a[0]), b[2], s);
    o[2] = slosh_fx_dot2(a[0], b[1], slosh_fx_neg(a[1]), b[0], s);
}

/* R^T v for R in Q30 (row-major): keeps v's format. */
static void rotate_to_body(const int32_t rot[9], const int32_t v[3], int32_t o[3])
{
    for (int i = 0; i < 3; ++i) {
        const int32_t col[3] = {rot[i], rot[3 + i], rot[6 + i]};
        o[i] = slosh_fx_dot3(col, v, 30);
    }
}

/* The commanded motion in an estimator's formats. */
static void excitation_of(const slosh_ctrl_q31_estimator_link *l, const int32_t f[3], const int32_t wb[3],
                          const int32_t dwb[3], slosh_excitation_q31 *e)
{
    for (int i = 0; i < 3; ++i) {
        e->f[i] = slosh_fx_mul(f[i], l->f_mul, l->f_shift);
        e->w[i] = slosh_fx_mul(wb[i], l->w_mul, l->w_shift);
        e->dw[i] = slosh_fx_mul(dwb[i], l->dw_mul, l->dw_shift);
    }
}

/* One estimator step on the excitation e; the height (level 0) in *eta on success. */
static int step_estimator(slosh_multirate_q31 *est, const slosh_ctrl_q31_estimator_link *l,
                          const slosh_excitation_q31 *e, int32_t *eta)
{
    int32_t h;
    if (slosh_multirate_q31_step(est, e) != SLOSH_OK || slosh_multirate_q31_height(est, &h, NULL) != SLOSH_OK)
        return 0;
    *eta = slosh_fx_mul(h, l->eta_mul, l->eta_shift);
    return 1;
}

slosh_status slosh_ctrl_q31_step(slosh_ctrl_q31 *c, const slosh_setpoint_q31 *sp, slosh_ctrl_q31_output *out)
{
    if (c == NULL || out == NULL) return SLOSH_E_NULL;
    if (!c->ready) return SLOSH_E_STATE;
    const slosh_ctrl_q31_config *cfg = &c->cfg;
    unsigned flags = 0;
    slosh_status sp_status = SLOSH_OK;
    start_pending(c);
    if (sp != NULL && slosh_law_q31_player_active(&c->law)) sp = law_setpoint(c, sp, &sp_status, &flags);
    if (sp != NULL) {
        sp_status = slosh_ctrl_q31_check_setpoint(c, sp);
        slosh_planner_q31_plan lin_plan, rot_plan; /* each move designed once */
        if (sp_status == SLOSH_OK) sp_status = slosh_planner_q31_plan_target(&c->lin, sp->target, &sp->lin, &lin_plan);
        if (sp_status == SLOSH_OK) sp_status = slosh_planner_q31_plan_target(&c->rot, &sp->gamma, &sp->rot, &rot_plan);
        if (sp_status == SLOSH_OK) {
            c->tilt_requested = sp->tilt;
            if (!slosh_planner_q31_moving(&c->lin)) c->tilt_active = sp->tilt;
            take_target(c, 0, sp->target, &sp->lin, &lin_plan);
            take_target(c, 1, &sp->gamma, &sp->rot, &rot_plan);
        } else {
            flags |= SLOSH_CTRL_REJECTED;
        }
    }
    const slosh_fir_q31 *lf = &c->lin.fir;
    if (c->tilt_requested != c->tilt_active && !slosh_planner_q31_moving(&c->lin)) c->tilt_active = c->tilt_requested;
    slosh_planner_q31_step(&c->lin);
    slosh_planner_q31_step(&c->rot);
    if (c->tilt_requested != c->tilt_active) flags |= SLOSH_CTRL_TILT_PENDING;

    int32_t C[3], Cd[3], Cdd[3], jerk[3], snap[3];
    for (int i = 0; i < 3; ++i) {
        C[i] = lf->out[0][i];
        Cd[i] = lf->out[1][i];
        Cdd[i] = lf->out[2][i];
        jerk[i] = lf->out[3][i];
        snap[i] = (lf->n_stages >= 4) ? lf->out[4][i] : 0;
    }
    int32_t gam = c->rot.fir.out[0][0], dgam = c->rot.fir.out[1][0], ddgam = c->rot.fir.out[2][0];
    if (slosh_law_q31_player_active(&c->law)) law_tick(c, C, Cd, Cdd, jerk, snap, &gam, &dgam, &ddgam, &flags);
    slosh_tilt_q31 t;
    if (slosh_tilt_q31_compute_pose(c->tilt_active, Cdd, jerk, snap, gam, dgam, ddgam, &cfg->tilt, &t) != SLOSH_OK) {
        slosh_tilt_q31_compute_pose(0, Cdd, jerk, snap, gam, dgam, ddgam, &cfg->tilt, &t);
        flags |= SLOSH_CTRL_TILT_SATURATED;
    }
    if (t.saturated) flags |= SLOSH_CTRL_TILT_SATURATED;

    /* Base centre from the rotation centre: S = C - r, r = R [0, 0, d]. */
    const int s0 = cfg->lin_fmt.level_shift[0], s1 = cfg->lin_fmt.level_shift[1], s2 = cfg->lin_fmt.level_shift[2];
    const int W = cfg->tilt.omega_shift, D = cfg->tilt.domega_shift;
    const int32_t d = cfg->centre_height;
    const int32_t r[3] = {slosh_fx_mul(t.rot[2], d, 30), slosh_fx_mul(t.rot[5], d, 30), slosh_fx_mul(t.rot[8], d, 30)};
    int32_t wr[3], wwr[3], dwr[3];
    cross_fx(t.omega, r, W + s0 - s1, wr);
    cross_fx(t.omega, wr, W + s1 - s2, wwr);
    cross_fx(t.domega, r, D + s0 - s2, dwr);
    for (int i = 0; i < 3; ++i) {
        out->position[i] = slosh_fx_sat32((int64_t)C[i] - r[i]);
        out->velocity[i] = slosh_fx_sat32((int64_t)Cd[i] - wr[i]);
        out->acceleration[i] = slosh_fx_sat32((int64_t)Cdd[i] - dwr[i] - wwr[i]);
        out->omega[i] = t.omega[i];
        out->domega[i] = t.domega[i];
        out->centre[i] = C[i];
        out->centre_vel[i] = Cd[i];
        out->centre_acc[i] = Cdd[i];
    }
    for (int i = 0; i < 9; ++i) out->rot[i] = t.rot[i];
    for (int i = 0; i < 4; ++i) out->quat[i] = t.quat[i];
    out->gamma = gam;
    out->dgamma = dgam;
    out->ddgamma = ddgam;
    out->tilt = t.beta; /* the angle of the container axis from the vertical */

    /* Estimators on the commanded container motion. */
    int32_t wb[3], dwb[3], fw[3], fb[3];
    rotate_to_body(t.rot, t.omega, wb);
    rotate_to_body(t.rot, t.domega, dwb);
    for (int i = 0; i < 3; ++i) fw[i] = out->acceleration[i];
    fw[2] = slosh_fx_sat32((int64_t)fw[2] + cfg->tilt.gravity);
    rotate_to_body(t.rot, fw, fb);
    int32_t eta;
    slosh_excitation_q31 e_pmd, e_pen;
    excitation_of(&cfg->pmd_link, fb, wb, dwb, &e_pmd);
    if (!c->pen_excitation_shared) excitation_of(&cfg->pen_link, fb, wb, dwb, &e_pen);
    if (step_estimator(&c->pmd, &cfg->pmd_link, &e_pmd, &eta))
        c->eta_pmd = eta;
    else
        flags |= SLOSH_CTRL_ESTIMATOR_FAULT;
    if (step_estimator(&c->pen, &cfg->pen_link, c->pen_excitation_shared ? &e_pmd : &e_pen, &eta))
        c->eta_pen = eta;
    else
        flags |= SLOSH_CTRL_ESTIMATOR_FAULT;
    out->eta_pmd = c->eta_pmd;
    out->eta_pen = c->eta_pen;
    if (c->eta_pmd > cfg->eta_limit || c->eta_pen > cfg->eta_limit) flags |= SLOSH_CTRL_HEIGHT_RANGE;
    if (slosh_planner_q31_moving(&c->lin) || slosh_planner_q31_moving(&c->rot) || slosh_law_q31_player_active(&c->law) ||
        c->start_pending[0] || c->start_pending[1])
        flags |= SLOSH_CTRL_MOVING;
    out->flags = flags;
    out->lin_active = c->lin.active;
    out->rot_active = c->rot.active;
    c->ticks++;
    return sp_status;
}

/* v |v| / (2 a) brought from (level 1, level 2) to level 0: num 2^(s0 + s2 - 2 s1) / (2 a). */
static int64_t braking_offset(int64_t num, int32_t acc, int e)
{
    if (acc <= 0) return 0;
    const int64_t den = 2 * (int64_t)acc;
    int64_t q = num / den; /* |num| <= 2^62 */
    if (e < 0) return slosh_fx_asr64(q, e < -62 ? 62 : -e);
    if (e > 30) e = 30;
    if (q > ((int64_t)1 << 32) || q < -((int64_t)1 << 32)) return q > 0 ? INT32_MAX : INT32_MIN;
    return q * ((int64_t)1 << e);
}

static int32_t clamp(int64_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : (int32_t)v); }

slosh_status slosh_ctrl_q31_stop_setpoint(const slosh_ctrl_q31 *c, slosh_setpoint_q31 *out)
{
    if (c == NULL || out == NULL) return SLOSH_E_NULL;
    if (!c->ready) return SLOSH_E_STATE;
    const slosh_ctrl_q31_config *cfg = &c->cfg;
    if (slosh_law_q31_player_active(&c->law)) { /* the target is where the law is: it brakes on its own path */
        for (int i = 0; i < 3; ++i) out->target[i] = c->law.last.p[i];
        out->gamma = c->law.last.p[3];
        out->lin = c->lin.active;
        out->rot = c->rot.active;
        out->tilt = c->tilt_active;
        return SLOSH_OK;
    }
    const slosh_fir_q31 *lf = &c->lin.fir;
    uint64_t v2 = 0;
    for (int i = 0; i < 3; ++i) v2 += (uint64_t)((int64_t)lf->out[1][i] * lf->out[1][i]);
    const int64_t speed = slosh_fx_isqrt64(v2);
    const int *L = cfg->lin_fmt.level_shift, *G = cfg->rot_fmt.level_shift;
    for (int i = 0; i < 3; ++i) {
        const int64_t x = lf->out[0][i] + braking_offset(lf->out[1][i] * speed, c->lin.active.acc, L[0] + L[2] - 2 * L[1]);
        out->target[i] = clamp(x, cfg->workspace_min[i], cfg->workspace_max[i]);
    }
    const int64_t w = c->rot.fir.out[1][0];
    const int64_t g = c->rot.fir.out[0][0] + braking_offset(w * (w < 0 ? -w : w), c->rot.active.acc, G[0] + G[2] - 2 * G[1]);
    out->gamma = clamp(g, -cfg->gamma_max, cfg->gamma_max);
    out->lin = c->lin.active;
    out->rot = c->rot.active;
    out->tilt = c->tilt_active;
    return SLOSH_OK;
}
