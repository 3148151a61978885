// The Results window: box plots drawn where the data says (a median at its height on the
// value axis), exports a user can open elsewhere, live updates while a session logs, and
// the player of a logged trial.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QFile>
#include <QImage>
#include <QSvgRenderer>
#include <QTest>
#include <QtCharts/QBoxPlotSeries>
#include <QtCharts/QBoxSet>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <cmath>

#include "core/study/study_log.h"
#include "support/study_fixture.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/results_charts.h"
#include "ui/results_view.h"
#include "ui/trial_player.h"

namespace scs::test {
namespace {

std::unique_ptr<study::StudyLog> open_log(const std::string& path) {
  const std::string protocol = read_file(assets_dir() + "/studies/arbitration-reach.yaml");
  auto log = study::StudyLog::open(path, "arbitration-reach", protocol);
  EXPECT_TRUE(log.ok()) << (log ? "" : log.error().str());
  return log ? std::move(*log) : nullptr;
}

// direct: completion times 100, 200, 300, 400, 900 (median 300, q1 200, q3 400, 900 an
// outlier beyond 400 + 1.5 * 200); adaptive: 150 and 250 (median 200).
std::string make_study(std::unique_ptr<study::StudyLog>* keep_open = nullptr) {
  const std::string path = make_temp_dir("results-view") + "/study.db";
  auto log = open_log(path);
  EXPECT_TRUE(log->add_participant("P01").ok());
  const auto session = log->begin_session({"P01", 1, "", "", ""}).value();
  int index = 1;
  for (const double t : {300.0, 100.0, 900.0, 400.0, 200.0}) {
    log_trial(*log, session, index++, {"direct", t, "{\"steps\": 50}"});
  }
  for (const double t : {150.0, 250.0}) log_trial(*log, session, index++, {"adaptive", t});
  EXPECT_TRUE(log->add_score(session, "direct", "nasa_tlx", "raw", 55.0).ok());
  if (keep_open != nullptr) *keep_open = std::move(log);
  return path;
}

bool is_color(QRgb pixel, const QColor& c, int tolerance) {
  return std::abs(qRed(pixel) - c.red()) + std::abs(qGreen(pixel) - c.green()) +
             std::abs(qBlue(pixel) - c.blue()) <=
         tolerance;
}

// The median line's row in column x of the image: the box's inside is the run of rows of
// the fill colour (outline rows blend into it at the edges: they are left out), the median
// the outline-coloured rows within it. -1 if there is no box.
double find_median_row(const QImage& image, int x) {
  int top = -1, bottom = -1;
  for (int y = 0; y < image.height(); ++y) {
    if (is_color(image.pixel(x, y), ui::group_fill_color(0), 12)) {
      if (top < 0) top = y;
      bottom = y;
    }
  }
  if (top < 0) return -1;
  double sum = 0;
  int n = 0;
  for (int y = top; y <= bottom; ++y) {
    if (is_color(image.pixel(x, y), ui::group_pen_color(0), 60)) sum += y, ++n;
  }
  return n > 0 ? sum / n : -1;
}

using ResultsView = UiTest;

TEST_F(ResultsView, BoxMedianIsDrawnAtItsHeightOnTheValueAxis) {
  ui::ResultsView view;
  ASSERT_TRUE(view.open_database(QString::fromStdString(make_study())))
      << view.last_error().toStdString();
  view.resize(1100, 800);
  view.show();
  QApplication::processEvents();
  QChartView* chart_view = view.chart_view(QStringLiteral("duration_s"));
  ASSERT_NE(chart_view, nullptr);
  const QImage image = chart_view->grab().toImage();
  QChart* chart = chart_view->chart();
  auto* box = qobject_cast<QBoxPlotSeries*>(chart->series().value(0));
  ASSERT_NE(box, nullptr);
  // The axis mapping of the medians 300 (direct, category 0) and 200 (adaptive, 1).
  for (const auto& [category, median] : {std::pair{0, 300.0}, std::pair{1, 200.0}}) {
    const QPointF scene = chart->mapToScene(chart->mapToPosition(QPointF(category, median), box));
    const QPoint at = chart_view->mapFromScene(scene);
    // A quarter box off the centre: the whisker's vertical line is not there.
    const QPointF right =
        chart->mapToScene(chart->mapToPosition(QPointF(category + 0.12, median), box));
    const int x = chart_view->mapFromScene(right).x();
    const double row = find_median_row(image, x);
    ASSERT_GE(row, 0) << "no box found in column " << x << " for category " << category;
    EXPECT_NEAR(row, at.y(), 2.0) << "category " << category << ": median drawn at row " << row
                                  << ", the axis puts " << median << " at " << at.y();
  }
}

TEST_F(ResultsView, ExportsPngSvgAndTheTableBehindThePlot) {
  ui::ResultsView view;
  ASSERT_TRUE(view.open_database(QString::fromStdString(make_study())));
  EXPECT_EQ(view.metric_keys(), QStringList({QStringLiteral("duration_s"), QStringLiteral("steps"),
                                             QStringLiteral("score:nasa_tlx.raw")}));
  view.resize(1100, 800);
  view.show();
  QApplication::processEvents();
  const QString dir = QString::fromStdString(make_temp_dir("results-export"));
  const QStringList written = view.export_all(dir);
  EXPECT_EQ(written.size(), 9);
  const QImage png(dir + QStringLiteral("/duration_s.png"));
  ASSERT_FALSE(png.isNull());
  EXPECT_EQ(png.size(), view.chart_view(QStringLiteral("duration_s"))->size());
  QSvgRenderer svg(dir + QStringLiteral("/duration_s.svg"));
  EXPECT_TRUE(svg.isValid());
  // Drawn in the plot's own pixel coordinates (its physical size depends on a dpi).
  EXPECT_EQ(svg.viewBox(),
            QRect(QPoint(0, 0), view.chart_view(QStringLiteral("duration_s"))->size()));
  EXPECT_TRUE(QFile::exists(dir + QStringLiteral("/score_nasa_tlx.raw.svg")));
  EXPECT_EQ(read_file(dir.toStdString() + "/duration_s.csv"),
            "metric,condition,group,n,median,q1,q3,whisker_low,whisker_high,outliers\n"
            "duration_s,direct,,5,300,200,400,100,400,900\n"
            "duration_s,adaptive,,2,200,175,225,150,250,\n");
  EXPECT_FALSE(view.export_png(QStringLiteral("mode_switches"), dir + QStringLiteral("/x.png")));
}

TEST_F(ResultsView, RedrawsWhenASessionLogsATrial) {
  std::unique_ptr<study::StudyLog> log;
  const std::string path = make_study(&log);
  ui::ResultsView view;
  view.set_poll_interval_ms(20);
  ASSERT_TRUE(view.open_database(QString::fromStdString(path)));
  auto median_of_adaptive = [&] {
    auto* box = qobject_cast<QBoxPlotSeries*>(
        view.chart_view(QStringLiteral("duration_s"))->chart()->series().value(0));
    return box->boxSets().value(1)->at(QBoxSet::Median);
  };
  EXPECT_DOUBLE_EQ(median_of_adaptive(), 200.0);
  const auto session = log->begin_session({"P01", 1, "", "", ""});
  ASSERT_TRUE(session.ok());
  log_trial(*log, *session, 1, {"adaptive", 650.0});  // 150, 250, 650: median 250
  EXPECT_TRUE(QTest::qWaitFor([&] { return view.results().completed_trials == 8; }, 5000));
  EXPECT_DOUBLE_EQ(median_of_adaptive(), 250.0);
}

TEST_F(ResultsView, GroupsGetBoxesSideBySideInEachCondition) {
  const std::string path = make_temp_dir("results-view") + "/study.db";
  {
    auto log = open_log(path);
    ASSERT_TRUE(log->add_participant("B1", "beginner").ok());
    ASSERT_TRUE(log->add_participant("E1", "expert").ok());
    for (const char* p : {"B1", "E1"}) {
      const auto session = log->begin_session({p, 1, "", "", ""}).value();
      const double base = p[0] == 'B' ? 500 : 250;
      int index = 1;
      for (const char* c : {"direct", "adaptive"}) {
        for (const double d : {0.0, 10.0, 20.0}) {
          log_trial(*log, session, index++, {c, (c[0] == 'd' ? base : base / 2) + d});
        }
      }
    }
  }
  ui::ResultsView view;
  ASSERT_TRUE(view.open_database(QString::fromStdString(path)));
  QChart* chart = view.chart_view(QStringLiteral("duration_s"))->chart();
  std::vector<QBoxPlotSeries*> boxes;
  for (QAbstractSeries* s : chart->series()) {
    if (auto* b = qobject_cast<QBoxPlotSeries*>(s)) boxes.push_back(b);
  }
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0]->name(), QStringLiteral("beginner"));
  EXPECT_EQ(boxes[1]->name(), QStringLiteral("expert"));
  // Categories in the protocol's order (direct before adaptive), one box per group each.
  EXPECT_EQ(boxes[0]->boxSets().value(0)->label(), QStringLiteral("direct"));
  EXPECT_DOUBLE_EQ(boxes[0]->boxSets().value(0)->at(QBoxSet::Median), 510.0);
  EXPECT_DOUBLE_EQ(boxes[1]->boxSets().value(0)->at(QBoxSet::Median), 260.0);
  EXPECT_DOUBLE_EQ(boxes[0]->boxSets().value(1)->at(QBoxSet::Median), 260.0);
  EXPECT_DOUBLE_EQ(boxes[1]->boxSets().value(1)->at(QBoxSet::Median), 135.0);
  EXPECT_TRUE(chart->legend()->isVisible());
}

TEST_F(ResultsView, RefusesAFileThatIsNotAStudyDatabase) {
  const std::string dir = make_temp_dir("results-view");
  write_file(dir + "/notes.db", "not sqlite");
  ui::ResultsView view;
  EXPECT_FALSE(view.open_database(QString::fromStdString(dir + "/notes.db")));
  EXPECT_EQ(view.last_error().toStdString(), dir + "/notes.db: not a study database");
  EXPECT_TRUE(view.metric_keys().isEmpty());
}

// A trial of 101 samples over 1 s: TCP z from 0.2 m to 0.3 m, one channel, two joints.
std::string make_trial_with_samples() {
  const std::string path = make_temp_dir("results-player") + "/study.db";
  auto log = open_log(path);
  EXPECT_TRUE(log->add_participant("P07", "expert").ok());
  const auto session = log->begin_session({"P07", 1, "", "", ""}).value();
  const auto trial = log->begin_trial(session, {"sa", 1, 1, false}, {"beta"}).value();
  for (int k = 0; k <= 100; ++k) {
    study::TickSample s;
    s.step = k;
    s.t_s = 0.01 * k;
    s.joints = 2;
    s.q_rad = {0.01 * k, -0.5};
    s.p_WT_m = {0.4, 0.0, 0.2 + 0.001 * k};
    s.channels = 1;
    s.channel = {1.0 - 0.005 * k};
    log->push_sample(s);
  }
  study::TrialResult r;
  r.duration_s = 1.0;
  EXPECT_TRUE(log->end_trial(trial, r).ok());
  return path;
}

TEST_F(ResultsView, PlayerPlaysScrubsAndPausesALoggedTrial) {
  ui::ResultsView view;
  ASSERT_TRUE(view.open_database(QString::fromStdString(make_trial_with_samples())));
  ui::TrialPlayer& player = *view.player();
  auto* participant = player.findChild<QComboBox*>(QStringLiteral("player.participant"));
  ASSERT_NE(participant, nullptr);
  EXPECT_EQ(participant->currentText(), QStringLiteral("P07"));
  ASSERT_EQ(player.samples().size(), 101u);
  EXPECT_DOUBLE_EQ(player.duration_s(), 1.0);
  std::vector<double> pose;
  QObject::connect(&player, &ui::TrialPlayer::pose_changed,
                   [&](const std::vector<double>& q) { pose = q; });
  player.seek(0.5);
  ASSERT_EQ(pose.size(), 2u);
  EXPECT_NEAR(pose[0], 0.5, 1e-12);  // the sample logged at 0.5 s
  // x4: a quarter second of wall time is one second of trial, which ends it.
  player.set_speed(4.0);
  player.seek(0.0);
  player.play();
  EXPECT_TRUE(player.playing());
  player.advance(0.1);
  EXPECT_NEAR(player.time_s(), 0.4, 1e-9);
  player.set_speed(0.25);
  player.advance(0.4);
  EXPECT_NEAR(player.time_s(), 0.5, 1e-9);
  player.pause();
  EXPECT_FALSE(player.playing());
  player.play();
  player.set_speed(4.0);
  player.advance(1.0);
  EXPECT_DOUBLE_EQ(player.time_s(), 1.0);
  EXPECT_FALSE(player.playing());  // stopped at the end
  // The plot shows the logged series and the cursor at the current time.
  QChart* chart = player.chart_view()->chart();
  QStringList names;
  for (QAbstractSeries* s : chart->series()) names << s->name();
  EXPECT_EQ(names, QStringList({QStringLiteral("p_WT_x_m"), QStringLiteral("p_WT_y_m"),
                                QStringLiteral("p_WT_z_m"), QStringLiteral("beta"),
                                QStringLiteral("now")}));
  auto* cursor = qobject_cast<QLineSeries*>(chart->series().back());
  ASSERT_EQ(cursor->count(), 2);
  EXPECT_DOUBLE_EQ(cursor->at(0).x(), 1.0);
  // The real timer drives it too.
  player.seek(0.0);
  player.play();
  EXPECT_TRUE(QTest::qWaitFor([&] { return player.time_s() > 0.1; }, 5000));
  player.pause();
}

TEST_F(ResultsView, ViewMenuOpensOneResultsWindow) {
  ui::MainWindow& w = make_window();
  auto* open = w.findChild<QAction*>(QStringLiteral("action.view.results"));
  ASSERT_NE(open, nullptr);
  EXPECT_TRUE(open->shortcut().isEmpty());  // none to collide with teleoperation keys
  open->trigger();
  open->trigger();
  const auto views = w.findChildren<ui::ResultsView*>();
  ASSERT_EQ(views.size(), 1);
  EXPECT_TRUE(views[0]->isVisible());
  EXPECT_TRUE(views[0]->isWindow());
  views[0]->close();
}

}  // namespace
}  // namespace scs::test
