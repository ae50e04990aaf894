/*
 * slosh_law.h - a precomputed motion law played by the controller tick
 * (float build; slosh_law_q31.h is the fixed-point twin).
 *
 * Table (caller-owned, built on the host from exact samples of a planned law):
 * knots k = 0..n_seg at law times t_k = k h, h = seg_sub dt / 2^16 (the
 * segment length in 2^-16 ticks, so tick times fall on exact sub-tick
 * counts), each holding position, velocity and acceleration of the rotation
 * centre (x, y, z, world [m]) and of gamma (rotation about z [rad]). Between
 * two knots every coordinate is the quintic Hermite polynomial through those
 * six values, so the law is C^2 by construction (position, velocity and
 * acceleration continuous; jerk and snap piecewise quadratic and linear).
 *
 * Interpolation error (f in C^6 on a segment): |f - P| <= h^6 max|f^(6)| / 46080
 * (the Hermite remainder f^(6)(xi) (t - t_k)^3 (t - t_k+1)^3 / 6!), and the
 * k-th derivative's error is O(h^(6-k)) max|f^(6)| (constants in
 * tests/firmware/test_law.cpp from the Peano kernel). A planned law whose s(t)
 * is a quintic spline on the same segments is reproduced exactly.
 *
 * Bounds: slosh_law_check takes every segment to Bernstein form; by the
 * convex-hull property the control points bound the position box, the norm
 * of the translation velocity, acceleration, jerk and snap and |gamma| and
 * its rates on the whole segment, not only at the knots. Those bounds are
 * what the tick checks against its workspace and active limits.
 *
 * Time scaling: every evaluation takes the law time in sub-ticks and the rate
 * of law time r = d(sigma)/dt with its scaled derivatives q1 = h r',
 * q2 = h^2 r'', q3 = h^3 r''' (1, 0, 0, 0 while the law plays at its own
 * pace); the outputs are the time derivatives of f(sigma(t)) (Faa di Bruno
 * to fourth order). The player's brake uses that: sigma slows down along the
 * planned path, r(u) = 1 - (10u^3 - 15u^4 + 6u^5), u = (t - t_b) / T_b, from
 * 1 to 0 with r', r'' zero at both ends (C^3 at the brake's start and end);
 * the law travels T_b / 2 further and stops on its own path. With the law's
 * bounds V, A, J (per part) and the active limits a_max, j_max,
 *   |a| <= A r^2 + V |r'| <= A + 1.875 V / T_b
 *   |j| <= J + 5.625 A / T_b + 5.774 V / T_b^2
 * so T_b is the shortest duration (whole ticks, at least 4 h) that keeps both
 * within the limits for translation and rotation; |v| <= V r <= V.
 * If the law's acceleration bound equals the limit (no T_b exists) or the
 * brake would last as long as the rest of the law, the law simply plays to
 * its end, which is within the limits and at rest no later.
 */
#ifndef SLOSH_LAW_H
#define SLOSH_LAW_H

#include <stdint.h>

#include "slosh/slosh_limits.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_LAW_SUB_BITS 16                  /* law time in 2^-16 ticks */
#define SLOSH_LAW_MAX_SEGMENTS (1L << 20)      /* knots: n_seg + 1 */
#define SLOSH_LAW_MIN_SEG_SUB (1L << 16)       /* a segment spans 1 .. 256 ticks */
#define SLOSH_LAW_MAX_SEG_SUB (1L << 24)

/* One knot: x, y, z of the rotation centre [m], gamma [rad]; their first and
 * second time derivatives; and the increment to the next knot, d = p_next - p,
 * formed on the host in double precision (0 at the last knot). Segments use d,
 * not the difference of two rounded positions: jerk and snap scale a position
 * error by 60/h^3 and 360/h^4, which in single precision would cost
 * metres per second cubed. */
typedef struct {
    slosh_real p[4];
    slosh_real v[4];
    slosh_real a[4];
    slosh_real d[4];
} slosh_law_knot;

typedef struct {
    slosh_real dt;                /* tick period the table is timed for [s] */
    int32_t seg_sub;              /* segment length in 2^-16 ticks */
    int32_t n_seg;                /* number of segments (n_seg + 1 knots) */
    const slosh_law_knot *knots;  /* caller-owned, n_seg + 1 entries */
} slosh_law;

/* Bounds over the whole law (convex hull of the Bernstein control points):
 * index 0 translation (Euclidean norms), 1 rotation (|gamma| rates). */
typedef struct {
    slosh_real vel[2], acc[2], jerk[2], snap[2];
    slosh_real lo[4], hi[4];      /* box of x, y, z and the range of gamma */
} slosh_law_bounds;

/* Position and derivatives 1..4 of x, y, z, gamma at one law time. */
typedef struct {
    slosh_real p[4], v[4], a[4], j[4], s[4];
} slosh_law_sample;

/* Rate of law time: r = dsigma/dt and q1..q3 = h r', h^2 r'', h^3 r'''. */
typedef struct {
    slosh_real r, q1, q2, q3;
} slosh_law_rate;

/*
 * Validates a table and computes its bounds: SLOSH_E_NULL (law, knots),
 * SLOSH_E_RANGE (dt not positive, seg_sub outside 2^16..2^24, n_seg outside
 * 1..SLOSH_LAW_MAX_SEGMENTS), SLOSH_E_NONFINITE (a knot value or a bound not
 * finite), SLOSH_E_STATE (first or last knot not at rest: velocity and
 * acceleration exactly 0), SLOSH_E_RANGE also for a discontinuous table
 * (|p + d - p_next| above 8 ulp of the positions, or d of the last knot not 0).
 * b may be NULL; on error *b is unchanged.
 */
slosh_status slosh_law_check(const slosh_law *law, slosh_law_bounds *b);

/* The same check in parts, for a controller that checks a table while it
 * ticks (e.g. one loaded over its link): slosh_law_checker_start checks the
 * header and both end knots in O(1) (the errors above that they show);
 * slosh_law_checker_run then checks up to `segments` more segments and
 * returns 1 while segments remain, SLOSH_OK when the whole table passed
 * (*b filled as by slosh_law_check, b may be NULL) or the table's error
 * (the checker is then idle; SLOSH_E_NULL when it was). The table must not
 * change meanwhile. */
typedef struct {
    const slosh_law *law; /* NULL: idle */
    int32_t next;         /* next segment to check */
    slosh_law_bounds bounds;
} slosh_law_checker;
slosh_status slosh_law_checker_start(slosh_law_checker *ck, const slosh_law *law);
int slosh_law_checker_run(slosh_law_checker *ck, int32_t segments, slosh_law_bounds *b);

/* Law end in sub-ticks, n_seg seg_sub. */
int64_t slosh_law_end(const slosh_law *law);

/* Evaluates a checked law at time `sub` (clamped to 0..end; beyond the end
 * the law rests at its last knot) with rate `rate` (NULL: the law's own pace). */
void slosh_law_eval(const slosh_law *law, int64_t sub, const slosh_law_rate *rate, slosh_law_sample *out);

/* The brake duration in ticks for a law with these bounds under these
 * limits (see above); 0 when no brake fits (the law then plays to its end). */
int32_t slosh_law_brake_ticks(const slosh_law *law, const slosh_law_bounds *b, const slosh_limits *lin,
                              const slosh_limits *rot);

/* Playing a law, tick by tick. */
typedef struct {
    const slosh_law *law;   /* NULL: idle */
    slosh_law_bounds bounds;
    int64_t time;           /* law time of the last sample [sub-ticks] */
    int64_t brake_start;    /* law time when the brake began */
    int32_t brake_ticks;    /* T_b / dt; 0: no brake fits */
    int32_t brake_tick;     /* ticks since the brake began; -1: not braking */
    int done;               /* the last sample was at rest (law end or brake end) */
    slosh_law_sample last;
} slosh_law_player;

/* Idle player. */
void slosh_law_player_reset(slosh_law_player *p);

/*
 * Starts a law at its time 0 (the first step samples t = dt). Checks the law
 * (slosh_law_check), its dt against `dt` (relative 1e-6), and its bounds
 * against the limits: vel, acc, jerk of both parts, and the translation snap
 * when check_snap. Errors: those of slosh_law_check, SLOSH_E_RANGE (dt or a
 * limit exceeded). Nothing changes on error.
 */
slosh_status slosh_law_player_start(slosh_law_player *p, const slosh_law *law, slosh_real dt,
                                    const slosh_limits *lin, const slosh_limits *rot, int check_snap);

/* slosh_law_player_start in O(1) for a table checked before: `bounds` are
 * what slosh_law_check gave for this table, which has not changed since (a
 * controller checks its tables at configuration, so that starting a law costs
 * no more than a tick). Checks dt and the limits as above; SLOSH_E_NULL. */
slosh_status slosh_law_player_start_checked(slosh_law_player *p, const slosh_law *law, const slosh_law_bounds *bounds,
                                            slosh_real dt, const slosh_limits *lin, const slosh_limits *rot,
                                            int check_snap);

/* One tick: advances the law time and fills *out (also kept in p->last).
 * Returns 1 on the tick the law comes to rest (end or brake end; the player
 * then goes idle), 0 while it runs, SLOSH_E_STATE when idle. */
int slosh_law_player_step(slosh_law_player *p, slosh_law_sample *out);

/* Requests the brake (no effect when idle or already braking). */
void slosh_law_player_brake(slosh_law_player *p);

/* 1 while a law plays. */
int slosh_law_player_active(const slosh_law_player *p);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LAW_H */
