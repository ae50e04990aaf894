/*
 * slosh_law_q31.h - fixed-point twin of slosh_law.h: the same knot table,
 * quintic Hermite segments, Bernstein bounds, time scaling and brake, in
 * integers only.
 *
 * Formats (designed on the host, slosh_qdesign_law in slosh_qdesign.h):
 *   knot p     int64, the tick's level 0 with SLOSH_LAW_Q31_FINE more fractional
 *              bits ("fine" units: x, y, z in the translation FIR's level 0,
 *              gamma in the rotation FIR's), so that segment increments keep
 *              the resolution jerk and snap need
 *   knot v, a  int32, levels 1 and 2 of the same FIR
 *   time       sub-ticks (2^-16 ticks, SLOSH_LAW_SUB_BITS), tau in a segment Q28
 *   rate       r, q1, q2, q3 of slosh_law.h in Q28
 * A segment is evaluated in fine units: V = h v and A = h^2 a as 64-bit
 * products with (hv_mul, hv_shift) and (hha_mul, hha_shift), rounded half up
 * and not saturated (they may exceed 32 bits: 10 ms segments at 6.3 rad/s or
 * m/s in a 2^-35 fine unit already do); twice the
 * Hermite coefficients as int64 (|D|, |V|, |A| < 2^35 fine units per segment,
 * checked at load, keep every Horner product below 2^63: tau multiplies by
 * halves of 14 bits, products rounded half up); the k-th tau-derivative is
 * taken to level k by slosh_fx_mul64 with (out_mul[k-1], out_shift[k-1])
 * (which include 1/(2 h^k)), saturating. Positions round fine units to level 0.
 * The brake length and h/T_b (Q28) come designed from the host with the
 * limits they were designed for; the table is refused when those limits are
 * above the active ones.
 */
#ifndef SLOSH_LAW_Q31_H
#define SLOSH_LAW_Q31_H

#include <stdint.h>

#include "slosh/slosh_limits_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_LAW_Q31_FINE 8       /* extra fractional bits of knot positions */
#define SLOSH_LAW_Q31_TAU 28       /* tau and the rate in Q28 */
#ifndef SLOSH_LAW_SUB_BITS
#define SLOSH_LAW_SUB_BITS 16
#define SLOSH_LAW_MAX_SEGMENTS (1L << 20)
#define SLOSH_LAW_MIN_SEG_SUB (1L << 16)
#define SLOSH_LAW_MAX_SEG_SUB (1L << 24)
#endif

typedef struct {
    int64_t p[4]; /* fine units: level 0 << SLOSH_LAW_Q31_FINE */
    int32_t v[4]; /* level 1 */
    int32_t a[4]; /* level 2 */
} slosh_law_q31_knot;

typedef struct {
    int32_t seg_sub, n_seg;
    int lin_shift[5], rot_shift[4];     /* the level formats designed for (must be the tick's) */
    uint32_t hv_mul[2], hha_mul[2];     /* [0] translation, [1] rotation */
    int hv_shift[2], hha_shift[2];
    uint32_t out_mul[2][4];             /* twice the k-th tau-derivative (fine) -> level k, k = 1..4 */
    int out_shift[2][4];
    int32_t brake_ticks;                /* 0: no brake fits (the law plays to its end) */
    int32_t brake_rho;                  /* h / T_b, Q28 */
    slosh_limits_q31 brake_lin, brake_rot; /* limits the brake was designed for */
    const slosh_law_q31_knot *knots;    /* caller-owned, n_seg + 1 */
} slosh_law_q31;

typedef struct {
    int32_t vel[2], acc[2], jerk[2], snap[2]; /* levels 1..4; [0] translation norm, [1] |gamma rates| */
    int32_t lo[4], hi[4];                     /* level 0 */
} slosh_law_q31_bounds;

typedef struct {
    int32_t p[4], v[4], a[4], j[4], s[4]; /* levels 0..4 (rotation: snap 0) */
} slosh_law_q31_sample;

typedef struct {
    int32_t r, q1, q2, q3; /* Q28 */
} slosh_law_q31_rate;

/* As slosh_law_check, for the tick's formats (lin_shift, rot_shift: levels
 * 0..4 and 0..3): also SLOSH_E_RANGE for other formats, a multiplier shift
 * outside 0..62, a segment increment beyond 2^35 fine units, brake_rho outside
 * (0, 2^26] with brake_ticks > 0. Bounds rounded outwards. */
slosh_status slosh_law_q31_check(const slosh_law_q31 *law, const int lin_shift[5], const int rot_shift[4],
                                 slosh_law_q31_bounds *b);

/* The check in parts (slosh_law_checker in slosh_law.h). */
typedef struct {
    const slosh_law_q31 *law; /* NULL: idle */
    int32_t next;
    int32_t half;                /* 1: segment `next` has its control points, not yet its bounds */
    slosh_law_q31_bounds bounds; /* levels 1..4 so far */
    int64_t lo[4], hi[4];        /* position box so far, fine units */
    int64_t cp[4][5][6];         /* segment `next`'s control points and their differences (half = 1) */
} slosh_law_q31_checker;
slosh_status slosh_law_q31_checker_start(slosh_law_q31_checker *ck, const slosh_law_q31 *law, const int lin_shift[5],
                                         const int rot_shift[4]);
int slosh_law_q31_checker_run(slosh_law_q31_checker *ck, int32_t segments, slosh_law_q31_bounds *b);
/* Half a segment per call (its control points, then its bounds: each about
 * half a segment's work, for a tick that cannot afford a whole one); returns
 * as checker_run does, and may be mixed with it. */
int slosh_law_q31_checker_step(slosh_law_q31_checker *ck, slosh_law_q31_bounds *b);

int64_t slosh_law_q31_end(const slosh_law_q31 *law);

void slosh_law_q31_eval(const slosh_law_q31 *law, int64_t sub, const slosh_law_q31_rate *rate,
                        slosh_law_q31_sample *out);

typedef struct {
    const slosh_law_q31 *law;
    slosh_law_q31_bounds bounds;
    int64_t time, brake_start;
    int32_t brake_tick; /* -1: not braking */
    int done;
    slosh_law_q31_sample last;
} slosh_law_q31_player;

void slosh_law_q31_player_reset(slosh_law_q31_player *p);

/* As slosh_law_player_start; limits in level formats; also SLOSH_E_RANGE when
 * the brake's design limits exceed the active ones. */
slosh_status slosh_law_q31_player_start(slosh_law_q31_player *p, const slosh_law_q31 *law, const int lin_shift[5],
                                        const int rot_shift[4], const slosh_limits_q31 *lin,
                                        const slosh_limits_q31 *rot, int check_snap);

/* slosh_law_player_start_checked in fixed point: `bounds` from
 * slosh_law_q31_check of this unchanged table for the tick's formats. */
slosh_status slosh_law_q31_player_start_checked(slosh_law_q31_player *p, const slosh_law_q31 *law,
                                                const slosh_law_q31_bounds *bounds, const slosh_limits_q31 *lin,
                                                const slosh_limits_q31 *rot, int check_snap);

int slosh_law_q31_player_step(slosh_law_q31_player *p, slosh_law_q31_sample *out);
void slosh_law_q31_player_brake(slosh_law_q31_player *p);
int slosh_law_q31_player_active(const slosh_law_q31_player *p);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_LAW_Q31_H */
