// Adaptive DoF control's arrows in the 3-D view (adaptive-dof §5): the controlled DoF (green)
// and the suggestion (amber) drawn at the end-effector from FrameState::dof_arrows, and
// switched off by VisualAids::dof_arrows. Pixels are read where the arrows project.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "core/adaptive_dof/dof_arrows.h"
#include "core/adaptive_dof/dof_modes.h"
#include "support/offscreen_frames.h"

namespace scs {
namespace {

constexpr int kW = 480, kH = 360;

class DofArrowsRender : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = test::load_test_robot("panda");
    scene_ = test::load_test_scene("table");
    renderer_ = test::make_offscreen(kW, kH, test::fixed_options(render::ShadowMode::kOff, 1),
                                     &robot_, &scene_);
    ASSERT_TRUE(renderer_);
    frame_ = render::still_frame(robot_, &scene_);
    X_WE_ = frame_.X_WT;
    // Close on the hand, as a participant looking at the arrows would be.
    camera_ = render::Camera::preset(render::CameraPreset::kIso, X_WE_.translation(), 0.4);
    aids_.target_ghost = false;
  }
  QImage render(const render::FrameState& frame, const render::VisualAids& aids) {
    return renderer_->render(frame, camera_, aids);
  }
  QPoint at(const QImage& image, const Eigen::Vector3d& p_W) {
    const std::optional<QPoint> p = test::pixel_of(camera_, image, p_W);
    EXPECT_TRUE(p) << "in view: " << p_W.transpose();
    return p.value_or(QPoint(0, 0));
  }

  Robot robot_;
  Scene scene_;
  std::unique_ptr<render::OffscreenRenderer> renderer_;
  render::FrameState frame_;
  Eigen::Isometry3d X_WE_;
  render::Camera camera_;
  render::VisualAids aids_;
};

// How much greener / more amber a pixel got than it was.
int greener(QColor now, QColor before) {
  return (now.green() - (now.red() + now.blue()) / 2) -
         (before.green() - (before.red() + before.blue()) / 2);
}
int more_amber(QColor now, QColor before) {
  return (now.red() - now.blue()) - (before.red() - before.blue());
}

TEST_F(DofArrowsRender, CurrentAndSuggestedDofsAreDrawnAtTheEndEffectorInTheirColours) {
  // Controlled: a translation along E's x. Suggested: a roll about E's z (the approach axis).
  const adof::Motion current = adof::cardinal_motion(adof::kX);
  const adof::Motion suggested = adof::cardinal_motion(adof::kRoll);
  const adof::DofArrowOptions options;
  render::FrameState with = frame_;
  with.dof_arrows = adof::dof_arrows(std::vector<adof::Motion>{current},
                                     std::vector<adof::Motion>{suggested}, X_WE_, options);
  const QImage base = render(frame_, aids_);
  const QImage image = render(with, aids_);

  // Along the straight arrow, in the middle of its shaft.
  const Eigen::Vector3d p_W_shaft = X_WE_ * Eigen::Vector3d(0.5 * options.length_m, 0.0, 0.0);
  const QPoint shaft = at(image, p_W_shaft);
  EXPECT_EQ(test::differing_around(image, base, shaft), 9) << "the current DoF's arrow";
  EXPECT_GT(greener(image.pixelColor(shaft), base.pixelColor(shaft)), 60)
      << "drawn in the controlled DoF's green";

  // On the arc about E's z: its segments (where the arc lies in W is the shapes' business;
  // the test reads them back). The hand hides some of them; most must show, in amber.
  std::vector<Eigen::Vector3d> arc_W;
  for (const OverlayShape& s : with.dof_arrows) {
    if (s.kind == OverlayShape::Kind::kCylinder && s.rgba == adof::kSuggestedDofRgba) {
      arc_W.push_back(s.X_WS.translation());
    }
  }
  ASSERT_GE(arc_W.size(), 3u);
  int amber_segments = 0;
  QPoint arc;  // one amber one, for the colour check below
  for (const Eigen::Vector3d& p_W : arc_W) {
    const Eigen::Vector3d p_E = X_WE_.inverse() * p_W;
    EXPECT_NEAR(p_E.z(), 0.0, 1e-9) << "about E's z, around the TCP";
    EXPECT_NEAR(p_E.norm(), options.arc_radius_m, 3e-3) << "a chord's middle";
    const QPoint px = at(image, p_W);
    if (more_amber(image.pixelColor(px), base.pixelColor(px)) > 60) {
      ++amber_segments;
      arc = px;
    }
  }
  EXPECT_GE(amber_segments, static_cast<int>(arc_W.size()) / 2)
      << "the suggestion's curved arrow, in amber, around the hand";

  // The two are told apart by hue: green over red on the shaft, red over green on the arc.
  const QColor shaft_colour = image.pixelColor(shaft), arc_colour = image.pixelColor(arc);
  EXPECT_GT(shaft_colour.green(), shaft_colour.red() + 60) << "the controlled DoF is green";
  EXPECT_GT(arc_colour.red(), arc_colour.green() + 20) << "the suggestion is amber";

  const test::ImageDiff diff = test::compare_images(image, base, 20);
  EXPECT_GT(diff.differing, 300u);
  EXPECT_LT(diff.fraction, 0.2) << "arrows at the hand, not the whole picture";
  EXPECT_TRUE(
      test::changed_only_within(diff, test::projected_shapes(camera_, image, with.dof_arrows)))
      << "nothing changed beside the arrows";

  if (std::getenv("SCS_DUMP_DOF_ARROWS")) image.save(QStringLiteral("dof_arrows.png"));
}

TEST_F(DofArrowsRender, TheViewMenuSwitchSkipsThem) {
  render::FrameState with = frame_;
  with.dof_arrows =
      adof::dof_arrows(std::vector<adof::Motion>{adof::cardinal_motion(adof::kZ)}, {}, X_WE_);
  const QImage base = render(frame_, aids_);
  const test::ImageDiff diff = test::compare_images(render(with, aids_), base, 20);
  EXPECT_GT(diff.differing, 100u);
  EXPECT_TRUE(
      test::changed_only_within(diff, test::projected_shapes(camera_, base, with.dof_arrows)));
  // The z arrow from the TCP: the changed pixels lie about the projection of its middle.
  const QPoint middle =
      at(base, X_WE_ * Eigen::Vector3d(0.0, 0.0, 0.5 * adof::DofArrowOptions{}.length_m));
  EXPECT_TRUE(test::centred_near(diff, middle, 0.1 * kH));
  render::VisualAids off = aids_;
  off.dof_arrows = false;
  EXPECT_EQ(test::compare_images(render(with, off), base, 0).differing, 0u);
}

}  // namespace
}  // namespace scs
