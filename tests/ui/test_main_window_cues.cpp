// The running template's manifold cues reach the viewport, and View > Visual Aids >
// Manifold Cues switches them off. On a ManualClock: every tick is one the test asked for.
#include <QAction>

#include "support/ui_fixture.h"
#include "ui/viewport_placeholder.h"

namespace scs::test {
namespace {

class MainWindowCues : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    window_ = &make_window();
    ASSERT_TRUE(window_->load_scene(QStringLiteral("table"))) << window_->log_text().toStdString();
    ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << window_->log_text().toStdString();
    sync(*window_);
  }
  const ui::ViewportPlaceholder& viewport() const {
    return dynamic_cast<const ui::ViewportPlaceholder&>(window_->viewport());
  }
  QAction* cues_action() const {
    return window_->findChild<QAction*>(QStringLiteral("action.aid.manifold_cues"));
  }
  // Some ticks, then the display timer's work.
  void run_and_show() {
    run_wall_ms(*window_, 20);
    window_->display_tick();
  }

  ui::MainWindow* window_ = nullptr;
};

TEST_F(MainWindowCues, TheViewportShowsTheCurrentStatesConstraints) {
  run_and_show();
  EXPECT_TRUE(viewport().last_frame().overlay.empty()) << "direct teleoperation: no manifold";

  window_->choose_template(1, QStringLiteral("grasp"));
  ASSERT_TRUE(errors_.empty()) << errors_.front().text.toStdString();
  run_and_show();
  // grasp's approach: the cone above the neck and the plane above the table.
  const std::vector<OverlayShape>& overlay = viewport().last_frame().overlay;
  ASSERT_EQ(overlay.size(), 2u);
  EXPECT_EQ(overlay[0].kind, OverlayShape::Kind::kCone);
  EXPECT_EQ(overlay[1].kind, OverlayShape::Kind::kPatch);
  EXPECT_TRUE(viewport().last_aids().manifold_cues);

  window_->choose_template(0, QString());
  run_and_show();
  EXPECT_TRUE(viewport().last_frame().overlay.empty()) << "back to direct teleoperation";
}

TEST_F(MainWindowCues, TheViewMenuTogglesThemAndTheyStartOn) {
  QAction* a = cues_action();
  ASSERT_NE(a, nullptr);
  EXPECT_TRUE(a->isCheckable());
  EXPECT_TRUE(a->isChecked()) << "on by default";
  EXPECT_EQ(a->isChecked(), render::VisualAids{}.manifold_cues);
  EXPECT_FALSE(a->text().isEmpty());

  window_->choose_template(1, QStringLiteral("grasp"));
  run_and_show();
  a->setChecked(false);
  window_->display_tick();
  EXPECT_FALSE(viewport().last_aids().manifold_cues) << "the renderer is told to skip them";
  a->setChecked(true);
  window_->display_tick();
  EXPECT_TRUE(viewport().last_aids().manifold_cues);
}

}  // namespace
}  // namespace scs::test
