// The SCIA automaton's command arrow in the 3-D view (sct-integrated-autonomy Fig. 5):
// FrameState::automaton_arrows, as TemplateCommandSource makes them (an arrow from the
// actual TCP along the command's task-space motion; grey: the ghost while the user drives,
// blue: the command while the automaton drives), switched off by VisualAids::automaton_ghost.
// Pixels are read where the arrow projects.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/sct/template_command_source.h"
#include "support/offscreen_frames.h"

namespace scs {
namespace {

constexpr int kW = 480, kH = 360;

Eigen::Vector4f rgba(const float (&c)[4]) { return {c[0], c[1], c[2], c[3]}; }

class AutomatonGhostRender : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = test::load_test_robot("panda");
    scene_ = test::load_test_scene("table");
    renderer_ = test::make_offscreen(kW, kH, test::fixed_options(render::ShadowMode::kOff, 1),
                                     &robot_, &scene_);
    ASSERT_TRUE(renderer_);
    frame_ = render::still_frame(robot_, &scene_);
    p_WT_ = frame_.X_WT.translation();
    // Close on the hand, as a participant following the arrow would be.
    camera_ = render::Camera::preset(render::CameraPreset::kIso, p_WT_, 0.4);
    aids_.target_ghost = false;
    base_ = render(frame_, aids_);
  }
  QImage render(const render::FrameState& frame, const render::VisualAids& aids) {
    return renderer_->render(frame, camera_, aids);
  }
  QPointF at(const Eigen::Vector3d& p_W) const {
    const std::optional<QPointF> p = test::project_px(camera_, base_, p_W);
    EXPECT_TRUE(p) << "in front of the camera: " << p_W.transpose();
    return p.value_or(QPointF());
  }
  // The frame with the automaton's arrow from the TCP along v_W (as command_arrow in
  // core/sct/template_command_source.cpp builds it).
  render::FrameState with_arrow(const Eigen::Vector3d& v_W, const float (&colour)[4]) const {
    OverlayShape arrow;
    arrow.kind = OverlayShape::Kind::kArrow;
    arrow.X_WS.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), v_W.normalized())
            .toRotationMatrix();
    arrow.X_WS.translation() = p_WT_;
    arrow.size = Eigen::Vector3d(TemplateCommandSource::kArrowShaftRadiusM,
                                 TemplateCommandSource::kArrowShaftRadiusM,
                                 TemplateCommandSource::kArrowLengthM);
    arrow.rgba = rgba(colour);
    render::FrameState frame = frame_;
    frame.automaton_arrows.push_back(arrow);
    return frame;
  }
  // The camera's right and up in W (rows of its view rotation).
  [[nodiscard]] Eigen::Vector3d camera_axis_W(int row) const {
    return camera_.view().block<1, 3>(row, 0).transpose().cast<double>().normalized();
  }

  Robot robot_;
  Scene scene_;
  std::unique_ptr<render::OffscreenRenderer> renderer_;
  render::FrameState frame_;
  Eigen::Vector3d p_WT_;
  render::Camera camera_;
  render::VisualAids aids_;
  QImage base_;
};

TEST_F(AutomatonGhostRender, TheArrowRunsFromTheTcpAlongTheCommandsDirection) {
  const Eigen::Vector3d right_W = camera_axis_W(0), up_W = camera_axis_W(1);
  // Across the view (so it projects at full length): right, left, and down-right, away
  // from the hand above the TCP.
  const std::pair<const char*, Eigen::Vector3d> directions[] = {
      {"right", right_W}, {"left", -right_W}, {"down-right", (right_W - up_W).normalized()}};
  const QPointF tcp = at(p_WT_);
  for (const auto& [name, v_W] : directions) {
    SCOPED_TRACE(name);
    const render::FrameState frame = with_arrow(v_W, TemplateCommandSource::kGhostRgba);
    const QImage image = render(frame, aids_);
    if (std::getenv("SCS_DUMP_AUTOMATON_GHOST") != nullptr) {
      (void)image.save(QStringLiteral("automaton_ghost_%1.png").arg(name));
    }
    std::vector<QPoint> pixels;
    const test::ImageDiff diff = test::compare_images(image, base_, 20, &pixels);
    const QPointF tip = at(p_WT_ + TemplateCommandSource::kArrowLengthM * v_W);
    const double length_px = std::hypot(tip.x() - tcp.x(), tip.y() - tcp.y());
    ASSERT_GT(length_px, 30.0) << "a 10 cm arrow across the view";
    EXPECT_GT(diff.differing, 100u);
    // Every changed pixel on the arrow: within its head's radius (2 shaft radii) of the
    // projected segment from the TCP to the tip, and nothing behind the TCP.
    const double head_px = 2.0 * TemplateCommandSource::kArrowShaftRadiusM /
                           TemplateCommandSource::kArrowLengthM * length_px;
    int off_arrow = 0, near_tip = 0;
    for (const QPoint& p : pixels) {
      const QPointF c(p.x() + 0.5, p.y() + 0.5);
      off_arrow += test::distance_to_segment(c, tcp, tip) > head_px + 2.0 ? 1 : 0;
      near_tip += std::hypot(c.x() - tip.x(), c.y() - tip.y()) < 0.2 * length_px ? 1 : 0;
    }
    EXPECT_EQ(off_arrow, 0) << "of " << pixels.size() << " changed pixels";
    EXPECT_GT(near_tip, 10) << "the head at the tip";
    // Centred on the arrow's middle: it points along v_W, not the other way.
    EXPECT_TRUE(test::centred_near(diff, 0.5 * (tcp + tip), 0.2 * length_px));
  }
}

TEST_F(AutomatonGhostRender, GreyWhileTheUserDrivesBlueWhileTheAutomatonDoes) {
  const Eigen::Vector3d v_W = camera_axis_W(0);
  const QPointF mid_f = at(p_WT_ + 0.5 * TemplateCommandSource::kArrowLengthM * v_W);
  const QPoint mid(static_cast<int>(mid_f.x()), static_cast<int>(mid_f.y()));
  const QColor before = base_.pixelColor(mid);
  const QColor ghost =
      render(with_arrow(v_W, TemplateCommandSource::kGhostRgba), aids_).pixelColor(mid);
  const QColor driving =
      render(with_arrow(v_W, TemplateCommandSource::kDrivingRgba), aids_).pixelColor(mid);
  EXPECT_GT(test::color_distance(ghost, before), 20) << "the ghost shows on the shaft";
  EXPECT_LT(ghost.hsvSaturationF(), 0.2) << "grey: " << ghost.name().toStdString();
  EXPECT_GT(driving.blue(), driving.red() + 60) << "blue: " << driving.name().toStdString();
  EXPECT_GT(driving.blue(), driving.green() + 30) << "blue: " << driving.name().toStdString();
}

TEST_F(AutomatonGhostRender, TheViewMenuSwitchSkipsItAndOnlyIt) {
  const render::FrameState frame = with_arrow(camera_axis_W(0), TemplateCommandSource::kGhostRgba);
  const QImage drawn = render(frame, aids_);
  EXPECT_GT(test::compare_images(drawn, base_, 20).differing, 100u);
  render::VisualAids off = aids_;
  off.automaton_ghost = false;
  EXPECT_EQ(test::compare_images(render(frame, off), base_, 0).differing, 0u) << "switched off";
  // The other overlays' switches leave it alone.
  render::VisualAids others_off = aids_;
  others_off.manifold_cues = false;
  others_off.dof_arrows = false;
  EXPECT_EQ(test::compare_images(render(frame, others_off), drawn, 0).differing, 0u);
}

}  // namespace
}  // namespace scs
