// FrameState::overlay: the translucent manifold cues of a running template (cones, patches,
// spheres, boxes, cylinders, arrows), drawn blended over the scene, and switched off by
// VisualAids::manifold_cues.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/offscreen_frames.h"

namespace scs {
namespace {

using render::CameraPreset;
using render::ShadowMode;
using Kind = OverlayShape::Kind;

constexpr int kW = 320, kH = 240;

class ManifoldCuesRender : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = test::load_test_robot("panda");
    scene_ = test::load_test_scene("table");
    renderer_ =
        test::make_offscreen(kW, kH, test::fixed_options(ShadowMode::kOff, 1), &robot_, &scene_);
    ASSERT_TRUE(renderer_);
    frame_ = render::still_frame(robot_, &scene_);
    camera_ = render::framing_camera(CameraPreset::kIso, frame_);
    none_.target_ghost = false;
  }
  QImage render(const render::FrameState& frame, const render::VisualAids& aids) {
    return renderer_->render(frame, camera_, aids);
  }

  Robot robot_;
  Scene scene_;
  std::unique_ptr<render::OffscreenRenderer> renderer_;
  render::FrameState frame_;
  render::Camera camera_;
  render::VisualAids none_;  // manifold_cues on, as by default
};

// Apex at p_W, axis up, the given half-angle and slant length (OverlayShape::kCone).
OverlayShape cone(const Eigen::Vector3d& p_W, double half_angle, double length,
                  const Eigen::Vector4f& rgba) {
  OverlayShape c;
  c.kind = Kind::kCone;
  c.X_WS.translation() = p_W;
  c.size =
      length * Eigen::Vector3d(std::sin(half_angle), std::sin(half_angle), std::cos(half_angle));
  c.rgba = rgba;
  return c;
}

TEST_F(ManifoldCuesRender, AConeOverlayTintsThePixelsItCoversAndNoOthers) {
  const Eigen::Vector4f magenta(1.0f, 0.0f, 1.0f, 0.6f);
  const Eigen::Vector3d p_W_apex(0.45, -0.2, 0.30);
  const double half_angle = 30.0 * std::numbers::pi / 180.0, length = 0.15;
  const QImage base = render(frame_, none_);
  render::FrameState with = frame_;
  with.overlay.push_back(cone(p_W_apex, half_angle, length, magenta));
  const QImage image = render(with, none_);

  // Inside the cone, on its axis: covered by its surface from any side.
  const Eigen::Vector3d p_W_inside =
      p_W_apex + Eigen::Vector3d(0, 0, 0.8 * length * std::cos(half_angle));
  const std::optional<QPoint> inside = test::pixel_of(camera_, image, p_W_inside);
  ASSERT_TRUE(inside) << "the cone is in view";
  EXPECT_EQ(test::differing_around(image, base, *inside), 9) << "the cone covers its axis";
  const QColor before = base.pixelColor(*inside), after = image.pixelColor(*inside);
  EXPECT_GT(after.red() + after.blue() - 2 * after.green(),
            before.red() + before.blue() - 2 * before.green() + 60)
      << "tinted towards the cue's magenta";
  // Beside the cone (its rim is 7.5 cm from the axis) nothing changed.
  const std::optional<QPoint> beside =
      test::pixel_of(camera_, image, p_W_apex + Eigen::Vector3d(0.0, -0.25, 0.0));
  ASSERT_TRUE(beside);
  EXPECT_EQ(test::differing_around(image, base, *beside, 5), 0);
  const test::ImageDiff diff = test::compare_images(image, base, 20);
  EXPECT_GT(diff.differing, 200u);
  EXPECT_LT(diff.fraction, 0.1) << "a small cue, not the whole picture";
  EXPECT_TRUE(test::changed_only_within(diff, test::projected_shapes(camera_, image, with.overlay)))
      << "nothing changed outside the cone";

  // Switched off in the View menu: the same picture as without an overlay.
  render::VisualAids off = none_;
  off.manifold_cues = false;
  EXPECT_EQ(test::compare_images(render(with, off), base, 0).differing, 0u);
}

TEST_F(ManifoldCuesRender, EveryShapeKindDrawsSomething) {
  const Eigen::Vector4f green(0.1f, 0.9f, 0.2f, 0.5f);
  const QImage base = render(frame_, none_);
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.45, -0.2, 0.30);
  // A tilt limit past 90 degrees: the cone opens downwards (a mirroring scale).
  OverlayShape wide = cone(X_WS.translation(), 110.0 * std::numbers::pi / 180.0, 0.12, green);
  auto shape = [&](Kind kind, const Eigen::Vector3d& size) {
    OverlayShape s;
    s.kind = kind;
    s.X_WS = X_WS;
    s.size = size;
    s.rgba = green;
    return s;
  };
  const std::pair<const char*, OverlayShape> shapes[] = {
      {"cone past 90 degrees", wide},
      {"patch", shape(Kind::kPatch, {0.3, 0.3, 0.0})},
      {"sphere", shape(Kind::kSphere, Eigen::Vector3d::Constant(0.08))},
      {"box", shape(Kind::kBox, {0.1, 0.15, 0.2})},
      {"cylinder", shape(Kind::kCylinder, {0.06, 0.06, 0.17})},
      {"arrow", shape(Kind::kArrow, {0.01, 0.01, 0.2})},
  };
  for (const auto& [name, s] : shapes) {
    SCOPED_TRACE(name);
    render::FrameState with = frame_;
    with.overlay.push_back(s);
    const test::ImageDiff diff = test::compare_images(render(with, none_), base, 20);
    EXPECT_GT(diff.differing, 100u);
    // Where the shape projects, and across all of it.
    const QRectF region = test::projected_shapes(camera_, base, {s});
    EXPECT_TRUE(test::changed_only_within(diff, region));
    EXPECT_TRUE(test::changed_across(diff, region, 0.9));
  }
  // The arrow's head: its tip is drawn, just past where the shaft ends.
  render::FrameState arrow = frame_;
  arrow.overlay.push_back(shape(Kind::kArrow, {0.01, 0.01, 0.2}));
  const QImage image = render(arrow, none_);
  const std::optional<QPoint> head =
      test::pixel_of(camera_, image, X_WS * Eigen::Vector3d(0, 0, 0.2 - 0.03));
  ASSERT_TRUE(head);
  EXPECT_GT(test::differing_around(image, base, *head), 0) << "head 6 shaft radii long";
}

}  // namespace
}  // namespace scs
