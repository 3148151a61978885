// The smart-glasses panel (adaptive-dof §5): the controlled DoF's arrows in the centre, a
// new suggestion highlighted on the side (and nothing there without one), the mode list
// while a cardinal mode is driven, the gripper icon; driven by the DoF-mode controller
// through accept and fallback, with its counters. Everything is read from grabbed pixels
// in the regions render::hud_layout() names: what a participant would see.
#include <QColor>
#include <QImage>
#include <cstdlib>
#include <functional>
#include <vector>

#include "core/adaptive_dof/dof_modes.h"
#include "render/hud_overlay.h"
#include "support/ui_fixture.h"
#include "ui/smart_glasses_panel.h"

namespace scs::test {
namespace {

using adof::Motion;
using render::HudLayout;
using render::HudState;

bool is_green(QColor c) { return c.green() > 200 && c.red() < 150 && c.blue() < 180; }
bool is_yellow(QColor c) { return c.red() > 200 && c.green() > 150 && c.blue() < 100; }
bool is_bright(QColor c) { return c.red() + c.green() + c.blue() > 450; }

int count_pixels(const QImage& image, const QRect& region,
                 const std::function<bool(QColor)>& pred) {
  int n = 0;
  const QRect r = region.intersected(image.rect());
  for (int y = r.top(); y <= r.bottom(); ++y) {
    for (int x = r.left(); x <= r.right(); ++x) n += pred(image.pixelColor(x, y)) ? 1 : 0;
  }
  return n;
}

Motion axis(int a) { return adof::cardinal_motion(a); }

class SmartGlassesPanelTest : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    panel_ = std::make_unique<ui::SmartGlassesPanel>();
    panel_->resize(480, 270);
  }
  QImage show(const HudState& s) {
    panel_->set_state(s);
    QImage image = panel_->grab().toImage().convertToFormat(QImage::Format_RGB32);
    // SCS_DUMP_HUD=dir: every grabbed panel as a PNG there, to look at the HUD.
    if (const char* dir = std::getenv("SCS_DUMP_HUD")) {
      static int n = 0;
      image.save(QStringLiteral("%1/hud_%2.png")
                     .arg(QString::fromUtf8(dir))
                     .arg(n++, 2, 10, QLatin1Char('0')));
    }
    return image;
  }
  HudLayout layout() const { return render::hud_layout(panel_->hud_rect()); }
  static HudState adaptive_with(std::vector<Motion> current, std::vector<Motion> suggested) {
    HudState s;
    s.adaptive = true;
    s.current_E = std::move(current);
    s.suggested_E = std::move(suggested);
    s.modes = {QStringLiteral("XY"), QStringLiteral("Z+yaw"), QStringLiteral("roll+pitch"),
               QStringLiteral("gripper")};
    return s;
  }

  std::unique_ptr<ui::SmartGlassesPanel> panel_;
};

TEST_F(SmartGlassesPanelTest, TheSideIsHighlightedExactlyWhenASuggestionIsShown) {
  const QImage without = show(adaptive_with({axis(adof::kX)}, {}));
  const HudLayout l = layout();
  EXPECT_GT(count_pixels(without, l.centre, is_green), 150) << "the controlled DoF's arrow";
  EXPECT_EQ(count_pixels(without, l.side, is_yellow), 0) << "no suggestion: nothing highlighted";
  EXPECT_EQ(count_pixels(without, l.side, is_bright), 0) << "no suggestion: the side is empty";

  const QImage with = show(adaptive_with({axis(adof::kX)}, {axis(adof::kRoll)}));
  EXPECT_GT(count_pixels(with, l.side, is_yellow), 150) << "the suggestion, highlighted";
  EXPECT_EQ(count_pixels(with, l.centre, is_yellow), 0) << "the highlight stays on the side";
  EXPECT_GT(count_pixels(with, l.centre, is_green), 150) << "the controlled DoF is still there";
}

TEST_F(SmartGlassesPanelTest, ATranslationArrowPointsTheWayTheDofMoves) {
  const HudLayout l = layout();
  const QRect c = l.centre;
  const QRect left(c.left(), c.top(), c.width() / 2, c.height());
  const QRect right(c.center().x() + 1, c.top(), c.width() / 2, c.height());
  const QRect top(c.left(), c.top(), c.width(), c.height() / 2);
  const QRect bottom(c.left(), c.center().y() + 1, c.width(), c.height() / 2);

  const QImage x = show(adaptive_with({axis(adof::kX)}, {}));
  EXPECT_GT(count_pixels(x, right, is_green), 10 * std::max(1, count_pixels(x, left, is_green)))
      << "E's x is to the right in the EE view";
  const QImage y = show(adaptive_with({axis(adof::kY)}, {}));
  EXPECT_GT(count_pixels(y, bottom, is_green), 10 * std::max(1, count_pixels(y, top, is_green)))
      << "E's y is down (the wrist camera's convention)";
  const QImage z = show(adaptive_with({axis(adof::kZ)}, {}));
  const QRect top_right(c.center().x() + 1, c.top(), c.width() / 2, c.height() / 2);
  EXPECT_GT(count_pixels(z, top_right, is_green),
            3 * std::max(1, count_pixels(z, bottom, is_green)))
      << "E's z (forward, away from the viewer) recedes up-right";
}

TEST_F(SmartGlassesPanelTest, ARotationIsACurvedArrowAroundTheCentreNotAStraightOne) {
  const HudLayout l = layout();
  const QRect c = l.centre;
  const QRect quarters[4] = {
      {c.left(), c.top(), c.width() / 2, c.height() / 2},
      {c.center().x() + 1, c.top(), c.width() / 2, c.height() / 2},
      {c.left(), c.center().y() + 1, c.width() / 2, c.height() / 2},
      {c.center().x() + 1, c.center().y() + 1, c.width() / 2, c.height() / 2},
  };
  const QImage roll = show(adaptive_with({axis(adof::kRoll)}, {}));
  // Three quarters of a circle: at least three quadrants well covered.
  int covered = 0;
  for (const QRect& q : quarters) covered += count_pixels(roll, q, is_green) > 40 ? 1 : 0;
  EXPECT_GE(covered, 3) << "an arc round the centre";
  // The middle stays open: an arc about the axis, not an arrow from the centre.
  const int r = c.height() / 8;
  const QRect middle(c.center().x() - r, c.center().y() - r, 2 * r, 2 * r);
  EXPECT_LT(count_pixels(roll, middle, is_green), count_pixels(roll, quarters[0], is_green) / 2);
}

TEST_F(SmartGlassesPanelTest, TheModeListShowsWhileCyclingWithTheActiveModeInverted) {
  HudState s = adaptive_with({axis(adof::kX), axis(adof::kY)}, {});
  s.adaptive = false;
  s.active_mode = 0;
  const QImage first = show(s);
  const HudLayout l = layout();
  EXPECT_EQ(render::hud_mode_labels(s).size(), 4);
  EXPECT_GT(count_pixels(first, l.modes, is_bright), 60) << "the mode names";
  EXPECT_GT(count_pixels(first, l.modes, is_green), 100) << "the active mode's box";
  // The active box moves right as the mode button cycles.
  auto green_centre_x = [&](const QImage& image) {
    long sum = 0, n = 0;
    const QRect r = l.modes;
    for (int y = r.top(); y <= r.bottom(); ++y) {
      for (int x = r.left(); x <= r.right(); ++x) {
        if (is_green(image.pixelColor(x, y))) sum += x, ++n;
      }
    }
    return n ? static_cast<double>(sum) / n : -1.0;
  };
  s.active_mode = 2;
  const QImage third = show(s);
  EXPECT_GT(green_centre_x(third), green_centre_x(first) + 30);
  EXPECT_EQ(render::hud_status_text(s), QStringLiteral("CLASSIC"));

  // The adaptive DoF driven: no list to skim.
  HudState a = adaptive_with({axis(adof::kX)}, {});
  const QImage adaptive = show(a);
  EXPECT_EQ(count_pixels(adaptive, l.modes, is_bright), 0);
  EXPECT_EQ(count_pixels(adaptive, l.modes, is_green), 0);
  EXPECT_GT(count_pixels(adaptive, l.status, is_green), 20) << "ADAPTIVE";
}

TEST_F(SmartGlassesPanelTest, TheGripperIconOpensClosesAndShowsAHeldObject) {
  HudState s = adaptive_with({axis(adof::kGripper)}, {});
  const HudLayout l = layout();
  const QRect g = l.gripper;
  // The gap between the fingers, below the palm.
  const QRect gap(g.center().x() - 1, g.top() + g.height() / 2, 3, g.height() / 3);
  s.gripper_opening = 1.0;
  EXPECT_EQ(count_pixels(show(s), gap, is_bright), 0) << "open: a gap between the fingers";
  s.gripper_opening = 0.0;
  EXPECT_GT(count_pixels(show(s), gap, is_bright), 0) << "closed: the fingers meet";
  s.gripper_opening = 0.8;
  s.holding = true;
  EXPECT_GT(count_pixels(show(s), gap, is_bright), 0) << "holding: the object between the fingers";
}

// The controller's accept and fallback, as the panel shows them, with the counters.
TEST_F(SmartGlassesPanelTest, FollowsTheControllerThroughFallbackAndAccept) {
  adof::DofModeController ctl(adof::DofScheme::kAdaptive);
  const std::vector<Motion> first{axis(adof::kX)};
  const std::vector<Motion> later{axis(adof::kRoll)};
  adof::DofCommand drive;
  drive.c = Eigen::Vector2d(1.0, 0.0);
  ctl.step(drive, first, 0.01);
  ctl.step(adof::DofCommand{}, later, 0.01);  // the suggestion moved on: offered on the side
  QImage image = show(render::hud_state(ctl, 1.0, false));
  const HudLayout l = layout();
  EXPECT_GT(count_pixels(image, l.side, is_yellow), 150);
  EXPECT_EQ(count_pixels(image, l.modes, is_bright), 0);

  adof::DofCommand nod;
  nod.fallback = true;
  ctl.step(nod, later, 0.01);  // fallback: the first cardinal mode
  image = show(render::hud_state(ctl, 1.0, false));
  EXPECT_EQ(panel_->state().active_mode, 0);
  EXPECT_EQ(render::hud_status_text(panel_->state()), QStringLiteral("FALLBACK"));
  EXPECT_GT(count_pixels(image, l.modes, is_bright), 60)
      << "the cardinal list while in the fallback";
  EXPECT_GT(count_pixels(image, l.side, is_yellow), 150) << "the suggestion stays on offer";

  adof::DofCommand flick;
  flick.accept = true;
  ctl.step(flick, later, 0.01);
  ctl.step(drive, later, 0.01);
  image = show(render::hud_state(ctl, 1.0, false));
  EXPECT_EQ(panel_->state().active_mode, -1);
  EXPECT_EQ(count_pixels(image, l.side, is_yellow), 0) << "accepted: now in the centre";
  EXPECT_EQ(count_pixels(image, l.modes, is_bright), 0);
  EXPECT_EQ(panel_->state().selection_gestures, 2);
  EXPECT_EQ(panel_->state().mode_switches, 1) << "skimmed to XY, then drove the roll";
  EXPECT_EQ(ctl.counters().accepts, 1);
}

TEST_F(SmartGlassesPanelTest, KeepsTheGlassesShapeInAnyDockSize) {
  panel_->resize(600, 200);
  const QRect r = panel_->hud_rect();
  EXPECT_EQ(r.height(), 200);
  EXPECT_NEAR(r.width(), 200 * 16 / 9, 1);
  EXPECT_EQ(r.center().x(), panel_->rect().center().x());
}

}  // namespace
}  // namespace scs::test
