// The Task dock picks a Shared Control Template for the robot: its state machine as a
// graph, the current state's transitions and what the robot does; None goes back to
// direct teleoperation.
// On a ManualClock, so every tick is one the test asked for.
#include <QComboBox>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <string>

#include "core/input/bindings.h"
#include "support/ui_fixture.h"
#include "ui/fsm_graph_view.h"
#include "ui/input_dock.h"
#include "ui/task_dock.h"
#include "ui/viewport.h"

namespace scs::test {
namespace {

// W/S = +x/-x: the test's own keys, so the shipped bindings may change.
Bindings test_keys() {
  Bindings b;
  b.name = "Test keys";
  b.device = DeviceKind::kKeyboard;
  b.x.resize(3);
  b.x[0].positive = ControlRef{"W"};
  b.x[0].negative = ControlRef{"S"};
  return b;
}

class TaskDockTest : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    window_ = &make_window();
    window_->input_dock().remove_bindings(DeviceKind::kGamepad);
    window_->input_dock().set_bindings(test_keys(), "");
    ASSERT_TRUE(window_->load_scene(QStringLiteral("table"))) << window_->log_text().toStdString();
    ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << window_->log_text().toStdString();
    sync(*window_);
    window_->show();
    window_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(window_));
    viewport()->setFocus(Qt::OtherFocusReason);
    ASSERT_TRUE(viewport()->hasFocus());
  }
  QWidget* viewport() const { return window_->viewport().widget(); }
  ui::TaskDock& dock() const { return window_->task_dock(); }
  Eigen::Vector3d tcp() const { return window_->runner()->snapshot()->sample.X_WT.translation(); }
  // As the user does it: the combo's entry, then the signal the window listens to.
  void choose(const QString& text) {
    QComboBox* combo = dock().template_combo();
    const int index = combo->findText(text);
    ASSERT_GE(index, 0) << text.toStdString();
    combo->setCurrentIndex(index);
    Q_EMIT combo->activated(index);
  }
  const ui::FsmLayout& graph() const { return dock().graph_view()->graph_layout(); }
  // The highlighted state of the graph.
  QString current_state() const {
    const int s = graph().highlighted;
    return s >= 0 && s < static_cast<int>(graph().nodes.size())
               ? graph().nodes[static_cast<std::size_t>(s)].name
               : QString();
  }

  ui::MainWindow* window_ = nullptr;
};

TEST_F(TaskDockTest, GraspShowsItsStatesAndHoldsStillWithoutInput) {
  EXPECT_EQ(dock().template_combo()->currentIndex(), 0) << "none at start";
  run_wall_ms(*window_, 20);
  choose(QStringLiteral("grasp"));
  ASSERT_TRUE(errors_.empty()) << errors_.front().text.toStdString();
  ASSERT_NE(window_->template_source(), nullptr);
  run_wall_ms(*window_, 20);
  dock().refresh();

  ASSERT_EQ(graph().nodes.size(), 4u);
  EXPECT_EQ(current_state(), QStringLiteral("approach"));
  EXPECT_TRUE(dock().graph_view()->isVisible());
  EXPECT_LT(dock().graph_view()->mapTo(&dock(), QPoint(0, 0)).y(),
            dock().transition_table()->mapTo(&dock(), QPoint(0, 0)).y())
      << "the graph above the table";
  for (const ui::FsmNode& node : graph().nodes) {
    EXPECT_EQ(node.current, node.name == QStringLiteral("approach")) << node.name.toStdString();
    EXPECT_EQ(node.goal, node.name == QStringLiteral("lifted")) << node.name.toStdString();
  }

  QTableWidget* table = dock().transition_table();
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_EQ(table->item(0, 0)->text(), QStringLiteral("close"));
  bool numeric = false;
  const double value = table->item(0, 1)->text().toDouble(&numeric);
  EXPECT_TRUE(numeric) << table->item(0, 1)->text().toStdString();
  EXPECT_GT(value, 0.012) << "far from the neck at home";
  EXPECT_EQ(table->item(0, 2)->text(), QStringLiteral("< 0.012"));
  // The graph's arrow to close carries the same numbers as the table (one refresh).
  const ui::FsmEdge* to_close = graph().edge(QStringLiteral("approach"), QStringLiteral("close"));
  ASSERT_NE(to_close, nullptr);
  EXPECT_TRUE(to_close->live);
  EXPECT_EQ(to_close->label, QStringLiteral("distance %1 / %2 m")
                                 .arg(table->item(0, 1)->text(), table->item(0, 2)->text()));
  EXPECT_TRUE(window_->template_source()->status().error.empty())
      << window_->template_source()->status().error;

  // The arm settles on its first target, then no input, no motion.
  run_wall_ms(*window_, 500);
  const Eigen::Vector3d p0 = tcp();
  run_wall_ms(*window_, 500);
  EXPECT_LT((tcp() - p0).norm(), 1e-4) << "the robot holds still without input";
  dock().refresh();
  EXPECT_EQ(current_state(), QStringLiteral("approach"));
  EXPECT_FALSE(dock().status_label()->text().isEmpty());

  // None: direct teleoperation again, W moves the TCP in +x.
  choose(QStringLiteral("None (direct teleoperation)"));
  EXPECT_EQ(window_->template_source(), nullptr);
  dock().refresh();
  EXPECT_FALSE(dock().graph_view()->has_template());
  EXPECT_TRUE(graph().nodes.empty());
  EXPECT_EQ(dock().transition_table()->rowCount(), 0);
  run_wall_ms(*window_, 20);
  const Eigen::Vector3d p1 = tcp();
  QTest::keyPress(viewport(), Qt::Key_W);
  run_wall_ms(*window_, 300);
  const Eigen::Vector3d p2 = tcp();
  QTest::keyRelease(viewport(), Qt::Key_W);
  EXPECT_GT(p2.x() - p1.x(), 0.02) << "0.3 s at 0.15 m/s: some centimetres forward";
  EXPECT_LT(std::abs(p2.y() - p1.y()), 0.005);
  EXPECT_LT(std::abs(p2.z() - p1.z()), 0.005);
}

TEST_F(TaskDockTest, ANewRobotKeepsTheChosenTemplate) {
  choose(QStringLiteral("grasp"));
  ASSERT_NE(window_->template_source(), nullptr);
  ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << window_->log_text().toStdString();
  sync(*window_);
  run_wall_ms(*window_, 20);
  const TaskStatus s = window_->template_source()->status();
  EXPECT_GT(s.ticks, 0) << "the new runner ticks the template";
  EXPECT_TRUE(s.error.empty()) << s.error;
  EXPECT_EQ(dock().template_combo()->currentText(), QStringLiteral("grasp"));
}

// Template authoring: a click on a state shows it, Jump (or a double click) moves the
// engine there, and the graph and the table follow; Run From Here lets the automaton drive.
TEST_F(TaskDockTest, ClickingAStateShowsItAndJumpMovesTheEngineAndTheGraphThere) {
  choose(QStringLiteral("grasp"));
  ASSERT_NE(window_->template_source(), nullptr);
  dock().show();
  run_wall_ms(*window_, 300);  // the arm settles on its first target
  dock().refresh();
  ASSERT_EQ(current_state(), QStringLiteral("approach"));
  EXPECT_FALSE(dock().jump_button()->isEnabled()) << "nothing selected";
  EXPECT_EQ(dock().state_details_title()->text(), QStringLiteral("Current: approach"));

  ASSERT_NE(graph().node(QStringLiteral("lift")), nullptr);
  // (A copy: the click lays the graph out again.)
  const ui::FsmNode lift = *graph().node(QStringLiteral("lift"));
  QTest::mouseClick(dock().graph_view(), Qt::LeftButton, {}, lift.rect.center().toPoint());
  EXPECT_EQ(dock().graph_view()->selected_state(), lift.state);
  EXPECT_TRUE(graph().node(QStringLiteral("lift"))->selected);
  // Its mappings, constraints and transitions, as the template writes them.
  EXPECT_EQ(dock().state_details_title()->text(), QStringLiteral("Selected: lift"));
  const QString details = dock().state_details()->toPlainText();
  EXPECT_TRUE(details.startsWith(QStringLiteral("lift:\n"))) << details.toStdString();
  EXPECT_TRUE(details.contains(QStringLiteral("translate: [0, 0, 1]"))) << details.toStdString();
  EXPECT_TRUE(
      details.contains(QStringLiteral("{orientation_lock: {frame: world}, name: keep upright}")))
      << details.toStdString();
  EXPECT_TRUE(details.contains(QStringLiteral("to: lifted"))) << details.toStdString();
  run_wall_ms(*window_, 20);
  dock().refresh();
  EXPECT_EQ(current_state(), QStringLiteral("approach")) << "a click alone does not jump";

  ASSERT_TRUE(dock().jump_button()->isEnabled());
  const Eigen::Vector3d p0 = tcp();
  QTest::mouseClick(dock().jump_button(), Qt::LeftButton);
  run_wall_ms(*window_, 20);
  dock().refresh();
  EXPECT_EQ(current_state(), QStringLiteral("lift")) << "the graph follows the engine";
  const TaskStatus s = window_->template_source()->status();
  EXPECT_EQ(s.states[static_cast<std::size_t>(s.current)], "lift");
  EXPECT_EQ(s.jump_requests_done, 1);
  ASSERT_EQ(dock().transition_table()->rowCount(), 1);
  EXPECT_EQ(dock().transition_table()->item(0, 0)->text(), QStringLiteral("lifted"));
  EXPECT_TRUE(dock().status_label()->text().startsWith(QStringLiteral("State: lift")))
      << dock().status_label()->text().toStdString();
  // No command, automaton off: the jump does not move the robot.
  run_wall_ms(*window_, 500);
  EXPECT_LT((tcp() - p0).norm(), 1e-3);

  // A double click jumps too.
  const ui::FsmNode* approach = graph().node(QStringLiteral("approach"));
  ASSERT_NE(approach, nullptr);
  QTest::mouseDClick(dock().graph_view(), Qt::LeftButton, {}, approach->rect.center().toPoint());
  run_wall_ms(*window_, 20);
  dock().refresh();
  EXPECT_EQ(current_state(), QStringLiteral("approach"));
  EXPECT_FALSE(window_->template_source()->status().autonomy_on);

  // Run From Here: the jump, and the automaton drives from there.
  QTest::mouseClick(dock().run_from_here_button(), Qt::LeftButton);
  run_wall_ms(*window_, 20);
  dock().refresh();
  EXPECT_TRUE(window_->template_source()->status().autonomy_on);
  EXPECT_TRUE(dock().status_label()->text().contains(QStringLiteral("Automaton: on")))
      << dock().status_label()->text().toStdString();
  run_wall_ms(*window_, 1000);
  dock().refresh();
  EXPECT_GT((tcp() - p0).norm(), 1e-3)
      << "the automaton moves the hand; " << dock().status_label()->text().toStdString();
}

}  // namespace
}  // namespace scs::test
