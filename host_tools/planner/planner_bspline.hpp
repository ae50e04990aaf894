// planner_bspline.hpp - B-spline basis functions and their derivatives
// (Cox-de Boor recursion, Piegl & Tiller's algorithms A2.1-A2.3), shared by
// the assigned spline path and the motion law.
#pragma once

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

}  // namespace planner
}  // namespace slosh
