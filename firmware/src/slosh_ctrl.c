/* slosh_ctrl.c - the controller tick (see header). */
#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_trig.h"

#include <stddef.h>

#define CTRL_PI SLOSH_R(3.14159265358979323846)

slosh_status slosh_ctrl_estimator_terms(slosh_ctrl_estimator preset, slosh_liquid_config *liquid,
                                        slosh_calibration *cal)
{
    if (liquid == NULL || cal == NULL) return SLOSH_E_NULL;
    if (preset == SLOSH_CTRL_ESTIMATOR_PUBLISHED) {
        liquid->rotation = SLOSH_LIQUID_CONTAINER;
        liquid->spin_up_time = SLOSH_R(0);
        *cal = slosh_calibration_off;
        return SLOSH_OK;
    }
    if (preset == SLOSH_CTRL_ESTIMATOR_CALIBRATED) {
        liquid->rotation = SLOSH_LIQUID_VISCOUS;
        liquid->spin_up_time = SLOSH_R(0); /* t99 = R^2 / nu */
        *cal = slosh_calibration_tick;
        return SLOSH_OK;
    }
    return SLOSH_E_RANGE;
}

void slosh_ctrl_config_default(slosh_ctrl_config *cfg, const slosh_container *container)
{
    if (cfg == NULL || container == NULL) return;
    cfg->dt = SLOSH_R(1e-3);
    cfg->container = *container;
    for (int i = 0; i < 3; ++i) {
        cfg->workspace_min[i] = SLOSH_R(-1.5);
        cfg->workspace_max[i] = SLOSH_R(1.5);
        cfg->initial_position[i] = SLOSH_R(0);
    }
    cfg->gamma_max = SLOSH_R(2) * CTRL_PI;
    cfg->tilt_max = SLOSH_R(0.6);
    cfg->zero_mode_periods = 1;
    cfg->lin_order = 3;
    cfg->centre_at_pendulum = 1;
    cfg->centre_height = SLOSH_R(0);
    cfg->rim_height = SLOSH_R(0);
    cfg->initial_gamma = SLOSH_R(0);
    cfg->lin.vel = SLOSH_R(1.0);
    cfg->lin.acc = SLOSH_R(3.0);
    cfg->lin.jerk = SLOSH_R(40.0);
    cfg->lin.snap = SLOSH_R(800.0);
    cfg->rot.vel = SLOSH_R(4.0);
    cfg->rot.acc = SLOSH_R(20.0);
    cfg->rot.jerk = SLOSH_R(400.0);
    cfg->rot.snap = SLOSH_R(0);
    cfg->estimator = SLOSH_CTRL_ESTIMATOR_CALIBRATED;
}

/* Whether every acceleration of norm <= a keeps the tilt within tilt_max: the
 * specific force a + g e_z leans at most asin(a/g) from the vertical (a < g). */
static int acc_fits_tilt(slosh_real a, slosh_real g, slosh_real tilt_max)
{
    return a < g && slosh_atan2(a, slosh_sqrt(g * g - a * a)) <= tilt_max;
}

slosh_status slosh_ctrl_check_setpoint(const slosh_ctrl *c, const slosh_setpoint *sp)
{
    if (c == NULL || sp == NULL) return SLOSH_E_NULL;
    for (int i = 0; i < 3; ++i)
        if (!slosh_isfinite(sp->target[i])) return SLOSH_E_NONFINITE;
    if (!slosh_isfinite(sp->gamma)) return SLOSH_E_NONFINITE;
    slosh_status st = slosh_limits_check(&sp->lin);
    if (st != SLOSH_OK) return st;
    st = slosh_limits_check(&sp->rot);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < 3; ++i)
        if (sp->target[i] < c->cfg.workspace_min[i] || sp->target[i] > c->cfg.workspace_max[i]) return SLOSH_E_RANGE;
    if (slosh_fabs(sp->gamma) > c->cfg.gamma_max) return SLOSH_E_RANGE;
    if (sp->tilt != 0 && sp->tilt != 1) return SLOSH_E_RANGE;
    if (!acc_fits_tilt(sp->lin.acc, c->cfg.container.gravity, c->cfg.tilt_max)) return SLOSH_E_RANGE;
    return SLOSH_OK;
}

slosh_status slosh_ctrl_init(slosh_ctrl *c, const slosh_ctrl_config *cfg)
{
    if (c == NULL || cfg == NULL) return SLOSH_E_NULL;
    c->ready = 0;
    if (!slosh_isfinite(cfg->dt) || !slosh_isfinite(cfg->gamma_max) || !slosh_isfinite(cfg->tilt_max) ||
        !slosh_isfinite(cfg->centre_height) || !slosh_isfinite(cfg->initial_gamma) ||
        !slosh_isfinite(cfg->rim_height))
        return SLOSH_E_NONFINITE;
    if (!(cfg->dt > SLOSH_R(0)) || !(cfg->gamma_max > SLOSH_R(0)) || !(cfg->tilt_max > SLOSH_R(0)) ||
        !(cfg->tilt_max < SLOSH_R(0.5) * CTRL_PI) || cfg->zero_mode_periods < 0 || cfg->zero_mode_periods > 8 ||
        (cfg->lin_order != 3 && cfg->lin_order != 4))
        return SLOSH_E_RANGE;
    for (int i = 0; i < 3; ++i) {
        if (!slosh_isfinite(cfg->workspace_min[i]) || !slosh_isfinite(cfg->workspace_max[i]) ||
            !slosh_isfinite(cfg->initial_position[i]))
            return SLOSH_E_NONFINITE;
        if (!(cfg->workspace_min[i] <= cfg->initial_position[i] && cfg->initial_position[i] <= cfg->workspace_max[i]))
            return SLOSH_E_RANGE;
    }
    if (slosh_fabs(cfg->initial_gamma) > cfg->gamma_max) return SLOSH_E_RANGE;
    slosh_liquid_config liquid;
    slosh_calibration cal;
    if (slosh_ctrl_estimator_terms(cfg->estimator, &liquid, &cal) != SLOSH_OK) return SLOSH_E_RANGE;
    if (cfg->rim_height != SLOSH_R(0) && !(cfg->rim_height > cfg->container.fill_height)) return SLOSH_E_RANGE;
    slosh_status st = slosh_params_compute(&cfg->container, 3, &c->params);
    if (st < 0) return st;
    if (slosh_limits_check(&cfg->lin) != SLOSH_OK || slosh_limits_check(&cfg->rot) != SLOSH_OK) return SLOSH_E_RANGE;
    if (!acc_fits_tilt(cfg->lin.acc, cfg->container.gravity, cfg->tilt_max)) return SLOSH_E_RANGE;
    c->cfg = *cfg;
    c->eta_limit = slosh_height_limit(&c->params, cfg->rim_height);
    c->centre_height = cfg->centre_at_pendulum
                           ? SLOSH_R(0.5) * cfg->container.fill_height + c->params.mode[0].height
                           : cfg->centre_height;
    const slosh_planner_config lin_cfg = {3, cfg->lin_order, cfg->dt,
                                          (slosh_real)cfg->zero_mode_periods * SLOSH_R(2) * CTRL_PI /
                                              c->params.mode[0].omega,
                                          c->lin_mem, SLOSH_CTRL_LIN_CAPACITY};
    const slosh_planner_config rot_cfg = {1, 3, cfg->dt, SLOSH_R(0), c->rot_mem, SLOSH_CTRL_ROT_CAPACITY};
    if ((st = slosh_planner_init(&c->lin, &lin_cfg, cfg->initial_position, &cfg->lin)) != SLOSH_OK) return st;
    if ((st = slosh_planner_init(&c->rot, &rot_cfg, &cfg->initial_gamma, &cfg->rot)) != SLOSH_OK) return st;
    /* Estimators start with the liquid at rest in the container at rest. */
    slosh_excitation rest;
    const slosh_real zero[3] = {0, 0, 0};
    slosh_excitation_scara(&rest, zero, cfg->initial_gamma, 0, 0, cfg->container.gravity);
    slosh_params p1 = c->params;
    p1.n_modes = 1;
    const slosh_estimator_config pmd = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
    const slosh_estimator_config pen = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0, 1};
    if ((st = slosh_multirate_init(&c->pmd, &c->params, &pmd, cfg->dt, &slosh_multirate_tick_pmd, &rest)) != SLOSH_OK)
        return st;
    if (cfg->estimator != SLOSH_CTRL_ESTIMATOR_PUBLISHED && /* published: the init's choice, untouched */
        ((st = slosh_multirate_set_liquid(&c->pmd, &liquid)) != SLOSH_OK ||
         (st = slosh_multirate_set_calibration(&c->pmd, &cal)) != SLOSH_OK))
        return st;
    if ((st = slosh_multirate_init(&c->pen, &p1, &pen, cfg->dt, &slosh_multirate_tick_pen, &rest)) != SLOSH_OK)
        return st;
    c->eta_pmd = c->eta_pen = SLOSH_R(0);
    c->tilt_active = c->tilt_requested = 1;
    c->start_next_tick = 0;
    c->start_pending[0] = c->start_pending[1] = 0;
    c->ticks = 0;
    slosh_law_player_reset(&c->law);
    c->ready = 1;
    return SLOSH_OK;
}

static void cross(const slosh_real a[3], const slosh_real b[3], slosh_real o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* A setpoint while a law plays: checked as usual; an accepted one brakes the
 * law instead of becoming a target. Returns NULL (nothing left for the planners). */
static const slosh_setpoint *law_setpoint(slosh_ctrl *c, const slosh_setpoint *sp, slosh_status *st, unsigned *flags)
{
    *st = slosh_ctrl_check_setpoint(c, sp);
    if (*st == SLOSH_OK)
        slosh_law_player_brake(&c->law);
    else
        *flags |= SLOSH_CTRL_REJECTED;
    return NULL;
}

/* One tick of the law in play: its sample replaces the planners' outputs; at
 * rest the planners restart there with their active limits. */
static void law_tick(slosh_ctrl *c, slosh_real C[3], slosh_real Cd[3], slosh_real Cdd[3], slosh_real jerk[3],
                     slosh_real snap[3], slosh_real *gam, slosh_real *dgam, slosh_real *ddgam, unsigned *flags)
{
    slosh_law_sample s;
    const int rest = slosh_law_player_step(&c->law, &s);
    for (int i = 0; i < 3; ++i) {
        C[i] = s.p[i];
        Cd[i] = s.v[i];
        Cdd[i] = s.a[i];
        jerk[i] = s.j[i];
        snap[i] = c->lin.fir.n_stages >= 4 ? s.s[i] : SLOSH_R(0); /* as the planner: no snap with 3 stages */
    }
    *gam = s.p[3];
    *dgam = s.v[3];
    *ddgam = s.a[3];
    *flags |= SLOSH_CTRL_LAW;
    if (rest == 1) {
        const slosh_limits lin = c->lin.active, rot = c->rot.active;
        const slosh_planner_config lcfg = c->lin.cfg, rcfg = c->rot.cfg;
        slosh_planner_init(&c->lin, &lcfg, s.p, &lin); /* cannot fail: the same configuration and limits */
        slosh_planner_init(&c->rot, &rcfg, &s.p[3], &rot);
    }
}

/* A law may start: at rest, none in play, no move waiting to start. */
static int law_may_start(const slosh_ctrl *c)
{
    return c->ready && !slosh_law_player_active(&c->law) && !slosh_planner_moving(&c->lin) &&
           !slosh_planner_moving(&c->rot) && !c->start_pending[0] && !c->start_pending[1];
}

/* Sets planner k's accepted target now, or with start_next_tick keeps a move
 * from rest (the plan restarts the cascade) for the next tick. */
static void take_target(slosh_ctrl *c, int k, const slosh_real *target, const slosh_limits *limits,
                        const slosh_planner_plan *plan)
{
    slosh_planner *p = k == 0 ? &c->lin : &c->rot;
    if (c->start_next_tick && slosh_planner_plan_starts_move(plan)) {
        c->start_pending[k] = 1;
        for (int i = 0; i < p->cfg.dim; ++i) c->pending_target[3 * k + i] = target[i];
        c->pending_limits[k] = *limits;
        c->pending_plan[k] = *plan;
        return;
    }
    slosh_planner_set_planned(p, target, limits, plan);
}

slosh_status slosh_ctrl_set_start_next_tick(slosh_ctrl *c, int on)
{
    if (c == NULL) return SLOSH_E_NULL;
    if (!c->ready || c->start_pending[0] || c->start_pending[1]) return SLOSH_E_STATE;
    if (on != 0 && on != 1) return SLOSH_E_RANGE;
    c->start_next_tick = on;
    return SLOSH_OK;
}

/* The moves that waited for this tick start (the planners have rested since their design). */
static void start_pending(slosh_ctrl *c)
{
    for (int k = 0; k < 2; ++k)
        if (c->start_pending[k]) {
            slosh_planner_set_planned(k == 0 ? &c->lin : &c->rot, &c->pending_target[3 * k], &c->pending_limits[k],
                                      &c->pending_plan[k]);
            c->start_pending[k] = 0;
        }
}

slosh_status slosh_ctrl_play_law(slosh_ctrl *c, const slosh_law *law)
{
    if (c == NULL || law == NULL) return SLOSH_E_NULL;
    if (!law_may_start(c)) return SLOSH_E_STATE;
    slosh_law_bounds b;
    const slosh_status st = slosh_law_check(law, &b);
    if (st != SLOSH_OK) return st;
    return slosh_ctrl_play_checked_law(c, law, &b);
}

slosh_status slosh_ctrl_play_checked_law(slosh_ctrl *c, const slosh_law *law, const slosh_law_bounds *bounds)
{
    if (c == NULL || law == NULL || bounds == NULL) return SLOSH_E_NULL;
    if (!law_may_start(c)) return SLOSH_E_STATE;
    slosh_law_player p;
    slosh_law_player_reset(&p);
    const slosh_status st = slosh_law_player_start_checked(&p, law, bounds, c->cfg.dt, &c->lin.active,
                                                           &c->rot.active, c->cfg.lin_order == 4);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < 3; ++i)
        if (!(slosh_fabs(law->knots[0].p[i] - c->lin.fir.out[0][i]) <= SLOSH_CTRL_LAW_START_TOL) ||
            p.bounds.lo[i] < c->cfg.workspace_min[i] || p.bounds.hi[i] > c->cfg.workspace_max[i])
            return SLOSH_E_RANGE;
    if (!(slosh_fabs(law->knots[0].p[3] - c->rot.fir.out[0][0]) <= SLOSH_CTRL_LAW_START_TOL) ||
        p.bounds.lo[3] < -c->cfg.gamma_max || p.bounds.hi[3] > c->cfg.gamma_max)
        return SLOSH_E_RANGE;
    c->law = p;
    c->tilt_active = c->tilt_requested; /* at rest: a pending switch would have happened this tick */
    return SLOSH_OK;
}

/* HEIGHT_RANGE when a predicted height is above the container's limit. */
static unsigned height_flags(const slosh_ctrl *c)
{
    return (c->eta_pmd > c->eta_limit || c->eta_pen > c->eta_limit) ? (unsigned)SLOSH_CTRL_HEIGHT_RANGE : 0u;
}

slosh_status slosh_ctrl_step(slosh_ctrl *c, const slosh_setpoint *sp, slosh_ctrl_output *out)
{
    if (c == NULL || out == NULL) return SLOSH_E_NULL;
    if (!c->ready) return SLOSH_E_STATE;
    unsigned flags = 0;
    slosh_status sp_status = SLOSH_OK;
    start_pending(c);
    if (sp != NULL && slosh_law_player_active(&c->law)) sp = law_setpoint(c, sp, &sp_status, &flags);
    if (sp != NULL) {
        sp_status = slosh_ctrl_check_setpoint(c, sp);
        /* Both targets are checked before either is set, so a setpoint is taken whole or not at all. */
        slosh_planner_plan lin_plan, rot_plan; /* each move designed once */
        if (sp_status == SLOSH_OK) sp_status = slosh_planner_plan_target(&c->lin, sp->target, &sp->lin, &lin_plan);
        if (sp_status == SLOSH_OK) sp_status = slosh_planner_plan_target(&c->rot, &sp->gamma, &sp->rot, &rot_plan);
        if (sp_status == SLOSH_OK) {
            /* Tilt on/off switches only with the translation at rest (zero planned
             * acceleration, where both laws give R = Rz(gamma)), before the new
             * target starts the next move; otherwise it waits for the next rest. */
            c->tilt_requested = sp->tilt;
            if (!slosh_planner_moving(&c->lin)) c->tilt_active = sp->tilt;
            take_target(c, 0, sp->target, &sp->lin, &lin_plan);
            take_target(c, 1, &sp->gamma, &sp->rot, &rot_plan);
        } else {
            flags |= SLOSH_CTRL_REJECTED;
        }
    }
    const slosh_fir *lf = &c->lin.fir;
    if (c->tilt_requested != c->tilt_active && !slosh_planner_moving(&c->lin)) c->tilt_active = c->tilt_requested;
    slosh_planner_step(&c->lin); /* cannot fail after a successful init: inputs are checked */
    slosh_planner_step(&c->rot);
    if (c->tilt_requested != c->tilt_active) flags |= SLOSH_CTRL_TILT_PENDING;

    slosh_real C[3], Cd[3], Cdd[3], jerk[3], snap[3];
    for (int i = 0; i < 3; ++i) {
        C[i] = lf->out[0][i];
        Cd[i] = lf->out[1][i];
        Cdd[i] = lf->out[2][i];
        jerk[i] = lf->out[3][i];
        snap[i] = (lf->n_stages >= 4) ? lf->out[4][i] : SLOSH_R(0); /* 3 stages: jerk steps, no snap */
    }
    slosh_real gam = c->rot.fir.out[0][0], dgam = c->rot.fir.out[1][0], ddgam = c->rot.fir.out[2][0];
    if (slosh_law_player_active(&c->law)) law_tick(c, C, Cd, Cdd, jerk, snap, &gam, &dgam, &ddgam, &flags);
    slosh_tilt t;
    if (slosh_tilt_compute_pose(c->tilt_active, Cdd, jerk, snap, gam, dgam, ddgam, c->cfg.container.gravity,
                           c->cfg.tilt_max, &t) != SLOSH_OK) {
        /* Not reachable with checked limits; fall back to no tilt. */
        slosh_tilt_compute_pose(0, Cdd, jerk, snap, gam, dgam, ddgam, c->cfg.container.gravity, c->cfg.tilt_max, &t);
        flags |= SLOSH_CTRL_TILT_SATURATED;
    }
    if (t.saturated) flags |= SLOSH_CTRL_TILT_SATURATED;

    /* Base centre from the rotation centre: S = C - r, r = R [0, 0, d]. */
    const slosh_real d = c->centre_height;
    const slosh_real r[3] = {t.rot[2] * d, t.rot[5] * d, t.rot[8] * d};
    slosh_real wr[3], wwr[3], dwr[3];
    cross(t.omega, r, wr);
    cross(t.omega, wr, wwr);
    cross(t.domega, r, dwr);
    for (int i = 0; i < 3; ++i) {
        out->position[i] = C[i] - r[i];
        out->velocity[i] = Cd[i] - wr[i];
        out->acceleration[i] = Cdd[i] - dwr[i] - wwr[i];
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

    /* Estimators on the commanded container motion (body-frame rates). */
    slosh_real wb[3], dwb[3];
    for (int i = 0; i < 3; ++i) {
        wb[i] = t.rot[0 + i] * t.omega[0] + t.rot[3 + i] * t.omega[1] + t.rot[6 + i] * t.omega[2];
        dwb[i] = t.rot[0 + i] * t.domega[0] + t.rot[3 + i] * t.domega[1] + t.rot[6 + i] * t.domega[2];
    }
    slosh_excitation e;
    slosh_real eta;
    if (slosh_excitation_from_matrix(&e, out->acceleration, t.rot, wb, dwb, c->cfg.container.gravity) == SLOSH_OK &&
        slosh_multirate_step(&c->pmd, &e) == SLOSH_OK && slosh_multirate_height(&c->pmd, &eta, NULL) == SLOSH_OK)
        c->eta_pmd = eta;
    else
        flags |= SLOSH_CTRL_ESTIMATOR_FAULT;
    if (slosh_multirate_step(&c->pen, &e) == SLOSH_OK && slosh_multirate_height(&c->pen, &eta, NULL) == SLOSH_OK)
        c->eta_pen = eta;
    else
        flags |= SLOSH_CTRL_ESTIMATOR_FAULT;
    out->eta_pmd = c->eta_pmd;
    out->eta_pen = c->eta_pen;
    flags |= height_flags(c);
    if (slosh_planner_moving(&c->lin) || slosh_planner_moving(&c->rot) || slosh_law_player_active(&c->law) ||
        c->start_pending[0] || c->start_pending[1])
        flags |= SLOSH_CTRL_MOVING;
    out->flags = flags;
    out->lin_active = c->lin.active;
    out->rot_active = c->rot.active;
    c->ticks++;
    return sp_status;
}

slosh_status slosh_ctrl_stop_setpoint(const slosh_ctrl *c, slosh_setpoint *out)
{
    if (c == NULL || out == NULL) return SLOSH_E_NULL;
    if (!c->ready) return SLOSH_E_STATE;
    if (slosh_law_player_active(&c->law)) { /* the target is where the law is: it brakes on its own path */
        for (int i = 0; i < 3; ++i) out->target[i] = c->law.last.p[i];
        out->gamma = c->law.last.p[3];
        out->lin = c->lin.active;
        out->rot = c->rot.active;
        out->tilt = c->tilt_active;
        return SLOSH_OK;
    }
    /* Where the rotation centre stops when braking at the acceleration limit
     * from its current velocity: x + v |v| / (2 a), inside the workspace. */
    const slosh_fir *lf = &c->lin.fir;
    slosh_real v2 = SLOSH_R(0);
    for (int i = 0; i < 3; ++i) v2 += lf->out[1][i] * lf->out[1][i];
    const slosh_real k = slosh_sqrt(v2) / (SLOSH_R(2) * c->lin.active.acc);
    for (int i = 0; i < 3; ++i) {
        slosh_real x = lf->out[0][i] + k * lf->out[1][i];
        if (x < c->cfg.workspace_min[i]) x = c->cfg.workspace_min[i];
        if (x > c->cfg.workspace_max[i]) x = c->cfg.workspace_max[i];
        out->target[i] = x;
    }
    const slosh_real w = c->rot.fir.out[1][0];
    slosh_real g = c->rot.fir.out[0][0] + w * slosh_fabs(w) / (SLOSH_R(2) * c->rot.active.acc);
    if (g > c->cfg.gamma_max) g = c->cfg.gamma_max;
    if (g < -c->cfg.gamma_max) g = -c->cfg.gamma_max;
    out->gamma = g;
    out->lin = c->lin.active;
    out->rot = c->rot.active;
    out->tilt = c->tilt_active;
    return SLOSH_OK;
}

slosh_status slosh_ctrl_rest_output(const slosh_ctrl *c, slosh_ctrl_output *out)
{
    if (c == NULL || out == NULL) return SLOSH_E_NULL;
    if (!c->ready) return SLOSH_E_STATE;
    /* At rest both laws give R = Rz(gamma); the base centre is d below the rotation centre. */
    const slosh_real gam = c->rot.fir.out[0][0], d = c->centre_height;
    for (int i = 0; i < 4; ++i) out->quat[i] = SLOSH_R(0);
    slosh_sincos(SLOSH_R(0.5) * gam, &out->quat[3], &out->quat[0]);
    slosh_rotation_from_quat(out->quat, out->rot);
    for (int i = 0; i < 3; ++i) {
        out->centre[i] = out->position[i] = c->lin.fir.out[0][i];
        out->velocity[i] = out->acceleration[i] = out->omega[i] = out->domega[i] = SLOSH_R(0);
        out->centre_vel[i] = out->centre_acc[i] = SLOSH_R(0);
    }
    out->position[2] -= d;
    out->gamma = gam;
    out->dgamma = out->ddgamma = SLOSH_R(0);
    out->tilt = SLOSH_R(0);
    out->eta_pmd = c->eta_pmd;
    out->eta_pen = c->eta_pen;
    out->flags = height_flags(c);
    out->lin_active = c->lin.active;
    out->rot_active = c->rot.active;
    return SLOSH_OK;
}

const slosh_planner *slosh_ctrl_planner(const slosh_ctrl *c, int rotation)
{
    if (c == NULL) return NULL;
    return rotation ? &c->rot : &c->lin;
}
