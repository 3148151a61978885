// The Control Modes dock in the main window: choosing classic or adaptive DoF control makes
// it drive the robot, the keyboard's mode keys cycle modes, and the counters the study
// reads follow the user's gestures.
#include <gtest/gtest.h>

#include <QAction>
#include <QLabel>

#include "support/ui_fixture.h"
#include "ui/control_modes_dock.h"
#include "ui/main_window.h"
#include "ui/task_dock.h"

namespace scs::test {
namespace {

class ControlModesGui : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    window_ = &make_window();
    ASSERT_TRUE(window_->load_scene(QStringLiteral("shelf"))) << window_->log_text().toStdString();
    ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << window_->log_text().toStdString();
    sync(*window_);
  }
  void run_and_show(int ms) {
    run_wall_ms(*window_, ms);
    window_->input_tick();
    window_->display_tick();
  }
  // A key held for `ms` of wall time, then released (the pipeline sees the press).
  void tap(const char* key, int ms = 60) {
    window_->keyboard().set_key(key, true);
    run_and_show(ms);
    window_->keyboard().set_key(key, false);
    run_and_show(ms);
  }
  DofControlStatus status() const { return window_->dof_source()->status(); }

  ui::MainWindow* window_ = nullptr;
};

TEST_F(ControlModesGui, ClassicModesCycleWithTabAndCountGesturesAndSwitches) {
  ui::ControlModesDock& dock = window_->control_modes_dock();
  EXPECT_EQ(dock.choice(), ui::ControlModesDock::kDirect);
  EXPECT_EQ(window_->dof_source(), nullptr);

  window_->choose_control(ui::ControlModesDock::kClassic);
  ASSERT_NE(window_->dof_source(), nullptr);
  EXPECT_EQ(dock.choice(), ui::ControlModesDock::kClassic);
  run_and_show(60);
  ASSERT_TRUE(status().modes.has_value()) << status().error;
  EXPECT_EQ(status().modes->cardinal_index(), 0) << "a trial starts in the first mode (XY)";

  tap("Tab");
  ASSERT_TRUE(status().modes.has_value());
  EXPECT_EQ(status().modes->cardinal_index(), 1);
  EXPECT_EQ(status().modes->counters().selection_gestures, 1);
  EXPECT_EQ(status().modes->counters().mode_switches, 0) << "no motion in the new mode yet";
  // W drives the second input axis: in Z+yaw that moves the hand, a switch is counted.
  tap("W", 200);
  EXPECT_EQ(status().modes->counters().mode_switches, 1);
  EXPECT_TRUE(dock.counters_label().text().contains(QStringLiteral("Mode switches 1")))
      << dock.counters_label().text().toStdString();
  EXPECT_TRUE(dock.panel().state().modes.size() == 4) << "the HUD lists the cardinal modes";

  window_->choose_control(ui::ControlModesDock::kDirect);
  EXPECT_EQ(window_->dof_source(), nullptr);
}

TEST_F(ControlModesGui, TheControlMenuChoosesTheSchemeWithFunctionKeysAndFollowsTheDock) {
  QAction* adaptive = window_->findChild<QAction*>(QStringLiteral("action.control.adaptive"));
  QAction* direct = window_->findChild<QAction*>(QStringLiteral("action.control.direct"));
  ASSERT_NE(adaptive, nullptr);
  ASSERT_NE(direct, nullptr);
  EXPECT_EQ(adaptive->shortcut(), QKeySequence(Qt::Key_F9));
  EXPECT_TRUE(direct->isChecked());
  adaptive->trigger();
  ASSERT_NE(window_->dof_source(), nullptr);
  EXPECT_EQ(window_->dof_source()->scheme(), adof::DofScheme::kAdaptive);
  EXPECT_EQ(window_->control_modes_dock().choice(), ui::ControlModesDock::kAdaptive);
  window_->choose_control(ui::ControlModesDock::kDirect);  // from the dock
  EXPECT_TRUE(direct->isChecked());
  EXPECT_FALSE(adaptive->isChecked());
}

TEST_F(ControlModesGui, AdaptiveFallbackAndAcceptAreCountedAndAWindowTemplateReplacesIt) {
  window_->choose_control(ui::ControlModesDock::kAdaptive);
  run_and_show(100);
  ASSERT_TRUE(status().modes.has_value()) << status().error;
  EXPECT_TRUE(status().modes->adaptive_active()) << "the first suggestion is adopted";
  EXPECT_FALSE(status().arrows.empty()) << "the controlled DoF is drawn at the hand";

  tap("X");  // cardinal fallback
  EXPECT_FALSE(status().modes->adaptive_active());
  EXPECT_EQ(status().modes->cardinal_index(), 0);
  tap("Space");  // accept: back to the suggestion
  EXPECT_TRUE(status().modes->adaptive_active());
  EXPECT_EQ(status().modes->counters().selection_gestures, 2);
  EXPECT_EQ(status().modes->counters().accepts, 1);

  // One command source drives: a template replaces the DoF control.
  window_->choose_template(1, QStringLiteral("grasp"));
  EXPECT_EQ(window_->dof_source(), nullptr);
  EXPECT_EQ(window_->control_modes_dock().choice(), ui::ControlModesDock::kDirect);
}

}  // namespace
}  // namespace scs::test
