// test_vision.cpp - the virtual camera: the wall height it reads from the
// container camera's pixels against the surface's analytic wall height, on
// static surfaces and on the reference plant's states along a straight-line
// and a planar tray motion at 60 frames/s (states from the plant library,
// no LCM); bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "liquid_line.hpp"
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

const CameraConfig &camera()
{
    static const CameraConfig c = default_container_camera(SLOSH_PAPER_RADIUS, 0.13);
    return c;
}

const VisionGeometry kGeometry{SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT};

// What the camera should see: the wall height at its two silhouette edges, the larger.
double reference_eta(const LiquidSurface &s, const CameraConfig &cam)
{
    const double t = right_edge_azimuth(cam);
    return std::max(wall_elevation(s, t), wall_elevation(s, t + M_PI));
}

struct Errors {
    double sum2 = 0, peak = 0, peak_eta = 0, peak_plant = 0;
    int n = 0;
    void add(double e, double ref)
    {
        sum2 += e * e;
        peak = std::max(peak, std::fabs(e));
        peak_eta = std::max(peak_eta, std::fabs(ref));
        ++n;
    }
    double rms() const { return std::sqrt(sum2 / n); }
};

Errors run(const char *name, const std::function<TrayKinematics(double)> &motion, double t_end)
{
    PlantConfig pc;
    LiquidPlant plant(pc);
    Errors e;
    double gap = 0;
    run_plant(plant, motion, t_end, 60.0, [&](double, const LiquidPlant &pl) {
        const LiquidSurface s = plant_surface(pl, 0);
        const Image img = renderer().container(one_container(s), 0, camera());
        const LiquidLine m = measure_liquid_line(img, camera(), kGeometry);
        ASSERT_TRUE(m.ok) << m.left.problem << " / " << m.right.problem;
        const double ref = reference_eta(s, camera());
        e.add(m.eta - ref, ref);
        e.peak_plant = std::max(e.peak_plant, pl.container(0).eta);
        gap = std::max(gap, pl.container(0).eta - ref);
    });
    const double mmpx = 1e3 * metres_per_pixel(camera(), (camera().look_at - camera().position).norm());
    std::printf("%s: %d frames at 60 fps, %.3f mm/px: camera - wall height RMS %.3f mm, peak %.3f mm "
                "(peak wall height %.2f mm; plant eta peak %.2f mm, eta - seen wall height up to %.2f mm)\n",
                name, e.n, mmpx, 1e3 * e.rms(), 1e3 * e.peak, 1e3 * e.peak_eta, 1e3 * e.peak_plant, 1e3 * gap);
    return e;
}

}  // namespace

// A flat surface at rest: in every column inside the wall, the rendered
// liquid line (its coverage summed over the column, the glass's own tint
// taken out) lies at the row where the camera model projects the rim of the
// rest level nearest the camera (the camera is below the level, so that is
// the outline's top).
TEST(Vision, FlatSurfaceAtRestLiesAtTheProjectedRow)
{
    const CameraConfig &cam = camera();
    const double R = SLOSH_PAPER_RADIUS, h = SLOSH_PAPER_FILL_HEIGHT;
    ASSERT_LT(cam.position.z(), h);
    const Image img = renderer().container(one_container(single_mode(0, 0)), 0, cam);
    auto blue = [&](int col, int row) {
        const std::uint8_t *p = img.at(col, row);
        return static_cast<double>(p[2]) - p[0];
    };
    double worst = 0, sum = 0;
    int n = 0;
    for (int col = 0; col < img.width; ++col) {
        // The near-side rim point (R cos phi, R sin phi, h), phi in (-pi, 0),
        // whose image is this column's centre (u grows with phi).
        double lo = -M_PI, hi = 0, u = 0, v = 0;
        project(cam, Eigen::Vector3d(R * std::cos(lo), R * std::sin(lo), h), u, v);
        if (u > col + 0.5) continue;
        project(cam, Eigen::Vector3d(R, 0, h), u, v);
        if (u < col + 0.5) continue;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            project(cam, Eigen::Vector3d(R * std::cos(mid), R * std::sin(mid), h), u, v);
            (u < col + 0.5 ? lo : hi) = mid;
        }
        const double x = R * std::cos(0.5 * (lo + hi));
        if (std::fabs(x) > R - 1e-3) continue;  // the silhouette edges: the wall's own outline
        const int r0 = static_cast<int>(std::floor(v));
        const double glass = blue(col, r0 - 12), liquid = blue(col, r0 + 12);
        ASSERT_GT(liquid - glass, 50) << "column " << col;
        double uncovered = 0;
        for (int r = r0 - 6; r <= r0 + 6; ++r) uncovered += 1 - std::clamp((blue(col, r) - glass) / (liquid - glass), 0.0, 1.0);
        const double e = (r0 - 6 + uncovered) - v;
        worst = std::max(worst, std::fabs(e));
        sum += e;
        ++n;
    }
    ASSERT_GT(n, 200);
    std::printf("flat surface at rest: %d columns, rendered line - projected rest row: mean %.3f px, max |.| %.3f px\n", n,
                sum / n, worst);
    EXPECT_LT(std::fabs(sum / n), 0.08);  // 4x multisampling: coverage in quarters
    EXPECT_LT(worst, 0.2);
    const LiquidLine m = measure_liquid_line(img, cam, kGeometry);
    ASSERT_TRUE(m.left.ok && m.right.ok);
    EXPECT_LT(std::fabs(m.left.eta), 0.5 * metres_per_pixel(cam, (cam.look_at - cam.position).norm()));
    EXPECT_LT(std::fabs(m.right.eta), 0.5 * metres_per_pixel(cam, (cam.look_at - cam.position).norm()));
}

TEST(Vision, StaticSurfacesReadWithinAFractionOfAPixel)
{
    const slosh_params p = paper_params();
    struct Case {
        double A[3], th[3], spin;
    } cases[] = {
        {{0.020, 0, 0}, {0.0, 0, 0}, 0},        {{0.025, 0, 0}, {M_PI, 0, 0}, 0},
        {{0.015, 0.003, 0}, {0.5, 2.0, 0}, 0},  {{0.010, 0.004, 0.002}, {-0.8, 0.0, 3.0}, 4.0},
        {{0.0, 0, 0}, {0, 0, 0}, 0},            {{0.030, 0.002, 0.001}, {1.2, 1.2, 1.2}, 0},
    };
    double worst = 0;
    for (const Case &c : cases) {
        LiquidSurface s = single_mode(0, 0);
        s.modes = 3;
        for (int n = 0; n < 3; ++n) s.mode[static_cast<size_t>(n)] = {p.mode[n].xi, c.A[n], c.th[n]};
        s.spin = c.spin;
        const Image img = renderer().container(one_container(s), 0, camera());
        const LiquidLine m = measure_liquid_line(img, camera(), kGeometry);
        ASSERT_TRUE(m.left.ok && m.right.ok) << m.left.problem << m.right.problem;
        const double t = right_edge_azimuth(camera());
        const double el = m.left.eta - wall_elevation(s, t + M_PI), er = m.right.eta - wall_elevation(s, t);
        worst = std::max({worst, std::fabs(el), std::fabs(er)});
        EXPECT_LT(std::fabs(el), 0.25e-3) << "left, A1 " << c.A[0] << " th1 " << c.th[0];
        EXPECT_LT(std::fabs(er), 0.25e-3) << "right, A1 " << c.A[0] << " th1 " << c.th[0];
    }
    std::printf("static surfaces: max |camera - wall height| %.3f mm\n", 1e3 * worst);
}

TEST(Vision, StraightLineAgainstThePlant)
{
    const Errors e = run("straight line", line_motion, 2.5);
    EXPECT_LE(e.rms(), 0.5e-3);
    EXPECT_LE(e.peak, 1.0e-3);
    EXPECT_GT(e.peak_eta, 5e-3) << "the motion must slosh";
}

TEST(Vision, PlanarAgainstThePlant)
{
    const Errors e = run("planar", planar_motion, 2.5);
    EXPECT_LE(e.rms(), 0.5e-3);
    EXPECT_LE(e.peak, 1.0e-3);
    EXPECT_GT(e.peak_eta, 5e-3) << "the motion must slosh";
}

TEST(Vision, BadInputIsRefusedOrReported)
{
    const Image img = renderer().container(one_container(single_mode(0.01, 0)), 0, camera());
    CameraConfig c = camera();
    c.width = 320;
    EXPECT_THROW(measure_liquid_line(img, c, kGeometry), std::invalid_argument);
    c = camera();
    c.cx = NAN;
    EXPECT_THROW(measure_liquid_line(img, c, kGeometry), std::invalid_argument);
    EXPECT_THROW(measure_liquid_line(img, camera(), VisionGeometry{-1, 0.078}), std::invalid_argument);
    VisionOptions o;
    o.band_inner = 0.1;
    EXPECT_THROW(measure_liquid_line(img, camera(), kGeometry, o), std::invalid_argument);
    // No liquid in view (a white image): nothing measured, and said why.
    Image white(640, 480);
    std::fill(white.rgb.begin(), white.rgb.end(), 255);
    const LiquidLine m = measure_liquid_line(white, camera(), kGeometry);
    EXPECT_FALSE(m.ok);
    EXPECT_FALSE(m.left.problem.empty());
    // A camera turned away from the container (looking 0.3 m beside it): the
    // rendered frame holds no liquid, and the camera says so instead of a number.
    CameraConfig away = camera();
    away.look_at += Eigen::Vector3d(0.3, 0, 0);
    const Image empty = renderer().container(one_container(single_mode(0.01, 0)), 0, away);
    const LiquidLine e = measure_liquid_line(empty, away, kGeometry);
    EXPECT_FALSE(e.ok);
    EXPECT_FALSE(e.left.ok || e.right.ok);
    EXPECT_FALSE(e.left.problem.empty() || e.right.problem.empty());
}
