// Rendered frames of the shipped and the external robots: the robot is where the
// camera model puts it, links have their materials' colours, joint motion moves the
// pixels, and a reference image catches regressions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/external_data.h"
#include "support/offscreen_frames.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using render::CameraPreset;
using render::ShadowMode;

constexpr int kW = 320, kH = 240;

// Renders `robot` alone (no scene) and an empty frame from the same camera, so robot
// pixels are those that differ.
struct RobotShot {
  render::FrameState frame;
  render::Camera camera;
  QImage with_robot, without_robot;
};

RobotShot shoot_alone(const Robot& robot, CameraPreset preset, const Eigen::VectorXd& q = {},
                      const render::Camera* camera = nullptr) {
  RobotShot shot;
  // A saturated background no robot part has (white links on the default light grey
  // would hardly differ), and no shadows: differing pixels are the robot's own.
  render::RenderOptions options;
  options.background_rgba = Eigen::Vector4f(0.10f, 0.45f, 0.20f, 1.0f);
  options.shadows = ShadowMode::kOff;
  auto r = test::make_offscreen(kW, kH, options, &robot, nullptr);
  if (!r) return shot;
  shot.frame = render::still_frame(robot, nullptr, q);
  shot.camera = camera != nullptr ? *camera : render::framing_camera(preset, shot.frame);
  shot.with_robot = r->render(shot.frame, shot.camera);
  (void)r->renderer().set_robot(RobotModel{});
  shot.without_robot = r->render(render::FrameState{}, shot.camera);
  return shot;
}

void expect_robot_at(const RobotShot& shot, const Eigen::Vector3d& p_W, const std::string& what) {
  const auto p = test::pixel_of(shot.camera, shot.with_robot, p_W);
  ASSERT_TRUE(p.has_value()) << what << " projects outside the image";
  EXPECT_GE(test::differing_around(shot.with_robot, shot.without_robot, *p), 5)
      << what << " at pixel (" << p->x() << ", " << p->y() << ") shows no robot";
}

class ShippedRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedRobot, HasPixelsWhereTheCameraPutsBaseAndFlange) {
  const Robot robot = test::load_test_robot(GetParam());
  for (CameraPreset preset : {CameraPreset::kIso, CameraPreset::kFront, CameraPreset::kSide}) {
    const RobotShot shot = shoot_alone(robot, preset);
    ASSERT_FALSE(shot.with_robot.isNull());
    EXPECT_EQ(shot.with_robot.size(), QSize(kW, kH));
    const std::string view = render::to_string(preset);
    expect_robot_at(shot, test::link_point_W(robot, shot.frame, 0), GetParam() + " base, " + view);
    expect_robot_at(shot, test::link_point_W(robot, shot.frame, robot.flange_link),
                    GetParam() + " flange, " + view);
    // And nothing where there is no robot: the image corners are background.
    EXPECT_EQ(test::differing_around(shot.with_robot, shot.without_robot, QPoint(2, 2)), 0);
  }
}

TEST_P(ShippedRobot, JointMotionMovesItsPixels) {
  const Robot robot = test::load_test_robot(GetParam());
  const Eigen::VectorXd q1 = robot.home_q();
  Eigen::VectorXd q2 = q1;
  q2[robot.arm_q_indices()[0]] += 1.0;  // turn the whole arm about its base axis
  // One camera for both: from above, where a turn about the base axis shows best.
  const RobotShot a = shoot_alone(robot, CameraPreset::kTop, q1);
  const RobotShot b = shoot_alone(robot, CameraPreset::kTop, q2, &a.camera);
  ASSERT_FALSE(a.with_robot.isNull() || b.with_robot.isNull());
  const test::ImageDiff diff = test::compare_images(a.with_robot, b.with_robot, 30);
  EXPECT_GT(diff.fraction, 0.01) << "the image changes";
  // The hand was at pixel p1 and is now at p2: robot there in one image, not the other.
  const Eigen::Vector3d p1_W = test::link_point_W(robot, a.frame, robot.flange_link);
  const Eigen::Vector3d p2_W = test::link_point_W(robot, b.frame, robot.flange_link);
  const auto p1 = test::pixel_of(a.camera, a.with_robot, p1_W);
  const auto p2 = test::pixel_of(b.camera, b.with_robot, p2_W);
  ASSERT_TRUE(p1 && p2);
  ASSERT_GT((*p1 - *p2).manhattanLength(), 20) << "the hand moved on screen";
  EXPECT_GE(test::differing_around(a.with_robot, a.without_robot, *p1), 5);
  EXPECT_GE(test::differing_around(b.with_robot, b.without_robot, *p2), 5);
  EXPECT_LE(test::differing_around(b.with_robot, b.without_robot, *p1), 4)
      << "the hand left its old place";
  EXPECT_LE(test::differing_around(a.with_robot, a.without_robot, *p2), 4);
}

INSTANTIATE_TEST_SUITE_P(Gl, ShippedRobot, ::testing::Values("panda", "jaco"));

// Colour (0..1) of the image at the centre of a link's visuals.
QColor color_at_link(const Robot& robot, const RobotShot& shot, const std::string& link) {
  const int l = robot.model.link_index(link);
  EXPECT_GE(l, 0) << link;
  const auto p =
      test::pixel_of(shot.camera, shot.with_robot, test::link_point_W(robot, shot.frame, l));
  EXPECT_TRUE(p.has_value()) << link;
  return p ? shot.with_robot.pixelColor(*p) : QColor();
}

TEST(LinkColour, ShippedLinksLookLikeTheirMaterials) {
  // Panda link3 is all "panda_white" (0.93 grey), Jaco link 3 all "jaco_carbon" (0.10).
  const Robot panda = test::load_test_robot("panda");
  const RobotShot p = shoot_alone(panda, CameraPreset::kIso);
  const QColor white = color_at_link(panda, p, "panda_link3");
  EXPECT_GT(test::luminance(white), 0.55) << white.name().toStdString();
  EXPECT_LT(white.hsvSaturationF(), 0.12) << white.name().toStdString();
  const Robot jaco = test::load_test_robot("jaco");
  const RobotShot j = shoot_alone(jaco, CameraPreset::kIso);
  const QColor carbon = color_at_link(jaco, j, "j2s7s300_link_3");
  EXPECT_LT(test::luminance(carbon), 0.30) << carbon.name().toStdString();
}

// The shipped Panda with its two materials recoloured red and blue (same meshes).
Robot recoloured_panda(const std::string& dir) {
  std::ifstream in(test::assets_dir() + "/robots/panda/panda.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = std::regex_replace(
      text.str(), std::regex(R"(<material name="panda_white"><color rgba="[^"]*"/>)"),
      R"(<material name="panda_white"><color rgba="0.85 0.12 0.10 1"/>)");
  urdf =
      std::regex_replace(urdf, std::regex(R"(<material name="panda_dark"><color rgba="[^"]*"/>)"),
                         R"(<material name="panda_dark"><color rgba="0.10 0.25 0.90 1"/>)");
  test::write_file(dir + "/panda.urdf", urdf);
  std::filesystem::create_directory_symlink(test::assets_dir() + "/robots/panda/meshes",
                                            dir + "/meshes");
  auto spec = load_robot_spec(test::assets_dir() + "/robots/panda/robot.yaml");
  if (!spec) throw std::runtime_error(spec.error().str());
  spec->urdf_path = dir + "/panda.urdf";
  auto robot = load_robot(spec.value());
  if (!robot) throw std::runtime_error(robot.error().str());
  return std::move(robot).value();
}

TEST(LinkColour, HueFollowsTheUrdfMaterial) {
  const Robot robot = recoloured_panda(test::make_temp_dir("scs-gl-colour"));
  const RobotShot shot = shoot_alone(robot, CameraPreset::kIso);
  ASSERT_FALSE(shot.with_robot.isNull());
  for (const char* link : {"panda_link1", "panda_link3", "panda_link5"}) {
    const QColor c = color_at_link(robot, shot, link);
    const int hue = c.hsvHue();  // red: near 0 or 360
    EXPECT_TRUE(hue <= 20 || hue >= 340) << link << " " << c.name().toStdString();
    EXPECT_GT(c.hsvSaturationF(), 0.45) << link << " " << c.name().toStdString();
  }
  // The accent parts are blue: count robot pixels of each hue.
  int red = 0, blue = 0, robot_pixels = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const QColor c = shot.with_robot.pixelColor(x, y);
      if (test::color_distance(c, shot.without_robot.pixelColor(x, y)) <= 30) continue;
      ++robot_pixels;
      if (c.hsvSaturationF() < 0.35) continue;
      const int hue = c.hsvHue();
      red += (hue <= 20 || hue >= 340) ? 1 : 0;
      blue += (hue >= 200 && hue <= 250) ? 1 : 0;
    }
  }
  EXPECT_GT(robot_pixels, 2000);
  EXPECT_GT(red, robot_pixels / 2);
  EXPECT_GT(blue, robot_pixels / 50);
}

TEST(ReferenceImage, CompareCountsPixelsBeyondTheTolerance) {
  QImage a(10, 10, QImage::Format_RGB32);
  a.fill(QColor(100, 100, 100));
  QImage b = a;
  EXPECT_EQ(test::compare_images(a, b, 0).differing, 0u);
  b.setPixelColor(3, 4, QColor(100, 130, 100));
  b.setPixelColor(5, 5, QColor(110, 100, 100));
  const test::ImageDiff d = test::compare_images(a, b, 20);
  EXPECT_EQ(d.differing, 1u);
  EXPECT_DOUBLE_EQ(d.fraction, 0.01);
  EXPECT_EQ(d.max_channel_diff, 30);
  EXPECT_TRUE(test::compare_images(a, QImage(5, 5, QImage::Format_RGB32), 20).size_mismatch);
}

struct ReferenceCase {
  std::string name, robot;
  CameraPreset camera;
  ShadowMode shadows;
  int msaa;
};

// Per-pixel tolerance for rasteriser differences (llvmpipe versions, MSAA resolve),
// and the share of pixels allowed beyond it (a few edges): 0.2 % = 150 pixels, less
// than the four cubes and the mug cover.
constexpr int kTolerance = 24;
constexpr double kMaxFraction = 0.002;

QImage render_reference(const ReferenceCase& c, const Scene& scene,
                        const Robot* robot_in = nullptr) {
  const Robot robot = robot_in != nullptr ? *robot_in : test::load_test_robot(c.robot);
  auto r = test::make_offscreen(kW, kH, test::fixed_options(c.shadows, c.msaa), &robot, &scene);
  if (!r) return {};
  const render::FrameState frame = render::still_frame(robot, &scene);
  return r->render(frame, render::framing_camera(c.camera, frame));
}

const ReferenceCase kPandaIso{"panda_table_iso", "panda", CameraPreset::kIso,
                              ShadowMode::kShadowMap, 4};
const ReferenceCase kJacoFront{"jaco_table_front", "jaco", CameraPreset::kFront,
                               ShadowMode::kPlanar, 1};

TEST(ReferenceImage, PandaAndJacoInTheTableSceneMatch) {
  const Scene scene = test::load_test_scene("table");
  for (const ReferenceCase& c : {kPandaIso, kJacoFront}) {
    const QImage image = render_reference(c, scene);
    ASSERT_FALSE(image.isNull());
    std::string why;
    EXPECT_TRUE(test::matches_reference(image, c.name, kTolerance, kMaxFraction, &why)) << why;
  }
}

TEST(ReferenceImage, AColourRegressionFailsTheComparison) {
  if (std::getenv("SCS_UPDATE_REFERENCE") != nullptr) GTEST_SKIP() << "updating references";
  const Scene scene = test::load_test_scene("table");
  // The robot's URDF colour lost (white links drawn in the default grey) ...
  Robot robot = test::load_test_robot(kPandaIso.robot);
  for (Link& link : robot.model.links) {
    for (Geometry& g : link.visuals) {
      if (g.material.name == "panda_white") g.material.rgba = Eigen::Vector4d(0.7, 0.7, 0.72, 1);
    }
  }
  QImage image = render_reference(kPandaIso, scene, &robot);
  ASSERT_FALSE(image.isNull());
  std::string why;
  EXPECT_FALSE(test::matches_reference(image, kPandaIso.name, kTolerance, kMaxFraction, &why));
  EXPECT_THAT(why, ::testing::HasSubstr("differ by more than"));
  // ... and small things: the mug and the four cubes in another colour.
  Scene recoloured = scene;
  for (SceneObject& o : recoloured.objects) {
    if (o.name.find("cube") == std::string::npos && o.name != "mug") continue;
    for (Geometry& g : o.parts) g.material.rgba = Eigen::Vector4d(0.6, 0.2, 0.8, 1.0);
  }
  image = render_reference(kPandaIso, recoloured);
  EXPECT_FALSE(test::matches_reference(image, kPandaIso.name, kTolerance, kMaxFraction, &why));
}

// External descriptions with package:// DAE meshes and their own colours.
class ExternalRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(ExternalRobot, RendersItsDaeMeshesWithTheirColours) {
  SCS_NEEDS_EXTERNAL_DATA();
  const Robot robot = test::load_test_robot(test::external_robots_dir() + GetParam());
  const RobotShot shot = shoot_alone(robot, CameraPreset::kFront);
  ASSERT_FALSE(shot.with_robot.isNull());
  int checked = 0;
  for (std::size_t l = 0; l < robot.model.links.size(); ++l) {
    if (robot.model.links[l].visuals.empty()) continue;
    const Eigen::Vector3d p_W = test::link_point_W(robot, shot.frame, static_cast<int>(l));
    const auto p = test::pixel_of(shot.camera, shot.with_robot, p_W);
    if (!p) continue;
    // Links seen edge-on or hollow at their centre are allowed; most are solid there.
    checked += test::differing_around(shot.with_robot, shot.without_robot, *p) >= 5 ? 1 : 0;
  }
  EXPECT_GE(checked, 5) << "robot pixels at the links' centres";
  int robot_pixels = 0, bright = 0, dark = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const QColor c = shot.with_robot.pixelColor(x, y);
      if (test::color_distance(c, shot.without_robot.pixelColor(x, y)) <= 30) continue;
      ++robot_pixels;
      bright += test::luminance(c) > 0.75 ? 1 : 0;
      dark += test::luminance(c) < 0.30 ? 1 : 0;
    }
  }
  EXPECT_GT(robot_pixels, 800);
  if (GetParam().find("panda") != std::string::npos) {
    // White shells and dark joint covers, both from the DAE files (the URDF has none).
    EXPECT_GT(bright, robot_pixels / 10) << bright << " of " << robot_pixels;
    EXPECT_GT(dark, robot_pixels / 30) << dark << " of " << robot_pixels;
  } else {
    // Carbon links: far darker than the default grey.
    EXPECT_GT(dark, robot_pixels / 3) << dark << " of " << robot_pixels;
  }
}

INSTANTIATE_TEST_SUITE_P(Gl, ExternalRobot,
                         ::testing::Values("/panda_description/urdf/panda.urdf",
                                           "/kinova_description/robots/kinova.urdf"));

TEST(ExternalRobot, LargeMeshesAreSimplifiedAndFullDetailIsAvailable) {
  SCS_NEEDS_EXTERNAL_DATA();
  const Robot robot =
      test::load_test_robot(test::external_robots_dir() + "/panda_description/urdf/panda.urdf");
  auto lod = test::make_offscreen(kW, kH, {}, &robot, nullptr);
  render::RenderOptions full_options;
  full_options.full_detail = true;
  auto full = test::make_offscreen(kW, kH, full_options, &robot, nullptr);
  ASSERT_TRUE(lod && full);
  const render::FrameState frame = render::still_frame(robot, nullptr);
  const render::Camera camera = render::framing_camera(CameraPreset::kIso, frame);
  const QImage a = lod->render(frame, camera);
  const QImage b = full->render(frame, camera);
  const render::RenderStats s_lod = lod->renderer().stats();
  const render::RenderStats s_full = full->renderer().stats();
  EXPECT_GT(s_lod.source_triangles, 100000u);
  EXPECT_LE(s_lod.simplified_triangles, 10 * render::RenderOptions{}.max_triangles_per_mesh);
  EXPECT_EQ(s_full.simplified_triangles, s_full.source_triangles);
  EXPECT_GT(s_full.triangles_drawn, 2 * s_lod.triangles_drawn);
  // The simplified robot looks like the full one.
  EXPECT_LT(test::compare_images(a, b, 40).fraction, 0.02);
}

}  // namespace
}  // namespace scs
