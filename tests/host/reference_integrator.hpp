// reference_integrator.hpp - adaptive Dormand-Prince 5(4) integrator with
// tight tolerances, used as the independent reference for the fixed-step
// estimator. It evaluates the excitation exactly at every stage time.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

namespace slosh_test {

template <size_t N>
using State = std::array<double, N>;

// Integrates y' = f(t, y) from t0 to each time in `outputs` (increasing),
// calling sink(t, y) there. Steps never cross an output time, so dense
// output is not needed. rtol/atol are per-component.
template <size_t N>
void dopri5(const std::function<State<N>(double, const State<N> &)> &f, double t0, State<N> y,
            const std::vector<double> &outputs, double rtol, double atol,
            const std::function<void(double, const State<N> &)> &sink, double h_max = 1e-3)
{
    static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static const double a21 = 1.0 / 5;
    static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
    static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
    static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                        a65 = -5103.0 / 18656;
    static const double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
    static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                        e6 = 22.0 / 525, e7 = -1.0 / 40;
    double t = t0, h = 1e-4;
    for (double t_out : outputs) {
        while (t < t_out - 1e-15) {
            h = std::min({h, h_max, t_out - t});
            State<N> k1 = f(t, y), tmp, k2, k3, k4, k5, k6, k7, yn;
            for (size_t i = 0; i < N; ++i) tmp[i] = y[i] + h * a21 * k1[i];
            k2 = f(t + c2 * h, tmp);
            for (size_t i = 0; i < N; ++i) tmp[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
            k3 = f(t + c3 * h, tmp);
            for (size_t i = 0; i < N; ++i) tmp[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
            k4 = f(t + c4 * h, tmp);
            for (size_t i = 0; i < N; ++i)
                tmp[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
            k5 = f(t + c5 * h, tmp);
            for (size_t i = 0; i < N; ++i)
                tmp[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
            k6 = f(t + h, tmp);
            for (size_t i = 0; i < N; ++i)
                yn[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
            k7 = f(t + h, yn);
            double err = 0;
            for (size_t i = 0; i < N; ++i) {
                const double ei = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
                const double sc = atol + rtol * std::max(std::fabs(y[i]), std::fabs(yn[i]));
                err = std::max(err, std::fabs(ei) / sc);
            }
            if (err <= 1.0) {
                t += h;
                y = yn;
            }
            const double fac = err > 0 ? 0.9 * std::pow(err, -0.2) : 5.0;
            h *= std::clamp(fac, 0.2, 5.0);
        }
        sink(t_out, y);
    }
}

}  // namespace slosh_test
