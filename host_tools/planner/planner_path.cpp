// planner_path.cpp - assigned paths (see header).
#include "planner_path.hpp"

#include <cmath>
#include <cstdio>

#include "json.hpp"
#include "motion_csv.hpp"
#include "planner_bspline.hpp"

namespace slosh {
namespace planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

double norm(const Vec3 &v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

std::string num(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

}  // namespace

Path Path::line(double length, const Vec3 &direction)
{
    if (!std::isfinite(length) || !(length > 0)) throw PathError("line: the length must be a finite number > 0");
    const double n = norm(direction);
    if (!std::isfinite(n) || !(n > 0)) throw PathError("line: the direction must be a finite, non-zero vector");
    Path p;
    p.kind_ = Kind::Line;
    p.a_ = length;
    for (int i = 0; i < 3; ++i) p.u_[static_cast<size_t>(i)] = direction[static_cast<size_t>(i)] / n;
    p.finish();
    return p;
}

Path Path::arch(double radius, double gamma)
{
    if (!std::isfinite(radius) || !(radius > 0)) throw PathError("arch: the radius must be a finite number > 0");
    if (!std::isfinite(gamma)) throw PathError("arch: the plane angle gamma must be finite");
    Path p;
    p.kind_ = Kind::Arch;
    p.a_ = radius;
    p.b_ = gamma;
    p.finish();
    return p;
}

Path Path::spline(int degree, const std::vector<Vec3> &control, const std::vector<double> &knots)
{
    if (degree < 3 || degree > 7) throw PathError("spline: the degree must be 3..7, got " + std::to_string(degree));
    const size_t n = control.size();
    if (n < static_cast<size_t>(degree) + 1 || n > 10000)
        throw PathError("spline: degree " + std::to_string(degree) + " needs " + std::to_string(degree + 1) +
                        "..10000 control points, got " + std::to_string(n));
    for (size_t j = 0; j < n; ++j)
        for (double c : control[j])
            if (!std::isfinite(c)) throw PathError("spline: control point " + std::to_string(j) + " is not finite");
    Path p;
    p.kind_ = Kind::Spline;
    p.degree_ = degree;
    p.ctrl_ = control;
    if (knots.empty()) {
        p.knots_ = clamped_uniform_knots(static_cast<int>(n), degree);
    } else {
        if (knots.size() != n + static_cast<size_t>(degree) + 1)
            throw PathError("spline: " + std::to_string(n) + " control points of degree " + std::to_string(degree) +
                            " need " + std::to_string(n + static_cast<size_t>(degree) + 1) + " knots, got " +
                            std::to_string(knots.size()));
        for (size_t i = 0; i < knots.size(); ++i) {
            if (!std::isfinite(knots[i])) throw PathError("spline: knot " + std::to_string(i) + " is not finite");
            if (i > 0 && knots[i] < knots[i - 1]) throw PathError("spline: the knots must not decrease");
        }
        for (int i = 0; i <= degree; ++i)
            if (knots[static_cast<size_t>(i)] != 0.0 || knots[knots.size() - 1 - static_cast<size_t>(i)] != 1.0)
                throw PathError("spline: the knots must start with degree + 1 zeros and end with degree + 1 ones");
        for (size_t i = static_cast<size_t>(degree) + 1; i < n;) {
            size_t m = 1;
            while (i + m < n && knots[i + m] == knots[i]) ++m;
            if (static_cast<int>(m) > degree - 2)
                throw PathError("spline: interior knot " + num(knots[i]) + " repeated " + std::to_string(m) +
                                " times (at most degree - 2, so the acceleration stays continuous)");
            i += m;
        }
        p.knots_ = knots;
    }
    p.basis_ = SplineBasisTable(p.knots_, degree, static_cast<int>(n));
    p.finish();
    return p;
}

PathPoint Path::at(double s) const
{
    s = std::fmin(1.0, std::fmax(0.0, s));
    PathPoint q;
    switch (kind_) {
    case Kind::Line:
        for (size_t i = 0; i < 3; ++i) {
            q.r[i] = a_ * s * u_[i];
            q.d1[i] = a_ * u_[i];
        }
        break;
    case Kind::Arch: {
        const double r = a_, phi = kPi * s, c = std::cos(phi), sn = std::sin(phi);
        const Vec3 e2{0.0, std::cos(b_), std::sin(b_)};
        const double k1 = r * kPi, k2 = k1 * kPi, k3 = k2 * kPi;
        q.r = {r * (1 - c), r * sn * e2[1], r * sn * e2[2]};
        q.d1 = {k1 * sn, k1 * c * e2[1], k1 * c * e2[2]};
        q.d2 = {k2 * c, -k2 * sn * e2[1], -k2 * sn * e2[2]};
        q.d3 = {-k3 * sn, -k3 * c * e2[1], -k3 * c * e2[2]};
        break;
    }
    case Kind::Spline: {
        SplineBasisTable::Rows ders;
        const int span = basis_.eval(s, ders);
        Vec3 *out[4] = {&q.r, &q.d1, &q.d2, &q.d3};
        for (size_t k = 0; k < 4; ++k)
            for (int j = 0; j <= degree_; ++j) {
                const Vec3 &P = ctrl_[static_cast<size_t>(span - degree_ + j)];
                for (size_t i = 0; i < 3; ++i) (*out[k])[i] += ders[k][static_cast<size_t>(j)] * P[i];
            }
        break;
    }
    }
    return q;
}

void Path::finish()
{
    // Arc length by composite Simpson on 2000 intervals, and the smallest speed.
    const int m = 2000;
    double sum = 0, min_speed = 1e300;
    for (int k = 0; k <= m; ++k) {
        const double v = norm(at(static_cast<double>(k) / m).d1);
        min_speed = std::fmin(min_speed, v);
        sum += v * (k == 0 || k == m ? 1.0 : (k % 2 ? 4.0 : 2.0));
    }
    length_ = sum / (3.0 * m);
    if (!std::isfinite(length_)) throw PathError("path: its length is not a finite number");
    if (!(length_ >= 1e-3)) throw PathError("path: degenerate, length " + num(length_) + " m (at least 1 mm)");
    if (!(min_speed >= 1e-3 * length_))
        throw PathError("path: degenerate, |dr/ds| falls to " + num(min_speed) +
                        " m (a standstill or cusp on the path; at least 1e-3 of its length)");
}

std::string Path::describe() const
{
    switch (kind_) {
    case Kind::Line:
        return "line " + num(a_) + " m along (" + num(u_[0]) + ", " + num(u_[1]) + ", " + num(u_[2]) + ")";
    case Kind::Arch:
        return "arch r = " + num(a_) + " m, gamma = " + num(b_ * 180.0 / kPi) + " deg";
    case Kind::Spline:
        return "spline of degree " + std::to_string(degree_) + ", " + std::to_string(ctrl_.size()) +
               " control points, length " + num(length_) + " m";
    }
    return "";
}

Path parse_spline_json(const std::string &text, const std::string &name)
{
    const Json doc = parse_json(text, name);
    if (!doc.is_object()) throw JsonError(name + ": a spline file is a JSON object");
    const double d = json_number_at(doc, "degree");
    if (d != std::floor(d) || d < 0 || d > 100) throw PathError(name + ": degree must be an integer");
    if (!doc.contains("control_points") || !doc["control_points"].is_array())
        throw JsonError(name + ": control_points must be an array of [x, y, z]");
    std::vector<Vec3> ctrl;
    for (const auto &p : doc["control_points"]) {
        if (!p.is_array() || p.size() != 3) throw JsonError(name + ": each control point is [x, y, z]");
        Vec3 v;
        for (size_t i = 0; i < 3; ++i) {
            if (!p[i].is_number()) throw JsonError(name + ": control point coordinates must be numbers");
            v[i] = p[i].get<double>();
        }
        ctrl.push_back(v);
        if (ctrl.size() > 10000) throw PathError(name + ": more than 10000 control points");
    }
    std::vector<double> knots;
    if (doc.contains("knots")) {
        if (!doc["knots"].is_array()) throw JsonError(name + ": knots must be an array of numbers");
        for (const auto &k : doc["knots"]) {
            if (!k.is_number()) throw JsonError(name + ": knots must be numbers");
            knots.push_back(k.get<double>());
            if (knots.size() > 20010) throw PathError(name + ": too many knots");
        }
    }
    try {
        return Path::spline(static_cast<int>(d), ctrl, knots);
    } catch (const PathError &e) {
        throw PathError(name + ": " + e.what());
    }
}

Path read_spline_file(const std::string &file) { return parse_spline_json(read_text_file(file), file); }

}  // namespace planner
}  // namespace slosh
