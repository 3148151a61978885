// Simulation actions: enabled as appropriate, their signals fire on trigger and shortcut,
// and they drive the window's RealtimeRunner (on a ManualClock: wall time passes only when
// a test says so, and each action is waited for until the sim thread applied it).
#include <QAction>
#include <QLabel>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTest>

#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/input_dock.h"

namespace scs::test {
namespace {

class MainWindowSimulation : public UiTest {
 protected:
  QAction* action(const char* name) {
    return window_->findChild<QAction*>(QString::fromLatin1(name));
  }
  void load_robot() {
    const std::string path = make_temp_dir("scs-ui-sim") + "/arm.urdf";
    write_file(path, small_urdf("sim_arm"));
    ASSERT_TRUE(window_->load_robot_file(QString::fromStdString(path)));
    // The sim thread's first wake (t = 0) is done: wake-ups fall on even milliseconds.
    sync(*window_);
  }
  void show_active() {
    window_->show();
    window_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(window_));
  }
  void SetUp() override {
    UiTest::SetUp();
    window_ = &make_window();
  }
  std::int64_t step() { return window_->runner()->status().step; }
  QString status_text(const char* name) {
    window_->refresh_status();
    return window_->statusBar()->findChild<QLabel*>(QString::fromLatin1(name))->text();
  }
  ui::MainWindow* window_ = nullptr;
};

TEST_F(MainWindowSimulation, ActionsNeedARobotAndStepNeedsPause) {
  QAction* pause = action("action.pause");
  QAction* step = action("action.step");
  QAction* reset = action("action.reset");
  ASSERT_TRUE(pause && step && reset);
  EXPECT_TRUE(pause->isCheckable());
  EXPECT_FALSE(step->isCheckable());
  EXPECT_FALSE(reset->isCheckable());
  // Nothing to simulate yet.
  EXPECT_FALSE(pause->isEnabled());
  EXPECT_FALSE(step->isEnabled());
  EXPECT_FALSE(reset->isEnabled());

  load_robot();
  EXPECT_TRUE(pause->isEnabled());
  EXPECT_FALSE(pause->isChecked()) << "starts running";
  EXPECT_FALSE(step->isEnabled()) << "stepping a running simulation makes no sense";
  EXPECT_TRUE(reset->isEnabled());

  pause->setChecked(true);
  EXPECT_TRUE(step->isEnabled());
  pause->setChecked(false);
  EXPECT_FALSE(step->isEnabled());
}

TEST_F(MainWindowSimulation, TriggersEmitTheRequests) {
  load_robot();
  QSignalSpy paused(window_, &ui::MainWindow::pause_toggled);
  QSignalSpy stepped(window_, &ui::MainWindow::step_requested);
  QSignalSpy reset(window_, &ui::MainWindow::reset_requested);

  action("action.pause")->trigger();
  ASSERT_EQ(paused.count(), 1);
  EXPECT_TRUE(paused.at(0).at(0).toBool());
  action("action.step")->trigger();
  action("action.step")->trigger();
  EXPECT_EQ(stepped.count(), 2);
  action("action.pause")->trigger();
  ASSERT_EQ(paused.count(), 2);
  EXPECT_FALSE(paused.at(1).at(0).toBool());
  action("action.step")->trigger();  // disabled again: no request
  EXPECT_EQ(stepped.count(), 2);
  action("action.reset")->trigger();
  EXPECT_EQ(reset.count(), 1);
}

TEST_F(MainWindowSimulation, ShortcutsEmitTheRequests) {
  load_robot();
  show_active();
  QSignalSpy paused(window_, &ui::MainWindow::pause_toggled);
  QSignalSpy stepped(window_, &ui::MainWindow::step_requested);
  QSignalSpy reset(window_, &ui::MainWindow::reset_requested);

  QTest::keyClick(window_, Qt::Key_F5);
  ASSERT_EQ(paused.count(), 1);
  EXPECT_TRUE(paused.at(0).at(0).toBool());
  QTest::keyClick(window_, Qt::Key_F6);
  EXPECT_EQ(stepped.count(), 1);
  QTest::keyClick(window_, Qt::Key_R, Qt::ControlModifier);
  EXPECT_EQ(reset.count(), 1);
  QTest::keyClick(window_, Qt::Key_F5);
  ASSERT_EQ(paused.count(), 2);
  EXPECT_FALSE(paused.at(1).at(0).toBool());
}

TEST_F(MainWindowSimulation, TeleoperationKeysTriggerNoAction) {
  load_robot();
  show_active();
  QSignalSpy paused(window_, &ui::MainWindow::pause_toggled);
  QSignalSpy stepped(window_, &ui::MainWindow::step_requested);
  QSignalSpy reset(window_, &ui::MainWindow::reset_requested);
  for (Qt::Key key :
       {Qt::Key_W, Qt::Key_A, Qt::Key_S, Qt::Key_D, Qt::Key_Q, Qt::Key_E, Qt::Key_Space, Qt::Key_Up,
        Qt::Key_Down, Qt::Key_Left, Qt::Key_Right, Qt::Key_1, Qt::Key_5, Qt::Key_9}) {
    QTest::keyClick(window_, key);
    QTest::keyClick(window_, key, Qt::ShiftModifier);
  }
  EXPECT_EQ(paused.count(), 0);
  EXPECT_EQ(stepped.count(), 0);
  EXPECT_EQ(reset.count(), 0);
  EXPECT_TRUE(window_->isVisible()) << "no key quit the window";
}

TEST_F(MainWindowSimulation, TheSimulationRunsOnceARobotIsLoaded) {
  EXPECT_EQ(window_->runner(), nullptr);
  load_robot();
  ASSERT_NE(window_->runner(), nullptr);
  sync(*window_);
  EXPECT_TRUE(window_->runner()->status().running);
  EXPECT_EQ(step(), 0);
  run_wall_ms(*window_, 40);
  EXPECT_EQ(step(), 40) << "1 kHz ticks paced to (manual) wall time";
}

TEST_F(MainWindowSimulation, PauseStopsSimTimeAndResumeContinues) {
  load_robot();
  run_wall_ms(*window_, 30);
  action("action.pause")->trigger();
  sync(*window_);
  const std::int64_t paused_at = step();
  EXPECT_EQ(paused_at, 30);
  run_wall_ms(*window_, 200);
  EXPECT_EQ(step(), paused_at) << "no sim time passes while paused";
  EXPECT_EQ(status_text("status.rtf"), QStringLiteral("paused"));
  EXPECT_EQ(status_text("status.simtime"), QStringLiteral("t = 0.03 s"));

  action("action.pause")->trigger();
  sync(*window_);
  run_wall_ms(*window_, 20);
  EXPECT_EQ(step(), paused_at + 20);
  EXPECT_TRUE(status_text("status.rtf").startsWith(QStringLiteral("RTF ")))
      << status_text("status.rtf").toStdString();
}

TEST_F(MainWindowSimulation, StepAdvancesExactlyOneTick) {
  load_robot();
  show_active();
  QTest::keyClick(window_, Qt::Key_F5);  // pause
  sync(*window_);
  const std::int64_t before = step();
  const double dt = window_->runner()->dt_s();
  QTest::keyClick(window_, Qt::Key_F6);
  sync(*window_);
  EXPECT_EQ(step(), before + 1);
  EXPECT_DOUBLE_EQ(window_->runner()->snapshot()->sample.t_s, static_cast<double>(before + 1) * dt);
  action("action.step")->trigger();
  sync(*window_);
  EXPECT_EQ(step(), before + 2);
  run_wall_ms(*window_, 50);
  EXPECT_EQ(step(), before + 2) << "stepping leaves it paused";
}

TEST_F(MainWindowSimulation, ResetReturnsToTimeZero) {
  load_robot();
  show_active();
  run_wall_ms(*window_, 120);
  ASSERT_EQ(step(), 120);
  QTest::keyClick(window_, Qt::Key_R, Qt::ControlModifier);
  sync(*window_);
  EXPECT_EQ(step(), 0);
  EXPECT_EQ(window_->runner()->snapshot()->sample.t_s, 0.0);
  EXPECT_EQ(window_->runner()->status().loop_generation, 1u);
  EXPECT_EQ(status_text("status.simtime"), QStringLiteral("t = 0.00 s"));
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("Simulation reset")));
  run_wall_ms(*window_, 10);
  EXPECT_EQ(step(), 10) << "and it runs on from there";
}

TEST_F(MainWindowSimulation, SpeedMenuAndShortcutsScaleTheSimulation) {
  load_robot();
  show_active();
  action("action.speed.x2")->trigger();
  EXPECT_EQ(window_->speed(), 2.0);
  sync(*window_);
  std::int64_t before = step();
  run_wall_ms(*window_, 100);
  EXPECT_EQ(step() - before, 200) << "x2: twice the ticks per wall second";
  EXPECT_TRUE(status_text("status.rtf").contains(QStringLiteral("×2")))
      << status_text("status.rtf").toStdString();

  QTest::keyClick(window_, Qt::Key_Minus, Qt::ControlModifier);  // x1
  QTest::keyClick(window_, Qt::Key_Minus, Qt::ControlModifier);  // x0.5
  EXPECT_EQ(window_->speed(), 0.5);
  EXPECT_TRUE(action("action.speed.x0_5")->isChecked());
  sync(*window_);
  before = step();
  run_wall_ms(*window_, 100);
  EXPECT_EQ(step() - before, 50);

  QTest::keyClick(window_, Qt::Key_Minus, Qt::ControlModifier);  // x0.25
  EXPECT_EQ(window_->speed(), 0.25);
  EXPECT_FALSE(action("action.speed.slower")->isEnabled()) << "slowest";
  for (int i = 0; i < 6; ++i) QTest::keyClick(window_, Qt::Key_Equal, Qt::ControlModifier);
  EXPECT_EQ(window_->speed(), 4.0) << "clamped at the fastest";
  EXPECT_FALSE(action("action.speed.faster")->isEnabled());
  EXPECT_TRUE(action("action.speed.x4")->isChecked());
  sync(*window_);
  EXPECT_EQ(window_->runner()->status().speed, 4.0);
}

TEST_F(MainWindowSimulation, PauseAndSpeedCarryOverToANewlyLoadedRobot) {
  load_robot();
  action("action.pause")->trigger();
  action("action.speed.x4")->trigger();
  const RealtimeRunner* first = window_->runner();
  load_robot();  // another one
  ASSERT_NE(window_->runner(), first);
  sync(*window_);
  EXPECT_TRUE(window_->runner()->status().paused) << "the Pause action is still checked";
  EXPECT_EQ(window_->runner()->status().speed, 4.0);
  run_wall_ms(*window_, 30);
  EXPECT_EQ(step(), 0);
}

TEST_F(MainWindowSimulation, StatusBarShowsTheLiveSimulation) {
  load_robot();
  run_wall_ms(*window_, 500);
  window_->display_tick();  // a frame just now: the FPS label counts, it is not idle
  EXPECT_EQ(status_text("status.simtime"), QStringLiteral("t = 0.50 s"));
  EXPECT_EQ(status_text("status.rtf"), QStringLiteral("RTF 1.00"));
  EXPECT_TRUE(status_text("status.fps").endsWith(QStringLiteral(" FPS")))
      << status_text("status.fps").toStdString();
  // The keyboard is always there; which bindings it has depends on the shipped files.
  const Bindings* keys = window_->input_dock().bindings(DeviceKind::kKeyboard);
  ASSERT_NE(keys, nullptr) << "the shipped keyboard bindings are loaded by default";
  EXPECT_TRUE(status_text("status.input")
                  .contains(QStringLiteral("Keyboard (") + QString::fromStdString(keys->name)))
      << status_text("status.input").toStdString();
}

}  // namespace
}  // namespace scs::test
