// free_surface.hpp - the liquid's free surface in an upright cylinder, from
// the reference plant's mode states.
//
// Elevation above the rest level in the container frame (r, theta polar about
// the axis, theta from the container x axis):
//   eta(r, theta) = sum_n A_n J1(xi_n r/R)/J1(xi_n) cos(theta - theta_n)
//                 + w^2 (r^2 - R^2/2)/(2 g)
// (paper eq. 8, xi_n the roots of J1'; the second term is the forced vortex
// of a container spinning at w about its axis, volume preserving, R^2 w^2/(4g)
// at the wall as slosh_height_vortex).
//
// Amplitude and direction of mode n from its state: A_n is the plant's own
// per-mode height map value (eta_mode[n], the wall amplitude of that mode for
// every formulation), theta_n the direction of the mode mass's horizontal
// displacement in the container frame (the surface rises on the side the
// mass moves to): PMSD/PMD/LMSD atan2(y, x); PEN with the bob at
// l (-cos phi_x sin phi_y, sin phi_x) atan2(sin phi_x, -cos phi_x sin phi_y).
// Formulas that count mode 1 only (the pendulum's) give the other modes A = 0.
// So a single mode's wall height at theta_n is the plant's eta exactly; with
// several modes the plant's eta = sum A_n bounds the wall height, reached
// where all modes point the same way.
#pragma once

#include <array>
#include <string>

#include "slosh/slosh_estimator.h"

namespace slosh::sim {

constexpr int kSurfaceMaxModes = SLOSH_MAX_MODES;

struct SurfaceMode {
    double xi = 0;         // root of J1'
    double amplitude = 0;  // A_n >= 0, wall amplitude [m]
    double direction = 0;  // theta_n [rad]
};

struct LiquidSurface {
    double radius = 0.049;       // R [m]
    double fill_height = 0.078;  // h [m]
    double gravity = SLOSH_G0;   // [m/s^2]
    int modes = 0;               // 0..kSurfaceMaxModes
    std::array<SurfaceMode, kSurfaceMaxModes> mode{};
    double spin = 0;             // angular velocity about the container axis [rad/s]
};

// One mode's state: q0, q1, dq0, dq1 (as the plant's ModeState).
using ModeState4 = std::array<double, 4>;

// Surface from the plant's parameters, model, formula and per-mode state.
// Throws std::invalid_argument naming the field on a non-finite or negative
// amplitude, a non-finite state or spin, or modes outside 0..p.n_modes.
LiquidSurface liquid_surface(const slosh_params &p, slosh_model_kind model, slosh_height_formula formula, int modes,
                             const double *eta_mode, const ModeState4 *state, double spin);

// Empty when the surface may be drawn, else what is wrong.
std::string surface_problem(const LiquidSurface &s);

// J1(xi r/R)/J1(xi): the radial shape of a mode (1 at the wall).
double mode_profile(double xi, double r_over_R);
// Its derivative with respect to r/R.
double mode_profile_slope(double xi, double r_over_R);

// Elevation above the rest level at (r, theta) [m], r in 0..R.
double surface_elevation(const LiquidSurface &s, double r, double theta);
// Elevation at the wall: sum_n A_n cos(theta - theta_n) + R^2 w^2/(4 g).
double wall_elevation(const LiquidSurface &s, double theta);
// Largest wall elevation over theta (closed form: the modes' wall terms add to
// one first harmonic) and where.
double max_wall_elevation(const LiquidSurface &s, double *theta_at = nullptr);

}  // namespace slosh::sim
