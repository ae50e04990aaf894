// camera.hpp - pinhole cameras of the simulation: intrinsics, pose, the
// projection both the renderer and the virtual camera use, and JSON.
//
// Pixel coordinates: u to the right, v down, from the top-left corner of the
// image; pixel (col, row) covers [col, col+1) x [row, row+1), so its centre is
// (col + 0.5, row + 0.5). Camera frame: x right, y down, z forward (optical
// axis); a point (X, Y, Z) with Z > 0 projects to u = fx X/Z + cx,
// v = fy Y/Z + cy. The pose is given in the parent frame (the world for the
// arm's camera, the container frame for the container's): position, a point
// looked at, and an up direction (not parallel to the view).
#pragma once

#include <Eigen/Dense>

#include <nlohmann/json.hpp>
#include <string>

namespace slosh::sim {

struct CameraConfig {
    int width = 640, height = 480;   // pixels, 16..4096
    double fx = 500, fy = 500;       // focal lengths [px]
    double cx = 320, cy = 240;       // principal point [px]
    double near_m = 0.05, far_m = 20;  // clip distances [m], 0 < near < far
    Eigen::Vector3d position{0, -1, 0};
    Eigen::Vector3d look_at{0, 0, 0};
    Eigen::Vector3d up{0, 0, 1};
};

// Empty when the camera is usable, else what is wrong.
std::string camera_problem(const CameraConfig &c);

// Camera-to-parent rotation: columns are the camera's x (right), y (down) and
// z (forward) axes in the parent frame.
Eigen::Matrix3d camera_rotation(const CameraConfig &c);

// Projects a parent-frame point; false if it is not in front of the camera.
bool project(const CameraConfig &c, const Eigen::Vector3d &p, double &u, double &v);
// Direction (unit, parent frame) of the ray through pixel coordinates (u, v).
Eigen::Vector3d pixel_ray(const CameraConfig &c, double u, double v);

// The container camera of the experiments (a camera fixed to the container,
// side view of its wall against a plain background): looks along the
// container's +y axis at the rest level from `distance` (10 m: telephoto), framing the whole
// container (radius R, wall height H) at width x height. Telephoto so the
// view is nearly orthographic (the wall's silhouette is close to its
// x = +-R generators).
CameraConfig default_container_camera(double radius, double wall_height, int width = 640, int height = 480,
                                      double distance = 10.0);
// A world camera framing the Smart-Six and its workspace.
CameraConfig default_world_camera(int width = 640, int height = 480);

// JSON: {"width", "height", "fx", "fy", "cx", "cy", "near", "far",
// "position": [x,y,z], "look_at": [x,y,z], "up": [x,y,z]}; missing members
// keep `base`'s values. Throws std::invalid_argument naming `name` and the
// member on a mistyped or unusable value.
CameraConfig camera_from_json(const nlohmann::json &j, const std::string &name, const CameraConfig &base);
nlohmann::json camera_json(const CameraConfig &c);

// Metres per pixel at distance d along the optical axis (vertical).
inline double metres_per_pixel(const CameraConfig &c, double d) { return d / c.fy; }

}  // namespace slosh::sim
