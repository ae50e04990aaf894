/* slosh_law_q31.c - the precomputed law and its player in fixed point (see header). */
#include "slosh/slosh_law_q31.h"

#include <stddef.h>

#include "slosh/slosh_fx.h"

#define SUB ((int64_t)1 << SLOSH_LAW_SUB_BITS)
#define TQ SLOSH_LAW_Q31_TAU
#define ONE ((int64_t)1 << TQ)
#define SEG_MAX ((int64_t)1 << 35) /* |D|, |V|, |A| per segment, fine units: every product below 2^63 */

/* round(x t / 2^28) for |x| < 2^48 and 0 <= |t| <= 2^29: t split in 14-bit halves. */
static int64_t mulq(int64_t x, int32_t t)
{
    const int64_t th = slosh_fx_asr64(t, 14), tl = (int64_t)((uint32_t)t & 0x3FFFu);
    const int64_t lo = x * tl; /* < 2^62 */
    return slosh_fx_asr64(x * th + slosh_fx_asr64(lo + ((int64_t)1 << 13), 14) + ((int64_t)1 << 13), 14);
}

int64_t slosh_law_q31_end(const slosh_law_q31 *law)
{
    return law == NULL ? 0 : (int64_t)law->n_seg * (int64_t)law->seg_sub;
}

typedef struct {
    int64_t d, v0, v1, a0, a1; /* fine units */
} seg_q;

/* round(x r / 2^s), rounded half up, as int64 (no saturation: h v and h^2 a
 * in fine units may exceed 32 bits, up to the 2^35 budget checked at load):
 * |x r| < 2^63, and floor((floor(x r / 2^(s-1)) + 1) / 2) never overflows. */
static int64_t mul_wide(int32_t x, uint32_t r, int s)
{
    const int64_t prod = (int64_t)x * (int64_t)r;
    return s <= 0 ? prod : slosh_fx_asr64(slosh_fx_asr64(prod, s - 1) + 1, 1);
}

static seg_q seg_of(const slosh_law_q31 *law, int32_t j, int c)
{
    const int part = c < 3 ? 0 : 1;
    const slosh_law_q31_knot *k0 = &law->knots[j], *k1 = &law->knots[j + 1];
    seg_q s;
    s.d = k1->p[c] - k0->p[c];
    s.v0 = mul_wide(k0->v[c], law->hv_mul[part], law->hv_shift[part]);
    s.v1 = mul_wide(k1->v[c], law->hv_mul[part], law->hv_shift[part]);
    s.a0 = mul_wide(k0->a[c], law->hha_mul[part], law->hha_shift[part]);
    s.a1 = mul_wide(k1->a[c], law->hha_mul[part], law->hha_shift[part]);
    return s;
}

static int shift_ok(int s) { return s >= 0 && s <= 62; }

/* |x| / 10 rounded up, with x's sign (bounds round outwards). */
static int64_t div10_out(int64_t x) { return x >= 0 ? (x + 9) / 10 : -((-x + 9) / 10); }

static int32_t to_level(int64_t fine2, const slosh_law_q31 *law, int part, int k)
{
    return slosh_fx_mul64(fine2, law->out_mul[part][k - 1], law->out_shift[part][k - 1]);
}

/* Fine units to level 0, rounded half up, saturated. */
static int32_t fine_to_level0(int64_t x)
{
    return slosh_fx_sat32(slosh_fx_asr64(x + ((int64_t)1 << (SLOSH_LAW_Q31_FINE - 1)), SLOSH_LAW_Q31_FINE));
}

static uint32_t norm3(int32_t x, int32_t y, int32_t z)
{
    const uint64_t s = (uint64_t)((int64_t)x * x) + (uint64_t)((int64_t)y * y) + (uint64_t)((int64_t)z * z);
    const uint32_t r = slosh_fx_isqrt64(s);
    return (uint64_t)r * r == s ? r : r + 1u; /* ceil */
}

static int32_t abs32(int32_t v) { return v == INT32_MIN ? INT32_MAX : (v < 0 ? -v : v); }

slosh_status slosh_law_q31_checker_start(slosh_law_q31_checker *ck, const slosh_law_q31 *law, const int lin_shift[5],
                                         const int rot_shift[4])
{
    if (ck == NULL || law == NULL || law->knots == NULL || lin_shift == NULL || rot_shift == NULL) return SLOSH_E_NULL;
    if (law->seg_sub < SLOSH_LAW_MIN_SEG_SUB || law->seg_sub > SLOSH_LAW_MAX_SEG_SUB || law->n_seg < 1 ||
        law->n_seg > SLOSH_LAW_MAX_SEGMENTS)
        return SLOSH_E_RANGE;
    for (int i = 0; i < 5; ++i)
        if (law->lin_shift[i] != lin_shift[i]) return SLOSH_E_RANGE;
    for (int i = 0; i < 4; ++i)
        if (law->rot_shift[i] != rot_shift[i]) return SLOSH_E_RANGE;
    for (int part = 0; part < 2; ++part) {
        if (!shift_ok(law->hv_shift[part]) || !shift_ok(law->hha_shift[part])) return SLOSH_E_RANGE;
        for (int k = 0; k < 4; ++k)
            if (!shift_ok(law->out_shift[part][k])) return SLOSH_E_RANGE;
    }
    if (law->brake_ticks < 0 || law->brake_ticks > 65535 ||
        (law->brake_ticks > 0 && (law->brake_rho <= 0 || law->brake_rho > ((int32_t)1 << (TQ - 2)))))
        return SLOSH_E_RANGE;
    const slosh_law_q31_knot *k = law->knots;
    const int32_t n = law->n_seg;
    for (int c = 0; c < 4; ++c)
        if (k[0].v[c] != 0 || k[0].a[c] != 0 || k[n].v[c] != 0 || k[n].a[c] != 0) return SLOSH_E_STATE;
    ck->law = law;
    ck->next = 0;
    ck->half = 0;
    for (int i = 0; i < 2; ++i) ck->bounds.vel[i] = ck->bounds.acc[i] = ck->bounds.jerk[i] = ck->bounds.snap[i] = 0;
    for (int c = 0; c < 4; ++c) ck->lo[c] = ck->hi[c] = k[0].p[c];
    return SLOSH_OK;
}

/* The first half of segment i: its Bernstein control points and their
 * differences into ck->cp, its position box into the running box;
 * SLOSH_E_RANGE for a knot or increment beyond the formats' budget. */
static slosh_status seg_points(slosh_law_q31_checker *ck, int32_t i)
{
    const slosh_law_q31 *law = ck->law;
    const slosh_law_q31_knot *k = law->knots;
    int64_t *lo = ck->lo, *hi = ck->hi;
    for (int c = 0; c < 4; ++c) {
        const int64_t lim = (int64_t)1 << 40;
        if (k[i].p[c] > lim * 256 || k[i].p[c] < -lim * 256) return SLOSH_E_RANGE;
        const seg_q s = seg_of(law, i, c);
        if (s.d >= SEG_MAX || s.d <= -SEG_MAX || s.v0 >= SEG_MAX || s.v0 <= -SEG_MAX || s.v1 >= SEG_MAX ||
            s.v1 <= -SEG_MAX || s.a0 >= SEG_MAX || s.a0 <= -SEG_MAX || s.a1 >= SEG_MAX || s.a1 <= -SEG_MAX)
            return SLOSH_E_RANGE;
        int64_t B[6] = {0, 4 * s.v0, 8 * s.v0 + s.a0, 20 * s.d - 8 * s.v1 + s.a1, 20 * s.d - 4 * s.v1, 20 * s.d};
        for (int j = 0; j < 6; ++j) {
            ck->cp[c][0][j] = B[j];
            const int64_t x = k[i].p[c] + (B[j] >= 0 ? (B[j] + 19) / 20 : -((-B[j] + 19) / 20));
            const int64_t y = k[i].p[c] + (B[j] >= 0 ? B[j] / 20 : -((-B[j]) / 20));
            if (x > hi[c]) hi[c] = x;
            if (y > hi[c]) hi[c] = y;
            if (x < lo[c]) lo[c] = x;
            if (y < lo[c]) lo[c] = y;
        }
        int64_t w[6];
        for (int j = 0; j < 6; ++j) w[j] = B[j];
        int64_t f = 1;
        for (int d = 1; d < 5; ++d) {
            for (int j = 0; j < 6 - d; ++j) w[j] = w[j + 1] - w[j];
            f *= 6 - d;
            /* 2 x (k-th derivative control point) = f Delta^k B / 10 */
            for (int j = 0; j < 6 - d; ++j) ck->cp[c][d][j] = div10_out(f * w[j]);
        }
    }
    return SLOSH_OK;
}

/* The second half: the derivative bounds of the control points in ck->cp
 * (the exact norms of the linear part) into the running bounds. */
static void seg_norms(slosh_law_q31_checker *ck)
{
    const slosh_law_q31 *law = ck->law;
    slosh_law_q31_bounds *r = &ck->bounds;
    for (int d = 1; d < 5; ++d) {
        int32_t *bl = d == 1 ? r->vel : d == 2 ? r->acc : d == 3 ? r->jerk : r->snap;
        for (int j = 0; j < 6 - d; ++j) {
            const uint32_t nl = norm3(to_level(ck->cp[0][d][j], law, 0, d), to_level(ck->cp[1][d][j], law, 0, d),
                                      to_level(ck->cp[2][d][j], law, 0, d));
            const int32_t nlv = nl > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)nl;
            const int32_t g = d < 4 ? abs32(to_level(ck->cp[3][d][j], law, 1, d)) : 0;
            if (nlv > bl[0]) bl[0] = nlv;
            if (g > bl[1]) bl[1] = g;
        }
    }
}

/* The check's end: 1 while segments remain, else SLOSH_OK and the bounds (the checker idle). */
static int checker_finish(slosh_law_q31_checker *ck, slosh_law_q31_bounds *b)
{
    if (ck->next < ck->law->n_seg) return 1;
    ck->law = NULL;
    slosh_law_q31_bounds r = ck->bounds;
    for (int c = 0; c < 4; ++c) {
        r.lo[c] = slosh_fx_sat32(slosh_fx_asr64(ck->lo[c], SLOSH_LAW_Q31_FINE));
        r.hi[c] = slosh_fx_sat32(-slosh_fx_asr64(-ck->hi[c], SLOSH_LAW_Q31_FINE));
    }
    if (b != NULL) *b = r;
    return SLOSH_OK;
}

int slosh_law_q31_checker_run(slosh_law_q31_checker *ck, int32_t segments, slosh_law_q31_bounds *b)
{
    if (ck == NULL || ck->law == NULL) return SLOSH_E_NULL;
    for (int32_t m = 0; m < segments && ck->next < ck->law->n_seg; ++m) {
        if (!ck->half) { /* else a step left the segment half checked */
            const slosh_status st = seg_points(ck, ck->next);
            if (st != SLOSH_OK) {
                ck->law = NULL;
                return st;
            }
        }
        seg_norms(ck);
        ck->half = 0;
        ck->next++;
    }
    return checker_finish(ck, b);
}

int slosh_law_q31_checker_step(slosh_law_q31_checker *ck, slosh_law_q31_bounds *b)
{
    if (ck == NULL || ck->law == NULL) return SLOSH_E_NULL;
    if (!ck->half) {
        const slosh_status st = seg_points(ck, ck->next);
        if (st != SLOSH_OK) {
            ck->law = NULL;
            return st;
        }
        ck->half = 1;
        return 1;
    }
    seg_norms(ck);
    ck->half = 0;
    ck->next++;
    return checker_finish(ck, b);
}

slosh_status slosh_law_q31_check(const slosh_law_q31 *law, const int lin_shift[5], const int rot_shift[4],
                                 slosh_law_q31_bounds *b)
{
    slosh_law_q31_checker ck;
    const slosh_status st = slosh_law_q31_checker_start(&ck, law, lin_shift, rot_shift);
    if (st != SLOSH_OK) return st;
    return (slosh_status)slosh_law_q31_checker_run(&ck, SLOSH_LAW_MAX_SEGMENTS, b);
}

void slosh_law_q31_eval(const slosh_law_q31 *law, int64_t sub, const slosh_law_q31_rate *rate,
                        slosh_law_q31_sample *out)
{
    const int64_t end = slosh_law_q31_end(law);
    if (sub < 0) sub = 0;
    if (sub > end) sub = end;
    int32_t j = (int32_t)(sub / law->seg_sub);
    if (j >= law->n_seg) j = law->n_seg - 1;
    const int64_t rem = sub - (int64_t)j * law->seg_sub;
    const int32_t tau = (int32_t)((rem << TQ) / law->seg_sub); /* Q28, 0..1 */
    const slosh_law_q31_rate own = {(int32_t)ONE, 0, 0, 0};
    const slosh_law_q31_rate *q = rate != NULL ? rate : &own;
    const int32_t r = q->r, r2 = (int32_t)mulq(r, r), r3 = (int32_t)mulq(r2, r), r4 = (int32_t)mulq(r2, r2);
    const int32_t q1sq = (int32_t)mulq(q->q1, q->q1), rq2 = (int32_t)mulq(r, q->q2), r2q1 = (int32_t)mulq(r2, q->q1),
                  rq1 = (int32_t)mulq(r, q->q1);
    for (int c = 0; c < 4; ++c) {
        const int part = c < 3 ? 0 : 1;
        const seg_q s = seg_of(law, j, c);
        /* twice the Hermite coefficients */
        const int64_t C1 = 2 * s.v0, C2 = s.a0;
        const int64_t C3 = 20 * s.d - 12 * s.v0 - 8 * s.v1 - 3 * s.a0 + s.a1;
        const int64_t C4 = -30 * s.d + 16 * s.v0 + 14 * s.v1 + 3 * s.a0 - 2 * s.a1;
        const int64_t C5 = 12 * s.d - 6 * s.v0 - 6 * s.v1 - s.a0 + s.a1;
        const int64_t P = mulq(mulq(mulq(mulq(mulq(C5, tau) + C4, tau) + C3, tau) + C2, tau) + C1, tau);
        const int64_t D1 = mulq(mulq(mulq(mulq(5 * C5, tau) + 4 * C4, tau) + 3 * C3, tau) + 2 * C2, tau) + C1;
        const int64_t D2 = mulq(mulq(mulq(20 * C5, tau) + 12 * C4, tau) + 6 * C3, tau) + 2 * C2;
        const int64_t D3 = mulq(60 * C5, tau) + 24 * C4;
        const int64_t D3f = mulq(D3, tau) + 6 * C3;
        const int64_t D4 = 120 * mulq(C5, tau) + 24 * C4;
        out->p[c] = fine_to_level0(law->knots[j].p[c] + slosh_fx_asr64(P + 1, 1));
        out->v[c] = to_level(mulq(D1, r), law, part, 1);
        out->a[c] = to_level(mulq(D2, r2) + mulq(D1, q->q1), law, part, 2);
        out->j[c] = to_level(mulq(D3f, r3) + 3 * mulq(D2, rq1) + mulq(D1, q->q2), law, part, 3);
        out->s[c] = part == 0 ? to_level(mulq(D4, r4) + 6 * mulq(D3f, r2q1) + mulq(D2, 3 * q1sq + 4 * rq2) +
                                             mulq(D1, q->q3),
                                         law, part, 4)
                              : 0;
    }
}

void slosh_law_q31_player_reset(slosh_law_q31_player *p)
{
    if (p == NULL) return;
    p->law = NULL;
    p->time = p->brake_start = 0;
    p->brake_tick = -1;
    p->done = 0;
}

int slosh_law_q31_player_active(const slosh_law_q31_player *p) { return p != NULL && p->law != NULL; }

slosh_status slosh_law_q31_player_start(slosh_law_q31_player *p, const slosh_law_q31 *law, const int lin_shift[5],
                                        const int rot_shift[4], const slosh_limits_q31 *lin,
                                        const slosh_limits_q31 *rot, int check_snap)
{
    if (p == NULL || lin == NULL || rot == NULL) return SLOSH_E_NULL;
    slosh_law_q31_bounds b;
    const slosh_status st = slosh_law_q31_check(law, lin_shift, rot_shift, &b);
    if (st != SLOSH_OK) return st;
    return slosh_law_q31_player_start_checked(p, law, &b, lin, rot, check_snap);
}

slosh_status slosh_law_q31_player_start_checked(slosh_law_q31_player *p, const slosh_law_q31 *law,
                                                const slosh_law_q31_bounds *bounds, const slosh_limits_q31 *lin,
                                                const slosh_limits_q31 *rot, int check_snap)
{
    if (p == NULL || law == NULL || bounds == NULL || lin == NULL || rot == NULL) return SLOSH_E_NULL;
    const slosh_law_q31_bounds b = *bounds;
    if (b.vel[0] > lin->vel || b.acc[0] > lin->acc || b.jerk[0] > lin->jerk || b.vel[1] > rot->vel ||
        b.acc[1] > rot->acc || b.jerk[1] > rot->jerk || (check_snap && b.snap[0] > lin->snap))
        return SLOSH_E_RANGE;
    if (law->brake_ticks > 0 && (law->brake_lin.acc > lin->acc || law->brake_lin.jerk > lin->jerk ||
                                 law->brake_rot.acc > rot->acc || law->brake_rot.jerk > rot->jerk))
        return SLOSH_E_RANGE;
    p->law = law;
    p->bounds = b;
    p->time = p->brake_start = 0;
    p->brake_tick = -1;
    p->done = 0;
    slosh_law_q31_eval(law, 0, NULL, &p->last);
    return SLOSH_OK;
}

void slosh_law_q31_player_brake(slosh_law_q31_player *p)
{
    if (!slosh_law_q31_player_active(p) || p->brake_tick >= 0 || p->law->brake_ticks <= 0) return;
    if (slosh_law_q31_end(p->law) - p->time <= (int64_t)p->law->brake_ticks * SUB) return;
    p->brake_start = p->time;
    p->brake_tick = 0;
}

int slosh_law_q31_player_step(slosh_law_q31_player *p, slosh_law_q31_sample *out)
{
    if (!slosh_law_q31_player_active(p) || out == NULL) return SLOSH_E_STATE;
    const int64_t end = slosh_law_q31_end(p->law);
    int rest = 0;
    if (p->brake_tick < 0) {
        p->time += SUB;
        if (p->time >= end) {
            p->time = end;
            rest = 1;
        }
        slosh_law_q31_eval(p->law, p->time, NULL, out);
    } else {
        const int32_t n = p->law->brake_ticks;
        p->brake_tick++;
        const int32_t u = (int32_t)(((int64_t)p->brake_tick << TQ) / n), w = (int32_t)(ONE - u);
        const int32_t u2 = (int32_t)mulq(u, u), u3 = (int32_t)mulq(u2, u), u4 = (int32_t)mulq(u2, u2);
        /* S, S', S'', S''' and the integral I of S (slosh_law.h), Q28 */
        const int64_t S = mulq(u3, (int32_t)(10 * ONE - 15 * (int64_t)u + 6 * (int64_t)u2));
        const int64_t S1 = 30 * mulq(u2, (int32_t)mulq(w, w));
        const int64_t S2 = 60 * mulq(mulq(u, w), (int32_t)(ONE - 2 * (int64_t)u));
        const int64_t S3 = 60 * (ONE - 6 * (int64_t)u + 6 * (int64_t)u2);
        const int64_t I = mulq(u4, (int32_t)((5 * ONE) / 2 - 3 * (int64_t)u + u2));
        const int32_t rho = p->law->brake_rho, rho2 = (int32_t)mulq(rho, rho), rho3 = (int32_t)mulq(rho2, rho);
        slosh_law_q31_rate q;
        q.r = (int32_t)(ONE - S);
        q.q1 = (int32_t)(-mulq(S1, rho));
        q.q2 = (int32_t)(-mulq(S2, rho2));
        q.q3 = (int32_t)(-mulq(S3, rho3));
        const int64_t span = (int64_t)n * SUB; /* < 2^32 */
        int64_t t = p->brake_start + slosh_fx_asr64(span * (u - I) + (ONE / 2), TQ);
        if (p->brake_tick >= n) {
            t = p->brake_start + span / 2;
            q.r = q.q1 = q.q2 = q.q3 = 0;
            rest = 1;
        }
        if (t > end) t = end;
        p->time = t;
        slosh_law_q31_eval(p->law, t, &q, out);
    }
    if (rest) {
        for (int c = 0; c < 4; ++c) out->v[c] = out->a[c] = out->j[c] = out->s[c] = 0;
        p->done = 1;
        p->law = NULL;
    }
    p->last = *out;
    return rest;
}
