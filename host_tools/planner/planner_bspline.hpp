// planner_bspline.hpp - B-spline basis functions and their derivatives
// (Cox-de Boor recursion, Piegl & Tiller's algorithms A2.1-A2.3), shared by
// the assigned spline path and the motion law.
#pragma once

#include <array>
#include <memory>
#include <vector>

namespace slosh {
namespace planner {

// Knots 0 (degree + 1 times), n - degree - 1 equally spaced interior knots,
// 1 (degree + 1 times): the clamped uniform vector for n control points.
std::vector<double> clamped_uniform_knots(int n_control, int degree);

// Index of the knot span holding x (clamped to [knots[degree], knots[n]]).
int bspline_span(const std::vector<double> &knots, int degree, int n_control, double x);

// ders[k][j]: k-th derivative (k = 0..n_deriv) of the basis functions
// N_{span-degree+j} (j = 0..degree) at x; the others are zero there.
void bspline_basis(const std::vector<double> &knots, int degree, int span, double x, int n_deriv,
                   std::vector<std::vector<double>> &ders);

// Dense row form: row[k][i] = d^k N_i / dx^k at x, i = 0..n_control-1.
std::vector<std::vector<double>> bspline_rows(const std::vector<double> &knots, int degree, int n_control, double x,
                                              int n_deriv);

// The basis of one knot vector in piecewise polynomial form, for evaluation at
// many points (the planner's simulations evaluate the path and the rotation law
// at every half step): on span k each N_j is a polynomial in t = x - knots[k],
// its coefficients the Taylor coefficients at knots[k] from bspline_basis (at
// construction), evaluated by Horner's scheme with its first three derivatives:
// no division per point (bspline_basis: about 30).
class SplineBasisTable {
public:
    static constexpr int kMaxOrder = 8;  // degree 7 at most
    using Rows = std::array<std::array<double, kMaxOrder>, 4>;

    SplineBasisTable() = default;
    SplineBasisTable(const std::vector<double> &knots, int degree, int n_control);
    bool empty() const { return knots_.empty(); }

    // The span holding x (as bspline_span) and, in rows[k][j], the k-th derivative
    // (k = 0..3) of N_{span-degree+j} (j = 0..degree) at x.
    int eval(double x, Rows &rows) const;

private:
    int degree_ = 0, n_ = 0;
    std::vector<double> knots_;
    // (*coef_)[span][j][p]: coefficient of t^p in N_{span-degree+j} on that span; shared
    // by copies (a Path is copied with every PlanSpec, and holds up to 10000 spans)
    using Span = std::array<std::array<double, kMaxOrder>, kMaxOrder>;
    std::shared_ptr<const std::vector<Span>> coef_;
};

}  // namespace planner
}  // namespace slosh
