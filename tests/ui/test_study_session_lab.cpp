// A study session in the lab, around the trial itself: quitting the studio mid-session
// asks first and leaves the session interrupted, so the next start offers to resume it as
// after a crash; while a session runs the experimenter's window does not change the task
// (a state jump, another template), and the participant's keys drive the robot wherever
// the focus is in the experimenter's window, while the experimenter's shortcuts still work.
#include <gmock/gmock.h>
#include <sqlite3.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTest>
#include <chrono>
#include <functional>
#include <thread>

#include "support/db_rows.h"
#include "support/live_study_fixture.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/live_study.h"
#include "ui/participant_window.h"
#include "ui/study_dock.h"
#include "ui/task_dock.h"
#include "ui/template_editor_dock.h"

namespace scs::test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kLab = R"(id: lab
title: One condition, two trials
design: within
order: fixed
trials_per_condition: 2
conditions:
  - id: by_hand
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: false}
    task: {kind: template_goal, time_limit_s: 60}
    instructions: Drive towards the bottle.
)";

class StudySessionLab : public LiveStudyUiTest {
 protected:
  // A new study for P01, the session started and its first trial running.
  void start_first_trial(ui::MainWindow& w, const std::string& dir) {
    write_file(dir + "/lab.yaml", kLab);
    ui::StudyDock& dock = w.study_dock();
    ASSERT_TRUE(dock.new_study(QString::fromStdString(dir + "/lab.yaml"),
                               QString::fromStdString(dir + "/lab.db")));
    dock.set_participant(QStringLiteral("P01"));
    QTest::mouseClick(button(w, "study.start"), Qt::LeftButton);
    ASSERT_NE(dock.live(), nullptr) << (errors_.empty() ? "" : errors_[0].text.toStdString());
    ui::ParticipantWindow& p = dock.participant_window();
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("instructions"); }));
    QTest::mouseClick(button(w, "study.start"), Qt::LeftButton);
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
    run_wall_ms(w, 50);
  }
};

TEST_F(StudySessionLab, QuittingMidSessionAsksLeavesItInterruptedAndTheNextStartOffersResume) {
  const std::string dir = make_temp_dir("study-quit");
  const std::string db = dir + "/lab.db";
  ui::MainWindow& w = make_window();
  ASSERT_NO_FATAL_FAILURE(start_first_trial(w, dir));
  ui::StudyDock& dock = w.study_dock();

  // "No": the window stays and the trial runs on.
  std::vector<QString> asked;
  bool quit = false;
  dock.set_asker([&](const QString&, const QString& text) {
    asked.push_back(text);
    return quit;
  });
  EXPECT_FALSE(w.close());
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_THAT(asked[0].toStdString(),
              testing::StartsWith("A session is running — quit and keep it resumable?"));
  ASSERT_NE(dock.live(), nullptr);
  EXPECT_TRUE(dock.live()->running());
  EXPECT_EQ(dock.participant_window().page(), QStringLiteral("trial"));

  // "Yes": the session and its running trial are left interrupted, as after a crash.
  quit = true;
  EXPECT_TRUE(w.close());
  EXPECT_EQ(asked.size(), 2u);
  EXPECT_EQ(dock.live(), nullptr);
  EXPECT_FALSE(dock.participant_window().isVisible()) << "the participant's window closes too";
  EXPECT_THAT(db_rows(db, "SELECT status, ended_utc FROM sessions"),
              ElementsAre("interrupted|NULL"));
  EXPECT_THAT(db_rows(db, "SELECT trial_index, attempt, status FROM trials ORDER BY trial_id"),
              ElementsAre("1|1|interrupted"));

  // The next start: the resume question for it, and resuming runs the cut trial again.
  ui::MainWindow& next = make_window();
  ui::StudyDock& again = next.study_dock();
  std::vector<QString> resume;
  again.set_asker([&](const QString&, const QString& text) {
    resume.push_back(text);
    return true;
  });
  ASSERT_TRUE(again.check_interrupted()) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ASSERT_EQ(resume.size(), 1u);
  EXPECT_EQ(resume[0].toStdString(),
            "Session P01 of study lab was interrupted at condition 1, trial 1 — resume?");
  ui::ParticipantWindow& p = again.participant_window();
  ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("instructions"); }));
  QTest::mouseClick(button(next, "study.start"), Qt::LeftButton);
  ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
  EXPECT_EQ(again.live()->progress().trial, 1);
  EXPECT_THAT(db_rows(db, "SELECT trial_index, attempt, status FROM trials ORDER BY trial_id"),
              ElementsAre("1|1|interrupted", "1|2|running"));
  EXPECT_THAT(db_rows(db, "SELECT status FROM sessions"), ElementsAre("running"));
}

TEST_F(StudySessionLab, DuringATrialTheExperimentersWindowDoesNotChangeTheTask) {
  const std::string dir = make_temp_dir("study-block");
  ui::MainWindow& w = make_window();
  // The studio's own template, chosen before the study (on the robot and scene the trial
  // uses, so the trial loads neither again): it must stay as it is.
  ASSERT_TRUE(w.load_scene(QStringLiteral("table")));
  ASSERT_TRUE(w.load_robot(QStringLiteral("panda")));
  const int grasp = w.task_dock().template_combo()->findData(QStringLiteral("grasp"));
  ASSERT_GT(grasp, 0);
  w.task_dock().select_template(grasp);
  w.choose_template(grasp, QStringLiteral("grasp"));
  ASSERT_NE(w.template_source(), nullptr);
  const TemplateCommandSource* before = w.template_source().get();
  ASSERT_NO_FATAL_FAILURE(start_first_trial(w, dir));
  ASSERT_TRUE(w.study_dock().session_running());

  Q_EMIT w.task_dock().jump_requested(QStringLiteral("approach"), false);
  EXPECT_THAT(w.statusBar()->currentMessage().toStdString(),
              testing::StartsWith("A state jump is blocked while a study session runs"));
  Q_EMIT w.task_dock().jump_requested(QStringLiteral("approach"), true);
  EXPECT_THAT(w.statusBar()->currentMessage().toStdString(),
              testing::StartsWith("Run From Here is blocked while a study session runs"));
  EXPECT_THAT(w.log_text().toStdString(), testing::Not(HasSubstr("Jump to state")));
  EXPECT_THAT(w.log_text().toStdString(), testing::Not(HasSubstr("Run the automaton from")));

  w.choose_template(0, QString());
  EXPECT_EQ(w.template_source().get(), before) << "the template stays";
  EXPECT_EQ(w.task_dock().template_combo()->currentIndex(), grasp);
  EXPECT_THAT(w.statusBar()->currentMessage().toStdString(),
              testing::StartsWith("Changing the template is blocked"));
  EXPECT_FALSE(w.template_editor().apply_action()->isEnabled());
}

TEST_F(StudySessionLab, TheParticipantsKeysDriveWhereverTheExperimentersFocusIs) {
  const std::string dir = make_temp_dir("study-keys");
  ui::MainWindow& w = make_window();
  w.show();
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  ASSERT_NO_FATAL_FAILURE(start_first_trial(w, dir));
  // The experimenter clicked Pause's neighbour: the focus is on a console button.
  QPushButton* repeat = button(w, "study.repeat");
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  repeat->setFocus(Qt::MouseFocusReason);
  ASSERT_TRUE(repeat->hasFocus());
  QTest::keyPress(repeat, Qt::Key_W);
  EXPECT_THAT(w.keyboard().pressed(), ElementsAre("W")) << "the key reached the robot";
  QTest::keyRelease(repeat, Qt::Key_W);
  EXPECT_THAT(w.keyboard().pressed(), ElementsAre());
  // Space would have pressed the button: it is the participant's key now.
  bool clicked = false;
  QObject::connect(repeat, &QPushButton::clicked, [&] { clicked = true; });
  QTest::keyClick(repeat, Qt::Key_Space);
  EXPECT_FALSE(clicked);
  // A text field keeps its keys: the experimenter types a note.
  auto* note = w.findChild<QLineEdit*>(QStringLiteral("study.note"));
  note->setFocus(Qt::MouseFocusReason);
  QTest::keyClicks(note, QStringLiteral("wd"));
  EXPECT_EQ(note->text(), QStringLiteral("wd"));
  EXPECT_THAT(w.keyboard().pressed(), ElementsAre());
  // The experimenter's shortcut still works from the focused button.
  repeat->setFocus(Qt::MouseFocusReason);
  QTest::keyClick(repeat, Qt::Key_P, Qt::ControlModifier | Qt::AltModifier);
  EXPECT_EQ(button(w, "study.pause")->text(), QStringLiteral("Resume"));
}

}  // namespace
}  // namespace scs::test
