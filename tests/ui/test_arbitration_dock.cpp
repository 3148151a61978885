// The Arbitration dock (adaptive-arbitration-expertise §V): the plot of beta and e_x over
// steps (Fig. 4) read from grabbed pixels, the dock's method selector and the Control menu
// in step, a method chosen in the dock reaching the running task, a finished trial in the
// table, and a scene without the cubes saying so.
#include <QAction>
#include <QColor>
#include <QDockWidget>
#include <QImage>
#include <QTableWidget>
#include <QTableWidgetItem>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/arbitration/arbitration_command_source.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/arbitration/reach_agent.h"
#include "core/control/control_loop.h"
#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/keyboard_keys.h"
#include "support/scenes.h"
#include "support/ui_fixture.h"
#include "ui/arbitration_dock.h"
#include "ui/arbitration_plot.h"
#include "ui/control_modes_dock.h"
#include "ui/main_window.h"

namespace scs::test {
namespace {

using arb::ArbitrationMethod;

bool near(QColor a, QColor b, int tolerance = 40) {
  return std::abs(a.red() - b.red()) <= tolerance && std::abs(a.green() - b.green()) <= tolerance &&
         std::abs(a.blue() - b.blue()) <= tolerance;
}

// Whether a pixel of about `colour` lies within `radius` px of p.
bool colour_near(const QImage& image, QPointF p, QColor colour, int radius = 2) {
  const int cx = qRound(p.x()), cy = qRound(p.y());
  for (int y = cy - radius; y <= cy + radius; ++y) {
    for (int x = cx - radius; x <= cx + radius; ++x) {
      if (image.rect().contains(x, y) && near(image.pixelColor(x, y), colour)) return true;
    }
  }
  return false;
}

int count_colour(const QImage& image, const QRect& region, QColor colour, int tolerance = 40) {
  int n = 0;
  const QRect r = region.intersected(image.rect());
  for (int y = r.top(); y <= r.bottom(); ++y) {
    for (int x = r.left(); x <= r.right(); ++x)
      n += near(image.pixelColor(x, y), colour, tolerance) ? 1 : 0;
  }
  return n;
}

class ArbitrationPlotTest : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    plot_ = std::make_unique<ui::ArbitrationPlot>();
    plot_->resize(420, 260);
  }
  QImage grab() const {
    QImage image = plot_->grab().toImage().convertToFormat(QImage::Format_RGB32);
    if (const char* dir = std::getenv("SCS_DUMP_PLOT")) {
      static int n = 0;
      image.save(QStringLiteral("%1/arbitration_plot_%2.png").arg(QString::fromUtf8(dir)).arg(n++));
    }
    return image;
  }
  std::unique_ptr<ui::ArbitrationPlot> plot_;
};

TEST_F(ArbitrationPlotTest, BetaAndExpertiseAreDrawnAtTheirValuesOverTheSteps) {
  // Fig. 4's shape: high beta while the user is right, both dropping near the goal.
  std::vector<ArbitrationSeriesPoint> series;
  for (int step = 1; step <= 20; ++step) {
    const bool late = step > 12;
    series.push_back({step, late ? 0.4 : 0.9, late ? 0.25 : 1.0, ArbitrationMethod::kAdaptive});
  }
  plot_->set_series(series, QStringLiteral("Trial 1: Red cube"));
  ASSERT_EQ(plot_->x_max(), 20);
  const QImage image = grab();
  const QColor beta = ui::ArbitrationPlot::beta_colour();
  const QColor e_x = ui::ArbitrationPlot::expertise_colour();
  for (const int step : {2, 6, 10}) {
    SCOPED_TRACE(step);
    EXPECT_TRUE(colour_near(image, plot_->point_px(step, 0.9), beta)) << "beta = 0.9";
    EXPECT_TRUE(colour_near(image, plot_->point_px(step, 1.0), e_x)) << "e_x = 1";
    EXPECT_FALSE(colour_near(image, plot_->point_px(step, 0.5), beta)) << "nothing at 0.5";
    EXPECT_FALSE(colour_near(image, plot_->point_px(step, 0.5), e_x));
    EXPECT_FALSE(colour_near(image, plot_->point_px(step, 0.25), e_x)) << "not yet dropped";
  }
  for (const int step : {14, 18}) {
    SCOPED_TRACE(step);
    EXPECT_TRUE(colour_near(image, plot_->point_px(step, 0.4), beta)) << "beta = 0.4";
    EXPECT_TRUE(colour_near(image, plot_->point_px(step, 0.25), e_x)) << "e_x = 0.25";
    EXPECT_FALSE(colour_near(image, plot_->point_px(step, 0.9), beta)) << "dropped";
  }
  // Lines join the steps: halfway from step 12 (0.9) to 13 (0.4), beta is at 0.65.
  EXPECT_TRUE(colour_near(image, plot_->point_px(12.5, 0.65), beta));
  // The legend above the data names both curves in their colours.
  const QRect legend(0, 0, plot_->width(), static_cast<int>(plot_->plot_rect().top()) - 1);
  EXPECT_GT(count_colour(image, legend, beta), 5);
  EXPECT_GT(count_colour(image, legend, e_x), 5);
}

TEST_F(ArbitrationPlotTest, TheAxisSpansZeroToOneAndGrowsWithTheSteps) {
  plot_->set_series(
      {{1, 0.0, 0.0, ArbitrationMethod::kAdaptive}, {3, 1.0, 1.0, ArbitrationMethod::kAdaptive}});
  EXPECT_EQ(plot_->x_max(), ui::ArbitrationPlot::kMinSteps) << "a few steps do not fill the width";
  const QRectF r = plot_->plot_rect();
  EXPECT_EQ(plot_->point_px(1, 0.0), r.bottomLeft()) << "step 1, value 0";
  EXPECT_EQ(plot_->point_px(ui::ArbitrationPlot::kMinSteps, 1.0), r.topRight());
  const QImage image = grab();
  EXPECT_TRUE(colour_near(image, plot_->point_px(1, 0.0), ui::ArbitrationPlot::beta_colour()));
  EXPECT_TRUE(colour_near(image, plot_->point_px(3, 1.0), ui::ArbitrationPlot::beta_colour()));

  std::vector<ArbitrationSeriesPoint> many;
  for (int step = 1; step <= 23; ++step)
    many.push_back({step, 1.0, 1.0, ArbitrationMethod::kDirect});
  plot_->set_series(many);
  EXPECT_EQ(plot_->x_max(), 25);
}

TEST_F(ArbitrationPlotTest, WithoutStepsItShowsItsMessageAndNoCurves) {
  plot_->set_message(QStringLiteral("No arbitration running: nothing to plot."));
  const QImage image = grab();
  EXPECT_EQ(count_colour(image, image.rect(), ui::ArbitrationPlot::beta_colour(), 20), 0);
  EXPECT_EQ(count_colour(image, image.rect(), ui::ArbitrationPlot::expertise_colour(), 20), 0);
  EXPECT_EQ(plot_->message(), QStringLiteral("No arbitration running: nothing to plot."));
}

std::string key_of(DiscreteAction a) { return test::keyboard_key_of(a); }

class ArbitrationGui : public UiTest {
 protected:
  void open(const char* scene) {
    window_ = &make_window();
    ASSERT_TRUE(window_->load_scene(QString::fromLatin1(scene)))
        << window_->log_text().toStdString();
    ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << window_->log_text().toStdString();
    sync(*window_);
  }
  void run_and_show(int ms) {
    run_wall_ms(*window_, ms);
    window_->input_tick();
    window_->display_tick();
    window_->arbitration_dock().refresh();
  }
  void tap(const std::string& key, int ms = 60) {
    window_->keyboard().set_key(key, true);
    run_and_show(ms);
    window_->keyboard().set_key(key, false);
    run_and_show(ms);
  }
  QAction* action(const char* name) const {
    return window_->findChild<QAction*>(QString::fromLatin1(name));
  }
  ui::ArbitrationDock& dock() const { return window_->arbitration_dock(); }
  ArbitrationStatus status() const { return window_->arbitration_source()->status(); }

  ui::MainWindow* window_ = nullptr;
};

TEST_F(ArbitrationGui, TheControlMenuEntryAndTheDockStayInStepAndOneSchemeDrives) {
  open("table");
  QAction* arbitration = action("action.control.arbitration");
  QAction* direct = action("action.control.direct");
  QAction* adaptive = action("action.control.adaptive");
  ASSERT_NE(arbitration, nullptr);
  ASSERT_NE(direct, nullptr);
  ASSERT_NE(adaptive, nullptr);
  EXPECT_EQ(arbitration->shortcut(), QKeySequence(Qt::Key_F10));
  EXPECT_TRUE(arbitration->text().contains(QStringLiteral("rbitration")));
  auto* dock_widget = window_->findChild<QDockWidget*>(QStringLiteral("dock.arbitration"));
  ASSERT_NE(dock_widget, nullptr);
  EXPECT_EQ(dock_widget->windowTitle(), QStringLiteral("Arbitration"));
  EXPECT_TRUE(window_->tabifiedDockWidgets(dock_widget)
                  .contains(window_->findChild<QDockWidget*>(QStringLiteral("dock.modes"))));
  EXPECT_TRUE(dock().message_label().text().contains(QStringLiteral("No arbitration running")))
      << dock().message_label().text().toStdString();
  EXPECT_FALSE(dock().run_button().isChecked());

  arbitration->trigger();  // F10
  ASSERT_NE(window_->arbitration_source(), nullptr);
  EXPECT_EQ(window_->dof_source(), nullptr);
  EXPECT_TRUE(arbitration->isChecked());
  EXPECT_FALSE(direct->isChecked());
  EXPECT_TRUE(dock().run_button().isChecked());
  EXPECT_EQ(window_->control_modes_dock().choice(), -1) << "none of the DoF schemes";
  EXPECT_EQ(window_->arbitration_source()->method(), dock().method());
  run_and_show(60);
  const ArbitrationStatus s = window_->arbitration_source()->status();
  ASSERT_TRUE(s.running) << s.error;
  const QString goal = dock().goal_label().text();
  EXPECT_TRUE(goal.contains(ui::ArbitrationDock::goal_text(s.goal))) << goal.toStdString();
  EXPECT_TRUE(goal.contains(QStringLiteral("trial 1 of 4"))) << goal.toStdString();
  EXPECT_TRUE(dock().order_label().text().contains(QStringLiteral("seed %1").arg(s.seed)))
      << dock().order_label().text().toStdString();
  // The shipped DQN is loaded as the agent (§IV-B), not the greedy fallback.
  EXPECT_EQ(dock().agent_label().text(), QStringLiteral("Agent a_R: dqn"));
  ASSERT_FALSE(dock().goal_swatch().isHidden());
  const QColor swatch = dock().goal_swatch().pixmap().toImage().pixelColor(4, 4);
  EXPECT_TRUE(
      near(swatch,
           QColor::fromRgbF(static_cast<float>(s.goal_rgba[0]), static_cast<float>(s.goal_rgba[1]),
                            static_cast<float>(s.goal_rgba[2])),
           3))
      << "the swatch is the goal's colour";

  // The Control Modes dock's choice ends the arbitration, and F10 brings it back.
  adaptive->trigger();
  EXPECT_EQ(window_->arbitration_source(), nullptr);
  ASSERT_NE(window_->dof_source(), nullptr);
  EXPECT_FALSE(dock().run_button().isChecked());
  EXPECT_FALSE(arbitration->isChecked());
  dock().run_button().click();  // the dock's button starts it too
  EXPECT_NE(window_->arbitration_source(), nullptr);
  EXPECT_EQ(window_->dof_source(), nullptr);
  EXPECT_TRUE(arbitration->isChecked());
  EXPECT_FALSE(adaptive->isChecked());
  dock().run_button().click();  // and stops it: direct teleoperation
  EXPECT_EQ(window_->arbitration_source(), nullptr);
  EXPECT_TRUE(direct->isChecked());
  EXPECT_EQ(window_->control_modes_dock().choice(), ui::ControlModesDock::kDirect);
  EXPECT_TRUE(dock().message_label().text().contains(QStringLiteral("No arbitration running")));

  // A template replaces it as well.
  arbitration->trigger();
  window_->choose_template(1, QStringLiteral("grasp"));
  EXPECT_EQ(window_->arbitration_source(), nullptr);
  EXPECT_FALSE(dock().has_source());
  EXPECT_TRUE(direct->isChecked());
}

TEST_F(ArbitrationGui, AMethodChosenInTheDockReachesTheRunningTaskAtTheNextStep) {
  open("table");
  // Chosen before the start: the task starts with it.
  dock().method_combo().setCurrentIndex(
      dock().method_combo().findData(static_cast<int>(ArbitrationMethod::kDirect)));
  action("action.control.arbitration")->trigger();
  ASSERT_NE(window_->arbitration_source(), nullptr);
  EXPECT_EQ(window_->arbitration_source()->method(), ArbitrationMethod::kDirect);
  run_and_show(40);
  tap("R");  // up: away from every cube, a wrong action
  run_and_show(300);
  ArbitrationStatus s = window_->arbitration_source()->status();
  ASSERT_TRUE(s.last_step.has_value()) << s.error;
  EXPECT_EQ(s.last_step->beta, 1.0);
  EXPECT_TRUE(dock().values_label().text().contains(QStringLiteral("β = 1.00")))
      << dock().values_label().text().toStdString();
  EXPECT_TRUE(dock().values_label().text().contains(QStringLiteral("a_H +z (wrong")))
      << dock().values_label().text().toStdString();

  // Switched at run time, in the dock: the next step is discretized.
  dock().method_combo().setCurrentIndex(
      dock().method_combo().findData(static_cast<int>(ArbitrationMethod::kDiscretized)));
  EXPECT_EQ(window_->arbitration_source()->method(), ArbitrationMethod::kDiscretized);
  tap("R");
  run_and_show(300);
  s = window_->arbitration_source()->status();
  ASSERT_TRUE(s.last_step.has_value());
  EXPECT_EQ(s.last_step->step, 2);
  EXPECT_EQ(s.last_step->method, ArbitrationMethod::kDiscretized);
  EXPECT_EQ(s.last_step->beta, 0.0);
  EXPECT_TRUE(dock().values_label().text().contains(QStringLiteral("β = 0.00")))
      << dock().values_label().text().toStdString();
  ASSERT_EQ(dock().plot().series().size(), 2u) << "both steps are plotted";
  EXPECT_EQ(dock().plot().series()[1].beta, 0.0);
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("Arbitration method: ")));
}

TEST_F(ArbitrationGui, ASceneWithoutTheCubesIsExplainedInTheDockAndTheAppKeepsRunning) {
  open("shelf");
  action("action.control.arbitration")->trigger();
  run_and_show(40);
  const QString text = dock().message_label().text();
  EXPECT_TRUE(text.contains(QStringLiteral("Cannot run the reach-and-grasp task")))
      << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("is not in"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("_cube'"))) << "names the missing goal";
  EXPECT_TRUE(dock().goal_swatch().isHidden());
  EXPECT_TRUE(dock().plot().series().empty());
  run_and_show(40);
  EXPECT_GT(window_->runner()->status().sim_time_s, 0.05) << "the simulation runs on";
  EXPECT_TRUE(errors_.empty()) << "a message in the dock, no dialog";
}

TEST_F(ArbitrationGui, OpeningTheGripperOnAGraspedGoalResetsTheSceneForTheNextTrial) {
  open("table");
  action("action.control.arbitration")->trigger();
  run_and_show(40);
  ASSERT_TRUE(status().running) << status().error;
  const std::string goal = status().goal;
  const Eigen::Vector3d p_WG = window_->scene_model()->find(goal)->X_WO.translation();
  const arb::GreedyReachAgent user(
      arb::ReachTask(arb::load_shipped_arbitration_settings().value().task));
  // The participant presses the right key each time the hand waits, then grasps.
  for (int presses = 0; !status().goal_reached; ++presses) {
    ASSERT_LT(presses, 80) << "the goal should be reached within 80 steps";
    const Eigen::Vector3d p_WT = window_->runner()->snapshot()->sample.X_WT.translation();
    tap(key_of(user.act(p_WT, p_WG)), 20);
    for (int i = 0; i < 50 && status().phase != ArbitrationController::Phase::kWaiting; ++i) {
      run_and_show(20);
    }
  }
  window_->keyboard().set_key("C", true);
  for (int i = 0; i < 100 && !status().trial_done; ++i) run_and_show(20);
  window_->keyboard().set_key("C", false);
  ASSERT_TRUE(status().trial_done) << "the goal is in the hand";
  EXPECT_EQ(dock().trials_table().rowCount(), 1);
  EXPECT_TRUE(dock().message_label().text().contains(QStringLiteral("Open the gripper (O)")))
      << dock().message_label().text().toStdString();
  const std::uint64_t generation = window_->runner()->status().loop_generation;

  tap("O");  // lets go: the window resets the scene for trial 2
  run_and_show(40);
  EXPECT_EQ(window_->runner()->status().loop_generation, generation + 1) << "a fresh scene";
  EXPECT_LT(window_->runner()->status().sim_time_s, 0.5);
  const ArbitrationStatus s = status();
  EXPECT_EQ(s.trial, 1);
  EXPECT_EQ(s.phase, ArbitrationController::Phase::kWaiting);
  EXPECT_FALSE(s.trial_done);
  EXPECT_TRUE(dock().goal_label().text().contains(QStringLiteral("trial 2 of 4")))
      << dock().goal_label().text().toStdString();
  EXPECT_TRUE(dock().goal_label().text().contains(ui::ArbitrationDock::goal_text(s.goal_order[1])));
  EXPECT_EQ(dock().trials_table().rowCount(), 1) << "trial 1 stays in the table";
  EXPECT_EQ(dock().trials_table().item(0, ui::ArbitrationDock::kGoalColumn)->text(),
            ui::ArbitrationDock::goal_text(goal));
  EXPECT_TRUE(window_->log_text().contains(QStringLiteral("reset for the next trial")));
}

// Fig. 7 two ways, side by side: robot authority (mean 1 - beta) and intervention share
// (beta != 1) in the live line and in their own table columns, told apart by values that
// differ; and the settings' SA variant and discretized rule named.
TEST_F(ArbitrationPlotTest, TheDockShowsRobotAuthorityAndInterventionShareApart) {
  ui::ArbitrationDock dock;
  ArbitrationStatus s;
  s.running = true;
  s.phase = ArbitrationController::Phase::kWaiting;
  s.goal = "green_cube";
  s.goal_order = {"red_cube", "green_cube", "blue_cube", "yellow_cube"};
  s.trial = 1;
  s.agent = "dqn";
  s.annealing_variant = arb::AnnealingVariant::kPrinted;
  s.discretized_rule = arb::DiscretizedRule::kReducesDistance;
  ArbitrationStepView last;
  last.step = 4;
  last.beta = 0.5;
  s.last_step = last;
  s.series = {{1, 1.0, 1.0, ArbitrationMethod::kAdaptive},
              {2, 0.5, 0.75, ArbitrationMethod::kAdaptive},
              {3, 1.0, 1.0, ArbitrationMethod::kAdaptive},
              {4, 0.5, 0.75, ArbitrationMethod::kAdaptive}};
  s.series_trial = 1;
  s.trial_robot_authority = 0.25;    // mean of 1 - beta over the four steps
  s.trial_intervention_share = 0.5;  // two of four with beta != 1
  s.finished = {{"red_cube", ArbitrationMethod::kAdaptive, 12.3, 10, 0.13, 0.6, true}};
  dock.show_status(&s);

  EXPECT_EQ(dock.intervention_label().text(),
            QStringLiteral("This trial: robot authority 25 % (mean 1 − β), intervention share "
                           "50 % (β ≠ 1)"));
  QTableWidget& table = dock.trials_table();
  ASSERT_EQ(table.rowCount(), 1);
  ASSERT_EQ(table.columnCount(), ui::ArbitrationDock::kTrialColumnCount);
  EXPECT_EQ(table.horizontalHeaderItem(ui::ArbitrationDock::kRobotAuthorityColumn)->text(),
            QStringLiteral("Robot %"));
  EXPECT_EQ(table.horizontalHeaderItem(ui::ArbitrationDock::kInterventionShareColumn)->text(),
            QStringLiteral("β≠1 %"));
  EXPECT_EQ(table.item(0, ui::ArbitrationDock::kRobotAuthorityColumn)->text(),
            QStringLiteral("13"));
  EXPECT_EQ(table.item(0, ui::ArbitrationDock::kInterventionShareColumn)->text(),
            QStringLiteral("60"));
  EXPECT_EQ(dock.variant_label().text(),
            QStringLiteral("SA: printed · discretized: reduces_distance"));

  // A fresh trial before its first step has no figures yet.
  s.last_step.reset();
  s.trial_robot_authority = s.trial_intervention_share = 0.0;
  dock.show_status(&s);
  EXPECT_EQ(dock.intervention_label().text(),
            QStringLiteral("This trial: robot authority —, intervention share —"));
  dock.show_status(nullptr);
  EXPECT_TRUE(dock.intervention_label().text().isEmpty());
}

TEST_F(ArbitrationGui, AFinishedTrialAppearsInTheTable) {
  // The task driven headless (fast), the dock reading it as it reads the GUI's runner.
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  std::unique_ptr<ControlLoop> loop = ControlLoop::create(*spec, table_scene()).value();
  auto keyboard = std::make_shared<KeyboardState>();
  auto pipeline = std::make_shared<InputPipeline>();
  pipeline->add_source(keyboard);
  pipeline->set_bindings({resolve_bindings("keyboard").value()});
  const arb::ArbitrationSettings settings = arb::load_shipped_arbitration_settings().value();
  auto source =
      std::make_shared<ArbitrationCommandSource>(pipeline, settings, ArbitrationMethod::kAdaptive);
  std::int64_t tick = 0;
  const auto step = [&] { loop->tick(source->next_command(tick++, loop->sim().time_s(), *loop)); };
  ui::ArbitrationDock dock;
  dock.set_source(source);
  step();
  const std::string goal = source->status().goal;
  const Eigen::Vector3d p_WG =
      loop->sim().object_pose(loop->sim().object_index(goal)).translation();
  const arb::GreedyReachAgent user(arb::ReachTask(settings.task));
  for (int presses = 0; !source->status().goal_reached; ++presses) {
    ASSERT_LT(presses, 80);
    keyboard->set_key(key_of(user.act(loop->tcp_pose().translation(), p_WG)), true);
    step();
    keyboard->release_all();
    for (int i = 0; i < 3000; ++i) {
      step();
      if (source->status().phase == ArbitrationController::Phase::kWaiting) break;
    }
  }
  dock.refresh();
  EXPECT_EQ(dock.trials_table().rowCount(), 0) << "reached, not grasped yet";
  EXPECT_TRUE(dock.message_label().text().contains(QStringLiteral("close the gripper")))
      << dock.message_label().text().toStdString();
  keyboard->set_key("C", true);
  for (int i = 0; i < 3000 && source->status().finished.empty(); ++i) step();
  keyboard->release_all();

  dock.refresh();
  const ArbitrationStatus s = source->status();
  ASSERT_EQ(s.finished.size(), 1u);
  QTableWidget& table = dock.trials_table();
  ASSERT_EQ(table.rowCount(), 1);
  const auto cell = [&](int column) { return table.item(0, column)->text(); };
  EXPECT_EQ(cell(ui::ArbitrationDock::kGoalColumn), ui::ArbitrationDock::goal_text(goal));
  EXPECT_EQ(cell(ui::ArbitrationDock::kMethodColumn),
            QString::fromLatin1(arb::arbitration_method_name(ArbitrationMethod::kAdaptive)));
  EXPECT_EQ(cell(ui::ArbitrationDock::kStepsColumn), QString::number(s.finished[0].steps));
  EXPECT_EQ(cell(ui::ArbitrationDock::kTimeColumn),
            QString::number(s.finished[0].completion_time_s, 'f', 1));
  EXPECT_GT(cell(ui::ArbitrationDock::kTimeColumn).toDouble(), 0.0);
  EXPECT_EQ(cell(ui::ArbitrationDock::kRobotAuthorityColumn),
            QString::number(100.0 * s.finished[0].robot_authority, 'f', 0));
  EXPECT_EQ(cell(ui::ArbitrationDock::kInterventionShareColumn),
            QString::number(100.0 * s.finished[0].intervention_share, 'f', 0));
  // Both figures come from the plotted betas: mean 1 - beta, and the share beta != 1.
  double authority = 0.0;
  int intervened = 0;
  for (const ArbitrationSeriesPoint& p : dock.plot().series()) {
    authority += 1.0 - p.beta;
    intervened += p.beta != 1.0 ? 1 : 0;
  }
  const double n = static_cast<double>(dock.plot().series().size());
  EXPECT_NEAR(s.finished[0].robot_authority, authority / n, 1e-12);
  EXPECT_DOUBLE_EQ(s.finished[0].intervention_share, intervened / n);
  EXPECT_TRUE(dock.intervention_label().text().contains(
      QStringLiteral("robot authority %1 %").arg(100.0 * authority / n, 0, 'f', 0)))
      << dock.intervention_label().text().toStdString();
  EXPECT_TRUE(dock.message_label().text().contains(QStringLiteral("Open the gripper")))
      << dock.message_label().text().toStdString();
  EXPECT_TRUE(dock.goal_label().text().contains(QStringLiteral("trial 1 of 4 (grasped)")))
      << dock.goal_label().text().toStdString();
  EXPECT_EQ(static_cast<int>(dock.plot().series().size()), s.finished[0].steps)
      << "the finished trial stays on the plot until the next one's first step";
  if (const char* dir = std::getenv("SCS_DUMP_PLOT")) {  // to look at the whole dock
    dock.resize(340, 760);
    dock.grab().save(QStringLiteral("%1/arbitration_dock.png").arg(QString::fromUtf8(dir)));
  }
}

}  // namespace
}  // namespace scs::test
