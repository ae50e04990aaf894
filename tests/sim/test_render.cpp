// test_render.cpp - the off-screen renderer: the liquid line it draws against
// the analytic projection of the surface, the world view, determinism
// across runs and llvmpipe thread counts, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "camera.hpp"
#include "image_io.hpp"
#include "render_test_util.hpp"
#include "renderer.hpp"

using namespace slosh::sim;
using namespace slosh::sim::test;

namespace {

Renderer &renderer()
{
    static Renderer r;
    return r;
}

int blue(const Image &img, int col, int row) { return img.at(col, row)[2] - img.at(col, row)[0]; }

// Sub-pixel top of the liquid in a column: first clearly blue row minus the
// coverage above it (coverage = blueness / blueness 6 rows lower).
double edge_row(const Image &img, int col)
{
    int r0 = -1;
    for (int r = 0; r < img.height; ++r)
        if (blue(img, col, r) > 24) {
            r0 = r;
            break;
        }
    if (r0 < 0) return NAN;
    const double ref = blue(img, col, r0 + 6);
    double cov = 0;
    for (int r = r0 - 3; r < r0 + 3; ++r) cov += std::min(1.0, std::max(0.0, blue(img, col, r) / ref));
    return r0 + 3 - cov;
}

// Analytic top of the liquid's outline in an image column: every surface
// point the column's plane of sight meets (the chord of the liquid disc under
// it, including its ends on the wall), projected; the smallest v.
double analytic_edge_row(const CameraConfig &cam, const LiquidSurface &s, int col)
{
    // The plane of sight through the camera and the column centre's rays.
    const Eigen::Vector3d a = pixel_ray(cam, col + 0.5, 0.0), b = pixel_ray(cam, col + 0.5, cam.height);
    const Eigen::Vector3d n = a.cross(b).normalized();
    // Horizontal line of the plane at any height: n . (p - c) = 0 with p = (x, y, z):
    // points x, y with n_x x + n_y y = n . c - n_z z; parametrise along the
    // horizontal direction of the plane.
    const Eigen::Vector3d dir = Eigen::Vector3d(-n.y(), n.x(), 0).normalized();
    double best = 1e300;
    const double R = s.radius;
    for (int k = 0; k <= 20000; ++k) {
        const double tt = -R + 2 * R * k / 20000.0;
        // The point of the plane at tt along dir whose height is the surface's
        // there (the offset depends on the height: fixed-point iteration).
        double z = s.fill_height;
        Eigen::Vector3d p;
        for (int iter = 0; iter < 6; ++iter) {
            const double off = (n.dot(cam.position) - n.z() * z) / (n.x() * n.x() + n.y() * n.y());
            const Eigen::Vector3d base(n.x() * off, n.y() * off, 0);
            p = base + tt * dir;
            const double r = std::hypot(p.x(), p.y());
            if (r > R) break;
            z = s.fill_height + surface_elevation(s, r, std::atan2(p.y(), p.x()));
            p.z() = z;
        }
        if (std::hypot(p.x(), p.y()) > R) continue;
        double u, v;
        if (project(cam, p, u, v)) best = std::min(best, v);
    }
    return best;
}

}  // namespace

TEST(Render, LiquidLineMatchesTheAnalyticProjection)
{
    const CameraConfig cam = default_container_camera(SLOSH_PAPER_RADIUS, 0.13);
    struct Case {
        double A, dir;
        int mode;
    } cases[] = {{0.020, 0.0, 0}, {0.015, 0.6, 0}, {0.006, 0.0, 1}, {0.012, 2.5, 0}};
    for (const Case &c : cases) {
        const LiquidSurface s = single_mode(c.A, c.dir, c.mode);
        const Image img = renderer().container(one_container(s), 0, cam);
        double worst = 0;
        int n = 0;
        for (double x : {-0.045, -0.030, -0.010, 0.0, 0.015, 0.035, 0.046}) {
            double u, v;
            ASSERT_TRUE(project(cam, Eigen::Vector3d(x, 0, s.fill_height), u, v));
            const int col = static_cast<int>(std::floor(u));
            const double got = edge_row(img, col), want = analytic_edge_row(cam, s, col);
            ASSERT_TRUE(std::isfinite(got));
            worst = std::max(worst, std::fabs(got - want));
            ++n;
        }
        std::printf("mode %d A = %.0f mm dir %.1f: max |rendered - analytic| liquid line %.3f px over %d columns\n",
                    c.mode + 1, 1e3 * c.A, c.dir, worst, n);
        // Four coverage samples per pixel place an edge to about a quarter
        // pixel, plus their rotated-grid positions: 0.4 px.
        EXPECT_LT(worst, 0.4) << "mode " << c.mode + 1;
    }
}

TEST(Render, WorldViewShowsArmTrayAndLiquid)
{
    SceneState s = one_container(single_mode(0.01, 0.0));
    s.arm = true;
    s.q = {0.0, 0.2182, 0.1798, 0.0, 1.1729, 0.0};
    const slosh::robot::SmartSix arm = slosh::robot::SmartSix::standard();
    // The DH chain drawn is the one the kinematics library composes.
    const auto T = dh_frames(arm, s.q);
    EXPECT_LT(slosh::robot::position_error(T[6], arm.forward_flange(s.q)), 1e-12);
    EXPECT_LT(slosh::robot::orientation_error(T[6], arm.forward_flange(s.q)), 1e-12);
    slosh::robot::Pose mount;
    mount.R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    mount.p = Eigen::Vector3d(0, 0, 0.10);
    s.tray = slosh::robot::compose(T[6], mount);
    s.containers[0].pose = s.tray;
    const CameraConfig cam = default_world_camera();
    const Image img = renderer().world(s, cam);
    // The liquid (blue) is seen where the container projects; the arm (orange) near the elbow.
    double u, v;
    ASSERT_TRUE(project(cam, s.tray.p + s.tray.R * Eigen::Vector3d(0, 0, 0.04), u, v));
    EXPECT_GT(blue(img, static_cast<int>(u), static_cast<int>(v)), 40);
    ASSERT_TRUE(project(cam, 0.5 * (T[3].p + T[4].p), u, v));  // the forearm
    const std::uint8_t *p = img.at(static_cast<int>(u), static_cast<int>(v));
    EXPECT_GT(p[0] - p[2], 60);
}

// Renders a fixed scene (both views) and dumps the raw pixels: run by the
// determinism test in a child process under a chosen LP_NUM_THREADS.
TEST(Render, DumpForDeterminism)
{
    const char *out = std::getenv("SLOSH_RENDER_DUMP");
    if (out == nullptr) GTEST_SKIP() << "child of RenderDeterminism only";
    LiquidSurface s = single_mode(0.012, 0.4, 0, 3.0);
    s.modes = 3;
    s.mode[1] = {paper_params().mode[1].xi, 0.004, 2.0};
    s.mode[2] = {paper_params().mode[2].xi, 0.002, -1.0};
    SceneState st = one_container(s);
    st.arm = true;
    st.q = {0.3, 0.2, 0.1, 0.4, 1.0, 0.2};
    st.tray.p = Eigen::Vector3d(0.9, 0.1, 0.6);
    st.containers[0].pose = st.tray;
    const Image a = renderer().container(st, 0, default_container_camera(SLOSH_PAPER_RADIUS, 0.13));
    const Image b = renderer().world(st, default_world_camera());
    std::ofstream f(out, std::ios::binary);
    f.write(reinterpret_cast<const char *>(a.rgb.data()), static_cast<std::streamsize>(a.rgb.size()));
    f.write(reinterpret_cast<const char *>(b.rgb.data()), static_cast<std::streamsize>(b.rgb.size()));
    ASSERT_TRUE(f.good());
}

TEST(RenderDeterminism, SamePixelsAcrossRunsAndThreadCounts)
{
    const std::string self = SLOSH_TEST_SELF;
    std::vector<std::string> dumps;
    for (const char *threads : {"1", "4", "4", "2"}) {
        const std::string path = testing::TempDir() + "render_dump_" + std::to_string(dumps.size()) + ".raw";
        const std::string cmd = "LP_NUM_THREADS=" + std::string(threads) + " SLOSH_RENDER_DUMP=" + path + " " + self +
                                " --gtest_filter=Render.DumpForDeterminism > /dev/null 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        std::ifstream f(path, std::ios::binary);
        dumps.emplace_back((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        std::remove(path.c_str());
        ASSERT_EQ(dumps.back().size(), 2u * 640 * 480 * 3);
    }
    for (size_t i = 1; i < dumps.size(); ++i) EXPECT_TRUE(dumps[i] == dumps[0]) << "run " << i << " differs";
}

TEST(Render, PngRoundTripKeepsPixels)
{
    const Image img = renderer().container(one_container(single_mode(0.01, 1.0)), 0,
                                           default_container_camera(SLOSH_PAPER_RADIUS, 0.13));
    const std::string path = testing::TempDir() + "render_roundtrip.png";
    write_png(path, img);
    EXPECT_TRUE(read_png(path) == img);
    std::remove(path.c_str());
    const Image sheet = contact_sheet({img, img, img}, 2, 160);
    EXPECT_EQ(sheet.width, 2 * 160 + 3 * 4);
    EXPECT_EQ(sheet.height, 2 * 120 + 3 * 4);
}

// A state the container cannot hold (a 0.1 m mode: 0.178 m at the wall, the
// rim at 0.13 m, and below the base opposite): drawn clamped to the rim and
// the base and flagged; a state inside the container is not flagged.
TEST(Render, SurfaceOutsideTheContainerIsClampedAndFlagged)
{
    const CameraConfig cam = default_container_camera(SLOSH_PAPER_RADIUS, 0.13);
    renderer().container(one_container(single_mode(0.02, 0.0)), 0, cam);
    EXPECT_EQ(renderer().clamped_vertices(), 0);
    const Image img = renderer().container(one_container(single_mode(0.1, 0.0), 0.13), 0, cam);
    EXPECT_GT(renderer().clamped_vertices(), 0);
    double u = 0, v_rim = 0;
    ASSERT_TRUE(project(cam, Eigen::Vector3d(0, -SLOSH_PAPER_RADIUS, 0.13), u, v_rim));
    int above = 0, liquid = 0;
    for (int r = 0; r < img.height; ++r)
        for (int c = 0; c < img.width; ++c) {
            const std::uint8_t *p = img.at(c, r);
            if (p[2] - p[0] <= 24) continue;
            ++liquid;
            if (r < v_rim - 1) ++above;
        }
    EXPECT_EQ(above, 0) << "liquid drawn above the rim";
    EXPECT_GT(liquid, 1000);
    renderer().world(one_container(single_mode(0.1, 0.0), 0.13), default_world_camera());
    EXPECT_GT(renderer().clamped_vertices(), 0);
    renderer().world(one_container(single_mode(0.02, 0.0), 0.13), default_world_camera());
    EXPECT_EQ(renderer().clamped_vertices(), 0);
}

TEST(Render, BadInputIsRefused)
{
    SceneState s = one_container(single_mode(0.01, 0.0));
    CameraConfig cam = default_container_camera(SLOSH_PAPER_RADIUS, 0.13);
    SceneState bad = s;
    bad.containers[0].surface.mode[0].amplitude = NAN;
    EXPECT_THROW(renderer().container(bad, 0, cam), std::invalid_argument);
    bad = s;
    bad.q[2] = INFINITY;
    EXPECT_THROW(renderer().world(bad, default_world_camera()), std::invalid_argument);
    bad = s;
    bad.containers[0].pose.R(0, 0) = 2;
    EXPECT_THROW(renderer().world(bad, default_world_camera()), std::invalid_argument);
    EXPECT_THROW(renderer().container(s, 1, cam), std::invalid_argument);
    CameraConfig c2 = cam;
    c2.fx = -1;
    EXPECT_THROW(renderer().container(s, 0, c2), std::invalid_argument);
    c2 = cam;
    c2.look_at = c2.position;
    EXPECT_THROW(renderer().container(s, 0, c2), std::invalid_argument);
    c2 = cam;
    c2.up = Eigen::Vector3d(0, 1, 0);  // along the view
    EXPECT_THROW(renderer().container(s, 0, c2), std::invalid_argument);
    // Camera JSON: unknown, mistyped and unusable members name the member.
    try {
        camera_from_json(nlohmann::json::parse(R"({"fx": "wide"})"), "cam.json", cam);
        FAIL();
    } catch (const std::invalid_argument &e) {
        EXPECT_NE(std::string(e.what()).find("'fx'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(camera_from_json(nlohmann::json::parse(R"({"zoom": 2})"), "cam.json", cam), std::invalid_argument);
    EXPECT_THROW(camera_from_json(nlohmann::json::parse(R"({"width": 100000})"), "cam.json", cam), std::invalid_argument);
    EXPECT_THROW(camera_from_json(nlohmann::json::parse(R"({"near": 5, "far": 1})"), "cam.json", cam), std::invalid_argument);
    EXPECT_THROW(camera_from_json(nlohmann::json::parse(R"({"position": [0, 1]})"), "cam.json", cam), std::invalid_argument);
    const CameraConfig back = camera_from_json(camera_json(cam), "cam.json", CameraConfig{});
    EXPECT_EQ(back.fx, cam.fx);
    EXPECT_EQ(back.position, cam.position);
    // Mode states: NaN and negative amplitudes never reach a surface.
    const slosh_params p = paper_params();
    double eta[5] = {0.01, 0, 0, 0, 0};
    ModeState4 st[5] = {};
    EXPECT_NO_THROW(liquid_surface(p, SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 5, eta, st, 0.0));
    st[2][1] = NAN;
    EXPECT_THROW(liquid_surface(p, SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 5, eta, st, 0.0), std::invalid_argument);
    st[2][1] = 0;
    eta[0] = -1e-3;
    EXPECT_THROW(liquid_surface(p, SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 5, eta, st, 0.0), std::invalid_argument);
    eta[0] = 0.01;
    EXPECT_THROW(liquid_surface(p, SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 5, eta, st, NAN), std::invalid_argument);
    EXPECT_THROW(liquid_surface(p, SLOSH_MODEL_PMSD, SLOSH_HEIGHT_PMSD, 6, eta, st, 0.0), std::invalid_argument);
}
