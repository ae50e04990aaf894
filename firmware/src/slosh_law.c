/* slosh_law.c - a precomputed motion law and its player (see header). */
#include "slosh/slosh_law.h"

#include <stddef.h>

#define SUB ((int64_t)1 << SLOSH_LAW_SUB_BITS)
/* Unit roundoff of slosh_real and a floor for positions near 0. */
#define LAW_EPS (sizeof(slosh_real) == sizeof(double) ? SLOSH_R(2.220446049250313e-16) : SLOSH_R(1.1920929e-7))
#define LAW_TINY SLOSH_R(1e-30)

/* Segment length [s]. */
static slosh_real seg_len(const slosh_law *law)
{
    return (slosh_real)law->seg_sub * (law->dt / (slosh_real)SUB);
}

int64_t slosh_law_end(const slosh_law *law)
{
    return law == NULL ? 0 : (int64_t)law->n_seg * (int64_t)law->seg_sub;
}

/* Segment-normalised data of one coordinate on a segment: the increment D and
 * V = h v, A = h^2 a at both ends, all in the units of the position. */
typedef struct {
    slosh_real d, v0, v1, a0, a1;
} seg_data;

static seg_data seg_of(const slosh_law_knot *k0, const slosh_law_knot *k1, int c, slosh_real h)
{
    seg_data s;
    (void)k1;
    s.d = k0->d[c];
    s.v0 = h * k0->v[c];
    s.v1 = h * k1->v[c];
    s.a0 = h * h * k0->a[c];
    s.a1 = h * h * k1->a[c];
    return s;
}

/* Bernstein control points b0..b5 of the quintic on [0, 1] (b0 = 0, b5 = D). */
static void bernstein(const seg_data *s, slosh_real b[6])
{
    b[0] = SLOSH_R(0);
    b[1] = s->v0 / SLOSH_R(5);
    b[2] = SLOSH_R(0.4) * s->v0 + s->a0 / SLOSH_R(20);
    b[3] = s->d - SLOSH_R(0.4) * s->v1 + s->a1 / SLOSH_R(20);
    b[4] = s->d - s->v1 / SLOSH_R(5);
    b[5] = s->d;
}

/* Control points of the k-th tau-derivative (k = 1..4): n!/(n-k)! Delta^k b, 6 - k of them. */
static void bernstein_deriv(const slosh_real b[6], int k, slosh_real out[5])
{
    slosh_real w[6];
    for (int i = 0; i < 6; ++i) w[i] = b[i];
    slosh_real f = SLOSH_R(1);
    for (int m = 0; m < k; ++m) {
        for (int i = 0; i < 5 - m; ++i) w[i] = w[i + 1] - w[i];
        f *= (slosh_real)(5 - m);
    }
    for (int i = 0; i < 6 - k; ++i) out[i] = f * w[i];
}

/* Knot i: finite, and its increment leads to the next knot's position (0 at the last). */
static slosh_status check_knot(const slosh_law *law, int32_t i)
{
    const slosh_law_knot *k = law->knots;
    for (int c = 0; c < 4; ++c)
        if (!slosh_isfinite(k[i].p[c]) || !slosh_isfinite(k[i].v[c]) || !slosh_isfinite(k[i].a[c]) ||
            !slosh_isfinite(k[i].d[c]))
            return SLOSH_E_NONFINITE;
    for (int c = 0; c < 4; ++c) {
        if (i == law->n_seg) {
            if (k[i].d[c] != SLOSH_R(0)) return SLOSH_E_RANGE;
            continue;
        }
        if (!slosh_isfinite(k[i + 1].p[c])) return SLOSH_E_NONFINITE;
        /* continuity: the increment leads to the next knot's position */
        const slosh_real gap = slosh_fabs(k[i].p[c] + k[i].d[c] - k[i + 1].p[c]);
        if (!(gap <= SLOSH_R(8) * LAW_EPS * (slosh_fabs(k[i].p[c]) + slosh_fabs(k[i + 1].p[c])) + LAW_TINY))
            return SLOSH_E_RANGE;
    }
    return SLOSH_OK;
}

/* Segment i's Bernstein control points into the running bounds. */
static void add_segment(const slosh_law *law, int32_t i, slosh_law_bounds *r)
{
    const slosh_law_knot *k = law->knots;
    const slosh_real h = seg_len(law);
    slosh_real inv_h[5];
    inv_h[0] = SLOSH_R(1);
    for (int d = 1; d < 5; ++d) inv_h[d] = inv_h[d - 1] / h;
    slosh_real cp[4][5][6]; /* [coordinate][derivative][control point] */
    for (int c = 0; c < 4; ++c) {
        const seg_data s = seg_of(&k[i], &k[i + 1], c, h);
        slosh_real bz[6];
        bernstein(&s, bz);
        for (int j = 0; j < 6; ++j) {
            cp[c][0][j] = bz[j];
            const slosh_real x = k[i].p[c] + bz[j];
            if (x < r->lo[c]) r->lo[c] = x;
            if (x > r->hi[c]) r->hi[c] = x;
        }
        for (int d = 1; d < 5; ++d) bernstein_deriv(bz, d, cp[c][d]);
    }
    for (int d = 1; d < 5; ++d) {
        slosh_real *bound_lin = d == 1 ? &r->vel[0] : d == 2 ? &r->acc[0] : d == 3 ? &r->jerk[0] : &r->snap[0];
        for (int j = 0; j < 6 - d; ++j) {
            const slosh_real n =
                slosh_sqrt(cp[0][d][j] * cp[0][d][j] + cp[1][d][j] * cp[1][d][j] + cp[2][d][j] * cp[2][d][j]) *
                inv_h[d];
            const slosh_real g = slosh_fabs(cp[3][d][j]) * inv_h[d];
            if (n > bound_lin[0]) bound_lin[0] = n;
            if (g > bound_lin[1]) bound_lin[1] = g;
        }
    }
}

slosh_status slosh_law_checker_start(slosh_law_checker *ck, const slosh_law *law)
{
    if (ck == NULL || law == NULL || law->knots == NULL) return SLOSH_E_NULL;
    if (!slosh_isfinite(law->dt)) return SLOSH_E_NONFINITE;
    if (!(law->dt > SLOSH_R(0)) || law->seg_sub < SLOSH_LAW_MIN_SEG_SUB || law->seg_sub > SLOSH_LAW_MAX_SEG_SUB ||
        law->n_seg < 1 || law->n_seg > SLOSH_LAW_MAX_SEGMENTS)
        return SLOSH_E_RANGE;
    const slosh_law_knot *k = law->knots;
    slosh_status st;
    if ((st = check_knot(law, law->n_seg)) != SLOSH_OK) return st;
    for (int c = 0; c < 4; ++c)
        if (!slosh_isfinite(k[0].p[c]) || !slosh_isfinite(k[0].v[c]) || !slosh_isfinite(k[0].a[c]))
            return SLOSH_E_NONFINITE;
    for (int c = 0; c < 4; ++c)
        if (k[0].v[c] != SLOSH_R(0) || k[0].a[c] != SLOSH_R(0) || k[law->n_seg].v[c] != SLOSH_R(0) ||
            k[law->n_seg].a[c] != SLOSH_R(0))
            return SLOSH_E_STATE;
    ck->law = law;
    ck->next = 0;
    slosh_law_bounds *r = &ck->bounds;
    for (int i = 0; i < 2; ++i) r->vel[i] = r->acc[i] = r->jerk[i] = r->snap[i] = SLOSH_R(0);
    for (int c = 0; c < 4; ++c) r->lo[c] = r->hi[c] = k[0].p[c];
    return SLOSH_OK;
}

int slosh_law_checker_run(slosh_law_checker *ck, int32_t segments, slosh_law_bounds *b)
{
    if (ck == NULL || ck->law == NULL) return SLOSH_E_NULL;
    const slosh_law *law = ck->law;
    for (int32_t m = 0; m < segments && ck->next < law->n_seg; ++m) {
        const slosh_status st = check_knot(law, ck->next);
        if (st != SLOSH_OK) {
            ck->law = NULL;
            return st;
        }
        add_segment(law, ck->next++, &ck->bounds);
    }
    if (ck->next < law->n_seg) return 1;
    const slosh_law_bounds *r = &ck->bounds;
    ck->law = NULL;
    for (int i = 0; i < 2; ++i)
        if (!slosh_isfinite(r->vel[i]) || !slosh_isfinite(r->acc[i]) || !slosh_isfinite(r->jerk[i]) ||
            !slosh_isfinite(r->snap[i]))
            return SLOSH_E_NONFINITE;
    for (int c = 0; c < 4; ++c)
        if (!slosh_isfinite(r->lo[c]) || !slosh_isfinite(r->hi[c])) return SLOSH_E_NONFINITE;
    if (b != NULL) *b = *r;
    return SLOSH_OK;
}

slosh_status slosh_law_check(const slosh_law *law, slosh_law_bounds *b)
{
    slosh_law_checker ck;
    const slosh_status st = slosh_law_checker_start(&ck, law);
    if (st != SLOSH_OK) return st;
    return (slosh_status)slosh_law_checker_run(&ck, SLOSH_LAW_MAX_SEGMENTS, b);
}

void slosh_law_eval(const slosh_law *law, int64_t sub, const slosh_law_rate *rate, slosh_law_sample *out)
{
    const int64_t end = slosh_law_end(law);
    if (sub < 0) sub = 0;
    if (sub > end) sub = end;
    int32_t j = (int32_t)(sub / law->seg_sub);
    if (j >= law->n_seg) j = law->n_seg - 1;
    const int64_t rem = sub - (int64_t)j * law->seg_sub; /* 0 .. seg_sub */
    const slosh_real tau = (slosh_real)rem / (slosh_real)law->seg_sub;
    const slosh_real h = seg_len(law);
    const slosh_law_rate own = {SLOSH_R(1), SLOSH_R(0), SLOSH_R(0), SLOSH_R(0)};
    const slosh_law_rate *q = rate != NULL ? rate : &own;
    const slosh_real r = q->r, r2 = r * r;
    const slosh_law_knot *k0 = &law->knots[j], *k1 = &law->knots[j + 1];
    const slosh_real ih = SLOSH_R(1) / h, ih2 = ih * ih, ih3 = ih2 * ih, ih4 = ih2 * ih2;
    for (int c = 0; c < 4; ++c) {
        const seg_data s = seg_of(k0, k1, c, h);
        const slosh_real c1 = s.v0, c2 = SLOSH_R(0.5) * s.a0;
        const slosh_real c3 = SLOSH_R(10) * s.d - SLOSH_R(6) * s.v0 - SLOSH_R(4) * s.v1 -
                              SLOSH_R(0.5) * (SLOSH_R(3) * s.a0 - s.a1);
        const slosh_real c4 = SLOSH_R(-15) * s.d + SLOSH_R(8) * s.v0 + SLOSH_R(7) * s.v1 +
                              SLOSH_R(0.5) * (SLOSH_R(3) * s.a0 - SLOSH_R(2) * s.a1);
        const slosh_real c5 =
            SLOSH_R(6) * s.d - SLOSH_R(3) * s.v0 - SLOSH_R(3) * s.v1 - SLOSH_R(0.5) * (s.a0 - s.a1);
        const slosh_real P = ((((c5 * tau + c4) * tau + c3) * tau + c2) * tau + c1) * tau;
        const slosh_real D1 =
            (((SLOSH_R(5) * c5 * tau + SLOSH_R(4) * c4) * tau + SLOSH_R(3) * c3) * tau + SLOSH_R(2) * c2) * tau + c1;
        const slosh_real D2 =
            ((SLOSH_R(20) * c5 * tau + SLOSH_R(12) * c4) * tau + SLOSH_R(6) * c3) * tau + SLOSH_R(2) * c2;
        const slosh_real D3 = (SLOSH_R(60) * c5 * tau + SLOSH_R(24) * c4) * tau + SLOSH_R(6) * c3;
        const slosh_real D4 = SLOSH_R(120) * c5 * tau + SLOSH_R(24) * c4;
        out->p[c] = k0->p[c] + P;
        out->v[c] = D1 * r * ih;
        out->a[c] = (D2 * r2 + D1 * q->q1) * ih2;
        out->j[c] = (D3 * r2 * r + SLOSH_R(3) * D2 * r * q->q1 + D1 * q->q2) * ih3;
        out->s[c] = (D4 * r2 * r2 + SLOSH_R(6) * D3 * r2 * q->q1 +
                     D2 * (SLOSH_R(3) * q->q1 * q->q1 + SLOSH_R(4) * r * q->q2) + D1 * q->q3) *
                    ih4;
    }
}

/* Shortest brake duration [s] for one part (bounds V, A, J; limits a, j); < 0 if none. */
static slosh_real brake_time(slosh_real V, slosh_real A, slosh_real J, slosh_real a, slosh_real j)
{
    if (!(A < a) || !(J < j)) return SLOSH_R(-1);
    const slosh_real ta = SLOSH_R(1.875) * V / (a - A);
    const slosh_real dj = j - J, b = SLOSH_R(5.625) * A;
    const slosh_real tj = (b + slosh_sqrt(b * b + SLOSH_R(4) * dj * SLOSH_R(5.7735027) * V)) / (SLOSH_R(2) * dj);
    return ta > tj ? ta : tj;
}

int32_t slosh_law_brake_ticks(const slosh_law *law, const slosh_law_bounds *b, const slosh_limits *lin,
                              const slosh_limits *rot)
{
    if (law == NULL || b == NULL || lin == NULL || rot == NULL) return 0;
    const slosh_real t0 = brake_time(b->vel[0], b->acc[0], b->jerk[0], lin->acc, lin->jerk);
    const slosh_real t1 = brake_time(b->vel[1], b->acc[1], b->jerk[1], rot->acc, rot->jerk);
    if (t0 < SLOSH_R(0) || t1 < SLOSH_R(0)) return 0;
    slosh_real t = t0 > t1 ? t0 : t1;
    const slosh_real tmin = SLOSH_R(4) * seg_len(law);
    if (t < tmin) t = tmin;
    const slosh_real n = t / law->dt;
    if (!(n < SLOSH_R(65536))) return 0;
    int32_t ticks = (int32_t)n;
    if ((slosh_real)ticks < n) ++ticks;
    return ticks;
}

void slosh_law_player_reset(slosh_law_player *p)
{
    if (p == NULL) return;
    p->law = NULL;
    p->time = p->brake_start = 0;
    p->brake_ticks = 0;
    p->brake_tick = -1;
    p->done = 0;
}

slosh_status slosh_law_player_start(slosh_law_player *p, const slosh_law *law, slosh_real dt,
                                    const slosh_limits *lin, const slosh_limits *rot, int check_snap)
{
    if (p == NULL || lin == NULL || rot == NULL) return SLOSH_E_NULL;
    slosh_law_bounds b;
    const slosh_status st = slosh_law_check(law, &b);
    if (st != SLOSH_OK) return st;
    return slosh_law_player_start_checked(p, law, &b, dt, lin, rot, check_snap);
}

slosh_status slosh_law_player_start_checked(slosh_law_player *p, const slosh_law *law, const slosh_law_bounds *bounds,
                                            slosh_real dt, const slosh_limits *lin, const slosh_limits *rot,
                                            int check_snap)
{
    if (p == NULL || law == NULL || bounds == NULL || lin == NULL || rot == NULL) return SLOSH_E_NULL;
    const slosh_law_bounds b = *bounds;
    if (!(slosh_fabs(law->dt - dt) <= SLOSH_R(1e-6) * dt)) return SLOSH_E_RANGE;
    if (b.vel[0] > lin->vel || b.acc[0] > lin->acc || b.jerk[0] > lin->jerk || b.vel[1] > rot->vel ||
        b.acc[1] > rot->acc || b.jerk[1] > rot->jerk || (check_snap && b.snap[0] > lin->snap))
        return SLOSH_E_RANGE;
    p->law = law;
    p->bounds = b;
    p->time = p->brake_start = 0;
    p->brake_ticks = slosh_law_brake_ticks(law, &b, lin, rot);
    p->brake_tick = -1;
    p->done = 0;
    slosh_law_eval(law, 0, NULL, &p->last);
    return SLOSH_OK;
}

int slosh_law_player_active(const slosh_law_player *p) { return p != NULL && p->law != NULL; }

void slosh_law_player_brake(slosh_law_player *p)
{
    if (!slosh_law_player_active(p) || p->brake_tick >= 0 || p->brake_ticks <= 0) return;
    /* A brake that lasts as long as the rest of the law: the law stops sooner on its own. */
    if (slosh_law_end(p->law) - p->time <= (int64_t)p->brake_ticks * SUB) return;
    p->brake_start = p->time;
    p->brake_tick = 0;
}

int slosh_law_player_step(slosh_law_player *p, slosh_law_sample *out)
{
    if (!slosh_law_player_active(p) || out == NULL) return SLOSH_E_STATE;
    const int64_t end = slosh_law_end(p->law);
    int rest = 0;
    if (p->brake_tick < 0) {
        p->time += SUB;
        if (p->time >= end) {
            p->time = end;
            rest = 1;
        }
        slosh_law_eval(p->law, p->time, NULL, out);
    } else {
        /* r = 1 - S(u), sigma = sigma_b + T_b (u - I(u)), I the integral of S. */
        const int32_t n = p->brake_ticks;
        p->brake_tick++;
        const slosh_real u = (slosh_real)p->brake_tick / (slosh_real)n, w = SLOSH_R(1) - u;
        const slosh_real S = u * u * u * (SLOSH_R(10) - SLOSH_R(15) * u + SLOSH_R(6) * u * u);
        const slosh_real S1 = SLOSH_R(30) * u * u * w * w;
        const slosh_real S2 = SLOSH_R(60) * u * w * (SLOSH_R(1) - SLOSH_R(2) * u);
        const slosh_real S3 = SLOSH_R(60) * (SLOSH_R(1) - SLOSH_R(6) * u + SLOSH_R(6) * u * u);
        const slosh_real I = u * u * u * u * (SLOSH_R(2.5) - SLOSH_R(3) * u + u * u);
        const slosh_real rho = (slosh_real)p->law->seg_sub / ((slosh_real)n * (slosh_real)SUB); /* h / T_b */
        slosh_law_rate q;
        q.r = SLOSH_R(1) - S;
        q.q1 = -rho * S1;
        q.q2 = -rho * rho * S2;
        q.q3 = -rho * rho * rho * S3;
        const slosh_real adv = (slosh_real)((int64_t)n * SUB) * (u - I);
        int64_t t = p->brake_start + (int64_t)(adv + SLOSH_R(0.5));
        if (p->brake_tick >= n) {
            t = p->brake_start + ((int64_t)n * SUB) / 2;
            q.r = q.q1 = q.q2 = q.q3 = SLOSH_R(0);
            rest = 1;
        }
        if (t > end) t = end;
        p->time = t;
        slosh_law_eval(p->law, t, &q, out);
    }
    if (rest) {
        for (int c = 0; c < 4; ++c) out->v[c] = out->a[c] = out->j[c] = out->s[c] = SLOSH_R(0);
        p->done = 1;
        p->law = NULL;
    }
    p->last = *out;
    return rest;
}
