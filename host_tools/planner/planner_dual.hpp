// planner_dual.hpp - forward-mode derivatives for the planner's simulations.
//
// A Dual<N> carries a value and its gradient with respect to N parameters.
// Running the planning model's fixed-step integration on Dual numbers gives
// the forward sensitivities of every simulated quantity: the exact gradient
// of the discrete objective and constraints (no finite differences), at
// about N times the cost of the plain simulation.
#pragma once

#include <array>
#include <cmath>

namespace slosh {
namespace planner {

template <int N>
struct Dual {
    double v = 0;
    std::array<double, N> g{};

    Dual() = default;
    Dual(double value) : v(value) {}  // a constant (implicit on purpose: mixed arithmetic)
    static Dual variable(double value, int index)
    {
        Dual d(value);
        d.g[static_cast<size_t>(index)] = 1.0;
        return d;
    }
    Dual &operator+=(const Dual &b)
    {
        v += b.v;
        for (int i = 0; i < N; ++i) g[i] += b.g[i];
        return *this;
    }
    Dual &operator-=(const Dual &b)
    {
        v -= b.v;
        for (int i = 0; i < N; ++i) g[i] -= b.g[i];
        return *this;
    }
    Dual &operator*=(const Dual &b)
    {
        for (int i = 0; i < N; ++i) g[i] = g[i] * b.v + v * b.g[i];
        v *= b.v;
        return *this;
    }
    Dual &operator*=(double b)
    {
        v *= b;
        for (int i = 0; i < N; ++i) g[i] *= b;
        return *this;
    }
};

template <int N>
inline Dual<N> operator+(Dual<N> a, const Dual<N> &b) { return a += b; }
template <int N>
inline Dual<N> operator-(Dual<N> a, const Dual<N> &b) { return a -= b; }
template <int N>
inline Dual<N> operator-(Dual<N> a)
{
    a *= -1.0;
    return a;
}
template <int N>
inline Dual<N> operator*(Dual<N> a, const Dual<N> &b) { return a *= b; }
template <int N>
inline Dual<N> operator*(Dual<N> a, double b) { return a *= b; }
template <int N>
inline Dual<N> operator*(double b, Dual<N> a) { return a *= b; }
template <int N>
inline Dual<N> operator+(Dual<N> a, double b)
{
    a.v += b;
    return a;
}
template <int N>
inline Dual<N> operator+(double b, Dual<N> a) { return a + b; }
template <int N>
inline Dual<N> operator-(Dual<N> a, double b)
{
    a.v -= b;
    return a;
}
template <int N>
inline Dual<N> operator-(double b, const Dual<N> &a) { return -a + b; }
template <int N>
inline Dual<N> operator/(const Dual<N> &a, const Dual<N> &b)
{
    Dual<N> r;
    r.v = a.v / b.v;
    const double ib = 1.0 / b.v;
    for (int i = 0; i < N; ++i) r.g[i] = (a.g[i] - r.v * b.g[i]) * ib;
    return r;
}
template <int N>
inline Dual<N> operator/(const Dual<N> &a, double b) { return a * (1.0 / b); }
template <int N>
inline Dual<N> operator/(double a, const Dual<N> &b) { return Dual<N>(a) / b; }

// f(a) with f(a.v) = value and f'(a.v) = slope.
template <int N>
inline Dual<N> chain(const Dual<N> &a, double value, double slope)
{
    Dual<N> r;
    r.v = value;
    for (int i = 0; i < N; ++i) r.g[i] = slope * a.g[i];
    return r;
}
template <int N>
inline Dual<N> sqrt(const Dual<N> &a)
{
    const double s = std::sqrt(a.v);
    return chain(a, s, 0.5 / s);
}
template <int N>
inline Dual<N> cos(const Dual<N> &a) { return chain(a, std::cos(a.v), -std::sin(a.v)); }
template <int N>
inline Dual<N> sin(const Dual<N> &a) { return chain(a, std::sin(a.v), std::cos(a.v)); }

// The same names for plain doubles, so templated code runs on both.
inline double value_of(double a) { return a; }
template <int N>
inline double value_of(const Dual<N> &a) { return a.v; }

}  // namespace planner
}  // namespace slosh
