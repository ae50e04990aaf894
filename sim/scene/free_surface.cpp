// free_surface.cpp - the liquid's free surface from the plant's mode states (see header).
#include "free_surface.hpp"

#include <cmath>
#include <stdexcept>

#include "slosh/slosh_height.h"

namespace slosh::sim {

namespace {

bool finite(double x) { return std::isfinite(x); }

}  // namespace

LiquidSurface liquid_surface(const slosh_params &p, slosh_model_kind model, slosh_height_formula formula, int modes,
                             const double *eta_mode, const ModeState4 *state, double spin)
{
    if (modes < 0 || modes > p.n_modes || modes > kSurfaceMaxModes)
        throw std::invalid_argument("surface: modes " + std::to_string(modes) + " outside 0.." + std::to_string(p.n_modes));
    if (modes > 0 && (eta_mode == nullptr || state == nullptr)) throw std::invalid_argument("surface: no mode data");
    if (!finite(spin)) throw std::invalid_argument("surface: spin is not finite");
    LiquidSurface s;
    s.radius = p.container.radius;
    s.fill_height = p.container.fill_height;
    s.gravity = p.container.gravity;
    s.modes = modes;
    s.spin = spin;
    const bool all = slosh_height_sums_modes(formula) != 0;
    for (int n = 0; n < modes; ++n) {
        const ModeState4 &q = state[n];
        for (double v : q)
            if (!finite(v)) throw std::invalid_argument("surface: mode " + std::to_string(n + 1) + " state is not finite");
        const double a = eta_mode[n];
        if (!finite(a) || a < 0)
            throw std::invalid_argument("surface: mode " + std::to_string(n + 1) + " amplitude is negative or not finite");
        SurfaceMode &m = s.mode[static_cast<size_t>(n)];
        m.xi = p.mode[n].xi;
        m.amplitude = (all || n == 0) ? a : 0.0;
        if (model == SLOSH_MODEL_PEN) {
            // Bob at l (-cos phi_x sin phi_y, sin phi_x, .) relative to its pivot.
            m.direction = std::atan2(std::sin(q[1]), -std::cos(q[1]) * std::sin(q[0]));
        } else {
            m.direction = std::atan2(q[1], q[0]);
        }
    }
    return s;
}

std::string surface_problem(const LiquidSurface &s)
{
    if (!(finite(s.radius) && s.radius > 0)) return "radius must be finite and > 0";
    if (!(finite(s.fill_height) && s.fill_height > 0)) return "fill height must be finite and > 0";
    if (!(finite(s.gravity) && s.gravity > 0)) return "gravity must be finite and > 0";
    if (s.modes < 0 || s.modes > kSurfaceMaxModes) return "modes outside 0..5";
    if (!finite(s.spin)) return "spin is not finite";
    for (int n = 0; n < s.modes; ++n) {
        const SurfaceMode &m = s.mode[static_cast<size_t>(n)];
        if (!(finite(m.xi) && m.xi > 1)) return "mode " + std::to_string(n + 1) + ": xi must be finite and > 1";
        if (!(finite(m.amplitude) && m.amplitude >= 0)) return "mode " + std::to_string(n + 1) + ": amplitude must be finite and >= 0";
        if (!finite(m.direction)) return "mode " + std::to_string(n + 1) + ": direction is not finite";
    }
    return {};
}

double mode_profile(double xi, double r_over_R) { return std::cyl_bessel_j(1.0, xi * r_over_R) / std::cyl_bessel_j(1.0, xi); }

double mode_profile_slope(double xi, double r_over_R)
{
    // d/ds J1(xi s) = xi J1'(xi s), J1'(x) = J0(x) - J1(x)/x (= xi/2 at x = 0).
    const double x = xi * r_over_R;
    const double d = x > 1e-12 ? std::cyl_bessel_j(0.0, x) - std::cyl_bessel_j(1.0, x) / x : 0.5;
    return xi * d / std::cyl_bessel_j(1.0, xi);
}

double surface_elevation(const LiquidSurface &s, double r, double theta)
{
    const double u = r / s.radius;
    double e = s.spin * s.spin * (r * r - 0.5 * s.radius * s.radius) / (2.0 * s.gravity);
    for (int n = 0; n < s.modes; ++n) {
        const SurfaceMode &m = s.mode[static_cast<size_t>(n)];
        if (m.amplitude != 0) e += m.amplitude * mode_profile(m.xi, u) * std::cos(theta - m.direction);
    }
    return e;
}

double wall_elevation(const LiquidSurface &s, double theta)
{
    double e = s.spin * s.spin * s.radius * s.radius / (4.0 * s.gravity);
    for (int n = 0; n < s.modes; ++n) {
        const SurfaceMode &m = s.mode[static_cast<size_t>(n)];
        e += m.amplitude * std::cos(theta - m.direction);
    }
    return e;
}

double max_wall_elevation(const LiquidSurface &s, double *theta_at)
{
    double a = 0, b = 0;
    for (int n = 0; n < s.modes; ++n) {
        const SurfaceMode &m = s.mode[static_cast<size_t>(n)];
        a += m.amplitude * std::cos(m.direction);
        b += m.amplitude * std::sin(m.direction);
    }
    if (theta_at != nullptr) *theta_at = std::atan2(b, a);
    return std::hypot(a, b) + s.spin * s.spin * s.radius * s.radius / (4.0 * s.gravity);
}

}  // namespace slosh::sim
