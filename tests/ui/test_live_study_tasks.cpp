// The shelf and reach-and-grasp tasks run live through the GUI, as the experimenter and
// the participant run them: a reach trial with adaptive arbitration (discrete presses on
// the keyboard) and a shelf trial with adaptive DoF control (the mode key and the stick
// keys), each driven with key events on the participant window until its time limit; the
// study database then holds each trial with its task's metrics, and `scstudio replay`
// replays each from its input recording to the logged final state, bit for bit.
#include <gmock/gmock.h>
#include <sqlite3.h>

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTest>
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/study/trial_replay.h"
#include "render/hud_overlay.h"
#include "support/db_rows.h"
#include "support/live_study_fixture.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/live_study.h"
#include "ui/main_window.h"
#include "ui/participant_window.h"
#include "ui/smart_glasses_panel.h"
#include "ui/study_dock.h"
#include "ui/task_dock.h"

namespace scs::test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kTasks = R"(id: gui-tasks
title: The shelf and reach tasks through the GUI
design: within
order: fixed
trials_per_condition: 1
conditions:
  - id: reach
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 3}
    instructions: Move the hand to the highlighted cube.
  - id: shelf
    robot: jaco
    scene: shelf
    control: {scheme: adaptive_dof}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 3}
    instructions: Put the can into the basket.
)";

class LiveStudyTasks : public LiveStudyUiTest {
 protected:
  void tap(QWidget* view, Qt::Key key, ui::MainWindow& w) {
    QTest::keyPress(view, key);
    run_wall_ms(w, 60);
    QTest::keyRelease(view, key);
    run_wall_ms(w, 300);
  }
};

TEST_F(LiveStudyTasks, ReachAndShelfTrialsRunLiveJudgedLoggedAndReplayable) {
  const std::string dir = make_temp_dir("live-tasks");
  const std::string db = dir + "/tasks.db";
  write_file(dir + "/tasks.yaml", kTasks);
  ui::MainWindow& w = make_window();
  ui::StudyDock& dock = w.study_dock();
  ASSERT_TRUE(
      dock.new_study(QString::fromStdString(dir + "/tasks.yaml"), QString::fromStdString(db)));
  QTest::keyClicks(w.findChild<QLineEdit*>(QStringLiteral("study.participant")),
                   QStringLiteral("P01"));
  QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("study.start")), Qt::LeftButton);
  ASSERT_NE(dock.live(), nullptr) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ui::ParticipantWindow& p = dock.participant_window();
  QWidget* view = p.view_widget();

  const std::function<void()> drive[] = {
      [&] {
        // Discrete presses towards the goal: +x, then +z twice.
        tap(view, Qt::Key_W, w);
        tap(view, Qt::Key_R, w);
        tap(view, Qt::Key_R, w);
      },
      [&] {
        // Two presses of the mode key, then the stick on the chosen mode.
        tap(view, Qt::Key_Tab, w);
        tap(view, Qt::Key_Tab, w);
        QTest::keyPress(view, Qt::Key_W);
        run_wall_ms(w, 500);
        QTest::keyRelease(view, Qt::Key_W);
      },
  };
  for (const auto& d : drive) {
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("instructions"); }));
    QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("study.start")), Qt::LeftButton);
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
    // Keys count from the trial's first tick (the runner's reset applied): before it, the
    // loop of the last trial holds still and its presses go nowhere.
    for (int i = 0; i < 200 && !(dock.live()->trial() && dock.live()->trial()->status().started);
         ++i) {
      run_wall_ms(w, 5);
      QApplication::processEvents(QEventLoop::AllEvents, 5);
    }
    ASSERT_TRUE(dock.live()->trial() && dock.live()->trial()->status().started);
    d();
    ASSERT_TRUE(drive_until_trial_ends(w, dock, 10.0))
        << w.findChild<QLabel*>(QStringLiteral("study.last_trial"))->text().toStdString();
  }
  ASSERT_TRUE(pump([&] { return !dock.live()->running(); }));

  // Each trial is in the database, judged by its task's judge, with its task's metrics.
  EXPECT_THAT(db_rows(db,
                      "SELECT condition_id, status, success, ROUND(duration_s, 3) FROM trials "
                      "ORDER BY trial_id"),
              ElementsAre("reach|completed|0|3.0", "shelf|completed|0|3.0"));
  const auto failures = db_rows(db, "SELECT detail FROM events WHERE kind = 'failure'");
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_THAT(failures[0], HasSubstr("time limit of the run reached at '"));
  EXPECT_EQ(failures[1], "timeout at 'retrieving shelf_can'");
  const auto metrics = db_rows(db, "SELECT metrics_json FROM trials ORDER BY trial_id");
  ASSERT_EQ(metrics.size(), 2u);
  const nlohmann::json reach = nlohmann::json::parse(metrics[0]);
  EXPECT_EQ(reach.at("steps").get<int>(), 3) << metrics[0];
  EXPECT_EQ(reach.at("goals_grasped").get<int>(), 0);
  EXPECT_TRUE(reach.contains("intervention_share"));
  EXPECT_TRUE(reach.contains("peak_contact_force_10ms_N"));
  const nlohmann::json shelf = nlohmann::json::parse(metrics[1]);
  // Two presses of the mode key are two selection gestures; driving the mode they chose
  // is one mode switch (core/adaptive_dof/dof_modes.h counts them so).
  EXPECT_EQ(shelf.at("selection_gestures").get<int>(), 2) << metrics[1];
  EXPECT_EQ(shelf.at("mode_switches").get<int>(), 1) << metrics[1];
  EXPECT_EQ(shelf.at("objects_placed").get<int>(), 0);
  EXPECT_TRUE(shelf.contains("peak_contact_force_N"));
  EXPECT_THAT(db_rows(db, "SELECT COUNT(*) FROM events WHERE kind = 'mode_switch'"),
              ElementsAre("1"));

  // The recordings hold the person's input, and replay it to the logged end, bit for bit.
  for (int n = 1; n <= 2; ++n) {
    SCOPED_TRACE(n);
    const Expected<study::ReplayResult> r = study::replay_trial(db, "P01", n);
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_GT(r->recorded_ticks, 2900);
    EXPECT_TRUE(r->match()) << "logged " << r->logged_final_state << "\nreplayed "
                            << r->replayed_final_state;
  }
}

constexpr const char* kHud = R"(id: gui-hud
title: The participant's glasses during live trials
design: within
order: fixed
trials_per_condition: 1
conditions:
  - id: shelf
    robot: jaco
    scene: shelf
    control: {scheme: adaptive_dof}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 1}
  - id: reach_hud
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive, hud: true}
    task: {kind: reach_grasp, time_limit_s: 1}
  - id: reach
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 1}
)";

TEST_F(LiveStudyTasks, TheParticipantsHudShowsTheTrialsControllerWhereTheConditionUsesIt) {
  const std::string dir = make_temp_dir("live-hud");
  const std::string db = dir + "/hud.db";
  write_file(dir + "/hud.yaml", kHud);
  ui::MainWindow& w = make_window();
  ui::StudyDock& dock = w.study_dock();
  ASSERT_TRUE(
      dock.new_study(QString::fromStdString(dir + "/hud.yaml"), QString::fromStdString(db)));
  QTest::keyClicks(w.findChild<QLineEdit*>(QStringLiteral("study.participant")),
                   QStringLiteral("P01"));
  QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("study.start")), Qt::LeftButton);
  ASSERT_NE(dock.live(), nullptr) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ui::ParticipantWindow& p = dock.participant_window();
  QWidget* view = p.view_widget();
  const auto start_trial = [&] {
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("instructions"); }));
    QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("study.start")), Qt::LeftButton);
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
    for (int i = 0; i < 200 && !(dock.live()->trial() && dock.live()->trial()->status().started);
         ++i) {
      run_wall_ms(w, 5);
      QApplication::processEvents(QEventLoop::AllEvents, 5);
    }
    ASSERT_TRUE(dock.live()->trial() && dock.live()->trial()->status().started);
    run_wall_ms(w, 100);
    p.display_tick();
  };

  // Adaptive DoF: the glasses show the controlled DoF; the mode key puts the cardinal
  // modes on them, one of them driven.
  start_trial();
  EXPECT_TRUE(p.hud_shown());
  EXPECT_EQ(render::hud_status_text(p.hud().state()), QStringLiteral("ADAPTIVE"));
  tap(view, Qt::Key_Tab, w);
  p.display_tick();
  EXPECT_EQ(render::hud_status_text(p.hud().state()), QStringLiteral("FALLBACK"));
  EXPECT_GE(p.hud().state().active_mode, 0);
  EXPECT_FALSE(p.hud().state().current_E.empty());
  EXPECT_FALSE(render::hud_mode_labels(p.hud().state()).isEmpty());
  EXPECT_EQ(p.hud().state().selection_gestures, 1);
  ASSERT_TRUE(drive_until_trial_ends(w, dock, 5.0));
  EXPECT_TRUE(p.hud().state().current_E.empty()) << "the glasses are cleared after the trial";

  // Arbitration with the HUD asked for: the goal the controller pursues, in its colour.
  start_trial();
  EXPECT_TRUE(p.hud_shown());
  const std::string state = dock.live()->trial()->status().state;  // "goal <name>"
  ASSERT_THAT(state, HasSubstr("goal "));
  EXPECT_EQ(p.hud().state().goal.toStdString(), state.substr(5));
  EXPECT_EQ(render::hud_status_text(p.hud().state()), QStringLiteral("GOAL"));
  ASSERT_TRUE(drive_until_trial_ends(w, dock, 5.0));

  // Arbitration as its paper runs it: no HUD at all.
  start_trial();
  EXPECT_FALSE(p.hud_shown());
  EXPECT_TRUE(p.hud().isHidden());
  EXPECT_TRUE(p.hud().state().goal.isEmpty());
  EXPECT_TRUE(p.hud().state().current_E.empty());
  ASSERT_TRUE(drive_until_trial_ends(w, dock, 5.0));
  ASSERT_TRUE(pump([&] { return !dock.live()->running(); }));
}

constexpr const char* kTemplate = R"(id: gui-template
title: A template trial through the GUI
design: within
order: fixed
trials_per_condition: 1
conditions:
  - id: grasp
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: true}
    task: {kind: template_goal, time_limit_s: 3}
)";

TEST_F(LiveStudyTasks, ATemplateTrialRecordsThePersonsInputAndReplaysBitForBit) {
  const std::string dir = make_temp_dir("live-template");
  const std::string db = dir + "/template.db";
  write_file(dir + "/template.yaml", kTemplate);
  ui::MainWindow& w = make_window();
  ui::StudyDock& dock = w.study_dock();
  ASSERT_TRUE(
      dock.new_study(QString::fromStdString(dir + "/template.yaml"), QString::fromStdString(db)));
  QTest::keyClicks(w.findChild<QLineEdit*>(QStringLiteral("study.participant")),
                   QStringLiteral("P01"));
  QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("study.start")), Qt::LeftButton);
  ASSERT_NE(dock.live(), nullptr) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ui::ParticipantWindow& p = dock.participant_window();
  QWidget* view = p.view_widget();
  ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("instructions"); }));
  QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("study.start")), Qt::LeftButton);
  ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
  for (int i = 0; i < 200 && !(dock.live()->trial() && dock.live()->trial()->status().started);
       ++i) {
    run_wall_ms(w, 5);
    QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  ASSERT_TRUE(dock.live()->trial() && dock.live()->trial()->status().started);
  // The stick, the gripper, the automaton on and off again, the stick and the gripper.
  QTest::keyPress(view, Qt::Key_W);
  run_wall_ms(w, 300);
  QTest::keyRelease(view, Qt::Key_W);
  // Meanwhile the Task dock shows the trial's template (the studio runs none), read-only.
  dock.refresh();
  w.task_dock().refresh();
  EXPECT_NE(w.task_dock().status_label()->text(),
            QStringLiteral("Direct teleoperation: no template."));
  EXPECT_FALSE(w.task_dock().status_label()->text().isEmpty());
  EXPECT_TRUE(w.task_dock().read_only());
  EXPECT_FALSE(w.task_dock().template_combo()->isEnabled());
  EXPECT_FALSE(w.task_dock().jump_button()->isEnabled());
  tap(view, Qt::Key_C, w);
  tap(view, Qt::Key_T, w);
  tap(view, Qt::Key_T, w);
  QTest::keyPress(view, Qt::Key_D);
  run_wall_ms(w, 200);
  QTest::keyRelease(view, Qt::Key_D);
  tap(view, Qt::Key_O, w);
  ASSERT_TRUE(drive_until_trial_ends(w, dock, 10.0))
      << w.findChild<QLabel*>(QStringLiteral("study.last_trial"))->text().toStdString();
  ASSERT_TRUE(pump([&] { return !dock.live()->running(); }));
  ASSERT_TRUE(pump([&] { return !w.task_dock().read_only(); }));
  w.task_dock().refresh();
  EXPECT_EQ(w.task_dock().status_label()->text(),
            QStringLiteral("Direct teleoperation: no template."));
  EXPECT_TRUE(w.task_dock().template_combo()->isEnabled());

  // The recording is the person's input in the template format: the stick, the gripper
  // buttons, the autonomy presses.
  const auto recording = db_rows(db, "SELECT input_recording FROM trials");
  ASSERT_EQ(recording.size(), 1u);
  EXPECT_THAT(recording[0], HasSubstr(R"("command":"template")"));
  EXPECT_THAT(recording[0], HasSubstr(R"("buttons":["gripper_close","gripper_open"])"));
  EXPECT_THAT(recording[0], HasSubstr(R"("event":"autonomy_on")"));
  EXPECT_THAT(recording[0], HasSubstr(R"("event":"autonomy_off")"));
  EXPECT_THAT(recording[0], HasSubstr(R"("buttons":"10")"));
  EXPECT_THAT(recording[0], HasSubstr(R"("buttons":"01")"));
  EXPECT_THAT(db_rows(db, "SELECT COUNT(*) FROM events WHERE kind = 'autonomy_on'"),
              ElementsAre("1"));

  const Expected<study::ReplayResult> r = study::replay_trial(db, "P01", 1);
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_GT(r->recorded_ticks, 2900);
  EXPECT_TRUE(r->match()) << "logged " << r->logged_final_state << "\nreplayed "
                          << r->replayed_final_state;
}

}  // namespace
}  // namespace scs::test
