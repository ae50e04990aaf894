// planner_path.hpp - the assigned path r(s), s in [0, 1], of the tray origin
// O' (thesis section 3.1), with its first three derivatives in s:
//   line   r(s) = L s u                      (length L, unit direction u)
//   arch   r(s) = r (1 - cos phi) e1 + r sin phi e2,  phi = pi s,
//          e1 = (1, 0, 0), e2 = (0, cos gamma, sin gamma): the thesis'
//          semicircle (figure 3.3), diameter 2r on the x axis from the origin,
//          its plane turned by gamma about that diameter
//   spline r(s) = sum_j B_j^d(s) p_j          (eq. 3.4; degree d, clamped knots)
#pragma once

#include "input_error.hpp"
#include "planner_bspline.hpp"

#include <array>
#include <string>
#include <vector>

namespace slosh {
namespace planner {

using Vec3 = std::array<double, 3>;

// A path that cannot be planned on (bad numbers, degenerate geometry).
struct PathError : InputError {
    using InputError::InputError;
};

struct PathPoint {
    Vec3 r{}, d1{}, d2{}, d3{};  // r and dr/ds, d2r/ds2, d3r/ds3
};

class Path {
public:
    enum class Kind { Line, Arch, Spline };

    // length > 0, direction finite and not zero (normalised here).
    static Path line(double length, const Vec3 &direction);
    // radius > 0; gamma in radians.
    static Path arch(double radius, double gamma);
    // degree 3..7 (acceleration continuous along the path), at least degree + 1
    // control points (at most 10000), finite; knots empty (clamped uniform) or
    // n + degree + 1 non-decreasing values from degree + 1 zeros to degree + 1
    // ones, no interior knot repeated more than degree - 2 times. Refused as
    // degenerate: a path shorter than 1 mm, or one whose speed |dr/ds| falls
    // below 1e-3 of its length anywhere (a cusp or a standstill on the path).
    static Path spline(int degree, const std::vector<Vec3> &control, const std::vector<double> &knots = {});

    Kind kind() const { return kind_; }
    PathPoint at(double s) const;  // s clamped to [0, 1]
    double length() const { return length_; }  // arc length (quadrature)
    std::string describe() const;

private:
    Kind kind_ = Kind::Line;
    double a_ = 0, b_ = 0;  // line: length; arch: radius, gamma
    Vec3 u_{};              // line direction
    int degree_ = 0;
    std::vector<Vec3> ctrl_;
    std::vector<double> knots_;
    SplineBasisTable basis_;  // the spline's basis, piecewise polynomial
    double length_ = 0;
    void finish();  // length and degeneracy checks
};

// A spline path from a JSON file {"degree": d, "control_points": [[x, y, z], ...],
// "knots": [...] (optional)} in metres; PathError / JsonError naming the file.
Path read_spline_file(const std::string &file);
Path parse_spline_json(const std::string &text, const std::string &name);

}  // namespace planner
}  // namespace slosh
