// Simulation actions: enabled as appropriate, and their signals fire on trigger and shortcut.
#include <QAction>
#include <QSignalSpy>
#include <QTest>

#include "support/test_paths.h"
#include "ui_test_support.h"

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

}  // namespace
}  // namespace scs::test
