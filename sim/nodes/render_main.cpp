// render_main.cpp - slosh-render: renders a simulation log (see render_node.hpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "render_node.hpp"

namespace {

const char *kUsage =
    "usage: slosh-render --log FILE --out-dir DIR [--scenario FILE] [--fps F] [--container N]\n"
    "                    [--world-camera FILE] [--container-camera FILE] [--no-frames] [--no-video]\n"
    "Renders the arm and liquid states of an LCM log (slosh sim's run.lcmlog) at F frames per\n"
    "second of simulation time (default 60) and measures the sloshing height with the virtual\n"
    "camera on container N (1-based, default 1). Writes DIR/frames/*.png, DIR/contact_sheet.png,\n"
    "DIR/camera.csv, DIR/render_summary.json and DIR/world.mp4 (when ffmpeg is installed).\n"
    "Cameras: JSON {width, height, fx, fy, cx, cy, near, far, position, look_at, up}.\n"
    "Exit: 0 done, 1 failure, 2 bad input.\n";

}  // namespace

int main(int argc, char **argv)
{
    slosh::sim::RenderNodeOptions o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (a == "--no-frames") {
            o.write_frames = false;
            continue;
        }
        if (a == "--no-video") {
            o.video = false;
            continue;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "slosh-render: %s needs a value (or is unknown); see --help\n", a.c_str());
            return 2;
        }
        const char *v = argv[++i];
        char *end = nullptr;
        if (a == "--log") o.log = v;
        else if (a == "--out-dir") o.out_dir = v;
        else if (a == "--scenario") o.scenario = v;
        else if (a == "--world-camera") o.world_camera = v;
        else if (a == "--container-camera") o.container_camera = v;
        else if (a == "--fps") {
            o.fps = std::strtod(v, &end);
            if (end == v || *end != '\0' || !(o.fps >= 1 && o.fps <= 1000)) {
                std::fprintf(stderr, "slosh-render: --fps must be a number in 1..1000\n");
                return 2;
            }
        } else if (a == "--container") {
            const long n = std::strtol(v, &end, 10);
            if (end == v || *end != '\0' || n < 1 || n > 8) {
                std::fprintf(stderr, "slosh-render: --container must be in 1..8\n");
                return 2;
            }
            o.container = static_cast<int>(n - 1);
        } else {
            std::fprintf(stderr, "slosh-render: unknown option %s; see --help\n", a.c_str());
            return 2;
        }
    }
    if (o.log.empty() || o.out_dir.empty()) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    return slosh::sim::run_render_node(o);
}
