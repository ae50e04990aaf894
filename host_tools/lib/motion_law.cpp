// motion_law.cpp - closed-form modified trapezoidal law (see header).
#include "motion_law.hpp"

#include <cmath>

namespace slosh {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Normalised law on the first half, tau in [0, 1/2]: value, d/dtau, d2/dtau2.
void first_half(double tau, double &s, double &v, double &a)
{
    const double A = ModifiedTrapezoid::kPeak;
    const double w = 8.0 * kPi;
    const double v1 = A / 16.0;  // velocity at tau = 1/8
    const double s1 = 0.5 * A * (1.0 / 128.0 - 2.0 / (w * w));
    if (tau <= 0.125) {
        a = 0.5 * A * (1.0 - std::cos(w * tau));
        v = 0.5 * A * (tau - std::sin(w * tau) / w);
        s = 0.5 * A * (0.5 * tau * tau + (std::cos(w * tau) - 1.0) / (w * w));
        return;
    }
    const double v2 = v1 + A * 0.25;  // velocity at tau = 3/8
    const double s2 = s1 + v1 * 0.25 + 0.5 * A * 0.0625;
    if (tau <= 0.375) {
        const double u = tau - 0.125;
        a = A;
        v = v1 + A * u;
        s = s1 + v1 * u + 0.5 * A * u * u;
        return;
    }
    const double u = tau - 0.375;  // a = A/2 (1 + cos w u) here
    a = 0.5 * A * (1.0 + std::cos(w * u));
    v = v2 + 0.5 * A * (u + std::sin(w * u) / w);
    s = s2 + v2 * u + 0.5 * A * (0.5 * u * u + (1.0 - std::cos(w * u)) / (w * w));
}

}  // namespace

LawSample ModifiedTrapezoid::at(double t) const
{
    LawSample out;
    const double tau = t / T_;
    if (!(tau > 0.0)) return out;
    if (tau >= 1.0) {
        out.s = 1.0;
        return out;
    }
    double s, v, a;
    if (tau <= 0.5) {
        first_half(tau, s, v, a);
    } else {  // point symmetry about (1/2, 1/2)
        first_half(1.0 - tau, s, v, a);
        s = 1.0 - s;
        a = -a;
    }
    out.s = s;
    out.ds = v / T_;
    out.dds = a / (T_ * T_);
    return out;
}

}  // namespace slosh
