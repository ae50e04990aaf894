/* slosh_qdesign.c - fixed-point scaling designed from the float model (see header). */
#include "slosh/slosh_qdesign.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "slosh/slosh_rotation.h"

#if !(defined(SLOSH_REAL_DOUBLE) && SLOSH_REAL_DOUBLE)
#error "slosh_qdesign.c is a host tool: build it with SLOSH_REAL_DOUBLE=1"
#endif

slosh_status slosh_qdesign_from_real(double v, int frac_bits, int32_t *out)
{
    if (out == NULL) return SLOSH_E_NULL;
    if (!isfinite(v)) return SLOSH_E_NONFINITE;
    const double x = nearbyint(ldexp(v, frac_bits));
    if (!(fabs(x) <= (double)SLOSH_Q31_RANGE_LIMIT)) return SLOSH_E_RANGE;
    *out = (int32_t)x;
    return SLOSH_OK;
}

/* Height-map factor of mode n in R units (slosh_height_q31.h from slosh_height.h). */
static double height_gain(const slosh_params *p, int n, slosh_height_formula f)
{
    const slosh_mode_params *m = &p->mode[n];
    const double R = p->container.radius, h = p->container.fill_height, g = p->container.gravity;
    const double xi2m1 = m->xi * m->xi - 1.0;
    switch (f) {
    case SLOSH_HEIGHT_PMSD: return 2.0 * R * m->omega * m->omega / (g * xi2m1);
    case SLOSH_HEIGHT_NL: return m->xi * m->xi * h * m->mass / (p->liquid_mass * R);
    case SLOSH_HEIGHT_L:
    case SLOSH_HEIGHT_LP: return 4.0 * h * m->mass / (p->liquid_mass * R);
    case SLOSH_HEIGHT_PEN_TAN:
    case SLOSH_HEIGHT_PEN_TAN_XY: return 1.0;
    case SLOSH_HEIGHT_PEN_RAD:
    case SLOSH_HEIGHT_PEN_VERT: return 2.0 / xi2m1;
    case SLOSH_HEIGHT_FORMULA_INT32: break;
    }
    return 0.0;
}

slosh_status slosh_qdesign_estimator(const slosh_params *p, const slosh_estimator_config *cfg, double dt,
                                        const slosh_qdesign_bounds *b, slosh_estimator_q31_config *out,
                                        slosh_qdesign_units *units)
{
    if (p == NULL || cfg == NULL || b == NULL || out == NULL || units == NULL) return SLOSH_E_NULL;
    if (!isfinite(dt) || !isfinite(b->max_specific_force) || !isfinite(b->max_omega) || !isfinite(b->max_domega))
        return SLOSH_E_NONFINITE;
    if (!(dt > 0) || !(b->max_specific_force > 0) || b->max_omega < 0 || b->max_domega < 0) return SLOSH_E_RANGE;
    if (cfg->model != SLOSH_MODEL_PMD && cfg->model != SLOSH_MODEL_PEN) return SLOSH_E_UNSUPPORTED;
    slosh_status st = slosh_height_check(cfg->model, cfg->formula);
    if (st != SLOSH_OK) return st;
    if (p->n_modes < 1 || p->n_modes > SLOSH_MAX_MODES) return SLOSH_E_RANGE;

    const double R = p->container.radius;
    /* Time unit: the step is 2^-m units, 1/tau the power-of-two neighbour of omega_1. */
    const double steps_per_rad = 1.0 / (p->mode[0].omega * dt);
    int m = (int)lround(log2(steps_per_rad));
    if (m < 0) m = 0;
    if (m > 24) return SLOSH_E_RANGE;
    const double tau = ldexp(dt, m);

    /* Constants in (R, tau) units and the largest magnitudes to represent: the
     * excitation bounds (already worst cases) and the constants and state scales. */
    double length[SLOSH_MAX_MODES], offset[SLOSH_MAX_MODES], damping[SLOSH_MAX_MODES], gain[SLOSH_MAX_MODES];
    double input = b->max_specific_force * tau * tau / R;
    if (b->max_omega * tau > input) input = b->max_omega * tau;
    if (b->max_domega * tau * tau > input) input = b->max_domega * tau * tau;
    double largest = 0;
    for (int n = 0; n < p->n_modes; ++n) {
        slosh_mode_model mm;
        st = slosh_mode_model_init(&mm, p, n, cfg->model, 0.0, 1);
        if (st != SLOSH_OK) return st;
        length[n] = mm.length / R;
        offset[n] = mm.offset / R;
        damping[n] = 2.0 * mm.zeta * mm.omega * tau;
        gain[n] = height_gain(p, n, cfg->formula);
        /* the mass position (pivot height c0 + l), 1/l, a mode swinging at omega_n with amplitude ~ R */
        const double cand[5] = {offset[n] + 2.0 * length[n], 1.0 / length[n], damping[n], gain[n],
                                mm.omega * tau};
        for (int i = 0; i < 5; ++i)
            if (cand[i] > largest) largest = cand[i];
    }
    const double vortex = R / (4.0 * p->container.gravity * tau * tau);
    if (cfg->formula == SLOSH_HEIGHT_LP && vortex > largest) largest = vortex;
    if (!(largest > 0) || !isfinite(largest) || !isfinite(input)) return SLOSH_E_RANGE;
    /* F is fixed at compile time: each magnitude times its headroom must fit 2^30 raw. */
    const int F = SLOSH_Q31_FRAC;
    if (SLOSH_Q31_DESIGN_HEADROOM * largest > ldexp(1.0, 30 - F) ||
        SLOSH_Q31_INPUT_HEADROOM * input > ldexp(1.0, 30 - F))
        return SLOSH_E_RANGE;

    slosh_estimator_q31_config c;
    c.model = cfg->model;
    c.formula = cfg->formula;
    c.fmt.frac_bits = F;
    /* binary angle per raw radian: 2^(31 - F) / pi, as a multiplier in [2^29, 2^30) and a shift */
    const double per_raw = ldexp(1.0, 31 - F) / 3.14159265358979323846;
    int shift = 0;
    while (ldexp(per_raw, shift + 1) < ldexp(1.0, 30)) ++shift;
    c.fmt.rad_to_angle = (int32_t)nearbyint(ldexp(per_raw, shift));
    c.fmt.rad_to_angle_shift = shift;
    c.step_shift = m;
    c.n_modes = p->n_modes;
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) {
        slosh_mode_q31 *q = &c.mode[n];
        q->length = q->inv_length = q->offset = q->damping = q->height_gain = 0;
        if (n >= p->n_modes) continue;
        const double vals[5] = {length[n], 1.0 / length[n], offset[n], damping[n], gain[n]};
        int32_t *dst[5] = {&q->length, &q->inv_length, &q->offset, &q->damping, &q->height_gain};
        for (int i = 0; i < 5; ++i) {
            st = slosh_qdesign_from_real(vals[i], F, dst[i]);
            if (st != SLOSH_OK) return st;
        }
        /* a length that rounds to nothing cannot be resolved */
        if (q->length < 1024) return SLOSH_E_RANGE;
    }
    c.vortex_gain = 0;
    if (cfg->formula == SLOSH_HEIGHT_LP) {
        st = slosh_qdesign_from_real(vortex, F, &c.vortex_gain);
        if (st != SLOSH_OK) return st;
    }
    *out = c;
    units->frac_bits = F;
    units->length = R;
    units->time = tau;
    return SLOSH_OK;
}

slosh_status slosh_qdesign_excitation(const slosh_qdesign_units *u, const slosh_excitation *e,
                                            slosh_excitation_q31 *out)
{
    if (u == NULL || e == NULL || out == NULL) return SLOSH_E_NULL;
    const double acc_unit = u->length / (u->time * u->time), rate_unit = 1.0 / u->time;
    slosh_excitation_q31 r;
    for (int i = 0; i < 3; ++i) {
        slosh_status st = slosh_qdesign_from_real(e->f[i] / acc_unit, u->frac_bits, &r.f[i]);
        if (st == SLOSH_OK) st = slosh_qdesign_from_real(e->w[i] / rate_unit, u->frac_bits, &r.w[i]);
        if (st == SLOSH_OK) st = slosh_qdesign_from_real(e->dw[i] / (rate_unit * rate_unit), u->frac_bits, &r.dw[i]);
        if (st != SLOSH_OK) return st;
    }
    *out = r;
    return SLOSH_OK;
}

double slosh_qdesign_length_to_m(const slosh_qdesign_units *u, int32_t raw) { return ldexp((double)raw, -u->frac_bits) * u->length; }

double slosh_qdesign_state_to_real(const slosh_qdesign_units *u, slosh_model_kind kind, int32_t raw, int rate)
{
    double v = ldexp((double)raw, -u->frac_bits);
    if (kind != SLOSH_MODEL_PEN) v *= u->length;
    if (rate) v /= u->time;
    return v;
}

slosh_status slosh_qdesign_fir(double dt, const double *bound, int n_levels, slosh_fir_q31_format *out)
{
    if (bound == NULL || out == NULL) return SLOSH_E_NULL;
    if (!isfinite(dt)) return SLOSH_E_NONFINITE;
    if (!(dt > 0) || n_levels < 1 || n_levels > SLOSH_FIR_Q31_MAX_STAGES + 1) return SLOSH_E_RANGE;
    slosh_fir_q31_format f;
    for (int k = 0; k <= SLOSH_FIR_Q31_MAX_STAGES; ++k) f.level_shift[k] = 0;
    for (int k = 0; k < n_levels; ++k) {
        if (!isfinite(bound[k])) return SLOSH_E_NONFINITE;
        if (!(bound[k] > 0)) return SLOSH_E_RANGE;
        const double bits = floor(31.0 - log2(SLOSH_Q31_FIR_HEADROOM * bound[k]));
        if (bits < 0 || bits > 40) return SLOSH_E_RANGE;
        f.level_shift[k] = (int)bits;
    }
    for (int k = n_levels; k <= SLOSH_FIR_Q31_MAX_STAGES; ++k) f.level_shift[k] = f.level_shift[n_levels - 1];
    const double rate = 1.0 / dt;
    int shift = 0;
    while (shift < 31 && ldexp(rate, shift + 1) < 4294967295.0) ++shift;
    const double mant = nearbyint(ldexp(rate, shift));
    if (!(mant >= 1.0) || mant > 4294967295.0) return SLOSH_E_RANGE;
    f.rate_mul = (uint32_t)mant;
    f.rate_shift = shift;
    *out = f;
    return SLOSH_OK;
}

int32_t slosh_qdesign_quantize(double v, int shift)
{
    if (isnan(v)) return 0;
    const double x = nearbyint(ldexp(v, shift));
    if (x >= 2147483647.0) return INT32_MAX;
    if (x <= -2147483648.0) return INT32_MIN;
    return (int32_t)x;
}

slosh_status slosh_qdesign_tilt(const slosh_fir_q31_format *lin, const slosh_fir_q31_format *rot, double g,
                                   double beta_max, double max_omega, double max_domega,
                                   slosh_tilt_q31_format *out)
{
    if (lin == NULL || rot == NULL || out == NULL) return SLOSH_E_NULL;
    if (!isfinite(g) || !isfinite(beta_max) || !isfinite(max_omega) || !isfinite(max_domega)) return SLOSH_E_NONFINITE;
    if (!(g > 0) || !(beta_max > 0) || !(beta_max < 0.5 * 3.14159265358979323846) || !(max_omega > 0) ||
        !(max_domega > 0))
        return SLOSH_E_RANGE;
    slosh_tilt_q31_format f;
    f.acc_shift = lin->level_shift[2];
    f.jerk_shift = lin->level_shift[3];
    f.snap_shift = lin->level_shift[4];
    f.gamma_shift = rot->level_shift[0];
    f.dgamma_shift = rot->level_shift[1];
    f.ddgamma_shift = rot->level_shift[2];
    f.omega_shift = (int)floor(31.0 - log2(SLOSH_Q31_FIR_HEADROOM * max_omega));
    f.domega_shift = (int)floor(31.0 - log2(SLOSH_Q31_FIR_HEADROOM * max_domega));
    if (f.omega_shift > 40) f.omega_shift = 40;
    if (f.domega_shift > 40) f.domega_shift = 40;
    if (f.omega_shift < 0 || f.domega_shift < 0) return SLOSH_E_RANGE;
    const double graw = nearbyint(ldexp(g, f.acc_shift));
    if (!(graw < 1073741824.0)) return SLOSH_E_RANGE; /* g must leave room for the acceleration */
    f.gravity = (int32_t)graw;
    f.beta_max = (slosh_angle)nearbyint(beta_max / 3.14159265358979323846 * 2147483648.0);
    /* binary angle of gamma/2 per raw gamma: 2^(31 - gamma_shift) / (2 pi), mantissa in [2^29, 2^30) */
    const double per_raw = ldexp(1.0, 31 - f.gamma_shift) / (2.0 * 3.14159265358979323846);
    int shift = 0;
    while (ldexp(per_raw, shift + 1) < ldexp(1.0, 30) && shift < 62) ++shift;
    f.gamma_to_angle = (int32_t)nearbyint(ldexp(per_raw, shift));
    f.gamma_to_angle_shift = shift;
    *out = f;
    return SLOSH_OK;
}

slosh_limits_q31 slosh_qdesign_limits(const slosh_limits *l, const slosh_fir_q31_format *fmt)
{
    slosh_limits_q31 q;
    q.vel = slosh_qdesign_quantize(l->vel, fmt->level_shift[1]);
    q.acc = slosh_qdesign_quantize(l->acc, fmt->level_shift[2]);
    q.jerk = slosh_qdesign_quantize(l->jerk, fmt->level_shift[3]);
    q.snap = slosh_qdesign_quantize(l->snap, fmt->level_shift[4]);
    return q;
}

void slosh_qdesign_setpoint(const slosh_setpoint *sp, const slosh_ctrl_q31_config *c, slosh_setpoint_q31 *out)
{
    for (int i = 0; i < 3; ++i) out->target[i] = slosh_qdesign_quantize(sp->target[i], c->lin_fmt.level_shift[0]);
    out->gamma = slosh_qdesign_quantize(sp->gamma, c->rot_fmt.level_shift[0]);
    out->lin = slosh_qdesign_limits(&sp->lin, &c->lin_fmt);
    out->rot = slosh_qdesign_limits(&sp->rot, &c->rot_fmt);
    out->tilt = sp->tilt;
}

static void limits_to_real(const slosh_limits_q31 *q, const slosh_fir_q31_format *f, slosh_limits *out)
{
    out->vel = ldexp((double)q->vel, -f->level_shift[1]);
    out->acc = ldexp((double)q->acc, -f->level_shift[2]);
    out->jerk = ldexp((double)q->jerk, -f->level_shift[3]);
    out->snap = ldexp((double)q->snap, -f->level_shift[4]);
}

void slosh_qdesign_output_to_real(const slosh_ctrl_q31_config *c, const slosh_ctrl_q31_output *q,
                                  slosh_ctrl_output *out)
{
    const int *L = c->lin_fmt.level_shift;
    const int *G = c->rot_fmt.level_shift;
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 3; ++i) {
        out->position[i] = ldexp((double)q->position[i], -L[0]);
        out->velocity[i] = ldexp((double)q->velocity[i], -L[1]);
        out->acceleration[i] = ldexp((double)q->acceleration[i], -L[2]);
        out->omega[i] = ldexp((double)q->omega[i], -c->tilt.omega_shift);
        out->domega[i] = ldexp((double)q->domega[i], -c->tilt.domega_shift);
        out->centre[i] = ldexp((double)q->centre[i], -L[0]);
        out->centre_vel[i] = ldexp((double)q->centre_vel[i], -L[1]);
        out->centre_acc[i] = ldexp((double)q->centre_acc[i], -L[2]);
    }
    for (int i = 0; i < 4; ++i) out->quat[i] = ldexp((double)q->quat[i], -30);
    slosh_rotation_from_quat(out->quat, out->rot);
    out->gamma = ldexp((double)q->gamma, -G[0]);
    out->dgamma = ldexp((double)q->dgamma, -G[1]);
    out->ddgamma = ldexp((double)q->ddgamma, -G[2]);
    out->tilt = (double)q->tilt * 3.14159265358979323846 / 2147483648.0;
    out->eta_pmd = ldexp((double)q->eta_pmd, -L[0]);
    out->eta_pen = ldexp((double)q->eta_pen, -L[0]);
    out->flags = q->flags;
    limits_to_real(&q->lin_active, &c->lin_fmt, &out->lin_active);
    limits_to_real(&q->rot_active, &c->rot_fmt, &out->rot_active);
}

/* factor = mul / 2^shift with mul in [2^29, 2^30) (or smaller at shift 0). */
static slosh_status mul_shift(double factor, int32_t *mul, int *shift)
{
    if (!isfinite(factor) || !(factor > 0)) return SLOSH_E_RANGE;
    int s = 0;
    while (ldexp(factor, s + 1) < ldexp(1.0, 30) && s < 62) ++s;
    const double m = nearbyint(ldexp(factor, s));
    if (!(m >= 1.0) || m >= 2147483647.0) return SLOSH_E_RANGE;
    *mul = (int32_t)m;
    *shift = s;
    return SLOSH_OK;
}

static slosh_status design_link(const slosh_qdesign_units *u, const slosh_fir_q31_format *lin, const slosh_tilt_q31_format *t,
                                slosh_ctrl_q31_estimator_link *l)
{
    const int F = u->frac_bits;
    const double tau = u->time, R = u->length;
    slosh_status st = mul_shift(tau * tau / R * ldexp(1.0, F - lin->level_shift[2]), &l->f_mul, &l->f_shift);
    if (st == SLOSH_OK) st = mul_shift(tau * ldexp(1.0, F - t->omega_shift), &l->w_mul, &l->w_shift);
    if (st == SLOSH_OK) st = mul_shift(tau * tau * ldexp(1.0, F - t->domega_shift), &l->dw_mul, &l->dw_shift);
    if (st == SLOSH_OK) st = mul_shift(R * ldexp(1.0, lin->level_shift[0] - F), &l->eta_mul, &l->eta_shift);
    return st;
}

slosh_status slosh_qdesign_ctrl(const slosh_ctrl_config *cfg, const slosh_limits *lin_ceiling,
                                   const slosh_limits *rot_ceiling, slosh_ctrl_q31_config *out)
{
    if (cfg == NULL || out == NULL) return SLOSH_E_NULL;
    /* The float controller validates the configuration (and gives the parameters);
     * its 160 KB of FIR buffers sit on the stack of this host-only function. */
    slosh_ctrl probe;
    slosh_status st = slosh_ctrl_init(&probe, cfg);
    if (st != SLOSH_OK) return st;
    const slosh_params *p = &probe.params;
    const double g = cfg->container.gravity, dt = cfg->dt;
    slosh_limits lc = cfg->lin, rc = cfg->rot;
    lc.vel *= 2; lc.acc *= 2; lc.jerk *= 2; lc.snap *= 2;
    rc.vel *= 2; rc.acc *= 2; rc.jerk *= 2; rc.snap *= 2;
    if (lin_ceiling != NULL) lc = *lin_ceiling;
    if (rot_ceiling != NULL) rc = *rot_ceiling;
    if (slosh_limits_check(&lc) != SLOSH_OK || slosh_limits_check(&rc) != SLOSH_OK) return SLOSH_E_RANGE;
    if (cfg->lin_order == 4 && !(lc.snap > 0)) return SLOSH_E_RANGE;
    const double a_tilt = g * sin(cfg->tilt_max);
    if (lc.acc > a_tilt) lc.acc = a_tilt; /* setpoints beyond it are rejected anyway */

    slosh_ctrl_q31_config c;
    /* translation levels */
    const double zero_T = cfg->zero_mode_periods * 2.0 * 3.14159265358979323846 / p->mode[0].omega;
    int zero_len = 0;
    if (cfg->zero_mode_periods > 0) {
        const double samples = zero_T / dt;
        zero_len = (int)(samples - 1e-4);
        if ((double)zero_len < samples - 1e-4) ++zero_len;
        if (zero_len < 1) zero_len = 1;
    }
    double ext = 0, diag2 = 0;
    for (int i = 0; i < 3; ++i) {
        const double lo = fabs(cfg->workspace_min[i]), hi = fabs(cfg->workspace_max[i]);
        if (lo > ext) ext = lo;
        if (hi > ext) ext = hi;
        diag2 += (cfg->workspace_max[i] - cfg->workspace_min[i]) * (cfg->workspace_max[i] - cfg->workspace_min[i]);
    }
    const double d = cfg->centre_at_pendulum ? 0.5 * cfg->container.fill_height + p->mode[0].height : cfg->centre_height;
    double lin_bound[SLOSH_FIR_Q31_MAX_STAGES + 1];
    const double lim_c[4] = {lc.vel, lc.acc, lc.jerk, lc.snap};
    int nl = 1;
    lin_bound[0] = fmax(sqrt(diag2), ext + d) + d;
    for (int k = 0; k < cfg->lin_order; ++k) lin_bound[nl++] = 2.0 * lim_c[k] + (k == 1 ? g : 0.0);
    if (zero_len > 0) {
        lin_bound[nl] = lin_bound[nl - 1] / (zero_len * dt);
        ++nl;
    }
    if ((st = slosh_qdesign_fir(dt, lin_bound, nl, &c.lin_fmt)) != SLOSH_OK) return st;
    /* rotation levels (order 3, no extra stage) */
    const double rot_bound[4] = {cfg->gamma_max * 1.01, 2.0 * rc.vel, 2.0 * rc.acc, 2.0 * rc.jerk};
    if ((st = slosh_qdesign_fir(dt, rot_bound, 4, &c.rot_fmt)) != SLOSH_OK) return st;
    c.lin_order = cfg->lin_order;
    c.lin_zero_len = zero_len;
    const int s0 = c.lin_fmt.level_shift[0];
    for (int i = 0; i < 3; ++i) {
        c.workspace_min[i] = slosh_qdesign_quantize(cfg->workspace_min[i], s0);
        c.workspace_max[i] = slosh_qdesign_quantize(cfg->workspace_max[i], s0);
        c.initial_position[i] = slosh_qdesign_quantize(cfg->initial_position[i], s0);
    }
    c.gamma_max = slosh_qdesign_quantize(cfg->gamma_max, c.rot_fmt.level_shift[0]);
    c.initial_gamma = slosh_qdesign_quantize(cfg->initial_gamma, c.rot_fmt.level_shift[0]);
    c.lin_ceiling = slosh_qdesign_limits(&lc, &c.lin_fmt);
    c.rot_ceiling = slosh_qdesign_limits(&rc, &c.rot_fmt);
    c.lin = slosh_qdesign_limits(&cfg->lin, &c.lin_fmt);
    c.rot = slosh_qdesign_limits(&cfg->rot, &c.rot_fmt);
    c.tilt_acc_limit = (int32_t)floor(ldexp(a_tilt, c.lin_fmt.level_shift[2]));
    c.centre_height = slosh_qdesign_quantize(d, s0);
    c.eta_limit = slosh_qdesign_quantize(slosh_height_limit(p, cfg->rim_height), s0);
    /* tilt law: |f| >= g - a_max; rates from jerk/|f| and snap/|f| */
    const double f_min = g - lc.acc;
    if (!(f_min > 0)) return SLOSH_E_RANGE;
    const double jn = lin_bound[3] / f_min, sn = (nl > 4 ? lin_bound[4] : 0.0) / f_min;
    const double max_w = 2.0 * jn + 2.0 * rc.vel;
    const double max_dw = sn + 3.0 * jn * jn + 2.0 * rc.acc + 2.0 * rc.vel * jn;
    if ((st = slosh_qdesign_tilt(&c.lin_fmt, &c.rot_fmt, g, cfg->tilt_max, max_w, max_dw, &c.tilt)) != SLOSH_OK)
        return st;
    /* estimators: PMD N = 3 (PMSD heights) and PEN N = 1 (PEN-tan) */
    const slosh_qdesign_bounds eb = {g + lin_bound[2] + max_dw * d + max_w * max_w * d, max_w, max_dw};
    const slosh_estimator_config pmd = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
    const slosh_estimator_config pen = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0, 1};
    slosh_params p1 = *p;
    p1.n_modes = 1;
    slosh_qdesign_units u_pmd, u_pen;
    if ((st = slosh_qdesign_estimator(p, &pmd, dt, &eb, &c.pmd, &u_pmd)) != SLOSH_OK) return st;
    if ((st = slosh_qdesign_estimator(&p1, &pen, dt, &eb, &c.pen, &u_pen)) != SLOSH_OK) return st;
    if ((st = design_link(&u_pmd, &c.lin_fmt, &c.tilt, &c.pmd_link)) != SLOSH_OK) return st;
    if ((st = design_link(&u_pen, &c.lin_fmt, &c.tilt, &c.pen_link)) != SLOSH_OK) return st;
    /* the PMD estimator's preset: its liquid rotation and calibrated terms for c.pmd's units */
    slosh_liquid_config liquid;
    slosh_calibration cal;
    if ((st = slosh_ctrl_estimator_terms(cfg->estimator, &liquid, &cal)) != SLOSH_OK) return st;
    c.estimator = cfg->estimator;
    if ((st = slosh_qdesign_liquid(p, &liquid, &c.pmd, &u_pmd, &c.pmd_liquid)) != SLOSH_OK) return st;
    if ((st = slosh_qdesign_calibration(p, &pmd, &cal, &c.pmd, &u_pmd, &c.pmd_cal)) != SLOSH_OK) return st;
    *out = c;
    return SLOSH_OK;
}

/* f = mul / 2^shift with mul in [2^31, 2^32): SLOSH_E_RANGE when shift leaves 0..62. */
static slosh_status factor(double f, uint32_t *mul, int *shift)
{
    if (!isfinite(f) || !(f > 0)) return SLOSH_E_RANGE;
    int e;
    frexp(f, &e); /* f = m 2^e, m in [0.5, 1) */
    int s = 32 - e;
    double m = nearbyint(ldexp(f, s));
    if (m >= 4294967296.0) {
        --s;
        m = nearbyint(ldexp(f, s));
    }
    if (s < 0 || s > 62) return SLOSH_E_RANGE;
    *mul = (uint32_t)m;
    *shift = s;
    return SLOSH_OK;
}

static int fits32(double x) { return isfinite(x) && fabs(x) < 2147483647.0; }

slosh_status slosh_qdesign_law(const slosh_law *law, const slosh_ctrl_q31_config *c, const slosh_limits *brake_lin,
                               const slosh_limits *brake_rot, slosh_law_q31 *out, slosh_law_q31_knot *knots,
                               size_t capacity)
{
    if (law == NULL || c == NULL || brake_lin == NULL || brake_rot == NULL || out == NULL || knots == NULL)
        return SLOSH_E_NULL;
    slosh_law_bounds b;
    slosh_status st = slosh_law_check(law, &b);
    if (st != SLOSH_OK) return st;
    if ((size_t)law->n_seg + 1 > capacity) return SLOSH_E_RANGE;
    slosh_law_q31 q;
    memset(&q, 0, sizeof q);
    q.seg_sub = law->seg_sub;
    q.n_seg = law->n_seg;
    const int *L = c->lin_fmt.level_shift, *G = c->rot_fmt.level_shift;
    for (int i = 0; i < 5; ++i) q.lin_shift[i] = L[i];
    for (int i = 0; i < 4; ++i) q.rot_shift[i] = G[i];
    const double h = (double)law->seg_sub * law->dt / (double)(1 << SLOSH_LAW_SUB_BITS);
    for (int part = 0; part < 2; ++part) {
        const int *S = part == 0 ? L : G;
        const int n_out = part == 0 ? 4 : 3;
        if ((st = factor(ldexp(h, S[0] + SLOSH_LAW_Q31_FINE - S[1]), &q.hv_mul[part], &q.hv_shift[part])) != SLOSH_OK ||
            (st = factor(ldexp(h * h, S[0] + SLOSH_LAW_Q31_FINE - S[2]), &q.hha_mul[part], &q.hha_shift[part])) !=
                SLOSH_OK)
            return st;
        for (int k = 1; k <= 4; ++k) {
            if (k > n_out) {
                q.out_mul[part][k - 1] = 1u;
                q.out_shift[part][k - 1] = 0;
                continue;
            }
            const double f = ldexp(1.0, S[k] - S[0] - SLOSH_LAW_Q31_FINE) / (2.0 * pow(h, (double)k));
            if ((st = factor(f, &q.out_mul[part][k - 1], &q.out_shift[part][k - 1])) != SLOSH_OK) return st;
        }
    }
    for (int32_t i = 0; i <= law->n_seg; ++i) {
        const slosh_law_knot *k = &law->knots[i];
        for (int j = 0; j < 4; ++j) {
            const int *S = j < 3 ? L : G;
            const double p = nearbyint(ldexp(k->p[j], S[0] + SLOSH_LAW_Q31_FINE));
            const double v = ldexp(k->v[j], S[1]), a = ldexp(k->a[j], S[2]);
            if (!(fabs(p) < 9.0e15) || !fits32(v) || !fits32(a)) return SLOSH_E_RANGE;
            knots[i].p[j] = (int64_t)p;
            knots[i].v[j] = slosh_qdesign_quantize(k->v[j], S[1]);
            knots[i].a[j] = slosh_qdesign_quantize(k->a[j], S[2]);
        }
    }
    q.brake_ticks = slosh_law_brake_ticks(law, &b, brake_lin, brake_rot);
    if (q.brake_ticks > 0) {
        q.brake_rho = (int32_t)nearbyint(ldexp((double)law->seg_sub / ((double)q.brake_ticks * 65536.0),
                                               SLOSH_LAW_Q31_TAU));
        q.brake_lin = slosh_qdesign_limits(brake_lin, &c->lin_fmt);
        q.brake_rot = slosh_qdesign_limits(brake_rot, &c->rot_fmt);
    }
    q.knots = knots;
    if ((st = slosh_law_q31_check(&q, L, G, NULL)) != SLOSH_OK) return st;
    *out = q;
    return SLOSH_OK;
}

void slosh_qdesign_law_sample_to_real(const slosh_ctrl_q31_config *c, const slosh_law_q31_sample *q,
                                      slosh_law_sample *out)
{
    for (int j = 0; j < 4; ++j) {
        const int *S = j < 3 ? c->lin_fmt.level_shift : c->rot_fmt.level_shift;
        out->p[j] = ldexp((double)q->p[j], -S[0]);
        out->v[j] = ldexp((double)q->v[j], -S[1]);
        out->a[j] = ldexp((double)q->a[j], -S[2]);
        out->j[j] = ldexp((double)q->j[j], -S[3]);
        out->s[j] = j < 3 ? ldexp((double)q->s[j], -S[4]) : 0.0;
    }
}

slosh_status slosh_qdesign_liquid(const slosh_params *p, const slosh_liquid_config *cfg,
                                  const slosh_estimator_q31_config *qc, const slosh_qdesign_units *units,
                                  slosh_liquid_q31 *out)
{
    if (p == NULL || cfg == NULL || qc == NULL || units == NULL || out == NULL) return SLOSH_E_NULL;
    const double h = ldexp(units->time, -qc->step_shift);
    slosh_liquid_model m;
    slosh_status st = slosh_liquid_model_init(&m, cfg, p, h);
    if (st != SLOSH_OK) return st;
    slosh_liquid_q31 r;
    r.rotation = cfg->rotation;
    r.vortex_gain = 0;
    if (cfg->rotation == SLOSH_LIQUID_NONE) {
        /* as the estimator's LP factor: R^2 w^2 / (4 g) in R units with w in 1/tau */
        const double vortex = p->container.radius / (4.0 * p->container.gravity * units->time * units->time);
        st = slosh_qdesign_from_real(vortex, units->frac_bits, &r.vortex_gain);
        if (st != SLOSH_OK) return st;
    }
    st = slosh_qdesign_from_real(m.rate * units->time, units->frac_bits, &r.rate);
    if (st != SLOSH_OK) return st;
    for (int i = 0; i < 2; ++i) {
        /* Q31 values in [0, 1]: 1 saturates to 1 - 2^-31 */
        const double v[3] = {m.decay[i], m.g1[i] / h, m.g2[i] / (h * h)};
        int32_t *dst[3] = {&r.decay[i], &r.g1[i], &r.g2[i]};
        for (int k = 0; k < 3; ++k) {
            if (!isfinite(v[k]) || v[k] < 0 || v[k] > 1) return SLOSH_E_RANGE;
            const double raw = nearbyint(ldexp(v[k], 31));
            *dst[k] = raw >= 2147483647.0 ? INT32_MAX : (int32_t)raw;
        }
    }
    *out = r;
    return SLOSH_OK;
}

slosh_status slosh_qdesign_calibration(const slosh_params *p, const slosh_estimator_config *cfg,
                                       const slosh_calibration *cal, const slosh_estimator_q31_config *qc,
                                       const slosh_qdesign_units *units, slosh_calibration_q31 *out)
{
    if (p == NULL || cfg == NULL || cal == NULL || qc == NULL || units == NULL || out == NULL) return SLOSH_E_NULL;
    slosh_status st = slosh_calibration_check(cal, cfg);
    if (st != SLOSH_OK) return st;
    if (qc->n_modes != p->n_modes) return SLOSH_E_RANGE;
    const int F = units->frac_bits;
    slosh_calibration_q31 r;
    slosh_calibration_q31_off(&r);
    /* damping in 1/tau: 2 zeta omega tau + 2 B |w_z| tau + 2 D g_n |q_d| tau / R, with
     * w_z in 1/tau and q_d in R/tau */
    if ((st = slosh_qdesign_from_real(2.0 * cal->spin_damping, F, &r.spin_gain)) != SLOSH_OK) return st;
    double share = 0;
    for (int n = 0; n < p->n_modes; ++n) {
        share += 2.0 / (p->mode[n].xi * p->mode[n].xi - 1.0);
        const double g = cal->drag_damping > 0 ? ldexp((double)qc->mode[n].height_gain, -F) : 0.0;
        if ((st = slosh_qdesign_from_real(2.0 * cal->drag_damping * g, F, &r.drag_gain[n])) != SLOSH_OK) return st;
    }
    r.static_correction = cal->static_correction;
    r.axis_heights = cal->axis_heights;
    if (cal->static_correction) {
        if ((st = slosh_qdesign_from_real(1.0 - share, F, &r.static_share)) != SLOSH_OK) return st;
        const double fz_min = 0.1 * p->container.gravity * units->time * units->time / units->length;
        if ((st = slosh_qdesign_from_real(fz_min, F, &r.fz_min)) != SLOSH_OK) return st;
        if (r.fz_min <= 0) return SLOSH_E_RANGE;
    }
    if ((st = slosh_qdesign_from_real(cal->height_gain, F, &r.height_gain)) != SLOSH_OK) return st;
    if (r.height_gain <= 0) return SLOSH_E_RANGE;
    if ((st = slosh_qdesign_from_real(cal->residual_height / units->length, F, &r.residual)) != SLOSH_OK) return st;
    *out = r;
    return SLOSH_OK;
}
