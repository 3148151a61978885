// Camera math (no GL): view and projection conventions, project(), orbit/pan/zoom,
// the presets; and the still frames the screenshots are made of.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/robot/robot_registry.h"
#include "render/camera.h"
#include "render/scene_view.h"

namespace scs::render {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Camera, EyeSitsOnTheOrbitSphere) {
  Camera c;
  c.focus_W = Eigen::Vector3d(1, 2, 3);
  c.distance_m = 2.0;
  c.azimuth_rad = 0.0;
  c.elevation_rad = 0.0;
  EXPECT_TRUE(c.eye_W().isApprox(Eigen::Vector3d(3, 2, 3))) << "azimuth 0: eye on +x";
  c.azimuth_rad = kPi / 2;
  EXPECT_TRUE(c.eye_W().isApprox(Eigen::Vector3d(1, 4, 3), 1e-12));
  c.elevation_rad = kPi / 2 - 1e-9;
  EXPECT_NEAR(c.eye_W().z(), 5.0, 1e-6);
}

TEST(Camera, ViewPutsTheFocusStraightAheadAndKeepsZUp) {
  Camera c;
  c.focus_W = Eigen::Vector3d(0.4, -0.2, 0.3);
  c.distance_m = 1.5;
  c.azimuth_rad = 0.7;
  c.elevation_rad = 0.4;
  const Eigen::Matrix4f V = c.view();
  const Eigen::Vector4f focus_C = V * c.focus_W.cast<float>().homogeneous();
  EXPECT_NEAR(focus_C.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(focus_C.y(), 0.0f, 1e-5f);
  EXPECT_NEAR(focus_C.z(), -1.5f, 1e-5f) << "OpenGL: the camera looks along -z";
  const Eigen::Vector4f eye_C = V * c.eye_W().cast<float>().homogeneous();
  EXPECT_LT(eye_C.head<3>().norm(), 1e-5f);
  // World up projects to screen up: a point above the focus has y > 0 in the camera.
  const Eigen::Vector4f up_C =
      V * (c.focus_W + Eigen::Vector3d::UnitZ()).cast<float>().homogeneous();
  EXPECT_GT(up_C.y(), 0.0f);
  const Eigen::Matrix3f R_CW = V.block<3, 3>(0, 0);
  EXPECT_NEAR(R_CW.determinant(), 1.0f, 1e-5f) << "a rotation";
}

TEST(Camera, ProjectMapsTheFocusToTheImageCentreAndRejectsPointsBehind) {
  Camera c = Camera::preset(CameraPreset::kIso, Eigen::Vector3d(0.3, 0.1, 0.2));
  const auto centre = c.project(c.focus_W, 640, 480);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), 320.0, 1e-3);
  EXPECT_NEAR(centre->y(), 240.0, 1e-3);
  const Eigen::Vector3d behind = c.eye_W() + (c.eye_W() - c.focus_W);
  EXPECT_FALSE(c.project(behind, 640, 480).has_value());
  // Screen y grows downwards: a point above the focus is above the centre.
  const auto above = c.project(c.focus_W + Eigen::Vector3d(0, 0, 0.1), 640, 480);
  ASSERT_TRUE(above.has_value());
  EXPECT_LT(above->y(), 240.0);
}

TEST(Camera, ProjectAgreesWithTheFieldOfView) {
  Camera c;
  c.focus_W = Eigen::Vector3d::Zero();
  c.distance_m = 2.0;
  c.azimuth_rad = 0.0;
  c.elevation_rad = 0.0;
  c.fov_y_deg = 90.0;
  // At 90 degrees the top edge of the image is as far above the axis as the distance.
  const auto top = c.project(Eigen::Vector3d(0, 0, 2.0), 200, 100);
  ASSERT_TRUE(top.has_value());
  EXPECT_NEAR(top->y(), 0.0, 1e-6);
  EXPECT_NEAR(top->x(), 100.0, 1e-6);
  // Square pixels: the same offset sideways moves as many pixels.
  const auto side = c.project(Eigen::Vector3d(0, -1.0, 0), 200, 100);
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(side->x() - 100.0, -25.0, 1e-6) << "looking along -x, camera right is +y";
}

TEST(Camera, OrbitKeepsTheElevationBelowThePoles) {
  Camera c;
  c.orbit(0.3, 10.0);
  EXPECT_NEAR(c.elevation_rad, 89.0 * kPi / 180.0, 1e-12);
  c.orbit(0.0, -20.0);
  EXPECT_NEAR(c.elevation_rad, -89.0 * kPi / 180.0, 1e-12);
  const double a = c.azimuth_rad;
  c.orbit(2 * kPi, 0.0);
  EXPECT_NEAR(std::remainder(c.azimuth_rad - a, 2 * kPi), 0.0, 1e-12);
  EXPECT_LE(std::abs(c.azimuth_rad), kPi + 1e-12) << "kept in (-pi, pi]";
}

TEST(Camera, ZoomScalesTheDistanceWithinLimits) {
  Camera c;
  c.distance_m = 2.0;
  c.zoom(0.5);
  EXPECT_DOUBLE_EQ(c.distance_m, 1.0);
  c.zoom(1e-6);
  EXPECT_DOUBLE_EQ(c.distance_m, 0.05);
  c.zoom(1e6);
  EXPECT_DOUBLE_EQ(c.distance_m, 40.0);
  c.zoom(-1.0);
  c.zoom(std::nan(""));
  EXPECT_DOUBLE_EQ(c.distance_m, 40.0) << "nonsense factors are ignored";
}

TEST(Camera, PanKeepsThePointUnderTheCursorUnderTheCursor) {
  Camera c = Camera::preset(CameraPreset::kIso, Eigen::Vector3d(0.3, 0.0, 0.2));
  const int w = 800, h = 600;
  // A point in the focal plane at the image centre moves with the drag.
  const Eigen::Vector3d p_W = c.focus_W;
  const Eigen::Vector2d before = *c.project(p_W, w, h);
  c.pan(40.0, -25.0, h);
  const Eigen::Vector2d after = *c.project(p_W, w, h);
  EXPECT_NEAR(after.x() - before.x(), 40.0, 1e-6);
  EXPECT_NEAR(after.y() - before.y(), -25.0, 1e-6);
}

TEST(Camera, PresetNamesRoundTrip) {
  const auto names = camera_preset_names();
  EXPECT_EQ(names.size(), 5u);
  for (const std::string& n : names) {
    const auto p = camera_preset_from_name(n);
    ASSERT_TRUE(p.has_value()) << n;
    EXPECT_EQ(n, to_string(*p));
  }
  EXPECT_EQ(camera_preset_from_name("over-the-shoulder"), CameraPreset::kOverShoulder);
  EXPECT_FALSE(camera_preset_from_name("fisheye").has_value());
}

TEST(Camera, PresetsLookFromWhereTheyAreNamed) {
  const Eigen::Vector3d focus(0.4, 0.0, 0.3);
  const Eigen::Vector3d front = Camera::preset(CameraPreset::kFront, focus).eye_W() - focus;
  EXPECT_GT(front.x(), 0.9 * front.norm()) << "front: from +x, facing the robot";
  const Eigen::Vector3d side = Camera::preset(CameraPreset::kSide, focus).eye_W() - focus;
  EXPECT_GT(std::abs(side.y()), 0.9 * side.norm());
  const Eigen::Vector3d top = Camera::preset(CameraPreset::kTop, focus).eye_W() - focus;
  EXPECT_GT(top.z(), 0.99 * top.norm());
  // Over the shoulder: a seated user behind (-x) and above the robot base at the origin,
  // looking forward over it.
  const Camera shoulder = Camera::preset(CameraPreset::kOverShoulder, focus);
  EXPECT_LT(shoulder.eye_W().x(), -0.2);
  EXPECT_GT(shoulder.eye_W().z(), focus.z());
  EXPECT_LT(shoulder.eye_W().z(), 1.2) << "a seated person's eye height above the table";
  const auto base_px = shoulder.project(Eigen::Vector3d::Zero(), 640, 480);
  ASSERT_TRUE(base_px.has_value()) << "the base is in view";
  EXPECT_GT(base_px->x(), 0.0);
  EXPECT_LT(base_px->x(), 640.0);
  // Every preset frames a region of the given size around the focus.
  for (const std::string& n : camera_preset_names()) {
    const Camera c = Camera::preset(*camera_preset_from_name(n), focus, 1.0);
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0), Eigen::Vector3d(0, 0, 0.4),
          Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d(0, -0.5, 0)}) {
      const auto px = c.project(focus + d, 640, 480);
      ASSERT_TRUE(px.has_value()) << n;
      EXPECT_GT(px->y(), -1.0) << n;
      EXPECT_LT(px->y(), 481.0) << n;
      EXPECT_GT(px->x(), -1.0) << n;
      EXPECT_LT(px->x(), 641.0) << n;
    }
  }
}

TEST(StillFrame, PosesTheRobotAtHomeAndFramesItsWorkspace) {
  auto robot = resolve_robot("panda");
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  const FrameState frame = still_frame(robot.value(), nullptr);
  ASSERT_EQ(frame.X_WL.size(), robot->model.links.size());
  // The spec's ready pose: TCP at (0.307, 0, 0.487).
  EXPECT_TRUE(frame.X_WT.translation().isApprox(Eigen::Vector3d(0.307, 0, 0.487), 2e-3))
      << frame.X_WT.translation().transpose();
  const Camera c = framing_camera(CameraPreset::kIso, frame);
  for (const Eigen::Isometry3d& X_WL : frame.X_WL) {
    const auto px = c.project(X_WL.translation(), 320, 240);
    ASSERT_TRUE(px.has_value());
    EXPECT_GT(px->x(), 0.0);
    EXPECT_LT(px->x(), 320.0);
    EXPECT_GT(px->y(), 0.0);
    EXPECT_LT(px->y(), 240.0);
  }
}

}  // namespace
}  // namespace scs::render
