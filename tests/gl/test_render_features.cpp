// The renderer's mesh cache, visual aids, shadows and camera presets, and the
// `screenshot` and `bench render` subcommands.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QOpenGLContext>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gl/gl_test_support.h"
#include "integration/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using render::CameraPreset;
using render::ShadowMode;
using ::testing::HasSubstr;

constexpr int kW = 320, kH = 240;

TEST(MeshCacheInRenderer, EachFileIsReadOnceAcrossRobotsAndRenderers) {
  const Robot panda = test::load_test_robot("panda");
  // A second robot description using the same mesh files (through a symlink).
  const std::string dir = test::make_temp_dir("scs-gl-cache");
  std::filesystem::copy_file(test::assets_dir() + "/robots/panda/panda.urdf", dir + "/twin.urdf");
  std::filesystem::create_directory_symlink(test::assets_dir() + "/robots/panda/meshes",
                                            dir + "/meshes");
  const Robot twin = test::load_test_robot(dir + "/twin.urdf");

  auto host = test::make_offscreen(kW, kH, {}, nullptr, nullptr);  // its context is current
  ASSERT_TRUE(host);
  ASSERT_NE(QOpenGLContext::currentContext(), nullptr);
  auto cache = std::make_shared<MeshCache>();
  {
    render::Renderer a({}, cache), b({}, cache);
    std::string error;
    ASSERT_TRUE(a.initialize(&error)) << error;
    ASSERT_TRUE(b.initialize(&error)) << error;
    EXPECT_TRUE(a.set_robot(panda.model).empty());
    EXPECT_TRUE(a.set_robot(panda.model).empty());  // set twice
    EXPECT_TRUE(b.set_robot(twin.model).empty());   // another robot, same files
    EXPECT_EQ(a.stats().meshes_loaded, 16u);
  }
  std::size_t files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::assets_dir() + "/robots/panda/meshes")) {
    EXPECT_EQ(cache->reads_of(entry.path().string()), 1u) << entry.path();
    ++files;
  }
  EXPECT_EQ(cache->files_read(), files);
}

TEST(MeshCacheInRenderer, AMissingMeshIsAWarningNamingTheFile) {
  const std::string dir = test::make_temp_dir("scs-gl-broken");
  test::write_file(dir + "/bad.dae", "<COLLADA><broken");
  test::write_file(dir + "/r.urdf",
                   "<robot name=\"r\"><link name=\"base\"><visual><geometry>"
                   "<mesh filename=\"bad.dae\"/></geometry></visual></link></robot>");
  const Robot robot = test::load_test_robot(dir + "/r.urdf");
  auto r = render::OffscreenRenderer::create(kW, kH, {}, nullptr);
  ASSERT_TRUE(r);
  const auto warnings = r->renderer().set_robot(robot.model);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr(dir + "/bad.dae"));
  EXPECT_THAT(warnings[0], HasSubstr("cannot read mesh"));
  EXPECT_FALSE(r->render(render::still_frame(robot, nullptr), render::Camera{}).isNull());
}

// The image with and without a visual aid differ.
TEST(VisualAids, EachAidDrawsSomething) {
  const Robot robot = test::load_test_robot("panda");
  const Scene scene = test::load_test_scene("table");
  auto r = test::make_offscreen(kW, kH, {}, &robot, &scene);
  ASSERT_TRUE(r);
  render::FrameState frame = render::still_frame(robot, &scene);
  frame.contact_points_W = {frame.X_WT.translation(), Eigen::Vector3d(0.35, -0.15, 0.05)};
  const render::Camera camera = render::framing_camera(CameraPreset::kIso, frame);
  render::VisualAids none;
  none.target_ghost = false;
  const QImage base = r->render(frame, camera, none);
  auto with = [&](bool render::VisualAids::*flag) {
    render::VisualAids aids = none;
    aids.*flag = true;
    return test::compare_images(r->render(frame, camera, aids), base, 20).differing;
  };
  EXPECT_GT(with(&render::VisualAids::link_frames), 50u);
  EXPECT_GT(with(&render::VisualAids::collision_geometry), 500u);
  EXPECT_GT(with(&render::VisualAids::contact_points), 10u);
  EXPECT_GT(with(&render::VisualAids::workspace_bounds), 2000u);
  // The ghost shows where the target is when it differs from the actual TCP.
  EXPECT_EQ(with(&render::VisualAids::target_ghost), 0u) << "no target, no ghost";
  frame.X_WT_target = Eigen::Translation3d(0.0, 0.15, -0.1) * frame.X_WT;
  render::VisualAids ghost = none;
  ghost.target_ghost = true;
  EXPECT_GT(test::compare_images(r->render(frame, camera, ghost), base, 20).differing, 300u);
}

TEST(Shadows, EveryModeRendersAndShadowsDarkenTheTable) {
  const Robot robot = test::load_test_robot("panda");
  const Scene scene = test::load_test_scene("table");
  const render::FrameState frame = render::still_frame(robot, &scene);
  const render::Camera camera = render::framing_camera(CameraPreset::kTop, frame);
  auto image = [&](ShadowMode mode) {
    auto r = test::make_offscreen(kW, kH, test::fixed_options(mode, 1), &robot, &scene);
    if (!r) return QImage();
    QImage img = r->render(frame, camera);
    EXPECT_EQ(r->renderer().stats().shadows, mode);
    return img;
  };
  const QImage off = image(ShadowMode::kOff);
  for (ShadowMode mode : {ShadowMode::kPlanar, ShadowMode::kShadowMap}) {
    const QImage lit = image(mode);
    ASSERT_FALSE(lit.isNull());
    std::size_t darker = 0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        darker +=
            test::luminance(lit.pixelColor(x, y)) < test::luminance(off.pixelColor(x, y)) - 0.08
                ? 1
                : 0;
      }
    }
    // The robot's and the furniture's shadows cover a few percent of the view.
    EXPECT_GT(darker, static_cast<std::size_t>(kW * kH / 50)) << render::to_string(mode);
  }
}

TEST(CameraPresets, EveryPresetShowsTheRobot) {
  const Robot robot = test::load_test_robot("panda");
  const Scene scene = test::load_test_scene("table");
  auto r = test::make_offscreen(kW, kH, {}, &robot, &scene);
  ASSERT_TRUE(r);
  const render::FrameState frame = render::still_frame(robot, &scene);
  for (const std::string& name : render::camera_preset_names()) {
    const render::Camera camera =
        render::framing_camera(*render::camera_preset_from_name(name), frame);
    const QImage with_robot = r->render(frame, camera);
    (void)r->renderer().set_robot(RobotModel{});
    const QImage without = r->render(frame, camera);
    (void)r->renderer().set_robot(robot.model, robot.tcp_link);
    const auto p = test::pixel_of(
        camera, with_robot,
        frame.X_WL[static_cast<std::size_t>(robot.model.link_index("panda_link4"))].translation());
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_GE(test::differing_around(with_robot, without, *p), 5) << name;
  }
}

// --- the subcommands -------------------------------------------------------------

TEST(CliScreenshot, WritesAPngOfTheRequestedSize) {
  const std::string out = test::make_temp_dir("scs-gl-cli") + "/shot.png";
  const auto r = test::run_scstudio({"screenshot", "--robot", "jaco", "--camera", "side", "--size",
                                     "400x300", "--out", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 400);
  EXPECT_EQ(j["camera"], "side");
  EXPECT_GT(j["triangles_drawn"].get<int>(), 1000);
  const QImage image(QString::fromStdString(out));
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(400, 300));
}

TEST(CliScreenshot, BadInputIsExitCodeTwo) {
  const std::string dir = test::make_temp_dir("scs-gl-cli");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--camera", "fisheye", "--out", dir + "/a.png"}, "unknown camera 'fisheye'"},
      {{"--size", "10x10", "--out", dir + "/a.png"}, "bad --size '10x10'"},
      {{"--size", "1280", "--out", dir + "/a.png"}, "bad --size '1280'"},
      {{"--out", "/nonexistent-dir/a.png"}, "cannot write '/nonexistent-dir/a.png'"},
      {{"--out", dir + "/a.txt"}, "cannot write images of type '.txt'"},
      {{"--robot", "r2d2", "--out", dir + "/a.png"}, "r2d2"},
      {{"--scene", "moon", "--out", dir + "/a.png"}, "moon"},
      {{}, "--out FILE.png is required"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"screenshot"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = test::run_scstudio(args);
    EXPECT_EQ(r.exit_code, 2) << c.message << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.png")) << "nothing written on bad input";
}

TEST(CliScreenshot, WithoutADisplayItSaysHowToGetOne) {
  const std::string display = std::getenv("DISPLAY") != nullptr ? std::getenv("DISPLAY") : "";
  ::unsetenv("DISPLAY");
  const auto r =
      test::run_scstudio({"screenshot", "--out", test::make_temp_dir("scs-gl-cli") + "/a.png"});
  if (!display.empty()) ::setenv("DISPLAY", display.c_str(), 1);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("needs a display: run under xvfb-run -a"));
}

TEST(CliBench, ReportsFramesPerSecondAsJson) {
  const auto r = test::run_scstudio(
      {"bench", "render", "--size", "320x240", "--frames", "10", "--warmup", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["fps"].get<double>(), 0.0);
  EXPECT_EQ(j["frames"], 10);
  EXPECT_GT(j["triangles_drawn"].get<int>(), 1000);
  EXPECT_LE(j["frame_ms"]["p10"].get<double>(), j["frame_ms"]["p90"].get<double>());
  EXPECT_GT(j["startup_to_first_frame_s"].get<double>(), 0.0);
  EXPECT_LT(j["startup_to_first_frame_s"].get<double>(), 30.0);
  EXPECT_EQ(j["simplification"]["meshes"], 16);

  const auto bad = test::run_scstudio({"bench", "render", "--frames", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  const auto unknown = test::run_scstudio({"bench", "physics"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown benchmark 'physics'"));
}

}  // namespace
}  // namespace scs
