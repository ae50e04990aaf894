// camera.cpp - pinhole cameras (see header).
#include "camera.hpp"

#include <cmath>
#include <stdexcept>

namespace slosh::sim {

namespace {

bool finite3(const Eigen::Vector3d &v) { return v.allFinite(); }

}  // namespace

std::string camera_problem(const CameraConfig &c)
{
    if (c.width < 16 || c.width > 4096 || c.height < 16 || c.height > 4096) return "width and height must be in 16..4096";
    for (double v : {c.fx, c.fy})
        if (!(std::isfinite(v) && v > 0 && v < 1e6)) return "fx and fy must be finite and in (0, 1e6)";
    if (!(std::isfinite(c.cx) && std::isfinite(c.cy))) return "cx and cy must be finite";
    if (std::fabs(c.cx) > 4.0 * c.width || std::fabs(c.cy) > 4.0 * c.height) return "cx, cy too far outside the image";
    if (!(std::isfinite(c.near_m) && std::isfinite(c.far_m) && c.near_m > 0 && c.far_m > c.near_m && c.far_m < 1e4))
        return "near and far must satisfy 0 < near < far < 1e4 m";
    if (!finite3(c.position) || !finite3(c.look_at) || !finite3(c.up)) return "position, look_at and up must be finite";
    const Eigen::Vector3d f = c.look_at - c.position;
    if (!(f.norm() > 1e-6)) return "look_at must differ from position";
    if (!(c.up.norm() > 1e-9) || f.normalized().cross(c.up.normalized()).norm() < 1e-6)
        return "up must be non-zero and not parallel to the view direction";
    return {};
}

Eigen::Matrix3d camera_rotation(const CameraConfig &c)
{
    const Eigen::Vector3d z = (c.look_at - c.position).normalized();
    const Eigen::Vector3d x = z.cross(c.up).normalized();  // right
    const Eigen::Vector3d y = z.cross(x);                  // down
    Eigen::Matrix3d R;
    R.col(0) = x;
    R.col(1) = y;
    R.col(2) = z;
    return R;
}

bool project(const CameraConfig &c, const Eigen::Vector3d &p, double &u, double &v)
{
    const Eigen::Vector3d q = camera_rotation(c).transpose() * (p - c.position);
    if (!(q.z() > 1e-12)) return false;
    u = c.fx * q.x() / q.z() + c.cx;
    v = c.fy * q.y() / q.z() + c.cy;
    return true;
}

Eigen::Vector3d pixel_ray(const CameraConfig &c, double u, double v)
{
    const Eigen::Vector3d d((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
    return (camera_rotation(c) * d).normalized();
}

CameraConfig default_container_camera(double radius, double wall_height, int width, int height, double distance)
{
    CameraConfig c;
    c.width = width;
    c.height = height;
    // The frame's height spans the wall plus 10 % margins at the axis distance.
    const double span = 1.2 * std::max(wall_height, 1.6 * radius);
    c.fy = c.fx = distance * height / span;
    c.cx = 0.5 * width;
    c.cy = 0.5 * height;
    c.near_m = 0.5 * distance;
    c.far_m = 2.0 * distance;
    const double zc = 0.5 * wall_height;
    c.position = Eigen::Vector3d(0, -distance, zc);
    c.look_at = Eigen::Vector3d(0, 0, zc);
    c.up = Eigen::Vector3d(0, 0, 1);
    return c;
}

CameraConfig default_world_camera(int width, int height)
{
    CameraConfig c;
    c.width = width;
    c.height = height;
    c.fx = c.fy = 0.8 * width;
    c.cx = 0.5 * width;
    c.cy = 0.5 * height;
    c.near_m = 0.1;
    c.far_m = 20;
    c.position = Eigen::Vector3d(2.2, -2.3, 1.6);
    c.look_at = Eigen::Vector3d(0.45, 0.0, 0.55);
    c.up = Eigen::Vector3d(0, 0, 1);
    return c;
}

namespace {

double number(const nlohmann::json &j, const char *key, double v, const std::string &name)
{
    if (!j.contains(key)) return v;
    if (!j[key].is_number()) throw std::invalid_argument(name + ": camera member '" + key + "' must be a number");
    return j[key].get<double>();
}

Eigen::Vector3d vec3(const nlohmann::json &j, const char *key, const Eigen::Vector3d &v, const std::string &name)
{
    if (!j.contains(key)) return v;
    const nlohmann::json &a = j[key];
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
        throw std::invalid_argument(name + ": camera member '" + key + "' must be an array of 3 numbers");
    return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

int integer(const nlohmann::json &j, const char *key, int v, const std::string &name)
{
    if (!j.contains(key)) return v;
    if (!j[key].is_number_integer()) throw std::invalid_argument(name + ": camera member '" + key + "' must be an integer");
    const long long x = j[key].get<long long>();
    if (x < 16 || x > 4096) throw std::invalid_argument(name + ": camera member '" + key + "' must be in 16..4096");
    return static_cast<int>(x);
}

}  // namespace

CameraConfig camera_from_json(const nlohmann::json &j, const std::string &name, const CameraConfig &base)
{
    if (!j.is_object()) throw std::invalid_argument(name + ": a camera must be a JSON object");
    static const char *known[] = {"width", "height", "fx", "fy", "cx", "cy", "near", "far", "position", "look_at", "up"};
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool ok = false;
        for (const char *k : known) ok = ok || it.key() == k;
        if (!ok) throw std::invalid_argument(name + ": unknown camera member '" + it.key() + "'");
    }
    CameraConfig c = base;
    c.width = integer(j, "width", c.width, name);
    c.height = integer(j, "height", c.height, name);
    c.fx = number(j, "fx", c.fx, name);
    c.fy = number(j, "fy", c.fy, name);
    c.cx = number(j, "cx", c.cx, name);
    c.cy = number(j, "cy", c.cy, name);
    c.near_m = number(j, "near", c.near_m, name);
    c.far_m = number(j, "far", c.far_m, name);
    c.position = vec3(j, "position", c.position, name);
    c.look_at = vec3(j, "look_at", c.look_at, name);
    c.up = vec3(j, "up", c.up, name);
    const std::string why = camera_problem(c);
    if (!why.empty()) throw std::invalid_argument(name + ": bad camera: " + why);
    return c;
}

nlohmann::json camera_json(const CameraConfig &c)
{
    auto v = [](const Eigen::Vector3d &x) { return nlohmann::json::array({x.x(), x.y(), x.z()}); };
    return {{"width", c.width}, {"height", c.height}, {"fx", c.fx},         {"fy", c.fy},
            {"cx", c.cx},       {"cy", c.cy},         {"near", c.near_m},   {"far", c.far_m},
            {"position", v(c.position)}, {"look_at", v(c.look_at)}, {"up", v(c.up)}};
}

}  // namespace slosh::sim
