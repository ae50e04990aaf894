// render_node.cpp - the renderer node (see header). The only place where the
// renderer meets LCM: decodes and checks every message, then hands plain
// structs to the scene, the renderer and the virtual camera.
#include "render_node.hpp"

#include <lcm/eventlog.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "arm_sim.hpp"
#include "image_io.hpp"
#include "liquid_line.hpp"
#include "liquid_plant.hpp"
#include "msg_check.h"
#include "node_common.h"
#include "renderer.hpp"
#include "scene_state.hpp"
#include "sim_scenario.hpp"
#include "slosh/slosh_params.h"

namespace slosh::sim {

namespace {

struct BadInput : std::runtime_error {
    using std::runtime_error::runtime_error;
};

Eigen::Matrix3d quat(const double q[4]) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix(); }

std::string slurp(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) throw BadInput("cannot read " + path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

CameraConfig camera_file(const std::string &path, const CameraConfig &base)
{
    if (path.empty()) return base;
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(slurp(path));
    } catch (const nlohmann::json::exception &e) {
        throw BadInput(path + ": not JSON: " + e.what());
    }
    try {
        return camera_from_json(j, path, base);
    } catch (const std::invalid_argument &e) {
        throw BadInput(e.what());
    }
}

bool is_dir(const std::string &p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool run_ffmpeg(const std::string &pattern, double fps, const std::string &out)
{
    const char *ff = "/usr/bin/ffmpeg";
    if (::access(ff, X_OK) != 0) return false;
    const std::string rate = std::to_string(fps);
    const pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) {
            ::dup2(null, 1);
            ::dup2(null, 2);
        }
        ::execl(ff, "ffmpeg", "-y", "-loglevel", "error", "-framerate", rate.c_str(), "-i", pattern.c_str(), "-pix_fmt",
                "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", out.c_str(), static_cast<char *>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid) return false;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

struct Frame {
    double t;
    double eta_camera, eta_seen, eta_plant;
    bool measured;
    bool clamped;  // the surface left the container (above the rim or below the base): drawn clamped
};

}  // namespace

int run_render_node(const RenderNodeOptions &opt)
{
    try {
        if (!is_dir(opt.out_dir)) throw BadInput("--out-dir " + opt.out_dir + " is not a folder");
        std::string scen_path = opt.scenario;
        if (scen_path.empty()) {
            const size_t slash = opt.log.find_last_of('/');
            const std::string dir = slash == std::string::npos ? "." : opt.log.substr(0, slash);
            if (::access((dir + "/scenario.json").c_str(), R_OK) == 0) scen_path = dir + "/scenario.json";
        }
        std::string plant_model = "pmsd";
        if (!scen_path.empty()) {
            try {
                const SimScenario s = sim_scenario_from_json(nlohmann::json::parse(slurp(scen_path)), scen_path);
                plant_model = s.plant_model;
            } catch (const std::exception &e) {
                throw BadInput(std::string("scenario: ") + e.what());
            }
        }
        const slosh_model_kind model = plant_model == "pen" ? SLOSH_MODEL_PEN : plant_model == "pmd" ? SLOSH_MODEL_PMD : SLOSH_MODEL_PMSD;
        const slosh_height_formula formula = default_height_formula(model);

        lcm_eventlog_t *log = lcm_eventlog_create(opt.log.c_str(), "r");
        if (log == nullptr) throw BadInput("cannot open the log " + opt.log);
        std::unique_ptr<lcm_eventlog_t, void (*)(lcm_eventlog_t *)> log_guard(log, lcm_eventlog_destroy);

        const ArmSimConfig arm_cfg = ArmSimConfig::defaults();
        const robot::SmartSix arm = robot::SmartSix::standard();
        Renderer renderer;
        CameraConfig world_cam = camera_file(opt.world_camera, default_world_camera());
        bool have_config = false, have_arm = false;
        slosh_ctrl_config_t cfg{};
        slosh_arm_state_t arm_msg{};
        slosh_params params{};
        CameraConfig box_cam;
        long rejected = 0, frames = 0;
        std::vector<Frame> series;
        std::vector<Image> sheet_frames;
        std::vector<double> sheet_times;
        double next_t = 0, render_seconds = 0;
        const std::string frame_dir = opt.out_dir + "/frames";
        if (opt.write_frames) ::mkdir(frame_dir.c_str(), 0755);

        for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(log)) != nullptr;) {
            std::unique_ptr<lcm_eventlog_event_t, void (*)(lcm_eventlog_event_t *)> ev_guard(ev, lcm_eventlog_free_event);
            const std::string ch(ev->channel, ev->channellen);
            if (ch == SLOSH_CH_CONFIG) {
                slosh_ctrl_config_t m;
                if (slosh_ctrl_config_t_decode(ev->data, 0, static_cast<int>(ev->datalen), &m) < 0 || slosh_msg_check_ctrl_config(&m)) {
                    ++rejected;
                    continue;
                }
                cfg = m;
                const slosh_container c{m.container.radius, m.container.fill_height, m.container.density,
                                        m.container.kinematic_viscosity, m.container.gravity};
                if (slosh_params_compute(&c, SLOSH_MAX_MODES, &params) != SLOSH_OK) throw BadInput("the log's container is not valid");
                const double rim = m.rim_height > m.container.fill_height ? m.rim_height : 1.6 * m.container.fill_height;
                box_cam = camera_file(opt.container_camera, default_container_camera(m.container.radius, rim));
                have_config = true;
            } else if (ch == SLOSH_CH_ARM_STATE) {
                slosh_arm_state_t m;
                if (slosh_arm_state_t_decode(ev->data, 0, static_cast<int>(ev->datalen), &m) < 0 || slosh_msg_check_arm_state(&m)) {
                    ++rejected;
                    continue;
                }
                arm_msg = m;
                have_arm = true;
            } else if (ch == SLOSH_CH_LIQUID) {
                slosh_liquid_state_t m;
                if (slosh_liquid_state_t_decode(ev->data, 0, static_cast<int>(ev->datalen), &m) < 0 || slosh_msg_check_liquid_state(&m)) {
                    ++rejected;
                    continue;
                }
                if (!have_config || !have_arm || m.tick != arm_msg.tick) continue;
                const double t = 1e-6 * static_cast<double>(m.utime);
                if (t + 1e-9 < next_t) continue;
                if (opt.container >= m.n_containers) throw BadInput("--container " + std::to_string(opt.container + 1) + ": the log has " + std::to_string(m.n_containers));
                if (m.n_modes > params.n_modes) throw BadInput("the log's liquid state has more modes than its container");

                // The scene: arm from its joints, tray from the flange and the
                // mount, each container where the log puts it relative to the tray.
                SceneState s;
                s.t = t;
                std::copy(arm_msg.q, arm_msg.q + 6, s.q.begin());
                s.tray = robot::compose(arm.forward_flange(s.q), arm_cfg.tray_mount);
                robot::Pose tray_msg;
                tray_msg.R = quat(arm_msg.tray_quat);
                tray_msg.p = Eigen::Vector3d(arm_msg.tray_position[0], arm_msg.tray_position[1], arm_msg.tray_position[2]);
                const Eigen::Vector3d omega(arm_msg.tray_omega[0], arm_msg.tray_omega[1], arm_msg.tray_omega[2]);
                const double rim = cfg.rim_height > cfg.container.fill_height ? cfg.rim_height : 1.6 * cfg.container.fill_height;
                for (int i = 0; i < m.n_containers; ++i) {
                    robot::Pose cm;
                    cm.R = quat(m.container_quat[i]);
                    cm.p = Eigen::Vector3d(m.container_position[i][0], m.container_position[i][1], m.container_position[i][2]);
                    ContainerView v;
                    v.pose = robot::compose(s.tray, robot::compose(robot::inverse(tray_msg), cm));
                    v.wall_height = rim;
                    std::vector<ModeState4> st(static_cast<size_t>(m.n_modes));
                    for (int n = 0; n < m.n_modes; ++n)
                        for (int k = 0; k < 4; ++k) st[static_cast<size_t>(n)][static_cast<size_t>(k)] = m.mode_state[i][4 * n + k];
                    const double spin = (cm.R.transpose() * omega).z();
                    v.surface = liquid_surface(params, model, formula, m.n_modes, m.eta_mode[i], st.data(), spin);
                    s.containers.push_back(v);
                }
                const auto t0 = std::chrono::steady_clock::now();
                const Image world = renderer.world(s, world_cam);
                const Image box = renderer.container(s, static_cast<size_t>(opt.container), box_cam);
                const bool clamped = renderer.clamped_vertices() > 0;
                render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const LiquidLine line = measure_liquid_line(box, box_cam, {cfg.container.radius, cfg.container.fill_height});
                const LiquidSurface &surf = s.containers[static_cast<size_t>(opt.container)].surface;
                const double th = right_edge_azimuth(box_cam);
                const double seen = std::max(wall_elevation(surf, th), wall_elevation(surf, th + M_PI));
                series.push_back({t, line.eta, seen, m.eta[opt.container], line.ok && !clamped, clamped});
                if (opt.write_frames) {
                    char name[64];
                    std::snprintf(name, sizeof name, "/world_%05ld.png", frames);
                    write_png(frame_dir + name, world);
                    std::snprintf(name, sizeof name, "/container_%05ld.png", frames);
                    write_png(frame_dir + name, box);
                }
                if (frames % 10 == 0) {
                    sheet_frames.push_back(world);
                    sheet_times.push_back(t);
                }
                ++frames;
                next_t = frames / opt.fps;
            }
        }
        if (!have_config) throw BadInput("the log has no valid SLOSH_CTRL_CONFIG message");
        if (frames == 0) throw BadInput("the log has no matching SLOSH_ARM_STATE and SLOSH_LIQUID_STATE messages");

        // Contact sheet: at most 12 evenly spaced frames.
        std::vector<Image> pick;
        const size_t step = std::max<size_t>(1, (sheet_frames.size() + 11) / 12);
        for (size_t i = 0; i < sheet_frames.size(); i += step) pick.push_back(sheet_frames[i]);
        write_png(opt.out_dir + "/contact_sheet.png", contact_sheet(pick, 4, 320));

        double sum2 = 0, peak = 0;
        long measured = 0, clamped = 0;
        std::ofstream csv(opt.out_dir + "/camera.csv");
        csv << "t_s,eta_camera_m,eta_wall_seen_m,eta_plant_m,error_m,measured,clamped\n";
        char b[256];
        for (const Frame &f : series) {
            const double e = f.measured ? f.eta_camera - f.eta_seen : NAN;
            if (f.measured) {
                sum2 += e * e;
                peak = std::max(peak, std::fabs(e));
                ++measured;
            }
            clamped += f.clamped ? 1 : 0;
            std::snprintf(b, sizeof b, "%.6f,%.9g,%.9g,%.9g,%.9g,%d,%d\n", f.t, f.measured ? f.eta_camera : NAN, f.eta_seen,
                          f.eta_plant, e, f.measured ? 1 : 0, f.clamped ? 1 : 0);
            csv << b;
        }
        bool video = false;
        if (opt.video && opt.write_frames) video = run_ffmpeg(frame_dir + "/world_%05d.png", opt.fps, opt.out_dir + "/world.mp4");
        nlohmann::json j = {{"frames", frames},
                            {"frames_measured", measured},
                            {"frames_clamped", clamped},
                            {"fps", opt.fps},
                            {"container", opt.container + 1},
                            {"camera_rms_error_m", measured ? std::sqrt(sum2 / measured) : 0.0},
                            {"camera_peak_error_m", peak},
                            {"render_frames_per_second_wall", render_seconds > 0 ? frames / render_seconds : 0.0},
                            {"messages_rejected", rejected},
                            {"video", video ? "world.mp4" : ""},
                            {"world_camera", camera_json(world_cam)},
                            {"container_camera", camera_json(box_cam)},
                            {"gl", renderer.gl_description()}};
        std::ofstream(opt.out_dir + "/render_summary.json") << j.dump(2) << "\n";
        std::printf("slosh-render: %ld frames (%ld measured), camera - wall height RMS %.3f mm, peak %.3f mm, %.1f frames/s\n",
                    frames, measured, measured ? 1e3 * std::sqrt(sum2 / measured) : 0.0, 1e3 * peak,
                    render_seconds > 0 ? frames / render_seconds : 0.0);
        if (clamped > 0)
            std::fprintf(stderr, "slosh-render: the liquid left the container (above the rim or below the base) in %ld frames: "
                                 "drawn clamped, not measured\n", clamped);
        if (measured < frames) std::fprintf(stderr, "slosh-render: the liquid line was not found in %ld frames\n", frames - measured);
        return 0;
    } catch (const BadInput &e) {
        std::fprintf(stderr, "slosh-render: %s\n", e.what());
        return 2;
    } catch (const std::invalid_argument &e) {
        std::fprintf(stderr, "slosh-render: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "slosh-render: %s\n", e.what());
        return 1;
    }
}

}  // namespace slosh::sim
