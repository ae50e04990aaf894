// test_render_node.cpp - the renderer node on recorded logs: `slosh sim
// --render` (straight line and planar) in a network namespace (relay, controller, simulator, then
// slosh-render on the run's log), its figures against the tolerances of the
// virtual camera, its frames decoded; bad input refused with exit 2.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "image_io.hpp"

namespace {

int run(const std::string &cmd) { return WEXITSTATUS(std::system((cmd + " > /dev/null 2>&1").c_str())); }

// `slosh sim --scenario NAME --render` in a network namespace; the run's
// summary (camera - wall height figures) or an empty object.
nlohmann::json render_run(const std::string &scenario, const std::string &dir)
{
    std::system(("rm -rf " + dir).c_str());
    const std::string cmd = std::string("unshare -n sh -c 'ip link set lo up; ") + SLOSH_CLI_PATH + " sim --scenario " +
                            scenario + " --render --out-dir " + dir + "'";
    if (run(cmd) != 0) return nlohmann::json::object();
    std::ifstream f(dir + "/summary.json");
    return nlohmann::json::parse(f);
}

}  // namespace

TEST(RenderNode, RecordedLineRun)
{
    const std::string dir = testing::TempDir() + "render_node_line";
    const nlohmann::json j = render_run("line", dir);
    ASSERT_TRUE(j.contains("frames")) << "slosh sim --scenario line --render failed";
    EXPECT_GT(j.at("frames").get<long>(), 100);
    EXPECT_LE(j.at("camera_rms_error_m").get<double>(), 0.5e-3);
    EXPECT_LE(j.at("camera_peak_error_m").get<double>(), 1.0e-3);
    const slosh::sim::Image a = slosh::sim::read_png(dir + "/render/frames/container_00010.png");
    EXPECT_EQ(a.width, 640);
    EXPECT_EQ(a.height, 480);
    // Rendering the same log again gives the same pixels.
    const std::string again = dir + "/again";
    std::system(("mkdir -p " + again).c_str());
    ASSERT_EQ(run(std::string(SLOSH_RENDER_PATH) + " --no-video --log " + dir + "/run.lcmlog --out-dir " + again), 0);
    EXPECT_TRUE(slosh::sim::read_png(again + "/frames/container_00010.png") == a);
    EXPECT_TRUE(slosh::sim::read_png(again + "/frames/world_00010.png") ==
                slosh::sim::read_png(dir + "/render/frames/world_00010.png"));
    // `slosh render` on the same log at half the frame rate: half the frames,
    // the same error bounds.
    const std::string cli = dir + "/cli";
    ASSERT_EQ(run(std::string(SLOSH_CLI_PATH) + " render --log " + dir + "/run.lcmlog --out-dir " + cli + " --fps 30 --no-frames"), 0);
    std::ifstream rs(cli + "/render_summary.json");
    const nlohmann::json r = nlohmann::json::parse(rs);
    EXPECT_NEAR(r.at("frames").get<double>(), 0.5 * j.at("frames").get<double>(), 1.0);
    EXPECT_LE(r.at("camera_rms_error_m").get<double>(), 0.5e-3);
    EXPECT_LE(r.at("camera_peak_error_m").get<double>(), 1.0e-3);
    // Bad input to `slosh render`: exit 2 and no output folder.
    const std::string none = dir + "/none";
    std::ofstream(dir + "/cam.json") << R"({"fx": -3})";
    std::ofstream(dir + "/junk.lcmlog") << "not an event log";
    const std::string base = std::string(SLOSH_CLI_PATH) + " render --out-dir " + none;
    EXPECT_EQ(run(std::string(SLOSH_CLI_PATH) + " render --log " + dir + "/run.lcmlog"), 2);
    EXPECT_EQ(run(base + " --log " + dir + "/missing.lcmlog"), 2);
    EXPECT_EQ(run(base + " --log " + dir + "/junk.lcmlog"), 2);
    EXPECT_EQ(run(base + " --log " + dir + "/run.lcmlog --fps 0"), 2);
    EXPECT_EQ(run(base + " --log " + dir + "/run.lcmlog --fps 2000"), 2);
    EXPECT_EQ(run(base + " --log " + dir + "/run.lcmlog --camera " + dir + "/cam.json"), 2);
    EXPECT_EQ(run(base + " --log " + dir + "/run.lcmlog --bogus 1"), 2);
    EXPECT_NE(access(none.c_str(), F_OK), 0) << "bad input left " << none;
    EXPECT_EQ(run(std::string(SLOSH_CLI_PATH) + " render --help"), 0);
    std::system(("rm -rf " + dir).c_str());
}

// The planar move with the 1 rad turn: several modes and spin, the case
// where the wall line is level at a silhouette edge.
TEST(RenderNode, RecordedPlanarRun)
{
    const std::string dir = testing::TempDir() + "render_node_planar";
    const nlohmann::json j = render_run("planar", dir);
    ASSERT_TRUE(j.contains("frames")) << "slosh sim --scenario planar --render failed";
    EXPECT_GT(j.at("frames").get<long>(), 100);
    EXPECT_LE(j.at("camera_rms_error_m").get<double>(), 0.5e-3);
    EXPECT_LE(j.at("camera_peak_error_m").get<double>(), 1.0e-3);
    std::system(("rm -rf " + dir).c_str());
}

TEST(RenderNode, BadInputExits2)
{
    const std::string dir = testing::TempDir() + "render_node_bad";
    std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
    const std::string exe = SLOSH_RENDER_PATH;
    EXPECT_EQ(run(exe + " --log " + dir + "/missing.lcmlog --out-dir " + dir), 2);
    std::ofstream(dir + "/junk.lcmlog") << "not an event log";
    EXPECT_EQ(run(exe + " --log " + dir + "/junk.lcmlog --out-dir " + dir), 2);
    EXPECT_EQ(run(exe + " --log " + dir + "/junk.lcmlog --out-dir " + dir + "/nope"), 2);
    EXPECT_EQ(run(exe + " --log x --out-dir " + dir + " --fps 0"), 2);
    EXPECT_EQ(run(exe + " --log x --out-dir " + dir + " --fps nan"), 2);
    std::ofstream(dir + "/cam.json") << R"({"fx": -3})";
    EXPECT_EQ(run(exe + " --log " + dir + "/junk.lcmlog --out-dir " + dir + " --world-camera " + dir + "/cam.json"), 2);
    std::system(("rm -rf " + dir).c_str());
}
