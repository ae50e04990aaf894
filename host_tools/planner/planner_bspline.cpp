// planner_bspline.cpp - B-spline basis (see header).
#include "planner_bspline.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace slosh {
namespace planner {
namespace {
constexpr int kMaxOrder = 8;  // degree 7 at most (paths 3..7, the law 5)
}  // namespace

std::vector<double> clamped_uniform_knots(int n_control, int degree)
{
    std::vector<double> k;
    const int interior = n_control - degree - 1;
    for (int i = 0; i <= degree; ++i) k.push_back(0.0);
    for (int i = 1; i <= interior; ++i) k.push_back(static_cast<double>(i) / (interior + 1));
    for (int i = 0; i <= degree; ++i) k.push_back(1.0);
    return k;
}

int bspline_span(const std::vector<double> &knots, int degree, int n_control, double x)
{
    const int n = n_control - 1;
    if (x >= knots[static_cast<size_t>(n + 1)]) {
        // The last non-empty span.
        int s = n;
        while (s > degree && knots[static_cast<size_t>(s)] >= knots[static_cast<size_t>(n + 1)]) --s;
        return s;
    }
    if (x <= knots[static_cast<size_t>(degree)]) {
        int s = degree;
        while (s < n && knots[static_cast<size_t>(s + 1)] <= knots[static_cast<size_t>(degree)]) ++s;
        return s;
    }
    const auto it = std::upper_bound(knots.begin() + degree, knots.begin() + n + 1, x);
    return static_cast<int>(it - knots.begin()) - 1;
}

void bspline_basis(const std::vector<double> &U, int p, int span, double x, int n_deriv,
                   std::vector<std::vector<double>> &ders)
{
    // Fixed-size work arrays (no allocation: the planner evaluates the path at
    // every half step of every simulation).
    if (p < 0 || p >= kMaxOrder) throw std::invalid_argument("bspline_basis: degree 0..7");
    const size_t P = static_cast<size_t>(p);
    std::array<std::array<double, kMaxOrder>, kMaxOrder> ndu{};
    std::array<double, kMaxOrder> left{}, right{};
    ndu[0][0] = 1.0;
    for (size_t j = 1; j <= P; ++j) {
        left[j] = x - U[static_cast<size_t>(span) + 1 - j];
        right[j] = U[static_cast<size_t>(span) + j] - x;
        double saved = 0.0;
        for (size_t r = 0; r < j; ++r) {
            ndu[j][r] = right[r + 1] + left[j - r];
            const double temp = ndu[j][r] == 0.0 ? 0.0 : ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    const size_t K = static_cast<size_t>(n_deriv);
    if (ders.size() != K + 1) ders.resize(K + 1);
    for (auto &row : ders) row.assign(P + 1, 0.0);  // keeps the rows' storage
    for (size_t j = 0; j <= P; ++j) ders[0][j] = ndu[j][P];
    std::array<std::array<double, kMaxOrder>, 2> a{};
    for (int r = 0; r <= p; ++r) {
        int s1 = 0, s2 = 1;
        a[0][0] = 1.0;
        for (int k = 1; k <= n_deriv; ++k) {
            double d = 0.0;
            const int rk = r - k, pk = p - k;
            if (r >= k) {
                const double den = ndu[static_cast<size_t>(pk + 1)][static_cast<size_t>(rk)];
                a[s2][0] = den == 0.0 ? 0.0 : a[s1][0] / den;
                d = a[s2][0] * ndu[static_cast<size_t>(rk)][static_cast<size_t>(pk)];
            }
            const int j1 = rk >= -1 ? 1 : -rk;
            const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
            for (int j = j1; j <= j2; ++j) {
                const double den = ndu[static_cast<size_t>(pk + 1)][static_cast<size_t>(rk + j)];
                a[s2][static_cast<size_t>(j)] =
                    den == 0.0 ? 0.0 : (a[s1][static_cast<size_t>(j)] - a[s1][static_cast<size_t>(j - 1)]) / den;
                d += a[s2][static_cast<size_t>(j)] * ndu[static_cast<size_t>(rk + j)][static_cast<size_t>(pk)];
            }
            if (r <= pk) {
                const double den = ndu[static_cast<size_t>(pk + 1)][static_cast<size_t>(r)];
                a[s2][static_cast<size_t>(k)] = den == 0.0 ? 0.0 : -a[s1][static_cast<size_t>(k - 1)] / den;
                d += a[s2][static_cast<size_t>(k)] * ndu[static_cast<size_t>(r)][static_cast<size_t>(pk)];
            }
            ders[static_cast<size_t>(k)][static_cast<size_t>(r)] = d;
            std::swap(s1, s2);
        }
    }
    double f = p;
    for (int k = 1; k <= n_deriv; ++k) {
        for (size_t j = 0; j <= P; ++j) ders[static_cast<size_t>(k)][j] *= f;
        f *= (p - k);
    }
}

std::vector<std::vector<double>> bspline_rows(const std::vector<double> &knots, int degree, int n_control, double x,
                                              int n_deriv)
{
    const int span = bspline_span(knots, degree, n_control, x);
    std::vector<std::vector<double>> ders;
    bspline_basis(knots, degree, span, x, n_deriv, ders);
    std::vector<std::vector<double>> rows(static_cast<size_t>(n_deriv + 1),
                                          std::vector<double>(static_cast<size_t>(n_control), 0.0));
    for (int k = 0; k <= n_deriv; ++k)
        for (int j = 0; j <= degree; ++j) rows[static_cast<size_t>(k)][static_cast<size_t>(span - degree + j)] =
            ders[static_cast<size_t>(k)][static_cast<size_t>(j)];
    return rows;
}

SplineBasisTable::SplineBasisTable(const std::vector<double> &knots, int degree, int n_control)
    : degree_(degree), n_(n_control), knots_(knots)
{
    if (degree < 0 || degree >= kMaxOrder || n_control < degree + 1 ||
        knots.size() != static_cast<size_t>(n_control + degree + 1))
        throw std::invalid_argument("SplineBasisTable: degree 0..7 and n_control + degree + 1 knots");
    auto coef = std::make_shared<std::vector<Span>>(static_cast<size_t>(n_control));
    std::vector<std::vector<double>> ders;
    for (int k = degree; k < n_control; ++k) {
        if (!(knots[static_cast<size_t>(k)] < knots[static_cast<size_t>(k + 1)])) continue;  // empty span
        bspline_basis(knots, degree, k, knots[static_cast<size_t>(k)], degree, ders);
        double fact = 1.0;
        for (int p = 0; p <= degree; ++p) {
            if (p > 0) fact *= p;
            for (int j = 0; j <= degree; ++j)
                (*coef)[static_cast<size_t>(k)][static_cast<size_t>(j)][static_cast<size_t>(p)] =
                    ders[static_cast<size_t>(p)][static_cast<size_t>(j)] / fact;
        }
    }
    coef_ = std::move(coef);
}

int SplineBasisTable::eval(double x, Rows &rows) const
{
    const int span = bspline_span(knots_, degree_, n_, x);
    const double t = x - knots_[static_cast<size_t>(span)];
    const Span &c = (*coef_)[static_cast<size_t>(span)];
    for (int j = 0; j <= degree_; ++j) {
        const auto &a = c[static_cast<size_t>(j)];
        // Horner with the first three derivatives (repeated synthetic division).
        double b = a[static_cast<size_t>(degree_)], d1 = 0.0, d2 = 0.0, d3 = 0.0;
        for (int p = degree_ - 1; p >= 0; --p) {
            d3 = d3 * t + d2;
            d2 = d2 * t + d1;
            d1 = d1 * t + b;
            b = b * t + a[static_cast<size_t>(p)];
        }
        const size_t J = static_cast<size_t>(j);
        rows[0][J] = b;
        rows[1][J] = d1;
        rows[2][J] = 2.0 * d2;
        rows[3][J] = 6.0 * d3;
    }
    return span;
}

}  // namespace planner
}  // namespace slosh
