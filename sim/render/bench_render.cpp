// bench_render.cpp - frames per second of the off-screen renderer at 640 x 480
// (world camera, arm and 1 or 8 containers; container camera), printed, not
// asserted. Optional argument: a folder to write one frame of each view into.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "image_io.hpp"
#include "renderer.hpp"
#include "slosh/slosh_params.h"

using namespace slosh::sim;

namespace {

SceneState scene(int containers, double phase)
{
    SceneState s;
    s.q = {0.1 * std::sin(phase), 0.2182, 0.1798, 0.0, 1.1729, 0.0};
    static const slosh::robot::SmartSix arm = slosh::robot::SmartSix::standard();
    slosh::robot::Pose mount;
    mount.R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    mount.p = Eigen::Vector3d(0, 0, 0.10);
    s.tray = slosh::robot::compose(arm.forward_flange(s.q), mount);
    slosh_container c{SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT, SLOSH_WATER_DENSITY, SLOSH_WATER_KINEMATIC_VISCOSITY, SLOSH_G0};
    slosh_params p;
    slosh_params_compute(&c, 5, &p);
    for (int i = 0; i < containers; ++i) {
        ContainerView v;
        v.pose = s.tray;
        v.pose.p = s.tray.p + s.tray.R * Eigen::Vector3d(0.15 * i - 0.075 * (containers - 1), 0, 0);
        v.surface.radius = c.radius;
        v.surface.fill_height = c.fill_height;
        v.surface.modes = 3;
        for (int n = 0; n < 3; ++n) {
            v.surface.mode[static_cast<size_t>(n)].xi = p.mode[n].xi;
            v.surface.mode[static_cast<size_t>(n)].amplitude = 0.02 / (1 + 3 * n) * std::cos(phase + n);
            v.surface.mode[static_cast<size_t>(n)].amplitude = std::fabs(v.surface.mode[static_cast<size_t>(n)].amplitude);
            v.surface.mode[static_cast<size_t>(n)].direction = 0.3 * n + phase;
        }
        v.surface.spin = 2.0;
        s.containers.push_back(v);
    }
    return s;
}

double fps(Renderer &r, int containers, bool container_view, int frames)
{
    const CameraConfig wc = default_world_camera(), cc = default_container_camera(SLOSH_PAPER_RADIUS, 0.13);
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
        const SceneState s = scene(containers, 0.05 * f);
        const Image img = container_view ? r.container(s, 0, cc) : r.world(s, wc);
        if (img.width != 640) return 0;
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return frames / dt;
}

}  // namespace

int main(int argc, char **argv)
{
    RenderOptions ro;
    if (const char *s = std::getenv("SLOSH_BENCH_SAMPLES")) ro.samples = std::atoi(s);
    Renderer r(ro);
    std::printf("renderer: %s, %d samples, %d sectors x %d rings\n", r.gl_description().c_str(), r.samples(),
                r.options().sectors, r.options().rings);
    if (argc > 1) {
        const std::string dir = argv[1];
        write_png(dir + "/world_1.png", r.world(scene(1, 0.7), default_world_camera()));
        write_png(dir + "/world_8.png", r.world(scene(8, 0.7), default_world_camera()));
        write_png(dir + "/container.png", r.container(scene(1, 0.7), 0, default_container_camera(SLOSH_PAPER_RADIUS, 0.13)));
    }
    fps(r, 1, false, 5);  // warm-up
    std::printf("640x480 world camera, arm + 1 container: %.1f frames/s\n", fps(r, 1, false, 120));
    std::printf("640x480 world camera, arm + 8 containers: %.1f frames/s\n", fps(r, 8, false, 60));
    std::printf("640x480 container camera, 1 container: %.1f frames/s\n", fps(r, 1, true, 120));
    return 0;
}
