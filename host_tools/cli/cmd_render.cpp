// cmd_render.cpp - `slosh render`: a simulation run's LCM log rendered with the
// virtual camera's figures (through slosh-render, the node that reads LCM logs
// and owns the renderer; this tool sees neither LCM nor GL).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "atomic_file.hpp"
#include "child_process.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "temp_dir.hpp"

namespace slosh {

const char *const kRenderHelp =
    "usage: slosh render --log LOG --out-dir DIR [--fps F] [--camera FILE] [--no-frames]\n"
    "\n"
    "Renders the arm and liquid states of a simulation run's LCM log (slosh sim writes\n"
    "DIR/run.lcmlog; its scenario.json beside it names the plant model) with OSMesa at F\n"
    "frames per second of simulation time, and measures the sloshing height at the wall\n"
    "with the virtual camera on container 1. Writes DIR/frames/{world,container}_*.png\n"
    "(not with --no-frames), DIR/contact_sheet.png, DIR/camera.csv (camera against the\n"
    "plant's wall height per frame), DIR/render_summary.json (RMS and peak error) and\n"
    "DIR/world.mp4 when Debian's ffmpeg is installed. --camera: the container camera as\n"
    "JSON {width, height, fx, fy, cx, cy, near, far, position, look_at, up} in the\n"
    "container's frame (members not given keep the default side view). A log or camera\n"
    "that cannot be used gives exit code 2 and no output.\n";

namespace {

std::string slurp(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

int cmd_render(const std::vector<std::string> &argv)
{
    CommandLine cl(kRenderHelp);
    std::string log, out_dir, camera;
    double fps = 60;
    bool no_frames = false;
    cl.required("log", log, "LOG");
    cl.required("out-dir", out_dir, "DIR");
    cl.number("fps", fps, "F", true);
    cl.text("camera", camera, "FILE", "the default side view");
    cl.flag("no-frames", no_frames);
    cl.parse(argv);
    if (!(fps >= 1 && fps <= 1000)) throw UsageError("--fps must be in 1..1000");
    if (::access(log.c_str(), R_OK) != 0) throw InputError(log + ": cannot read the log");
    if (!camera.empty() && ::access(camera.c_str(), R_OK) != 0) throw InputError(camera + ": cannot read the camera file");

    OutputTransaction txn;
    txn.input(log);
    if (!camera.empty()) txn.input(camera);
    txn.folder("--out-dir", out_dir);
    const std::string exe = sim_tool_dir() + "/slosh-render";
    if (::access(exe.c_str(), X_OK) != 0) throw std::runtime_error(exe + " missing (build the project)");
    TempDir tmp("slosh_render_");
    const std::string rdir = tmp.file("render");
    struct Remove {
        std::string dir;
        ~Remove() { std::filesystem::remove_all(dir); }
    } remove{rdir};
    std::filesystem::create_directories(rdir);
    std::vector<std::string> args{exe, "--log", log, "--out-dir", rdir, "--fps", std::to_string(fps)};
    if (!camera.empty()) args.insert(args.end(), {"--container-camera", camera});
    if (no_frames) args.push_back("--no-frames");
    ChildProcess p(args, tmp.file("render.out"));
    if (!p.wait(3600)) {
        p.stop();
        throw std::runtime_error("slosh-render did not finish");
    }
    if (p.exit_code() == 2) throw InputError(p.log_tail(2));
    if (p.exit_code() != 0) throw std::runtime_error("slosh-render failed (exit " + std::to_string(p.exit_code()) + "): " + p.log_tail(2));
    const Json j = parse_json(slurp(rdir + "/render_summary.json"), "render_summary.json");
    for (const auto &e : std::filesystem::recursive_directory_iterator(rdir)) {
        if (!e.is_regular_file()) continue;
        const std::filesystem::path rel = std::filesystem::relative(e.path(), rdir);
        txn.folder("--out-dir", (std::filesystem::path(out_dir) / rel.parent_path()).string());
        std::ifstream in(e.path(), std::ios::binary);
        txn.stream("--out-dir", (std::filesystem::path(out_dir) / rel).string()) << in.rdbuf();
    }
    txn.commit();
    std::printf("slosh render: %ld frames, camera - wall height RMS %.3f mm, peak %.3f mm; wrote %s/\n",
                j.at("frames").get<long>(), 1e3 * j.at("camera_rms_error_m").get<double>(),
                1e3 * j.at("camera_peak_error_m").get<double>(), out_dir.c_str());
    return 0;
}

}  // namespace slosh
