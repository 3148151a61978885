// Mouse conventions (RViz / MuJoCo), presets and follow of the widget-free camera controller.
#include <gtest/gtest.h>

#include <cmath>

#include "ui/camera_controller.h"

namespace scs::test {
namespace {

using Drag = ui::CameraController::Drag;
constexpr int kHeight = 600;

class CameraControllerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    c_.set_home(Eigen::Vector3d(0.3, 0.0, 0.4), 1.5);
    c_.apply_preset(render::CameraPreset::kFront);
    before_ = c_.camera();
  }
  void drag(Qt::MouseButton button, QPointF from, QPointF to,
            Qt::KeyboardModifiers mods = Qt::NoModifier) {
    c_.mouse_press(button, mods, from);
    c_.mouse_move(0.5 * (from + to), kHeight);  // in two moves, as a real drag comes
    c_.mouse_move(to, kHeight);
    c_.mouse_release(button);
  }
  ui::CameraController c_;
  render::Camera before_;
};

TEST_F(CameraControllerTest, LeftDragOrbitsAboutTheFocus) {
  drag(Qt::LeftButton, {100, 100}, {140, 120});  // 40 px right, 20 px down
  const render::Camera& cam = c_.camera();
  const double k = ui::CameraController::kOrbitRadPerPx;
  EXPECT_NEAR(cam.azimuth_rad, before_.azimuth_rad - 40 * k, 1e-12) << "drag right: eye goes left";
  EXPECT_NEAR(cam.elevation_rad, before_.elevation_rad + 20 * k, 1e-12) << "drag down: eye goes up";
  EXPECT_EQ(cam.focus_W, before_.focus_W);
  EXPECT_DOUBLE_EQ(cam.distance_m, before_.distance_m);
  EXPECT_EQ(c_.drag(), Drag::kNone) << "released";
}

TEST_F(CameraControllerTest, MiddleDragAndShiftLeftDragPan) {
  drag(Qt::MiddleButton, {300, 300}, {350, 300});
  const render::Camera after_middle = c_.camera();
  EXPECT_GT((after_middle.focus_W - before_.focus_W).norm(), 1e-3);
  EXPECT_DOUBLE_EQ(after_middle.azimuth_rad, before_.azimuth_rad);
  EXPECT_DOUBLE_EQ(after_middle.distance_m, before_.distance_m);

  c_.set_camera(before_);
  drag(Qt::LeftButton, {300, 300}, {350, 300}, Qt::ShiftModifier);
  EXPECT_TRUE(c_.camera().focus_W.isApprox(after_middle.focus_W, 1e-12)) << "same pan";
  EXPECT_DOUBLE_EQ(c_.camera().azimuth_rad, before_.azimuth_rad) << "no orbit";
}

TEST_F(CameraControllerTest, PanMovesTheFocusInTheViewPlane) {
  drag(Qt::MiddleButton, {300, 300}, {300, 360});
  const Eigen::Vector3d moved = c_.camera().focus_W - before_.focus_W;
  const Eigen::Vector3d view_dir = (before_.focus_W - before_.eye_W()).normalized();
  EXPECT_GT(moved.norm(), 1e-3);
  EXPECT_LT(std::abs(moved.dot(view_dir)), 1e-9) << "panning never moves along the view";
}

TEST_F(CameraControllerTest, RightDragAndWheelZoom) {
  drag(Qt::RightButton, {200, 200}, {200, 250});  // down: out
  EXPECT_NEAR(c_.camera().distance_m,
              before_.distance_m * std::exp(50 * ui::CameraController::kZoomPerPx), 1e-9);
  EXPECT_EQ(c_.camera().focus_W, before_.focus_W);

  c_.set_camera(before_);
  c_.wheel(120);  // one notch away from the user: in
  EXPECT_NEAR(c_.camera().distance_m, before_.distance_m * ui::CameraController::kZoomPerWheelNotch,
              1e-12);
  c_.wheel(-240);
  EXPECT_GT(c_.camera().distance_m, before_.distance_m);
}

TEST_F(CameraControllerTest, TheFirstButtonOwnsTheDrag) {
  c_.mouse_press(Qt::LeftButton, Qt::NoModifier, {0, 0});
  c_.mouse_press(Qt::RightButton, Qt::NoModifier, {0, 0});  // ignored
  EXPECT_EQ(c_.drag(), Drag::kOrbit);
  c_.mouse_release(Qt::RightButton);
  EXPECT_EQ(c_.drag(), Drag::kOrbit) << "releasing another button does not end it";
  c_.mouse_move({10, 0}, kHeight);
  EXPECT_DOUBLE_EQ(c_.camera().distance_m, before_.distance_m) << "still orbiting, not zooming";
  c_.mouse_release(Qt::LeftButton);
  EXPECT_EQ(c_.drag(), Drag::kNone);
  const render::Camera idle = c_.camera();
  c_.mouse_move({100, 100}, kHeight);  // hovering does nothing
  EXPECT_EQ(c_.camera().azimuth_rad, idle.azimuth_rad);
  EXPECT_EQ(c_.camera().focus_W, idle.focus_W);
}

TEST_F(CameraControllerTest, PresetsFrameTheHomeRegion) {
  for (const render::CameraPreset p :
       {render::CameraPreset::kFront, render::CameraPreset::kSide, render::CameraPreset::kTop,
        render::CameraPreset::kOverShoulder, render::CameraPreset::kIso}) {
    SCOPED_TRACE(render::to_string(p));
    drag(Qt::LeftButton, {0, 0}, {77, 33});  // somewhere else first
    c_.apply_preset(p);
    const render::Camera expected = render::Camera::preset(p, c_.home_focus(), c_.home_size());
    EXPECT_EQ(c_.camera().focus_W, expected.focus_W);
    EXPECT_DOUBLE_EQ(c_.camera().azimuth_rad, expected.azimuth_rad);
    EXPECT_DOUBLE_EQ(c_.camera().elevation_rad, expected.elevation_rad);
    EXPECT_DOUBLE_EQ(c_.camera().distance_m, expected.distance_m);
  }
}

TEST_F(CameraControllerTest, FollowTracksTheTcpAndKeepsAPanOffset) {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() << 0.5, 0.1, 0.3;
  c_.update_follow(X_WT);
  EXPECT_EQ(c_.camera().focus_W, before_.focus_W) << "not following yet";

  c_.set_follow(true);
  EXPECT_EQ(c_.camera().focus_W, X_WT.translation()) << "jumps to the TCP";
  X_WT.translation().x() += 0.2;
  c_.update_follow(X_WT);
  EXPECT_EQ(c_.camera().focus_W, X_WT.translation());

  drag(Qt::MiddleButton, {300, 300}, {340, 300});
  const Eigen::Vector3d offset = c_.camera().focus_W - X_WT.translation();
  EXPECT_GT(offset.norm(), 1e-3);
  X_WT.translation().y() -= 0.1;
  c_.update_follow(X_WT);
  EXPECT_TRUE(c_.camera().focus_W.isApprox(X_WT.translation() + offset, 1e-12))
      << "the pan offset rides along";

  c_.apply_preset(render::CameraPreset::kTop);
  EXPECT_EQ(c_.camera().focus_W, X_WT.translation()) << "a preset while following looks at it";

  c_.set_follow(false);
  const Eigen::Vector3d focus = c_.camera().focus_W;
  X_WT.translation().z() += 0.3;
  c_.update_follow(X_WT);
  EXPECT_EQ(c_.camera().focus_W, focus) << "stopped following";
}

TEST_F(CameraControllerTest, EveryChangeBumpsTheRevision) {
  std::uint64_t r = c_.revision();
  const auto changed = [&] {
    const bool bumped = c_.revision() != r;
    r = c_.revision();
    return bumped;
  };
  drag(Qt::LeftButton, {0, 0}, {5, 5});
  EXPECT_TRUE(changed());
  c_.wheel(120);
  EXPECT_TRUE(changed());
  c_.apply_preset(render::CameraPreset::kSide);
  EXPECT_TRUE(changed());
  c_.mouse_move({50, 50}, kHeight);  // no drag
  c_.wheel(0);
  EXPECT_FALSE(changed());
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  c_.set_follow(true);
  c_.update_follow(X_WT);
  EXPECT_TRUE(changed());
  c_.update_follow(X_WT);  // same place: nothing to redraw
  EXPECT_FALSE(changed());
}

}  // namespace
}  // namespace scs::test
