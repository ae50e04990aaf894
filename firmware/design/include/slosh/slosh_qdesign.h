/*
 * slosh_qdesign.h - host-side design of the fixed-point estimator's
 * scaling (double precision; not part of any MCU image).
 *
 * From the container parameters, the estimator configuration, the sample
 * period and bounds on the excitation it must represent, it chooses the time
 * unit (step = 2^-m units, 1/tau next to omega_1), checks that with the
 * fixed F = SLOSH_Q31_FRAC the constants and state scales times a headroom
 * of 8 and the excitation bounds times 2 fit in 2^30 raw, and converts every
 * constant with a range check. The
 * float formulas (slosh_mode.c, slosh_height.c) are the source of the
 * constants; nothing is typed in.
 */
#ifndef SLOSH_QDESIGN_H
#define SLOSH_QDESIGN_H

#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_estimator.h"
#include "slosh/slosh_estimator_q31.h"
#include "slosh/slosh_fir_q31.h"
#include "slosh/slosh_law.h"
#include "slosh/slosh_law_q31.h"
#include "slosh/slosh_tilt_q31.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the estimator will be fed (body frame, slosh_excitation.h). */
typedef struct {
    double max_specific_force; /* max |f| incl. gravity [m/s^2], >= g */
    double max_omega;          /* max |w| [rad/s] */
    double max_domega;         /* max |dw| [rad/s^2] */
} slosh_qdesign_bounds;

/* Physical value of one unit of the fixed-point estimator. */
typedef struct {
    int frac_bits;  /* F */
    double length;  /* [m] (the container radius) */
    double time;    /* [s] (tau = dt 2^m) */
} slosh_qdesign_units;

/* Headroom between the largest constant or state scale (pivot height, 1/l,
 * damping, omega_n tau, height gains) and SLOSH_Q31_RANGE_LIMIT, and between
 * the excitation bounds (worst cases already) and the same limit. */
#define SLOSH_Q31_DESIGN_HEADROOM 8.0
#define SLOSH_Q31_INPUT_HEADROOM 2.0

/*
 * Fills *out and *units. Errors: SLOSH_E_NULL, SLOSH_E_NONFINITE,
 * SLOSH_E_UNSUPPORTED (model other than PMD/PEN, or a formula it does not
 * define), SLOSH_E_RANGE (dt or bounds not positive, or magnitudes beyond
 * what F = SLOSH_Q31_FRAC holds with the headroom).
 */
slosh_status slosh_qdesign_estimator(const slosh_params *p, const slosh_estimator_config *cfg, double dt,
                                        const slosh_qdesign_bounds *b, slosh_estimator_q31_config *out,
                                        slosh_qdesign_units *units);

/*
 * The liquid-rotation constants (slosh_liquid_q31.h) of the float model
 * (slosh_liquid.h) at the estimator's step and units. Errors: SLOSH_E_NULL,
 * those of slosh_liquid_model_init, SLOSH_E_RANGE when a constant does not fit.
 */
slosh_status slosh_qdesign_liquid(const slosh_params *p, const slosh_liquid_config *cfg,
                                  const slosh_estimator_q31_config *qc, const slosh_qdesign_units *units,
                                  slosh_liquid_q31 *out);

/*
 * The calibrated terms (slosh_calibration_q31, slosh_estimator_q31.h) of the
 * float calibration (slosh_estimator.h) for the designed estimator qc of the
 * float configuration cfg. Errors: SLOSH_E_NULL, those of
 * slosh_calibration_check, SLOSH_E_RANGE when a constant does not fit.
 */
slosh_status slosh_qdesign_calibration(const slosh_params *p, const slosh_estimator_config *cfg,
                                       const slosh_calibration *cal, const slosh_estimator_q31_config *qc,
                                       const slosh_qdesign_units *units, slosh_calibration_q31 *out);

/* round(v 2^F) with a range check: SLOSH_E_NONFINITE, or SLOSH_E_RANGE beyond +-SLOSH_Q31_RANGE_LIMIT. */
slosh_status slosh_qdesign_from_real(double v, int frac_bits, int32_t *out);

/* Excitation in SI units -> estimator units, range-checked. */
slosh_status slosh_qdesign_excitation(const slosh_qdesign_units *u, const slosh_excitation *e,
                                            slosh_excitation_q31 *out);

/* A QF length (height) in metres. */
double slosh_qdesign_length_to_m(const slosh_qdesign_units *u, int32_t raw);

/* A QF mode coordinate (q, or q_d when rate = 1) in SI: metres or radians for
 * q of PMD/PEN modes, per second for rates. */
double slosh_qdesign_state_to_real(const slosh_qdesign_units *u, slosh_model_kind kind, int32_t raw, int rate);

/* Headroom between a FIR level's bound and the int32 range (2^31 / 2 / bound). */
#define SLOSH_Q31_FIR_HEADROOM 2.0

/*
 * FIR level formats: level k (0..n_levels-1) holds |value| <= bound[k] (SI)
 * with the most fractional bits that leave SLOSH_Q31_FIR_HEADROOM, and the
 * sample rate 1/dt as a 32-bit mantissa and shift. Errors: SLOSH_E_NULL,
 * SLOSH_E_NONFINITE, SLOSH_E_RANGE (n_levels outside 1..SLOSH_FIR_Q31_MAX_STAGES + 1,
 * bounds not positive, or a bound needing fewer than 0 or more than 40 bits).
 */
slosh_status slosh_qdesign_fir(double dt, const double *bound, int n_levels, slosh_fir_q31_format *out);

/*
 * Tilt-law formats: inputs from the translation FIR's levels 2..4 (`lin`) and
 * the rotation FIR's levels 0..2 (`rot`), outputs sized for |omega| <=
 * max_omega and |domega| <= max_domega with SLOSH_Q31_FIR_HEADROOM; g and
 * beta_max converted with range checks. Errors: SLOSH_E_NULL,
 * SLOSH_E_NONFINITE, SLOSH_E_RANGE (a value that does not fit, beta_max
 * outside (0, pi/2), or shifts the law cannot combine).
 */
slosh_status slosh_qdesign_tilt(const slosh_fir_q31_format *lin, const slosh_fir_q31_format *rot, double g,
                                   double beta_max, double max_omega, double max_domega,
                                   slosh_tilt_q31_format *out);

/*
 * The fixed-point tick's configuration from the float one. lin_ceiling and
 * rot_ceiling are the largest limits setpoints may request (the formats are
 * sized for them; NULL: twice the configured limits). Level bounds: level 0
 * the workspace diagonal (so that any distance inside it fits), level k the
 * ceiling of derivative k times 2 (mid-motion retargets), level 2 also
 * holding g, the level after the limited ones the previous bound over the
 * zero-placing stage's duration. Errors as the float slosh_ctrl_init, plus
 * SLOSH_E_RANGE when a format cannot hold its bound.
 */
slosh_status slosh_qdesign_ctrl(const slosh_ctrl_config *cfg, const slosh_limits *lin_ceiling,
                                   const slosh_limits *rot_ceiling, slosh_ctrl_q31_config *out);

/* Limits in the level formats of fmt (vel level 1 ... snap level 4), rounded. */
slosh_limits_q31 slosh_qdesign_limits(const slosh_limits *l, const slosh_fir_q31_format *fmt);

/* A float setpoint in the formats of a designed fixed tick: target and gamma
 * quantised to level 0 of the translation and rotation cascades, limits with
 * slosh_qdesign_limits, tilt copied. */
void slosh_qdesign_setpoint(const slosh_setpoint *sp, const slosh_ctrl_q31_config *c, slosh_setpoint_q31 *out);

/* A fixed tick's output in SI units (the float tick's output struct): pose,
 * rates, centre and gamma levels, heights, tilt, flags and active limits from
 * the formats of the designed configuration c; rot from the quaternion. */
void slosh_qdesign_output_to_real(const slosh_ctrl_q31_config *c, const slosh_ctrl_q31_output *q,
                                  slosh_ctrl_output *out);

/*
 * The fixed-point twin of a (double) law table for a designed tick c: knot
 * positions in fine units (level 0 << SLOSH_LAW_Q31_FINE), velocities and
 * accelerations in levels 1 and 2 of each FIR, the segment multipliers
 * (slosh_law_q31.h) as 32-bit mantissas with shifts, and the brake designed
 * by slosh_law_brake_ticks for the law's bounds under brake_lin/brake_rot
 * (in the designed formats too, so the tick can refuse the table when its
 * active limits are lower). knots holds capacity entries (n_seg + 1 needed).
 * Errors: SLOSH_E_NULL, those of slosh_law_check, SLOSH_E_RANGE (too few
 * knots, a value or multiplier the formats do not hold).
 */
slosh_status slosh_qdesign_law(const slosh_law *law, const slosh_ctrl_q31_config *c, const slosh_limits *brake_lin,
                               const slosh_limits *brake_rot, slosh_law_q31 *out, slosh_law_q31_knot *knots,
                               size_t capacity);

/* A fixed law sample (levels of c's formats) in SI units. */
void slosh_qdesign_law_sample_to_real(const slosh_ctrl_q31_config *c, const slosh_law_q31_sample *q,
                                      slosh_law_sample *out);

/* round(v 2^shift) saturated to int32 (NaN gives 0): conversion of FIR samples. */
int32_t slosh_qdesign_quantize(double v, int shift);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_QDESIGN_H */
