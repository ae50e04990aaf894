/*
 * slosh_params.h - equivalent mechanical-model parameters of a cylindrical
 * container (Di Leva et al., 4D sloshing paper, eqs. 12-17 and 29).
 *
 * For mode n (xi_n = n-th root of J1'):
 *   omega_n = sqrt(g xi_n/R tanh(xi_n h/R))                       (12)
 *   m_n     = m_F 2R tanh(xi_n h/R) / (xi_n h (xi_n^2 - 1))       (13)
 *   h_n     = h/2 [1 - 2R tanh(xi_n h/R)/(xi_n h)]                 (14)
 *   l_n     = g/omega_n^2                                          (28/29)
 *   zeta_n  = 0.92 sqrt(nu/sqrt(g R^3)) [1 + 0.318/sinh(xi_n h/R)
 *             (1 + (1 - h/R)/cosh(xi_n h/R))]                      (17)
 * with nu the kinematic viscosity. Eq. (17) as printed uses 1.84 h/R for all
 * modes; the paper's Table 2 is reproduced with xi_n h/R per mode, which is
 * what this module does. h_n is measured from the undisturbed liquid centre
 * of mass, which sits h/2 above the container base.
 */
#ifndef SLOSH_PARAMS_H
#define SLOSH_PARAMS_H

#include "slosh/slosh_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Physical description of a container and its liquid (SI units). */
typedef struct {
    slosh_real radius;              /* R [m], > 0 */
    slosh_real fill_height;         /* static liquid height h [m], > 0 */
    slosh_real density;             /* rho [kg/m^3], > 0 */
    slosh_real kinematic_viscosity; /* nu [m^2/s], > 0 */
    slosh_real gravity;             /* g [m/s^2], > 0 */
} slosh_container;

/* Water at 20 degC in standard gravity (values that reproduce Table 2). */
#define SLOSH_WATER_DENSITY 998.2
#define SLOSH_WATER_KINEMATIC_VISCOSITY 1.0e-6

/* The papers' experimental container (R = 49 mm, filled to h = 78 mm): the
 * tools' default and the MCU images' built-in scenario. */
#define SLOSH_PAPER_RADIUS 0.049
#define SLOSH_PAPER_FILL_HEIGHT 0.078

/* Accepted h/R range of the model, and the experimentally validated one. */
#define SLOSH_FILL_RATIO_MIN 0.3
#define SLOSH_FILL_RATIO_MAX 3.0
#define SLOSH_FILL_RATIO_VALIDATED_MIN 0.6
#define SLOSH_FILL_RATIO_VALIDATED_MAX 1.6

/* Physical ranges accepted for a container and its liquid (SI units): from a
 * 1 mm vial to a 10 m tank, liquids from light hydrocarbons to mercury and
 * from liquid metals to glycerol, gravity from the Moon's to ten g. Values
 * outside them are refused: the models were never meant for them, and at the
 * extremes (1e-300, 1e300) the parameter formulas themselves underflow or
 * overflow. The fill height is bounded through h/R below. */
#define SLOSH_RADIUS_MIN 1e-3
#define SLOSH_RADIUS_MAX 10.0
#define SLOSH_DENSITY_MIN 100.0
#define SLOSH_DENSITY_MAX 3.0e4
#define SLOSH_KINEMATIC_VISCOSITY_MIN 1e-8
#define SLOSH_KINEMATIC_VISCOSITY_MAX 1e-2
#define SLOSH_GRAVITY_MIN 1.0
#define SLOSH_GRAVITY_MAX 100.0

/* Parameters of one sloshing mode. */
typedef struct {
    slosh_real xi;     /* n-th root of J1'(x) = 0 */
    slosh_real omega;  /* natural frequency [rad/s] */
    slosh_real length; /* l_n = g/omega^2 [m] (pendulum length, paraboloid scale) */
    slosh_real mass;   /* m_n [kg] */
    slosh_real height; /* h_n above the undisturbed centre of mass [m] */
    slosh_real zeta;   /* damping ratio */
} slosh_mode_params;

/* Parameters of the whole model. */
typedef struct {
    slosh_container container;
    slosh_real liquid_mass; /* m_F = rho pi R^2 h [kg] */
    int n_modes;            /* 1..SLOSH_MAX_MODES */
    slosh_mode_params mode[SLOSH_MAX_MODES];
} slosh_params;

/* Fills *c with water at 20 degC, standard gravity, and the given geometry. */
void slosh_container_water(slosh_container *c, slosh_real radius, slosh_real fill_height);

/*
 * Computes the parameters of n_modes modes.
 * Returns SLOSH_OK, SLOSH_WARN_UNVALIDATED_RANGE (parameters valid, h/R outside
 * 0.6..1.6), or an error (SLOSH_E_NULL, SLOSH_E_NONFINITE, SLOSH_E_RANGE for
 * values outside the physical ranges above, h/R outside 0.3..3, or n_modes
 * outside 1..5); on error
 * *out is left untouched.
 */
slosh_status slosh_params_compute(const slosh_container *c, int n_modes, slosh_params *out);

#ifdef __cplusplus
}
#endif

#endif /* SLOSH_PARAMS_H */
