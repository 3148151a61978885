// The keyboard drives the robot: key events on the viewport reach the KeyboardState the
// sim thread reads each tick, through the bindings, into a TCP twist (InputTeleop). On a
// ManualClock, so every tick is one the test asked for.
#include <QAction>
#include <QDockWidget>
#include <QKeyEvent>
#include <QLabel>
#include <QPlainTextEdit>
#include <QSignalSpy>
#include <QTest>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "support/ui_fixture.h"
#include "ui/input_dock.h"
#include "ui/key_names.h"
#include "ui/viewport.h"

namespace scs::test {
namespace {

// W/S = +x/-x, A/D = +y/-y, P = pause, Escape = abort: the test's own keys, so the shipped
// files may change without this test noticing.
Bindings test_keys() {
  Bindings b;
  b.name = "Test keys";
  b.device = DeviceKind::kKeyboard;
  b.x.resize(3);
  b.x[0].positive = ControlRef{"W"};
  b.x[0].negative = ControlRef{"S"};
  b.x[1].positive = ControlRef{"A"};
  b.x[1].negative = ControlRef{"D"};
  b.actions[static_cast<int>(Action::kPause)] = ControlRef{"P"};
  b.actions[static_cast<int>(Action::kAbort)] = ControlRef{"Escape"};
  return b;
}

class InputKeyboard : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    window_ = &make_window();
    // Only the keyboard: a gamepad plugged into the test machine must not move the robot.
    window_->input_dock().remove_bindings(DeviceKind::kGamepad);
    window_->input_dock().set_bindings(test_keys(), "");
    ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << window_->log_text().toStdString();
    sync(*window_);
    window_->show();
    window_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(window_));
    viewport()->setFocus(Qt::OtherFocusReason);
    ASSERT_TRUE(viewport()->hasFocus());
  }
  QWidget* viewport() const { return window_->viewport().widget(); }
  Eigen::Vector3d tcp() const { return window_->runner()->snapshot()->sample.X_WT.translation(); }
  InputCommand command() const { return window_->input_pipeline()->status().command; }
  std::vector<std::string> held() const { return window_->keyboard().pressed(); }
  QAction* pause_action() const {
    return window_->findChild<QAction*>(QStringLiteral("action.pause"));
  }
  // A key event as the platform sends it while a key is held down.
  void send_auto_repeat(QEvent::Type type, Qt::Key key) {
    QKeyEvent e(type, key, Qt::NoModifier, QString(), /*autorep=*/true);
    QApplication::sendEvent(viewport(), &e);
  }

  ui::MainWindow* window_ = nullptr;
};

TEST_F(InputKeyboard, AHeldKeyMovesTheTcpAndReleasingItHoldsItStill) {
  run_wall_ms(*window_, 20);
  const Eigen::Vector3d p0 = tcp();
  QTest::keyPress(viewport(), Qt::Key_W);
  EXPECT_EQ(held(), std::vector<std::string>{"W"});
  run_wall_ms(*window_, 300);
  EXPECT_EQ(command().x, Eigen::Vector3d(1.0, 0.0, 0.0)) << "W is +x";
  const Eigen::Vector3d p1 = tcp();
  EXPECT_GT(p1.x() - p0.x(), 0.02) << "0.3 s at 0.15 m/s: some centimetres forward";
  EXPECT_LT(std::abs(p1.y() - p0.y()), 0.005);
  EXPECT_LT(std::abs(p1.z() - p0.z()), 0.005);

  QTest::keyRelease(viewport(), Qt::Key_W);
  EXPECT_TRUE(held().empty());
  run_wall_ms(*window_, 4);
  EXPECT_TRUE(command().motion_zero()) << "no key, no motion";
  run_wall_ms(*window_, 300);  // the arm catches up with its target, then stops
  const Eigen::Vector3d p2 = tcp();
  run_wall_ms(*window_, 500);
  EXPECT_LT((tcp() - p2).norm(), 1e-4) << "the robot holds still without input";

  // A is +y.
  QTest::keyPress(viewport(), Qt::Key_A);
  run_wall_ms(*window_, 200);
  EXPECT_EQ(command().x, Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_GT(tcp().y() - p2.y(), 0.01);
  QTest::keyRelease(viewport(), Qt::Key_A);
}

TEST_F(InputKeyboard, KeysPressedOnTheWindowCountToo) {
  QTest::keyPress(window_, Qt::Key_S);
  EXPECT_EQ(held(), std::vector<std::string>{"S"});
  run_wall_ms(*window_, 4);
  EXPECT_EQ(command().x, Eigen::Vector3d(-1.0, 0.0, 0.0));
  QTest::keyRelease(window_, Qt::Key_S);
  EXPECT_TRUE(held().empty());
}

TEST_F(InputKeyboard, AutoRepeatIsIgnored) {
  QTest::keyPress(viewport(), Qt::Key_W);
  // What X11 sends while W stays down: release + press pairs, both flagged auto-repeat.
  for (int i = 0; i < 3; ++i) {
    send_auto_repeat(QEvent::KeyRelease, Qt::Key_W);
    EXPECT_EQ(held(), std::vector<std::string>{"W"}) << "an auto-repeat release is no release";
    send_auto_repeat(QEvent::KeyPress, Qt::Key_W);
  }
  send_auto_repeat(QEvent::KeyPress, Qt::Key_D);
  EXPECT_EQ(held(), std::vector<std::string>{"W"}) << "an auto-repeat press is no press";
  run_wall_ms(*window_, 4);
  EXPECT_EQ(command().x, Eigen::Vector3d(1.0, 0.0, 0.0));
  QTest::keyRelease(viewport(), Qt::Key_W);
  EXPECT_TRUE(held().empty());
}

TEST_F(InputKeyboard, LeavingTheViewportReleasesEveryKey) {
  QTest::keyPress(viewport(), Qt::Key_W);
  QTest::keyPress(viewport(), Qt::Key_Shift);
  EXPECT_EQ(held(), (std::vector<std::string>{"Left Shift", "W"}));
  // The focus goes to the log: W's release will go there, so nothing may stay held.
  auto* log = window_->findChild<QPlainTextEdit*>(QStringLiteral("log.view"));
  ASSERT_NE(log, nullptr);
  log->setFocus(Qt::MouseFocusReason);
  ASSERT_TRUE(log->hasFocus());
  EXPECT_TRUE(held().empty());
  run_wall_ms(*window_, 4);
  EXPECT_TRUE(command().motion_zero());

  // Keys typed where the focus is now are that widget's, not the robot's.
  QTest::keyPress(log, Qt::Key_W);
  EXPECT_TRUE(held().empty());
  QTest::keyRelease(log, Qt::Key_W);

  // And the window losing activation (another application) releases too.
  viewport()->setFocus(Qt::MouseFocusReason);
  QTest::keyPress(viewport(), Qt::Key_D);
  EXPECT_EQ(held(), std::vector<std::string>{"D"});
  QEvent deactivate(QEvent::WindowDeactivate);
  QApplication::sendEvent(window_, &deactivate);
  EXPECT_TRUE(held().empty());
}

TEST_F(InputKeyboard, MenuShortcutsStillWorkWithTheViewportFocused) {
  QSignalSpy paused(window_, &ui::MainWindow::pause_toggled);
  QSignalSpy reset(window_, &ui::MainWindow::reset_requested);
  QTest::keyClick(viewport(), Qt::Key_F5);
  EXPECT_EQ(paused.count(), 1);
  QTest::keyClick(viewport(), Qt::Key_R, Qt::ControlModifier);
  EXPECT_EQ(reset.count(), 1);
  QTest::keyClick(viewport(), Qt::Key_F5);
  EXPECT_EQ(paused.count(), 2);
  // Tab drives (next_mode in the shipped bindings) instead of moving the focus away.
  QTest::keyPress(viewport(), Qt::Key_Tab);
  EXPECT_TRUE(viewport()->hasFocus());
  EXPECT_EQ(held(), std::vector<std::string>{"Tab"});
  QTest::keyRelease(viewport(), Qt::Key_Tab);
  // Shift+Tab is the keyboard's way out.
  QTest::keyPress(viewport(), Qt::Key_Shift);
  QTest::keyClick(viewport(), Qt::Key_Backtab, Qt::ShiftModifier);
  EXPECT_FALSE(viewport()->hasFocus());
  EXPECT_TRUE(held().empty()) << "leaving released Shift";
}

TEST_F(InputKeyboard, ThePauseKeyPausesAndResumes) {
  run_wall_ms(*window_, 10);
  QTest::keyPress(viewport(), Qt::Key_P);
  run_wall_ms(*window_, 4);
  window_->input_tick();
  EXPECT_TRUE(pause_action()->isChecked()) << "P pauses like the menu";
  QTest::keyRelease(viewport(), Qt::Key_P);
  sync(*window_);
  const std::int64_t paused_at = window_->runner()->status().step;
  run_wall_ms(*window_, 20);
  window_->input_tick();
  EXPECT_EQ(window_->runner()->status().step, paused_at);
  EXPECT_TRUE(pause_action()->isChecked());

  // Paused, the pipeline only polls; the window still sees P go down again.
  QTest::keyPress(viewport(), Qt::Key_P);
  run_wall_ms(*window_, 4);
  window_->input_tick();
  EXPECT_FALSE(pause_action()->isChecked()) << "P resumes";
  QTest::keyRelease(viewport(), Qt::Key_P);
  run_wall_ms(*window_, 10);
  window_->input_tick();
  EXPECT_FALSE(pause_action()->isChecked()) << "one press, one toggle";
  EXPECT_GT(window_->runner()->status().step, paused_at);
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("Paused from the input device")));
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("Resumed from the input device")));
}

TEST_F(InputKeyboard, AbortPausesAndSaysSo) {
  run_wall_ms(*window_, 10);
  QTest::keyPress(viewport(), Qt::Key_Escape);
  run_wall_ms(*window_, 4);
  QTest::keyRelease(viewport(), Qt::Key_Escape);
  window_->input_tick();
  EXPECT_TRUE(pause_action()->isChecked());
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("Experimenter abort")))
      << window_->log_text().toStdString();
  auto* banner = window_->findChild<QLabel*>(QStringLiteral("status.input_warning"));
  ASSERT_NE(banner, nullptr);
  EXPECT_FALSE(banner->isHidden());
  EXPECT_TRUE(banner->text().contains(QStringLiteral("Experimenter abort")));
  pause_action()->trigger();  // the experimenter resumes
  window_->input_tick();
  EXPECT_TRUE(banner->isHidden());
}

// Every key the shipped keyboard layouts use, against every shortcut of the window: a
// shortcut without Ctrl/Alt/Meta on one of them would take it from the robot.
TEST_F(InputKeyboard, NoShortcutTakesAKeyOfTheShippedKeyboardBindings) {
  std::set<std::string> bound;
  for (const std::string& name : shipped_bindings_names()) {
    const Expected<Bindings> b = load_shipped_bindings(name);
    ASSERT_TRUE(b.ok()) << b.error().str();
    if (b->device != DeviceKind::kKeyboard) continue;
    const auto add = [&](const std::optional<ControlRef>& r) {
      if (r) bound.insert(r->control);
    };
    for (const auto* axes : {&b->x, &b->c, &b->rotation}) {
      for (const AxisBinding& a : *axes) {
        add(a.positive);
        add(a.negative);
      }
    }
    for (const auto& r : b->discrete) add(r);
    for (const auto& r : b->actions) add(r);
    add(b->deadman);
    if (b->scan) {
      bound.insert(b->scan->next.control);
      bound.insert(b->scan->act.control);
    }
  }
  ASSERT_FALSE(bound.empty());
  for (const QAction* a : window_->findChildren<QAction*>()) {
    for (const QKeySequence& seq : a->shortcuts()) {
      const QKeyCombination combo = seq[0];
      const Qt::KeyboardModifiers mods = combo.keyboardModifiers();
      if ((mods & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) != Qt::NoModifier) {
        continue;
      }
      const std::string key = ui::sdl_key_name_from_qt_key(combo.key(), mods);
      EXPECT_EQ(bound.count(key), 0u) << a->objectName().toStdString() << " uses " << key;
    }
  }
}

}  // namespace
}  // namespace scs::test
