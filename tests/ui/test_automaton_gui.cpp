// The SCIA automaton in the main window: Simulation > Autonomy switches it on and off and
// reflects it, the status bar says when it drives, the viewport gets its command arrow
// (View > Visual Aids > Automaton Ghost), the Task dock names its kappa and loss, and the
// Plots dock plots it. On a ManualClock: every tick is one the test asked for.
#include <QAction>
#include <QDockWidget>
#include <QImage>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>
#include <cmath>
#include <memory>

#include "core/control/control_loop.h"
#include "core/input/input_pipeline.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_yaml.h"
#include "core/sim/scene.h"
#include "support/ui_fixture.h"
#include "ui/automaton_plot_dock.h"
#include "ui/task_dock.h"
#include "ui/viewport_placeholder.h"

namespace scs::test {
namespace {

Eigen::Vector4f rgba(const float (&c)[4]) { return {c[0], c[1], c[2], c[3]}; }

class AutomatonGui : public UiTest {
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
  QAction* action(const char* name) const {
    return window_->findChild<QAction*>(QString::fromLatin1(name));
  }
  QLabel* banner() const {
    return window_->statusBar()->findChild<QLabel*>(QStringLiteral("status.automaton"));
  }
  ui::AutomatonPlotDock& plot() const { return window_->automaton_plot_dock(); }
  // Some ticks, then the timers' work.
  void run_and_show(int ms) {
    run_wall_ms(*window_, ms);
    window_->input_tick();
    window_->display_tick();
  }
  TaskStatus status() const { return window_->template_source()->status(); }

  ui::MainWindow* window_ = nullptr;
};

TEST_F(AutomatonGui, TheAutonomyActionTogglesTheAutomatonAndReflectsIt) {
  QAction* a = window_->autonomy_action();
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a, action("action.autonomy"));
  QMenu* sim = window_->menuBar()->findChild<QMenu*>(QStringLiteral("menu.simulation"));
  ASSERT_NE(sim, nullptr);
  EXPECT_TRUE(sim->actions().contains(a));
  EXPECT_TRUE(a->isCheckable());
  EXPECT_EQ(a->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_T));
  EXPECT_FALSE(a->isEnabled()) << "direct teleoperation has no automaton";
  ASSERT_NE(banner(), nullptr);
  EXPECT_TRUE(banner()->isHidden());

  window_->choose_template(1, QStringLiteral("grasp"));
  ASSERT_TRUE(errors_.empty()) << errors_.front().text.toStdString();
  run_and_show(20);
  EXPECT_TRUE(a->isEnabled());
  EXPECT_FALSE(a->isChecked());
  EXPECT_FALSE(status().autonomy_on);

  a->trigger();
  EXPECT_TRUE(a->isChecked());
  window_->input_tick();
  EXPECT_TRUE(a->isChecked()) << "a pending request keeps its check mark";
  run_and_show(5);
  EXPECT_TRUE(status().autonomy_on) << "the sim thread applied the request";
  EXPECT_TRUE(a->isChecked());
  EXPECT_FALSE(banner()->isHidden());
  EXPECT_EQ(banner()->text(), QStringLiteral("Automaton driving"));
  window_->task_dock().refresh();
  EXPECT_TRUE(window_->task_dock().status_label()->text().contains(QStringLiteral("Automaton: on")))
      << window_->task_dock().status_label()->text().toStdString();

  a->trigger();
  run_and_show(5);
  EXPECT_FALSE(status().autonomy_on);
  EXPECT_FALSE(a->isChecked());
  EXPECT_TRUE(banner()->isHidden());
  window_->task_dock().refresh();
  EXPECT_TRUE(
      window_->task_dock().status_label()->text().contains(QStringLiteral("Automaton: off")))
      << window_->task_dock().status_label()->text().toStdString();

  window_->choose_template(0, QString());
  window_->input_tick();
  EXPECT_FALSE(a->isEnabled());
  EXPECT_FALSE(a->isChecked());
}

TEST_F(AutomatonGui, TheViewportShowsTheCommandArrowInTheColourOfWhoDrives) {
  QAction* aid = action("action.aid.automaton_ghost");
  ASSERT_NE(aid, nullptr);
  EXPECT_TRUE(aid->isCheckable());
  EXPECT_TRUE(aid->isChecked()) << "on by default";
  EXPECT_EQ(aid->isChecked(), render::VisualAids{}.automaton_ghost);
  QMenu* aids = window_->menuBar()->findChild<QMenu*>(QStringLiteral("menu.view.aids"));
  ASSERT_NE(aids, nullptr);
  EXPECT_TRUE(aids->actions().contains(aid));

  run_and_show(20);
  EXPECT_TRUE(viewport().last_frame().automaton_arrows.empty()) << "no template, no automaton";

  window_->choose_template(1, QStringLiteral("grasp"));
  window_->autonomy_action()->trigger();
  // The automaton drives through the alignment (an automatic motion: no arrow) into the
  // approach, where Alg. 1 gives it a direction.
  int ms = 0;
  while (ms < 6000 && status().automaton.status != sct::SciaStatus::kActive) {
    run_wall_ms(*window_, 100);
    ms += 100;
  }
  ASSERT_EQ(status().automaton.status, sct::SciaStatus::kActive) << "after " << ms << " ms";
  run_and_show(5);
  ASSERT_TRUE(status().autonomy_on);
  {
    const std::vector<OverlayShape>& arrows = viewport().last_frame().automaton_arrows;
    ASSERT_EQ(arrows.size(), 1u);
    EXPECT_EQ(arrows[0].kind, OverlayShape::Kind::kArrow);
    EXPECT_EQ(arrows[0].rgba, rgba(TemplateCommandSource::kDrivingRgba));
    const Eigen::Vector3d p_WT = viewport().last_frame().X_WT.translation();
    EXPECT_LT((arrows[0].X_WS.translation() - p_WT).norm(), 0.01) << "at the hand";
    EXPECT_EQ(viewport().last_frame().overlay.size(), 2u) << "the cues are still there";
  }

  window_->autonomy_action()->trigger();
  run_and_show(20);
  ASSERT_FALSE(status().autonomy_on);
  {
    const std::vector<OverlayShape>& arrows = viewport().last_frame().automaton_arrows;
    ASSERT_EQ(arrows.size(), 1u) << "the ghost, while the user drives";
    EXPECT_EQ(arrows[0].rgba, rgba(TemplateCommandSource::kGhostRgba));
  }

  aid->setChecked(false);
  window_->display_tick();
  EXPECT_FALSE(viewport().last_aids().automaton_ghost) << "the renderer is told to skip them";
  EXPECT_TRUE(viewport().last_aids().manifold_cues) << "a toggle of its own";
  aid->setChecked(true);
  window_->display_tick();
  EXPECT_TRUE(viewport().last_aids().automaton_ghost);
}

TEST_F(AutomatonGui, ThePlotsDockPlotsFourStripsAndClearsOnATemplateChange) {
  auto* dock = window_->findChild<QDockWidget*>(QStringLiteral("dock.plots"));
  ASSERT_NE(dock, nullptr);
  EXPECT_EQ(dock->windowTitle(), QStringLiteral("Plots"));
  EXPECT_EQ(dock->widget(), &plot());
  QMenu* view = window_->menuBar()->findChild<QMenu*>(QStringLiteral("menu.view"));
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->actions().contains(dock->toggleViewAction()));
  EXPECT_FALSE(plot().has_source());
  EXPECT_TRUE(plot().samples().empty());

  window_->choose_template(1, QStringLiteral("grasp"));
  EXPECT_TRUE(plot().has_source());
  run_wall_ms(*window_, 500);
  plot().refresh();
  const std::size_t n = plot().samples().size();
  EXPECT_GE(n, 49u) << "100 Hz";
  EXPECT_LE(n, 51u);
  const ui::AutomatonPlotModel& m = plot().model();
  ASSERT_EQ(m.strips.size(), static_cast<std::size_t>(ui::AutomatonPlotDock::kStripCount));
  for (const ui::PlotStrip& s : m.strips) {
    SCOPED_TRACE(s.title.toStdString());
    EXPECT_FALSE(s.title.isEmpty());
    ASSERT_FALSE(s.curves.empty());
    for (const ui::PlotCurve& c : s.curves) {
      EXPECT_FALSE(c.name.isEmpty()) << "a legend entry";
      ASSERT_EQ(static_cast<std::size_t>(c.points.size()), n);
      for (const QPointF& p : c.points) {
        EXPECT_GE(p.x(), 0.0);
        EXPECT_LE(p.x(), 1.0);
        EXPECT_GE(p.y(), 0.0);
        EXPECT_LE(p.y(), 1.0);
      }
      EXPECT_LT(c.points.front().x(), c.points.back().x()) << "time runs left to right";
    }
  }
  EXPECT_EQ(m.strips[ui::AutomatonPlotDock::kUserStrip].curves.size(), 3u) << "x1, x2, x3";
  EXPECT_EQ(m.strips[ui::AutomatonPlotDock::kAutomatonStrip].curves.size(), 3u);
  // kappa on its log axis 0.1 .. 100: y = (log10 kappa + 1) / 3.
  const ui::PlotStrip& kappa = m.strips[ui::AutomatonPlotDock::kKappaStrip];
  EXPECT_TRUE(kappa.log_scale);
  EXPECT_NEAR(kappa.curves[0].points.back().y(),
              (std::log10(plot().samples().back().kappa) + 1.0) / 3.0, 1e-9);
  EXPECT_TRUE(m.autonomy_spans.empty()) << "the user drove";

  window_->autonomy_action()->trigger();
  run_wall_ms(*window_, 300);
  plot().refresh();
  ASSERT_EQ(m.autonomy_spans.size(), 1u) << "shaded where the automaton drives";
  EXPECT_GT(m.autonomy_spans[0].second, m.autonomy_spans[0].first);
  EXPECT_NEAR(m.autonomy_spans[0].second,
              m.strips[ui::AutomatonPlotDock::kKappaStrip].curves[0].points.back().x(), 1e-9)
      << "up to now";
  EXPECT_GT(plot().samples().size(), n + 25);
  // It paints (offscreen) without complaint.
  plot().resize(400, 400);
  const QImage image = plot().grab().toImage();
  EXPECT_FALSE(image.isNull());

  window_->choose_template(0, QString());
  EXPECT_FALSE(plot().has_source());
  EXPECT_TRUE(plot().samples().empty()) << "no template, no plot";
  window_->choose_template(1, QStringLiteral("grasp"));
  EXPECT_TRUE(plot().samples().empty()) << "a new template starts a new plot";
  run_wall_ms(*window_, 100);
  plot().refresh();
  EXPECT_GE(plot().samples().size(), 9u);
  EXPECT_LE(plot().samples().size(), 11u);
}

// The dock on its own, fed by a source the test ticks as fast as it can: a long trial.
using AutomatonPlotWindow = UiTest;

TEST_F(AutomatonPlotWindow, KeepsTheLast20SecondsAndStartsAgainAfterAReset) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  Expected<Scene> scene = load_scene_by_name("table");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  std::unique_ptr<ControlLoop> loop = ControlLoop::create(*spec, scene.value()).value();
  auto source = std::make_shared<TemplateCommandSource>(sct::resolve_template("grasp").value(),
                                                        std::make_shared<InputPipeline>());
  ui::AutomatonPlotDock plot;
  plot.set_source(source);
  std::int64_t tick = 0;
  const auto run = [&](int ticks) {
    for (int i = 0; i < ticks; ++i) {
      loop->tick(source->next_command(tick++, loop->sim().time_s(), *loop));
      if (tick % 100 == 0) plot.refresh();  // 10 Hz of sim time, as the timer would
    }
  };
  run(25'000);
  ASSERT_FALSE(plot.samples().empty());
  const double t_newest = plot.samples().back().t_s;
  EXPECT_GT(t_newest, 24.9);
  EXPECT_GE(plot.samples().front().t_s, t_newest - ui::AutomatonPlotDock::kWindowS - 1e-9);
  EXPECT_LT(plot.samples().front().t_s, t_newest - ui::AutomatonPlotDock::kWindowS + 0.011);
  EXPECT_NEAR(static_cast<double>(plot.samples().size()), 2001.0, 1.0) << "20 s at 100 Hz";
  EXPECT_NEAR(plot.model().t_begin_s, t_newest - ui::AutomatonPlotDock::kWindowS, 1e-9);
  const QPolygonF& kappa = plot.model().strips[ui::AutomatonPlotDock::kKappaStrip].curves[0].points;
  EXPECT_NEAR(kappa.back().x(), 1.0, 1e-9) << "the newest sample at the right edge";
  EXPECT_NEAR(kappa.front().x(), 0.0, 1e-3);

  // A runner reset builds a new loop: time starts again, so does the plot.
  loop = ControlLoop::create(*spec, scene.value()).value();
  run(300);
  ASSERT_FALSE(plot.samples().empty());
  EXPECT_LT(plot.samples().back().t_s, 0.31);
  EXPECT_LE(plot.samples().size(), 30u);
}

}  // namespace
}  // namespace scs::test
