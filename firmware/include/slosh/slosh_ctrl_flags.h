/*
 * slosh_ctrl_flags.h - the flags of a controller tick's output, the same bits
 * for the float tick (slosh_ctrl.h) and the fixed tick (slosh_ctrl_q31.h), and
 * the tick's estimator preset, a member of both configurations.
 * No float types: shared by both builds.
 */
#ifndef SLOSH_CTRL_FLAGS_H
#define SLOSH_CTRL_FLAGS_H

enum {
    SLOSH_CTRL_MOVING = 1u << 0,          /* a planner is not at rest at its target */
    SLOSH_CTRL_REJECTED = 1u << 1,        /* this tick's setpoint was rejected */
    SLOSH_CTRL_TILT_SATURATED = 1u << 2,  /* tilt limited to tilt_max */
    SLOSH_CTRL_ESTIMATOR_FAULT = 1u << 3, /* an estimator step failed; heights held */
    SLOSH_CTRL_TILT_PENDING = 1u << 4,    /* tilt on/off change waits for rest */
    SLOSH_CTRL_HEIGHT_RANGE = 1u << 5,    /* a predicted height is above slosh_height_limit (models' range, rim) */
    SLOSH_CTRL_LAW = 1u << 6              /* this tick's motion came from a precomputed law (slosh_law.h), not the planners */
};

/* Every flag above: a received flag word with another bit is corrupt. */
#define SLOSH_CTRL_ALL_FLAGS                                                                                     \
    (SLOSH_CTRL_MOVING | SLOSH_CTRL_REJECTED | SLOSH_CTRL_TILT_SATURATED | SLOSH_CTRL_ESTIMATOR_FAULT |         \
     SLOSH_CTRL_TILT_PENDING | SLOSH_CTRL_HEIGHT_RANGE | SLOSH_CTRL_LAW)

/*
 * The tick's PMD N = 3 estimator (the PEN-tan one is always the published model):
 *   CALIBRATED  the calibrated estimator (README, "Liquid rotation and the
 *               calibrated estimator"): viscous dragging at t99 = R^2/nu and
 *               slosh_calibration_tick (slosh_multirate_set_liquid,
 *               _set_calibration); slosh_ctrl_config_default's choice
 *   PUBLISHED   the published PMD N = 3 (the liquid turns with the container,
 *               slosh_calibration_off): the tick as it was before the choice
 */
typedef enum {
    SLOSH_CTRL_ESTIMATOR_PUBLISHED = 0,
    SLOSH_CTRL_ESTIMATOR_CALIBRATED = 1,
    SLOSH_CTRL_ESTIMATOR_INT32 = 0x7FFFFFFF /* not a preset: 32 bits wide everywhere (see SLOSH_MODEL_KIND_INT32) */
} slosh_ctrl_estimator;

#endif /* SLOSH_CTRL_FLAGS_H */
