/*
 * slosh_ctrl.h - the 1 kHz controller tick.
 *
 *   setpoint (target, gamma, limits, tilt on/off)
 *     -> online planners (FIR cascades): rotation-centre path C(t) and gamma(t)
 *     -> tilt-compensation law: orientation R, angular velocity and acceleration
 *     -> container base pose: S = C - R [0, 0, d]   (d: rotation centre above the base)
 *     -> PMD (N = 3) and PEN-tan estimators on the commanded container motion
 *        (multirate: slosh_multirate.h with the schedules slosh_multirate_tick_pmd/_pen;
 *        the PMD one calibrated or published, slosh_ctrl_estimator)
 *     -> output pose, velocity, acceleration, angular rates, predicted heights, flags
 *
 * Geometry: the planned path is that of the rotation centre, a point on the
 * container axis d above the base centre. With d = 0 the container turns
 * about its base centre (the tool point). With `centre_at_pendulum` the
 * centre is the first-mode pendulum mass at rest, d = h/2 + h_1 (eq. 16 with
 * d_1 = l_1): the mass then follows the planned path exactly and the tilt
 * adds no centripetal or tangential acceleration to it; the base centre (and
 * the tool holding it) moves by -R[0,0,d] + [0,0,d] around it.
 *
 * Fixed-size state (the FIR ring buffers live inside the struct), no heap,
 * deterministic. A rejected setpoint leaves the previous target in force;
 * the output is always finite.
 */
#ifndef SLOSH_CTRL_H
#define SLOSH_CTRL_H

#include "slosh/slosh_ctrl_flags.h"
#include "slosh/slosh_law.h"
#include "slosh/slosh_multirate.h"
#include "slosh/slosh_planner.h"
#include "slosh/slosh_tilt.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SLOSH_CTRL_LIN_CAPACITY
#define SLOSH_CTRL_LIN_CAPACITY 16384 /* slosh_real values for the translation cascade */
#endif
#ifndef SLOSH_CTRL_ROT_CAPACITY
#define SLOSH_CTRL_ROT_CAPACITY 4096 /* slosh_real values for the rotation cascade */
#endif

/* The liquid rotation and calibrated terms of a preset (the float tick's and
 * slosh_qdesign_ctrl's one source): SLOSH_OK, SLOSH_E_NULL, SLOSH_E_RANGE for
 * a value that is not a preset. */
slosh_status slosh_ctrl_estimator_terms(slosh_ctrl_estimator preset, slosh_liquid_config *liquid,
                                        slosh_calibration *cal);

typedef struct {
    slosh_real dt;                   /* tick period [s] */
    slosh_container container;       /* liquid and geometry for the estimators and omega_1 */
    slosh_real workspace_min[3];     /* box for targets of the rotation centre [m] */
    slosh_real workspace_max[3];
    slosh_real gamma_max;            /* |gamma target| bound [rad] */
    slosh_real tilt_max;             /* tilt bound, (0, pi/2) [rad] */
    int zero_mode_periods;           /* k >= 1: extra translation stage k 2 pi/omega_1; 0: none */
    int lin_order;                   /* translation stages from limits: 3 (v, a, j) or 4 (+ snap) */
    int centre_at_pendulum;          /* 1: rotation centre at the first-mode mass */
    slosh_real centre_height;        /* d when centre_at_pendulum = 0 [m] */
    slosh_real rim_height;           /* container wall height above its base [m], > fill height; 0: unknown */
    slosh_real initial_position[3];  /* rotation centre at start [m] */
    slosh_real initial_gamma;        /* [rad] */
    slosh_limits lin, rot;           /* limits until the first setpoint */
    slosh_ctrl_estimator estimator;  /* the PMD estimator's preset (default: calibrated) */
} slosh_ctrl_config;

typedef struct {
    slosh_real target[3]; /* rotation-centre target, world [m] */
    slosh_real gamma;     /* imposed rotation about z [rad] */
    slosh_limits lin;     /* translation limits (norms) */
    slosh_limits rot;     /* rotation limits */
    int tilt;             /* 1: tilt compensation on (switches when the translation is at rest) */
} slosh_setpoint;

typedef struct {
    slosh_real position[3];     /* container base centre, world [m] */
    slosh_real velocity[3];
    slosh_real acceleration[3];
    slosh_real rot[9];          /* orientation, container -> world, row-major */
    slosh_real quat[4];         /* (w, x, y, z) */
    slosh_real omega[3];        /* angular velocity, world [rad/s] */
    slosh_real domega[3];       /* angular acceleration, world [rad/s^2] */
    slosh_real centre[3];       /* planned rotation-centre position [m] */
    slosh_real centre_vel[3];   /* its velocity [m/s] */
    slosh_real centre_acc[3];   /* its acceleration [m/s^2] */
    slosh_real gamma, dgamma, ddgamma;
    slosh_real tilt;            /* angle between container axis and vertical [rad] */
    slosh_real eta_pmd;         /* predicted height, PMD N = 3 (cfg.estimator's preset) [m] */
    slosh_real eta_pen;         /* predicted height, PEN-tan [m] */
    unsigned flags;             /* SLOSH_CTRL_* (slosh_ctrl_flags.h) */
    slosh_limits lin_active, rot_active;
} slosh_ctrl_output;

typedef struct {
    slosh_ctrl_config cfg;
    slosh_params params;
    slosh_real centre_height; /* d in use */
    slosh_planner lin, rot;
    slosh_multirate pmd, pen;
    slosh_real eta_pmd, eta_pen;
    slosh_real eta_limit;     /* slosh_height_limit of the container and rim */
    int tilt_active, tilt_requested;
    int start_next_tick;      /* slosh_ctrl_set_start_next_tick */
    /* with it: a planner's accepted move from rest, started by the next tick */
    int start_pending[2];     /* translation, rotation */
    slosh_real pending_target[4]; /* x, y, z; gamma */
    slosh_limits pending_limits[2];
    slosh_planner_plan pending_plan[2];
    unsigned long ticks;
    int ready;
    slosh_law_player law;     /* a precomputed law in play (slosh_ctrl_play_law) */
    slosh_real lin_mem[SLOSH_CTRL_LIN_CAPACITY];
    slosh_real rot_mem[SLOSH_CTRL_ROT_CAPACITY];
} slosh_ctrl;

/* Fills a configuration with sensible defaults around a container (liquid and
 * geometry, e.g. from slosh_container_water), the calibrated PMD estimator
 * (SLOSH_CTRL_ESTIMATOR_CALIBRATED) among them; the controller derives its mode
 * parameters from it once, in slosh_ctrl_init. */
void slosh_ctrl_config_default(slosh_ctrl_config *cfg, const slosh_container *container);

/* Validates the configuration and starts at rest (SLOSH_E_RANGE also for an
 * estimator that is not a preset). */
slosh_status slosh_ctrl_init(slosh_ctrl *c, const slosh_ctrl_config *cfg);

/* Checks a setpoint against the configuration (what slosh_ctrl_step would reject). */
slosh_status slosh_ctrl_check_setpoint(const slosh_ctrl *c, const slosh_setpoint *sp);

/*
 * One tick. sp may be NULL (no new setpoint). Returns the setpoint's status
 * (SLOSH_OK, or the reason it was rejected); the tick itself always runs and
 * fills *out with finite values.
 *
 * After slosh_ctrl_set_start_next_tick(c, 1), a planner at rest that takes a
 * setpoint's target away from where it rests keeps the checked and designed
 * move and starts it on the next tick, before
 * that tick's setpoint (which then finds the planner moving): the work of a
 * move from rest is split over two ticks (the design on the first, the
 * cascade's re-initialisation on the second) at the price of one tick of
 * latency. The status is the setpoint's tick's, as without the option; MOVING
 * is set from that tick on; a law cannot start while a move waits. A planner
 * already moving, or a target where the planner rests, is taken at once, as
 * without the option.
 */
slosh_status slosh_ctrl_step(slosh_ctrl *c, const slosh_setpoint *sp, slosh_ctrl_output *out);

/* Moves from rest start on the tick after their setpoint (on = 1) or on it
 * (0, the default after slosh_ctrl_init): see slosh_ctrl_step. A choice of the
 * controller that runs a configuration, not of the configuration (laws and
 * law images do not carry it). SLOSH_E_NULL, SLOSH_E_STATE before a
 * successful init or while a move waits to start, SLOSH_E_RANGE for other
 * values than 0 and 1. */
slosh_status slosh_ctrl_set_start_next_tick(slosh_ctrl *c, int on);

/*
 * The setpoint that brings the controller to a controlled stop within its
 * active limits: the rotation centre's target x + v |v| / (2 a) (where it
 * would come to rest braking at the acceleration limit from its planned
 * velocity), clamped to the workspace; gamma likewise, clamped to gamma_max;
 * the active limits and tilt mode unchanged. What a session commands on a
 * command timeout. SLOSH_E_NULL, SLOSH_E_STATE before a successful init.
 */
slosh_status slosh_ctrl_stop_setpoint(const slosh_ctrl *c, slosh_setpoint *out);

/* The output the tick gives at rest where the planners are now: the rotation
 * centre at its planned position, R = Rz(gamma), the base centre d below it,
 * no velocity or acceleration, the last predicted heights (0 before the first
 * tick), the active limits. What the state before the first tick looks like. */
slosh_status slosh_ctrl_rest_output(const slosh_ctrl *c, slosh_ctrl_output *out);

/* Largest distance [m] or angle [rad] between a law's first knot and where
 * the planners rest for slosh_ctrl_play_law. */
#define SLOSH_CTRL_LAW_START_TOL SLOSH_R(1e-6)

/*
 * Plays a precomputed law (slosh_law.h, caller-owned table that must outlive
 * the play) from the next tick on. Only at rest (both planners at rest, no
 * law in play): SLOSH_E_STATE otherwise. The law must start where the
 * planners rest (SLOSH_CTRL_LAW_START_TOL), its box must lie in the
 * workspace and its gamma range within gamma_max, and its bounds within the
 * active limits (translation snap too with lin_order 4): SLOSH_E_RANGE, or
 * the table's own error (slosh_law_check). Nothing changes on error.
 *
 * While it plays, the law's rotation-centre path and gamma with their
 * derivatives replace the planners' outputs; the tilt law, base pose and
 * estimators run on them as usual and every such tick has SLOSH_CTRL_LAW
 * (and MOVING until the law rests). A setpoint that arrives meanwhile is
 * checked as usual (rejected ones are flagged and change nothing); an
 * accepted one, such as the stop setpoint a session sends on a command
 * timeout, does not become a target: it brakes the law along its own path
 * (slosh_law.h: law time slows to a stop within the active acceleration and
 * jerk limits, or the law plays to its end where that is sooner). When the
 * law comes to rest (end or brake) both planners are re-initialised there
 * with their active limits, so the next setpoint starts from that point.
 */
slosh_status slosh_ctrl_play_law(slosh_ctrl *c, const slosh_law *law);

/* slosh_ctrl_play_law for a table checked before (slosh_law_check at
 * configuration gave `bounds`; the table has not changed since): the same
 * rules and statuses, in O(1), where slosh_ctrl_play_law checks every
 * segment of the table in the calling tick. */
slosh_status slosh_ctrl_play_checked_law(slosh_ctrl *c, const slosh_law *law, const slosh_law_bounds *bounds);

/* The translation (rotation = 0) or rotation (1) planner, read-only: whether it
 * is at rest (slosh_planner_moving), its configuration and active limits. */
const slosh_planner *slosh_ctrl_planner(const slosh_ctrl *c, int rotation);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_CTRL_H */
