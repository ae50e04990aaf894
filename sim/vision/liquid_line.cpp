// liquid_line.cpp - the virtual camera's wall height (see header).
#include "liquid_line.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace slosh::sim {

namespace {

int blueness(const Image &img, int col, int row)
{
    const std::uint8_t *p = img.at(col, row);
    return static_cast<int>(p[2]) - static_cast<int>(p[0]);
}

// Sub-pixel liquid line in one column (v from the top), or false.
bool column_edge(const Image &img, int col, int threshold, double &v_edge)
{
    int row0 = -1;
    for (int r = 0; r < img.height; ++r)
        if (blueness(img, col, r) > threshold) {
            row0 = r;
            break;
        }
    if (row0 < 3 || row0 + 12 >= img.height) return false;
    std::vector<int> ref;
    for (int r = row0 + 3; r <= row0 + 10; ++r) ref.push_back(blueness(img, col, r));
    std::nth_element(ref.begin(), ref.begin() + 4, ref.end());
    const double d_ref = ref[4];
    if (d_ref <= threshold) return false;
    const int stop = row0 + 3;
    double covered = 0;
    for (int r = row0 - 3; r < stop; ++r) covered += std::clamp(blueness(img, col, r) / d_ref, 0.0, 1.0);
    v_edge = stop - covered;
    return true;
}

// Least squares for c in A c = y (n x 3) by the normal equations.
bool fit3(const std::vector<std::array<double, 3>> &A, const std::vector<double> &y, double c[3], double &rms)
{
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < y.size(); ++i) {
        const Eigen::Vector3d a(A[i][0], A[i][1], A[i][2]);
        N += a * a.transpose();
        b += a * y[i];
    }
    Eigen::ColPivHouseholderQR<Eigen::Matrix3d> qr(N);
    if (qr.rank() < 3) return false;
    const Eigen::Vector3d x = qr.solve(b);
    double s = 0;
    for (size_t i = 0; i < y.size(); ++i) {
        const double e = x[0] * A[i][0] + x[1] * A[i][1] + x[2] * A[i][2] - y[i];
        s += e * e;
    }
    rms = std::sqrt(s / static_cast<double>(y.size()));
    for (int k = 0; k < 3; ++k) c[k] = x[k];
    return std::isfinite(c[0]);
}

}  // namespace

double right_edge_azimuth(const CameraConfig &cam)
{
    const Eigen::Vector3d x = camera_rotation(cam).col(0);
    return std::atan2(x.y(), x.x());
}

LiquidLine measure_liquid_line(const Image &img, const CameraConfig &cam, const VisionGeometry &g, const VisionOptions &opt)
{
    const std::string why = camera_problem(cam);
    if (!why.empty()) throw std::invalid_argument("vision: bad camera: " + why);
    if (img.width != cam.width || img.height != cam.height || img.rgb.size() != static_cast<size_t>(img.width) * img.height * 3)
        throw std::invalid_argument("vision: the image is not the camera's size");
    if (!(std::isfinite(g.radius) && g.radius > 0 && std::isfinite(g.fill_height) && g.fill_height > 0))
        throw std::invalid_argument("vision: radius and fill height must be finite and > 0");
    if (!(opt.band_outer >= 0 && opt.band_inner > opt.band_outer && opt.band_inner < g.radius) || opt.min_columns < 3 ||
        opt.blue_threshold < 1 || opt.blue_threshold > 254)
        throw std::invalid_argument("vision: bad options (0 <= band_outer < band_inner < R, min_columns >= 3, threshold 1..254)");

    // The plane through the axis facing the camera: horizontal axis hx (the
    // camera's right, made horizontal), normal nv.
    const Eigen::Matrix3d Rc = camera_rotation(cam);
    Eigen::Vector3d hx(Rc(0, 0), Rc(1, 0), 0);
    if (hx.norm() < 1e-6) throw std::invalid_argument("vision: the camera must not look along the container axis");
    hx.normalize();
    const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ(), nv = ez.cross(hx);
    auto on_plane = [&](double u, double v, Eigen::Vector3d &P) {
        const Eigen::Vector3d d = pixel_ray(cam, u, v);
        const double den = d.dot(nv);
        if (std::fabs(den) < 1e-9) return false;
        const double t = -(cam.position.dot(nv)) / den;
        if (!(t > 0)) return false;
        P = cam.position + t * d;
        return true;
    };

    LiquidLine out;
    const double theta_r = right_edge_azimuth(cam);
    for (int side = 0; side < 2; ++side) {
        const double sgn = side == 0 ? 1.0 : -1.0;
        WallLine &w = side == 0 ? out.right : out.left;
        w.theta = side == 0 ? theta_r : theta_r + M_PI;
        std::vector<std::array<double, 3>> A;
        std::vector<double> y;
        double v_rest = 0, u_dummy = 0;
        project(cam, Eigen::Vector3d(0, 0, g.fill_height), u_dummy, v_rest);
        for (int col = 0; col < img.width; ++col) {
            Eigen::Vector3d P;
            if (!on_plane(col + 0.5, v_rest, P)) continue;
            const double x = sgn * P.dot(hx), delta = g.radius - x;
            if (delta < opt.band_outer || delta > opt.band_inner) continue;
            double v_edge = 0;
            if (!column_edge(img, col, opt.blue_threshold, v_edge)) continue;
            if (!on_plane(col + 0.5, v_edge, P)) continue;
            const double xe = std::clamp(sgn * P.dot(hx) / g.radius, -1.0, 1.0);
            A.push_back({1.0, 1.0 - xe, std::sqrt(std::max(0.0, 1.0 - xe * xe))});
            y.push_back(P.z() - g.fill_height);
        }
        w.columns = static_cast<int>(y.size());
        if (w.columns < opt.min_columns) {
            w.problem = "liquid line found in " + std::to_string(w.columns) + " columns near the wall (need " +
                        std::to_string(opt.min_columns) + ")";
            continue;
        }
        double c[3];
        if (!fit3(A, y, c, w.rms_fit)) {
            w.problem = "wall fit singular";
            continue;
        }
        w.ok = true;
        w.eta = c[0];
    }
    out.ok = out.left.ok || out.right.ok;
    if (out.left.ok && out.right.ok) out.eta = std::max(out.left.eta, out.right.eta);
    else if (out.ok) out.eta = out.left.ok ? out.left.eta : out.right.eta;
    return out;
}

}  // namespace slosh::sim
