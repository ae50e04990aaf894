// planner_volumes.cpp - way-volume files, their feasibility and the nested
// path / law solve (see header).
#include "planner_volumes.hpp"

#include <nlopt.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "json.hpp"
#include "motion_csv.hpp"
#include "planner_bspline.hpp"
#include "planner_verify.hpp"

namespace slosh {
namespace planner {
namespace {

constexpr int kPathDegree = 3;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGeomTol = 1e-6;  // [m] a volume constraint counts as met within this
constexpr double kPullInside = 0.99;  // a path point pulled into its sphere lands at this fraction of the radius

std::string num(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

std::string vol_name(size_t j) { return "way-volume " + std::to_string(j + 1); }

Vec3 json_point(const Json &doc, const char *key, const std::string &name)
{
    if (!doc.contains(key) || !doc[key].is_array() || doc[key].size() != 3)
        throw JsonError(name + ": " + key + " must be [x, y, z]");
    Vec3 v;
    for (size_t i = 0; i < 3; ++i) {
        if (!doc[key][i].is_number()) throw JsonError(name + ": " + key + " coordinates must be numbers");
        v[i] = doc[key][i].get<double>();
    }
    return v;
}

double json_optional(const Json &doc, const char *key, double fallback, const std::string &name)
{
    if (!doc.contains(key)) return fallback;
    if (!doc[key].is_number()) throw JsonError(name + ": " + key + " must be a number");
    return doc[key].get<double>();
}

std::vector<std::string> split_csv(const std::string &line)
{
    std::vector<std::string> out;
    std::string cell;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) {
        const size_t a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
        out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
}

double csv_number(const std::string &cell, double fallback, const std::string &where)
{
    if (cell.empty()) {
        if (std::isnan(fallback)) throw InputError(where + ": a number is required");
        return fallback;
    }
    char *end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (end == cell.c_str() || *end != '\0') throw InputError(where + ": '" + cell + "' is not a number");
    return v;
}

// Basis row of the path at s (control points n).
std::vector<double> basis(const std::vector<double> &knots, int n, double s)
{
    return bspline_rows(knots, kPathDegree, n, s, 0)[0];
}

}  // namespace

WayProblem parse_way_volumes_json(const std::string &text, const std::string &name)
{
    const Json doc = parse_json(text, name);
    if (!doc.is_object()) throw JsonError(name + ": a way-volume file is a JSON object");
    WayProblem w;
    w.start = json_point(doc, "start", name);
    w.end = json_point(doc, "end", name);
    w.z_min = json_optional(doc, "z_min", -kInf, name);
    w.z_max = json_optional(doc, "z_max", kInf, name);
    const double pp = json_optional(doc, "path_points", 0, name);
    if (pp != std::floor(pp) || pp < 0 || pp > 60) throw JsonError(name + ": path_points must be an integer 0..60");
    w.path_points = static_cast<int>(pp);
    if (!doc.contains("volumes") || !doc["volumes"].is_array())
        throw JsonError(name + ": volumes must be an array of {\"centre\": [x, y, z], \"radius\": rho, ...}");
    for (const auto &v : doc["volumes"]) {
        if (!v.is_object()) throw JsonError(name + ": each volume is an object");
        WayVolume o;
        o.centre = json_point(v, "centre", name);
        o.radius = json_optional(v, "radius", 0.0, name);
        o.z_min = json_optional(v, "z_min", -kInf, name);
        o.z_max = json_optional(v, "z_max", kInf, name);
        o.s = json_optional(v, "s", std::numeric_limits<double>::quiet_NaN(), name);
        w.volumes.push_back(o);
        if (w.volumes.size() > 50) throw JsonError(name + ": at most 50 volumes");
    }
    return w;
}

WayProblem parse_way_volumes_csv(const std::string &text, const std::string &name)
{
    std::stringstream in(text);
    std::string line;
    int row = 0;
    bool header = false, has_start = false, has_end = false, has_bounds = false;
    WayProblem w;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    while (std::getline(in, line)) {
        ++row;
        if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
        const std::vector<std::string> c = split_csv(line);
        const std::string where = name + " line " + std::to_string(row);
        if (!header) {
            const std::vector<std::string> want = {"kind", "x", "y", "z", "radius", "z_min", "z_max", "s"};
            if (c != want) throw InputError(name + ": the header must be kind,x,y,z,radius,z_min,z_max,s");
            header = true;
            continue;
        }
        if (c.size() != 8) throw InputError(where + ": 8 cells expected, got " + std::to_string(c.size()));
        const std::string &k = c[0];
        if (k == "bounds") {
            if (has_bounds) throw InputError(where + ": a second bounds row");
            has_bounds = true;
            w.z_min = csv_number(c[5], -kInf, where);
            w.z_max = csv_number(c[6], kInf, where);
            continue;
        }
        Vec3 p{csv_number(c[1], nan, where), csv_number(c[2], nan, where), csv_number(c[3], nan, where)};
        if (k == "start" || k == "end") {
            bool &seen = k == "start" ? has_start : has_end;
            if (seen) throw InputError(where + ": a second " + k + " row");
            seen = true;
            (k == "start" ? w.start : w.end) = p;
        } else if (k == "volume" || k == "point") {
            WayVolume v;
            v.centre = p;
            v.radius = csv_number(c[4], k == "point" ? 0.0 : nan, where);
            if (k == "point" && v.radius != 0) throw InputError(where + ": a point has radius 0 (or none)");
            v.z_min = csv_number(c[5], -kInf, where);
            v.z_max = csv_number(c[6], kInf, where);
            v.s = csv_number(c[7], kInf, where);
            if (v.s == kInf) v.s = nan;
            w.volumes.push_back(v);
            if (w.volumes.size() > 50) throw InputError(name + ": at most 50 volumes");
        } else {
            throw InputError(where + ": kind must be start, end, volume, point or bounds, got '" + k + "'");
        }
    }
    if (!header) throw InputError(name + ": empty (the header kind,x,y,z,radius,z_min,z_max,s is missing)");
    if (!has_start || !has_end) throw InputError(name + ": one start row and one end row are required");
    return w;
}

WayProblem read_way_volumes(const std::string &file)
{
    const std::string text = read_text_file(file);
    const bool json = file.size() >= 5 && file.compare(file.size() - 5, 5, ".json") == 0;
    return json ? parse_way_volumes_json(text, file) : parse_way_volumes_csv(text, file);
}

std::vector<double> check_way_problem(const WayProblem &w)
{
    auto finite3 = [](const Vec3 &v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); };
    if (!finite3(w.start) || !finite3(w.end)) throw InputError("way-volumes: start and end must be finite");
    if (w.volumes.empty()) throw InputError("way-volumes: at least one volume or waypoint");
    if (std::isnan(w.z_min) || std::isnan(w.z_max) || w.z_min == kInf || w.z_max == -kInf)
        throw InputError("way-volumes: the path's z bounds must be numbers");
    if (!(w.z_min <= w.z_max))
        throw PlanInfeasible("way-volumes: the path's z bounds are empty (z_min " + num(w.z_min) + " > z_max " +
                             num(w.z_max) + ")");
    for (const Vec3 *p : {&w.start, &w.end})
        if (!((*p)[2] >= w.z_min && (*p)[2] <= w.z_max))
            throw PlanInfeasible(std::string("way-volumes: the ") + (p == &w.start ? "start" : "end") +
                                 " lies outside the path's z bounds");
    const size_t n = w.volumes.size();
    const bool given = !std::isnan(w.volumes[0].s);
    std::vector<double> s(n);
    for (size_t j = 0; j < n; ++j) {
        const WayVolume &v = w.volumes[j];
        if (!finite3(v.centre) || !std::isfinite(v.radius) || !(v.radius >= 0))
            throw InputError(vol_name(j) + ": the centre must be finite and the radius >= 0");
        if (std::isnan(v.z_min) || std::isnan(v.z_max)) throw InputError(vol_name(j) + ": z bounds must be numbers");
        if (std::isnan(v.s) == given) throw InputError("way-volumes: give s for every volume or for none");
        // The z range the volume leaves: the sphere's, its own bounds and the path's.
        const double lo = std::max({v.centre[2] - v.radius, v.z_min, w.z_min});
        const double hi = std::min({v.centre[2] + v.radius, v.z_max, w.z_max});
        if (!(lo <= hi))
            throw PlanInfeasible(vol_name(j) + " cannot be reached: its sphere (centre z " + num(v.centre[2]) +
                                 " m, radius " + num(v.radius) + " m) and the z bounds [" +
                                 num(std::max(v.z_min, w.z_min)) + ", " + num(std::min(v.z_max, w.z_max)) +
                                 "] m have no point in common");
        s[j] = v.s;
    }
    if (given) {
        for (size_t j = 0; j < n; ++j)
            if (!(s[j] > 0 && s[j] < 1 && (j == 0 || s[j] > s[j - 1])))
                throw PlanInfeasible("way-volumes: s must increase strictly inside (0, 1); " + vol_name(j) +
                                     " has s = " + num(s[j]));
    } else {
        std::vector<double> len(n + 1);
        Vec3 prev = w.start;
        double total = 0;
        for (size_t j = 0; j <= n; ++j) {
            const Vec3 &p = j < n ? w.volumes[j].centre : w.end;
            total += std::sqrt((p[0] - prev[0]) * (p[0] - prev[0]) + (p[1] - prev[1]) * (p[1] - prev[1]) +
                               (p[2] - prev[2]) * (p[2] - prev[2]));
            len[j] = total;
            prev = p;
        }
        if (!(total >= 1e-3)) throw PlanInfeasible("way-volumes: start, volumes and end lie within 1 mm of each other");
        for (size_t j = 0; j < n; ++j) {
            s[j] = len[j] / total;
            if (!(s[j] > 1e-3 && s[j] < 1 - 1e-3 && (j == 0 || s[j] > s[j - 1] + 1e-3)))
                throw PlanInfeasible(vol_name(j) + ": its centre coincides with the start, the end or the previous "
                                     "centre; give s in the file");
        }
    }
    const int np = w.path_points ? w.path_points : static_cast<int>(n) + 4;
    if (np < static_cast<int>(n) + 3 || np < 5)
        throw InputError("way-volumes: path_points must be at least the volumes + 3 (and 5)");
    return s;
}

namespace {

struct Outer {
    const PlanSpec *spec;
    const WayProblem *w;
    const std::vector<double> *s;
    const std::vector<double> *knots;
    int np;
    SolveOptions inner;
    int evals = 0;
};

std::vector<Vec3> controls(const Outer &o, const double *x)
{
    std::vector<Vec3> c(static_cast<size_t>(o.np));
    c.front() = o.w->start;
    c.back() = o.w->end;
    for (int j = 1; j + 1 < o.np; ++j)
        for (size_t i = 0; i < 3; ++i) c[static_cast<size_t>(j)][i] = x[3 * (j - 1) + static_cast<int>(i)];
    return c;
}

Vec3 point_at(const Outer &o, const std::vector<Vec3> &c, double s)
{
    const std::vector<double> b = basis(*o.knots, o.np, s);
    Vec3 r{0, 0, 0};
    for (size_t j = 0; j < c.size(); ++j)
        for (size_t i = 0; i < 3; ++i) r[i] += b[j] * c[j][i];
    return r;
}

double outer_cost(unsigned, const double *x, double *, void *data)
{
    Outer &o = *static_cast<Outer *>(data);
    ++o.evals;
    double f = 1e3;  // a path no law can be planned on (degenerate, or limits never met)
    try {
        PlanSpec s = *o.spec;
        s.path = Path::spline(kPathDegree, controls(o, x));
        f = solve(s, s.eta_max, s.residual_fraction * s.eta_max, o.inner).cost;
    } catch (const InputError &) {
    } catch (const std::invalid_argument &) {
    }
    return f;
}

// The distance of each volume's path point from its centre (into distance), and the
// volume the path misses by the most (beyond kGeomTol: sphere or z bounds), -1 if none.
int misses(const Outer &o, const std::vector<Vec3> &c, std::vector<double> &distance)
{
    const WayProblem &w = *o.w;
    distance.clear();
    int worst = -1;
    double worst_by = 0;
    for (size_t j = 0; j < w.volumes.size(); ++j) {
        const WayVolume &v = w.volumes[j];
        const Vec3 r = point_at(o, c, (*o.s)[j]);
        double d2 = 0;
        for (size_t i = 0; i < 3; ++i) d2 += (r[i] - v.centre[i]) * (r[i] - v.centre[i]);
        distance.push_back(std::sqrt(d2));
        const double by = std::max({std::sqrt(d2) - v.radius, v.z_min - r[2], r[2] - v.z_max, w.z_min - r[2],
                                    r[2] - w.z_max});
        if (by > kGeomTol && by > worst_by) {
            worst = static_cast<int>(j);
            worst_by = by;
        }
    }
    return worst;
}

// A path that ends a little outside its volumes (SLSQP stopping on "xtol" there,
// a few mm out on Path 2) pulled in: the least change of the free control points
// (minimum norm, each coordinate) that moves every volume's path point onto its
// sphere at kPullInside of the radius if it lies outside (a waypoint onto its
// centre, z into the bounds) and keeps the others; the control points kept in the
// path's z bounds. Up to three passes; true if the path then meets every volume.
bool pull_into(const Outer &o, std::vector<Vec3> &c, std::vector<double> &distance)
{
    const WayProblem &w = *o.w;
    const size_t nv = w.volumes.size();
    const int nfree = o.np - 2;
    if (nv == 0 || nfree < 1) return misses(o, c, distance) < 0;
    for (int pass = 0; pass < 3; ++pass) {
        Eigen::MatrixXd A(static_cast<int>(nv), nfree);
        Eigen::MatrixXd d(static_cast<int>(nv), 3);
        for (size_t j = 0; j < nv; ++j) {
            const WayVolume &v = w.volumes[j];
            const std::vector<double> b = basis(*o.knots, o.np, (*o.s)[j]);
            for (int k = 0; k < nfree; ++k) A(static_cast<int>(j), k) = b[static_cast<size_t>(k + 1)];
            const Vec3 r = point_at(o, c, (*o.s)[j]);
            double dist = 0;
            for (size_t i = 0; i < 3; ++i) dist += (r[i] - v.centre[i]) * (r[i] - v.centre[i]);
            dist = std::sqrt(dist);
            // The target: the nearest point of the sphere at kPullInside of its radius cut by
            // the z bounds (z clamped into both, then the horizontal offset shortened to fit).
            const double zl = std::max(v.z_min, w.z_min), zu = std::min(v.z_max, w.z_max);
            const double rr = kPullInside * v.radius;
            Vec3 target = r;
            if (dist > v.radius || r[2] < zl || r[2] > zu) {
                target[2] = std::min(std::max(r[2], std::max(zl, v.centre[2] - rr)), std::min(zu, v.centre[2] + rr));
                const double dz = target[2] - v.centre[2];
                const double h = std::hypot(r[0] - v.centre[0], r[1] - v.centre[1]);
                const double hmax = std::sqrt(std::max(0.0, rr * rr - dz * dz));
                for (size_t i = 0; i < 2; ++i)
                    target[i] = h > hmax ? v.centre[i] + (r[i] - v.centre[i]) * hmax / h : r[i];
            }
            for (size_t i = 0; i < 3; ++i) d(static_cast<int>(j), static_cast<int>(i)) = target[i] - r[i];
        }
        const Eigen::MatrixXd G = A * A.transpose();
        const Eigen::MatrixXd dP = A.transpose() * G.ldlt().solve(d);
        // A singular or ill-conditioned system (volumes bunched in s, more than a span
        // holds) gives no correction but wild control points: refused. A well-posed one
        // moves a control point at most a few times the largest point move (the basis
        // functions of a point sum to 1).
        if (!dP.allFinite() || dP.cwiseAbs().maxCoeff() > 20.0 * d.cwiseAbs().maxCoeff() + 1e-9) return false;
        for (int k = 0; k < nfree; ++k)
            for (int i = 0; i < 3; ++i) {
                double &p = c[static_cast<size_t>(k + 1)][static_cast<size_t>(i)];
                p += dP(k, i);
                if (i == 2) p = std::min(std::max(p, w.z_min), w.z_max);
            }
        if (misses(o, c, distance) < 0) return true;
    }
    return false;
}

// Volume constraints, all "<= 0": for each volume the sphere (squared distance
// minus rho^2, scaled by rho^2 + 1e-4 m^2) and its two z bounds; waypoints are
// equality constraints handled separately.
struct VolumeCon {
    const Outer *o;
    size_t j;
    int kind;  // 0 sphere, 1 z_min, 2 z_max, 3..5: waypoint x, y, z
};

double volume_con(unsigned, const double *x, double *, void *data)
{
    const VolumeCon &v = *static_cast<VolumeCon *>(data);
    const WayVolume &vol = v.o->w->volumes[v.j];
    const Vec3 r = point_at(*v.o, controls(*v.o, x), (*v.o->s)[v.j]);
    switch (v.kind) {
    case 0: {
        double d2 = 0;
        for (size_t i = 0; i < 3; ++i) d2 += (r[i] - vol.centre[i]) * (r[i] - vol.centre[i]);
        return (d2 - vol.radius * vol.radius) / (vol.radius * vol.radius + 1e-4);
    }
    case 1: return std::isfinite(vol.z_min) ? vol.z_min - r[2] : -1.0;
    case 2: return std::isfinite(vol.z_max) ? r[2] - vol.z_max : -1.0;
    default: return r[static_cast<size_t>(v.kind - 3)] - vol.centre[static_cast<size_t>(v.kind - 3)];
    }
}

// The joint problem's constraints: the law's (PlanProblem, on the free path)
// followed by the volumes' (sphere and z bounds; waypoints apart, as
// equalities), with exact gradients (the volumes' are linear or quadratic in
// the control points).
struct Joint {
    const PlanProblem *p;
    const WayProblem *w;
    const std::vector<double> *s;
    const std::vector<double> *knots;
    int np;
    int evals = 0;
    std::vector<std::pair<size_t, int>> ineq, eq;  // (volume, kind) as in VolumeCon
    // Regridding: the first point found with t_end below regrid_below that meets
    // every constraint (the law's to 0.01 %, the geometry to kGeomTol) stops the
    // solve (stop_x), to go on on a grid sized for it; 0: never.
    double regrid_below = 0;
    nlopt::opt *opt = nullptr;
    std::vector<double> stop_x;
};

// Path point at s_j of volume j and its basis row.
Vec3 joint_point(const Joint &J, const double *x, size_t j, std::vector<double> &b)
{
    b = basis(*J.knots, J.np, (*J.s)[j]);
    const std::vector<Vec3> c = J.p->path_control(x);
    Vec3 r{0, 0, 0};
    for (size_t k = 0; k < c.size(); ++k)
        for (size_t i = 0; i < 3; ++i) r[i] += b[k] * c[k][i];
    return r;
}

// Value and gradient row (size n) of volume constraint (j, kind) at x.
double joint_volume(const Joint &J, const double *x, size_t j, int kind, double *row)
{
    const WayVolume &v = J.w->volumes[j];
    std::vector<double> b;
    const Vec3 r = joint_point(J, x, j, b);
    const int n = J.p->n_params(), off = J.p->n_law_params();
    if (row) std::fill(row, row + n, 0.0);
    auto dP = [&](size_t i, double f) {  // d/dP_k[i] of a term f * r_i, interior k only
        if (!row) return;
        for (int k = 1; k + 1 < J.np; ++k) row[off + 3 * (k - 1) + static_cast<int>(i)] += f * b[static_cast<size_t>(k)];
    };
    switch (kind) {
    case 0: {
        const double sc = 1.0 / (v.radius * v.radius + 1e-4);
        double d2 = 0;
        for (size_t i = 0; i < 3; ++i) {
            d2 += (r[i] - v.centre[i]) * (r[i] - v.centre[i]);
            dP(i, 2.0 * (r[i] - v.centre[i]) * sc);
        }
        return (d2 - v.radius * v.radius) * sc;
    }
    case 1: dP(2, -1.0); return v.z_min - r[2];
    case 2: dP(2, 1.0); return r[2] - v.z_max;
    default: {
        const size_t i = static_cast<size_t>(kind - 3);
        dP(i, 1.0);
        return r[i] - v.centre[i];
    }
    }
}

double joint_cost(unsigned, const double *x, double *grad, void *data)
{
    Joint &J = *static_cast<Joint *>(data);
    ++J.evals;
    return J.p->cost(x, grad);
}

void joint_ineq(unsigned m, double *result, unsigned n, const double *x, double *grad, void *data)
{
    Joint &J = *static_cast<Joint *>(data);
    const size_t m1 = static_cast<size_t>(J.p->n_constraints());
    J.p->constraints(x, result, grad);
    for (size_t q = 0; q < J.ineq.size() && m1 + q < m; ++q)
        result[m1 + q] = joint_volume(J, x, J.ineq[q].first, J.ineq[q].second, grad ? grad + (m1 + q) * n : nullptr);
    if (J.regrid_below > 0 && x[0] < J.regrid_below && J.stop_x.empty() && J.opt) {
        bool ok = *std::max_element(result, result + m1) <= 1e-4;
        for (size_t q = m1; q < m && ok; ++q) ok = result[q] <= kGeomTol;
        for (size_t q = 0; q < J.eq.size() && ok; ++q)
            ok = std::fabs(joint_volume(J, x, J.eq[q].first, J.eq[q].second, nullptr)) <= kGeomTol;
        if (ok) {
            J.stop_x.assign(x, x + n);
            J.opt->force_stop();
        }
    }
}

void joint_eq(unsigned, double *result, unsigned n, const double *x, double *grad, void *data)
{
    const Joint &J = *static_cast<const Joint *>(data);
    for (size_t q = 0; q < J.eq.size(); ++q)
        result[q] = joint_volume(J, x, J.eq[q].first, J.eq[q].second, grad ? grad + q * n : nullptr);
}

}  // namespace

bool pull_into_volumes(const WayProblem &w, const std::vector<double> &s, std::vector<Vec3> &control)
{
    if (control.size() < static_cast<size_t>(kPathDegree + 1) || s.size() != w.volumes.size())
        throw std::invalid_argument("pull_into_volumes: at least degree + 1 control points and one s per volume");
    const int np = static_cast<int>(control.size());
    const std::vector<double> knots = clamped_uniform_knots(np, kPathDegree);
    const Outer o{nullptr, &w, &s, &knots, np, SolveOptions(), 0};
    std::vector<double> distance;
    return misses(o, control, distance) < 0 || pull_into(o, control, distance);
}

WayResult plan_way_volumes(const PlanSpec &spec, const WayProblem &w, const SolveOptions &opt_in, const WayOptions &wopt)
{
    // The long-motion rules (SolveOptions::regrid_min_steps: coarse starts, restarts,
    // regridding) apply here too unless regrid_way_volumes is false: on Path 2's volumes
    // they stop a start stalled far from the optimum (7.70 s for 5.9 s, which sent the
    // joint search to 1 115 evaluations and 6.8 s) at the cost of about 0.3 s elsewhere
    // (README). Earlier, before the PMD stage, they made that search slower.
    SolveOptions opt = opt_in;
    if (!opt.regrid_way_volumes) opt.regrid_min_steps = -1;
    const std::vector<double> s = check_way_problem(w);
    if (!(wopt.grid_margin == -1.0 || (wopt.grid_margin >= 0 && wopt.grid_margin < 0.5)))
        throw InputError("way-volumes: grid_margin must be -1 (the sampling bound) or in [0, 0.5)");
    opt.grid_margin = wopt.grid_margin >= 0 ? wopt.grid_margin : grid_sampling_margin(spec, opt.step_seconds);
    if (!(opt.grid_margin < 0.5))
        throw InputError("way-volumes: the grid's sampling margin is 0.5 or more (grid steps too long for mode 1)");
    const int np = w.path_points ? w.path_points : static_cast<int>(w.volumes.size()) + 4;
    const std::vector<double> knots = clamped_uniform_knots(np, kPathDegree);
    const int nfree = np - 2, nx = 3 * nfree;

    // Starting path: least squares through the volumes' nearest admissible points
    // (the centre, its z clamped into the bounds) at their s, plus a small
    // second-difference penalty on the control points (a smooth, nearly straight
    // path elsewhere).
    const size_t nv = w.volumes.size();
    const int rows = static_cast<int>(nv) + (np - 2);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, nfree);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(rows, 3);
    for (size_t j = 0; j < nv; ++j) {
        const WayVolume &v = w.volumes[j];
        Vec3 target = v.centre;
        target[2] = std::min(std::max(target[2], std::max(v.z_min, w.z_min)), std::min(v.z_max, w.z_max));
        const std::vector<double> b = basis(knots, np, s[j]);
        const int r = static_cast<int>(j);
        for (int k = 0; k < nfree; ++k) A(r, k) = b[static_cast<size_t>(k + 1)];
        for (int i = 0; i < 3; ++i)
            B(r, i) = target[static_cast<size_t>(i)] - b[0] * w.start[static_cast<size_t>(i)] -
                      b[static_cast<size_t>(np - 1)] * w.end[static_cast<size_t>(i)];
    }
    const double lam = 1e-2;
    for (int k = 1; k + 1 < np; ++k) {  // P_{k-1} - 2 P_k + P_{k+1}
        const int r = static_cast<int>(nv) + k - 1;
        for (int d = -1; d <= 1; ++d) {
            const int m = k + d;
            const double c = lam * (d == 0 ? -2.0 : 1.0);
            if (m == 0) for (int i = 0; i < 3; ++i) B(r, i) -= c * w.start[static_cast<size_t>(i)];
            else if (m == np - 1) for (int i = 0; i < 3; ++i) B(r, i) -= c * w.end[static_cast<size_t>(i)];
            else A(r, m - 1) += c;
        }
    }
    const Eigen::MatrixXd P = A.colPivHouseholderQr().solve(B);
    std::vector<double> x(static_cast<size_t>(nx));
    std::vector<double> lb(static_cast<size_t>(nx), -kInf), ub(static_cast<size_t>(nx), kInf);
    for (int k = 0; k < nfree; ++k)
        for (int i = 0; i < 3; ++i) {
            double v = P(k, i);
            if (i == 2) {
                v = std::min(std::max(v, w.z_min), w.z_max);
                lb[static_cast<size_t>(3 * k + 2)] = w.z_min;
                ub[static_cast<size_t>(3 * k + 2)] = w.z_max;
            }
            x[static_cast<size_t>(3 * k + i)] = v;
        }

    const std::vector<double> x0 = x;
    Outer o{&spec, &w, &s, &knots, np, opt, 0};
    if (wopt.joint && spec.sdot_limit.empty() && 1 + (spec.law_points - 6) + nx <= 48) {
        // Joint solve: the law on the starting path (all starts), then SLSQP over
        // the law and the path's control points together, the volumes as
        // constraints, every gradient exact (the forward sensitivities carry the
        // control points too); the path found is planned and verified from that
        // law, the starting path only if it does not verify.
        const auto t0 = std::chrono::steady_clock::now();
        WayResult res;
        res.s = s;
        const std::vector<Vec3> c0 = controls(o, x0.data());
        PlanSpec start_spec = spec;
        start_spec.path = Path::spline(kPathDegree, c0);
        const PlanResult r0 = solve(start_spec, spec.eta_max, spec.residual_fraction * spec.eta_max, opt);
        res.initial_cost = r0.cost;
        FreePath fp;
        fp.degree = kPathDegree;
        fp.control = c0;
        // The joint solve shortens the law (Path 2's volumes: 9.7 s on the starting path,
        // 3.3 s found), so on a long motion (a grid of more than regrid_min_steps at the
        // starting law's duration) a grid sized for the start would run ever shorter steps
        // (2.7 ms at the end, 1196 steps, 513 evaluations of 22 ms). There the search
        // starts on a grid of start_step_factor times the step and runs in stages: a point
        // meeting every constraint whose steps have fallen below regrid_ratio of
        // step_seconds stops a stage, and a stage that ends on steps longer than
        // step_seconds / regrid_ratio is followed by one on the grid sized for its end
        // (at most wopt.regrid_stages; each stage a fresh quasi-Newton model). Short
        // motions keep the starting law's grid (their volumes move t_end by 5-10 %).
        std::vector<double> xj = r0.x;
        xj.insert(xj.end(), x0.begin(), x0.end());
        const bool long_motion = opt_in.regrid_min_steps >= 0 &&
                                 grid_steps_for(r0.t_end, opt.step_seconds) > opt_in.regrid_min_steps;
        const bool staged = long_motion && wopt.regrid_ratio > 0;
        int steps = staged ? grid_steps_for(r0.t_end, opt_in.start_step_factor * opt.step_seconds) : r0.steps;
        std::shared_ptr<const PlanProblem> pp;
        Joint J{nullptr, &w, &s, &knots, np, 0, {}, {}, 0.0, nullptr, {}};
        for (size_t j = 0; j < nv; ++j) {
            const WayVolume &v = w.volumes[j];
            if (v.radius > 0) {
                J.ineq.push_back({j, 0});
                if (std::isfinite(v.z_min)) J.ineq.push_back({j, 1});
                if (std::isfinite(v.z_max)) J.ineq.push_back({j, 2});
            } else {
                for (int k = 3; k < 6; ++k) J.eq.push_back({j, k});
            }
        }
        // One SLSQP run of the joint problem of spec js on `steps` grid steps from xj
        // (regrid_below > 0: stopped at the first feasible point below it, J.stop_x).
        auto joint_stage = [&](const PlanSpec &js, int stage_steps, double regrid_below) {
            pp = std::make_shared<const PlanProblem>(js, r0.eta_grid, r0.residual_grid, stage_steps, &fp);
            const PlanProblem &P = *pp;
            const unsigned n = static_cast<unsigned>(P.n_params());
            std::vector<double> jl(n, 0.0), ju(n, 1.0);
            jl[0] = 0.02;
            ju[0] = 60.0;
            for (int k = 0; k < nx; ++k) {
                const size_t K = static_cast<size_t>(P.n_law_params() + k);
                const bool z = k % 3 == 2;
                jl[K] = z && std::isfinite(w.z_min) ? w.z_min : -100.0;
                ju[K] = z && std::isfinite(w.z_max) ? w.z_max : 100.0;
            }
            nlopt::opt jo(nlopt::LD_SLSQP, n);
            J.p = &P;
            J.opt = &jo;
            J.stop_x.clear();
            J.regrid_below = regrid_below;
            jo.set_lower_bounds(jl);
            jo.set_upper_bounds(ju);
            jo.set_min_objective(joint_cost, &J);
            const size_t m = static_cast<size_t>(P.n_constraints()) + J.ineq.size();
            jo.add_inequality_mconstraint(joint_ineq, &J, std::vector<double>(m, 1e-7));
            if (!J.eq.empty()) jo.add_equality_mconstraint(joint_eq, &J, std::vector<double>(J.eq.size(), 1e-9));
            jo.set_xtol_rel(opt.xtol_rel);
            jo.set_maxeval(opt.max_evals);
            // SLSQP can stall at a start on the boundary of many sampled constraints (it
            // returns the start): then once more from the law stretched by 2 %, inside. An
            // end that is cheaper counts, and so does a feasible end from an infeasible start
            // (a PMD stage starts from the Lp law, often over the PMD limits: its feasible
            // end may cost more).
            const std::vector<double> xs = xj;
            const double c_start = P.cost(xs.data(), nullptr);
            const bool start_infeasible = P.max_constraint(xs.data()) > 1e-4;
            // One SLSQP run from xj; its result (or what stopped it) names the status.
            auto optimize = [&]() -> std::string {
                double f = 0;
                try {
                    return solver_result_name(static_cast<int>(jo.optimize(xj, f)));
                } catch (const nlopt::roundoff_limited &) {
                    return "roundoff-limited";
                } catch (const std::exception &e) {  // forced_stop too: stop_x holds the point
                    return e.what();
                }
            };
            std::string status = "?";
            for (int attempt = 0; attempt < 2; ++attempt) {
                status = optimize();
                if (!J.stop_x.empty() || P.cost(xj.data(), nullptr) < c_start - 1e-6 ||
                    (start_infeasible && P.max_constraint(xj.data()) <= 1e-4))
                    break;
                xj = xs;
                xj[0] *= 1.02;
            }
            // An end far outside the limits (SLSQP stopping on "xtol" with a height 76 % over
            // its limit, 4 containers on Path 2's volumes at 79 mm): once more from there, with
            // a fresh quasi-Newton model. The plan on the path found restores small
            // violations (a restart from ends 0.05-8 % over took 125-225 more evaluations
            // for the same plan), not this.
            if (J.stop_x.empty() && !(P.max_constraint(xj.data()) <= wopt.joint_restart_violation)) {
                const std::vector<double> xe = xj;
                ++res.joint_restarts;
                status = optimize() + " (restarted)";
                // The restarted end is kept if it is nearer the law's limits (or the first end's
                // simulation diverged); the volumes are pulled in below either way.
                const double before = P.max_constraint(xe.data());
                if (J.stop_x.empty() && !(std::isnan(before) || P.max_constraint(xj.data()) < before)) xj = xe;
            }
            J.opt = nullptr;
            if (opt.verbose)
                std::fprintf(stderr, "  joint %s stage on %d steps: t_end %.4f -> %.4f s, %d evaluations so far%s, %s, violation %.3g\n",
                             plan_model_name(js.model), stage_steps, xs[0], J.stop_x.empty() ? xj[0] : J.stop_x[0],
                             J.evals, J.stop_x.empty() ? "" : " (regridded)", status.c_str(),
                             P.max_constraint(J.stop_x.empty() ? xj.data() : J.stop_x.data()));
        };
        // The Lp law x on the path of `control` (`steps` grid steps) verified: the worst
        // container's peak and residual as fractions of the limits in res; true if that is
        // a refusal (WayOptions::pmd_stage_peak, pmd_stage_residual). A path the checks
        // cannot take (degenerate or non-finite control points) is not refused here: it is
        // refused below as before, and the starting path planned.
        auto lp_refused = [&](const std::vector<Vec3> &control, const double *x, int lp_steps) {
            res.lp_peak_ratio = res.lp_residual_ratio = 0;
            try {
                PlanSpec vs = spec;
                vs.path = Path::spline(kPathDegree, control);
                const PlanProblem pv(vs, spec.eta_max, spec.residual_fraction * spec.eta_max, lp_steps);
                for (const Verified &c : verify(pv, x, opt.verify_rate)) {
                    res.lp_peak_ratio = std::max(res.lp_peak_ratio, c.peak / spec.eta_max);
                    res.lp_residual_ratio =
                        std::max(res.lp_residual_ratio, c.residual / (spec.residual_fraction * spec.eta_max));
                }
            } catch (const std::exception &e) {
                if (opt.verbose) std::fprintf(stderr, "  the Lp law cannot be verified (%s)\n", e.what());
                return false;
            }
            return res.lp_peak_ratio > wopt.pmd_stage_peak || res.lp_residual_ratio > wopt.pmd_stage_residual;
        };
        const bool check_lp = spec.model == PlanModel::Lp && wopt.pmd_stage_peak > 0;
        PlanSpec pmd_spec = spec;
        pmd_spec.model = PlanModel::Pmd;
        // A refused Lp law on the starting path: the Lp model does not hold on this problem,
        // and an Lp joint law would be refused too (on Path 2's volumes every one was): the
        // search runs in the PMD model from the start, without the Lp stage and its check.
        // Not with waypoints (equality constraints): from the start, the PMD search on Path
        // 2's eight waypoints stepped into laws whose PMD simulation diverges (violations of
        // 1e77) and ran to its evaluation limit (plans 5.4-8.1 s, against 5.28-5.33 s with
        // the Lp stage first).
        if (check_lp && wopt.pmd_from_start && J.eq.empty() && lp_refused(c0, r0.x.data(), r0.steps)) {
            res.pmd_stage = res.pmd_from_start = true;
            res.lp_t_end = r0.t_end;
            if (opt.verbose)
                std::fprintf(stderr, "  the Lp law on the starting path verifies at %.1f %% of the peak limit, %.1f %% of "
                                     "the residual limit: the joint search in the PMD model\n",
                             100 * res.lp_peak_ratio, 100 * res.lp_residual_ratio);
        }
        // An Lp joint law the verifier refuses (on Path 2's volumes its residual: the
        // nonlinear mode 1 rings on after the Lp law's stop) repairs badly by tightening on
        // the path found (the tightened Lp plans ended 12-60 % slower there, or needed the
        // PMD fallback at 5-9 s): the law and the path move on together by a PMD stage. The
        // check follows every Lp stage, so that a refused law is not polished further.
        for (int stage = 0;; ++stage) {
            joint_stage(res.pmd_from_start ? pmd_spec : spec, steps,
                        staged && stage < wopt.regrid_stages ? wopt.regrid_ratio * steps * opt.step_seconds : 0.0);
            const bool stopped = !J.stop_x.empty();
            if (stopped) xj = J.stop_x;
            // The grid sized for the stage's end: the next stage's (a stop, or an end on a
            // grid too coarse for its duration, the first stage's at start_step_factor steps).
            const int fine = grid_steps_for(xj[0], opt.step_seconds);
            const bool regrid = staged && (stopped || (stage < wopt.regrid_stages && fine * wopt.regrid_ratio > steps));
            if (check_lp && !res.pmd_from_start && lp_refused(pp->path_control(xj.data()), xj.data(), pp->steps())) {
                res.pmd_stage = true;
                if (regrid) steps = fine;
                break;
            }
            if (!regrid) break;
            steps = fine;
        }
        PlanSpec found_spec = res.pmd_stage ? pmd_spec : spec;
        if (res.pmd_stage && !res.pmd_from_start) {
            res.lp_t_end = xj[0];
            if (opt.verbose)
                std::fprintf(stderr, "  the Lp joint law verifies at %.1f %% of the peak limit, %.1f %% of the residual "
                                     "limit: a PMD stage\n",
                             100 * res.lp_peak_ratio, 100 * res.lp_residual_ratio);
            joint_stage(found_spec, steps, 0.0);
        }
        const PlanProblem &P = *pp;
        res.outer_evaluations = J.evals;
        res.final_cost = P.cost(xj.data(), nullptr);
        res.joint = true;
        J.regrid_below = 0;
        // The path found counts if it meets every volume (to 1 um): plan() below solves
        // the law on it again from the joint law, so a joint end a little outside the
        // law's limits (SLSQP stopping on "xtol" there) still yields its plan.
        res.control = P.path_control(xj.data());
        bool ok = misses(o, res.control, res.distance) < 0;
        if (!ok) ok = pull_into(o, res.control, res.distance);
        res.outer_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (ok) {
            try {
                res.path = Path::spline(kPathDegree, res.control);
                PlanSpec final_spec = found_spec;
                final_spec.path = res.path;
                SolveOptions warm = opt;
                warm.warm_start.assign(xj.begin(), xj.begin() + P.n_law_params());
                warm.warm_steps = P.steps();
                warm.warm_trusted = true;
                res.plan = plan(final_spec, warm);
                if (res.pmd_stage) {
                    res.plan.lp_unverified = true;
                    res.plan.lp_t_end = res.lp_t_end;
                    res.plan.lp_tightenings = 0;
                }
                if (res.plan.verified) return res;
                if (opt.verbose) std::fprintf(stderr, "  the path found did not verify: the starting path instead\n");
            } catch (const InputError &e) {
                if (opt.verbose) std::fprintf(stderr, "  the path found is refused (%s): the starting path instead\n", e.what());
            }
        } else if (opt.verbose) {
            std::fprintf(stderr, "  the path found misses a volume: the starting path instead\n");
        }
        // The starting path: planned with all starts and verified.
        WayResult st = res;
        st.control = c0;
        st.path = start_spec.path;
        st.kept_start = true;
        st.pmd_stage = st.pmd_from_start = false;  // the starting path is planned by plan() alone (its own PMD fallback)
        st.lp_t_end = 0;
        st.lp_peak_ratio = st.lp_residual_ratio = 0;  // no Lp law of the search is reported
        st.final_cost = st.initial_cost;
        // The least-squares start passes near, not through, a waypoint: pulled onto it
        // (and into any sphere it cuts short) first.
        int missed = misses(o, st.control, st.distance);
        if (missed >= 0 && pull_into(o, st.control, st.distance)) {
            missed = -1;
            st.path = Path::spline(kPathDegree, st.control);
            start_spec.path = st.path;
        }
        if (missed >= 0)  // the least-squares start cut a sphere short (its z bounds, say)
            throw PlanInfeasible(vol_name(static_cast<size_t>(missed)) +
                                 ": the path search ended outside the volumes and the starting path misses this "
                                 "one; nothing planned");
        st.plan = plan(start_spec, opt);
        if (!st.plan.verified)
            throw PlanInfeasible("no verified plan through the way-volumes (the limits are too tight on the paths "
                                 "found); nothing planned");
        return st;
    }
    o.inner.multi_start = false;
    o.inner.max_dense_rounds = 0;
    WayResult res;
    res.s = s;
    res.initial_cost = outer_cost(0, x.data(), nullptr, &o);

    const auto t0 = std::chrono::steady_clock::now();
    nlopt::opt outer(nlopt::LN_COBYLA, static_cast<unsigned>(nx));
    outer.set_min_objective(outer_cost, &o);
    if (std::isfinite(w.z_min)) outer.set_lower_bounds(lb);
    if (std::isfinite(w.z_max)) outer.set_upper_bounds(ub);
    std::vector<VolumeCon> cons;
    cons.reserve(6 * nv);
    for (size_t j = 0; j < nv; ++j) {
        if (w.volumes[j].radius > 0) {
            for (int k = 0; k < 3; ++k) cons.push_back({&o, j, k});
        } else {
            for (int k = 3; k < 6; ++k) cons.push_back({&o, j, k});
        }
    }
    for (VolumeCon &c : cons) {
        if (c.kind >= 3) outer.add_equality_constraint(volume_con, &c, kGeomTol);
        else outer.add_inequality_constraint(volume_con, &c, 1e-9);
    }
    outer.set_initial_step(wopt.initial_step);
    outer.set_xtol_abs(1e-5);
    outer.set_maxeval(wopt.max_outer_evals);
    double f = 0;
    try {
        outer.optimize(x, f);
    } catch (const nlopt::roundoff_limited &) {
    } catch (const std::exception &) {
    }
    res.outer_evaluations = o.evals;
    res.final_cost = outer_cost(0, x.data(), nullptr, &o);
    res.outer_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Both the path found and the starting path are planned with all starts and
    // verified (the inner objective is the unverified single-start cost, and a
    // tightening the verifier asks for can reorder them); the better verified
    // plan is returned. The geometry must hold to 1 um.
    auto finish = [&](const std::vector<double> &xv, WayResult &out) {
        out.control = controls(o, xv.data());
        if (misses(o, out.control, out.distance) >= 0) return false;
        try {
            out.path = Path::spline(kPathDegree, out.control);
            PlanSpec final_spec = spec;
            final_spec.path = out.path;
            out.plan = plan(final_spec, opt);
        } catch (const InputError &) {
            return false;
        }
        return out.plan.verified;
    };
    WayResult start = res;
    const bool ok_found = finish(x, res), ok_start = finish(x0, start);
    if (ok_start && (!ok_found || start.plan.cost < res.plan.cost)) {
        start.final_cost = start.initial_cost;
        start.kept_start = true;
        start.outer_evaluations = res.outer_evaluations;
        start.outer_seconds = res.outer_seconds;
        res = start;
    }
    if (!ok_found && !ok_start) {
        size_t worst = 0;
        for (size_t j = 1; j < res.distance.size(); ++j)
            if (res.distance[j] - w.volumes[j].radius > res.distance[worst] - w.volumes[worst].radius) worst = j;
        throw PlanInfeasible(vol_name(worst) + ": no verified plan through the volumes (the path search ended " +
                             num((res.distance[worst] - w.volumes[worst].radius) * 1e3) +
                             " mm outside it, or the limits are too tight on that path); nothing planned");
    }
    return res;
}

}  // namespace planner
}  // namespace slosh
