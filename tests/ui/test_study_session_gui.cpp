// A whole study session run through the GUI, as an experimenter and a participant do it:
// the participant is entered in the Study dock, the session started, each trial driven
// with key events on the participant window until it succeeds or times out, the
// questionnaires answered by clicking, the session finished; then the study database holds
// the trials, answers and scores, and the export says the same. And the start-up after a
// crash: a real `scstudio study run` child process killed with SIGKILL mid-trial, the
// resume question for its session, and the resumed session continuing at the trial that
// was interrupted.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QAbstractButton>
#include <QApplication>
#include <QButtonGroup>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSettings>
#include <QStyle>
#include <QStyleOptionButton>
#include <QTest>
#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "core/study/study_export.h"
#include "support/db_rows.h"
#include "support/live_study_fixture.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/live_study.h"
#include "ui/participant_window.h"
#include "ui/questionnaire_form.h"
#include "ui/study_dock.h"

namespace scs::test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Two conditions, one trial each: the automaton grasps once the participant hands over
// (success); by hand, two seconds are too short to grasp (the time limit ends it).
constexpr const char* kTwo = R"(id: gui-two
title: Two conditions through the GUI
design: within
order: fixed
trials_per_condition: 1
conditions:
  - id: automaton
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: true}
    task: {kind: template_goal, time_limit_s: 60}
    instructions: Press T and let the robot grasp the bottle.
    questionnaires: [nasa_tlx]
  - id: by_hand
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: false}
    task: {kind: template_goal, time_limit_s: 2}
    instructions: Drive towards the bottle.
    questionnaires: [nasa_tlx]
)";

class StudySessionGui : public LiveStudyUiTest {
 protected:
};

// Answers the form by clicking, as a participant does: every answer control it shows,
// then its submit; returns the answers it had before the submit.
std::map<std::string, std::string> answer_by_clicking(ui::QuestionnaireForm& form);

TEST_F(StudySessionGui, ATwoConditionProtocolRunsThroughTheGuiIntoTheDatabaseAndTheExport) {
  const std::string dir = make_temp_dir("study-gui");
  const std::string db = dir + "/two.db";
  write_file(dir + "/two.yaml", kTwo);
  ui::MainWindow& w = make_window();
  ui::StudyDock& dock = w.study_dock();
  ASSERT_TRUE(
      dock.new_study(QString::fromStdString(dir + "/two.yaml"), QString::fromStdString(db)));
  QTest::keyClicks(w.findChild<QLineEdit*>(QStringLiteral("study.participant")),
                   QStringLiteral("P01"));
  QTest::keyClicks(w.findChild<QLineEdit*>(QStringLiteral("study.group")), QStringLiteral("A"));
  EXPECT_EQ(w.findChild<QLabel*>(QStringLiteral("study.order"))->text(),
            QStringLiteral("P1: automaton → by_hand"));
  QTest::mouseClick(button(w, "study.start"), Qt::LeftButton);
  ASSERT_NE(dock.live(), nullptr) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ui::ParticipantWindow& p = dock.participant_window();
  EXPECT_TRUE(p.isVisible()) << "the participant's screen opens with the session";

  std::vector<std::map<std::string, std::string>> given;
  const struct {
    const char* instructions;
    std::function<void()> drive;
  } conditions[] = {
      {"Press T and let the robot grasp the bottle.",
       [&] {
         // The participant hands over to the automaton with the autonomy key.
         run_wall_ms(w, 200);
         QTest::keyPress(p.view_widget(), Qt::Key_T);
         run_wall_ms(w, 60);
         QTest::keyRelease(p.view_widget(), Qt::Key_T);
         ASSERT_TRUE(drive_until_trial_ends(w, dock, 60.0));
       }},
      {"Drive towards the bottle.",
       [&] {
         QTest::keyPress(p.view_widget(), Qt::Key_W);
         ASSERT_TRUE(drive_until_trial_ends(w, dock, 3.0));
         QTest::keyRelease(p.view_widget(), Qt::Key_W);
       }},
  };
  for (const auto& c : conditions) {
    SCOPED_TRACE(c.instructions);
    // The condition's instructions wait for the experimenter's start.
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("instructions"); }));
    EXPECT_EQ(p.message_text(), QString::fromLatin1(c.instructions));
    QTest::mouseClick(button(w, "study.start"), Qt::LeftButton);
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
    c.drive();
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("questionnaire"); }));
    ASSERT_NE(p.form(), nullptr);
    given.push_back(answer_by_clicking(*p.form()));
    ASSERT_EQ(given.back().size(), 6u)
        << "the six NASA-TLX subscales; last trial: "
        << w.findChild<QLabel*>(QStringLiteral("study.last_trial"))->text().toStdString();
  }
  ASSERT_TRUE(pump([&] { return !dock.live()->running(); }));
  ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("thanks"); }));
  EXPECT_THAT(w.findChild<QLabel*>(QStringLiteral("study.last_trial"))->text().toStdString(),
              HasSubstr("time limit in grasp/"));

  // What was done is in the database.
  EXPECT_THAT(db_rows(db, "SELECT participant_id, group_name FROM participants"),
              ElementsAre("P01|A"));
  EXPECT_THAT(db_rows(db, "SELECT status FROM sessions"), ElementsAre("completed"));
  const auto trials = db_rows(db,
                              "SELECT condition_id, status, success, duration_s < 60, "
                              "samples_logged > 0 FROM trials ORDER BY trial_id");
  EXPECT_THAT(trials, ElementsAre("automaton|completed|1|1|1", "by_hand|completed|0|1|1"));
  EXPECT_THAT(db_rows(db, "SELECT ROUND(duration_s, 3) FROM trials WHERE condition_id = 'by_hand'"),
              ElementsAre("2.0"));
  EXPECT_THAT(db_rows(db, "SELECT detail FROM events WHERE kind = 'failure'"),
              ElementsAre(testing::StartsWith("time limit in grasp/")));
  EXPECT_THAT(db_rows(db, "SELECT COUNT(*) FROM events WHERE kind = 'autonomy_on'"),
              ElementsAre("1"));
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string where = k == 0 ? "automaton" : "by_hand";
    std::vector<std::string> expected;
    for (const auto& [item, value] : given[k]) expected.push_back(item + "|" + value);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(db_rows(db, "SELECT item, value FROM questionnaire_items WHERE condition_id = '" +
                              where + "' ORDER BY item"),
              expected);
  }
  EXPECT_THAT(db_rows(db,
                      "SELECT condition_id, questionnaire, scale FROM questionnaire_scores ORDER "
                      "BY rowid"),
              testing::Contains(HasSubstr("automaton|nasa_tlx|")));
  EXPECT_THAT(db_rows(db, "SELECT COUNT(DISTINCT condition_id) FROM questionnaire_scores"),
              ElementsAre("2"));

  // The export says the same.
  const Expected<study::ExportSummary> exported = study::export_study(db, dir + "/export");
  ASSERT_TRUE(exported) << exported.error().str();
  std::istringstream csv(read_file(dir + "/export/trials.csv"));
  std::string line;
  std::getline(csv, line);  // header
  std::vector<std::string> exported_trials;
  while (std::getline(csv, line)) exported_trials.push_back(line);
  ASSERT_EQ(exported_trials.size(), 2u);
  EXPECT_THAT(exported_trials[0], HasSubstr(",P01,automaton,1,1,"));
  EXPECT_THAT(exported_trials[0], HasSubstr(",completed,"));
  EXPECT_THAT(exported_trials[1], HasSubstr(",P01,by_hand,2,1,"));
  const std::string items = read_file(dir + "/export/questionnaire_items.csv");
  for (const auto& answers : given) {
    for (const auto& [item, value] : answers) {
      EXPECT_THAT(items, HasSubstr("," + item + "," + value + ",")) << item;
    }
  }
}

// --- resume after a crash ---------------------------------------------------------------

// Two template conditions the scripted hand user drives headless, short trials.
constexpr const char* kCrash = R"(id: crash
title: Killed mid-trial
design: within
order: fixed
trials_per_condition: 2
conditions:
  - id: by_hand
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: false}
    task: {kind: template_goal, time_limit_s: 3}
    questionnaires: [nasa_tlx]
  - id: automaton
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: true}
    task: {kind: template_goal, time_limit_s: 3}
    questionnaires: [nasa_tlx]
)";

pid_t spawn(const std::vector<std::string>& args, const std::string& log_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<std::string> copy = args;
    std::string bin = SCSTUDIO_BINARY;
    std::vector<char*> argv{bin.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

TEST_F(StudySessionGui, AfterAKilledSessionTheResumeQuestionNamesItsTrialAndResumingRunsIt) {
  const std::string dir = make_temp_dir("study-gui-crash");
  const std::string db = dir + "/crash.db";
  write_file(dir + "/crash.yaml", kCrash);
  const pid_t pid = spawn({"study", "run", dir + "/crash.yaml", "--participant", "P07", "--db", db,
                           "--user", "expert", "--seed", "3"},
                          dir + "/child.log");
  // Two trials completed and the third running with samples committed: kill it.
  std::string running;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (running.empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto done = db_rows(db, "SELECT COUNT(*) FROM trials WHERE status = 'completed'");
    const auto r = db_rows(db,
                           "SELECT condition_position, trial_index FROM trials t WHERE status = "
                           "'running' AND (SELECT COUNT(*) FROM samples s WHERE s.trial_id = "
                           "t.trial_id) > 0");
    if (!done.empty() && std::stoi(done[0]) >= 2 && !r.empty()) {
      ASSERT_EQ(kill(pid, SIGKILL), 0);
      running = r[0];
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_FALSE(running.empty()) << read_file(dir + "/child.log");
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << read_file(dir + "/child.log");
  const std::string condition = running.substr(0, running.find('|'));
  const std::string trial = running.substr(running.find('|') + 1);

  // The next start of the studio: the last study database used is remembered.
  QSettings(QStringLiteral("scstudio"), QStringLiteral("scstudio"))
      .setValue(ui::StudyDock::kLastStudyKey, QString::fromStdString(db));
  ui::MainWindow& w = make_window();
  ui::StudyDock& dock = w.study_dock();
  std::vector<QString> asked;
  dock.set_asker([&](const QString&, const QString& text) {
    asked.push_back(text);
    return true;
  });
  ASSERT_TRUE(dock.check_interrupted()) << (errors_.empty() ? "" : errors_[0].text.toStdString());
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].toStdString(), "Session P07 of study crash was interrupted at condition " +
                                        condition + ", trial " + trial + " — resume?");
  // The interrupted trial runs again, as the engine resumes: the participant's screen
  // shows it and the console says where the session stands.
  ASSERT_NE(dock.live(), nullptr);
  ui::ParticipantWindow& p = dock.participant_window();
  // A condition's first trial waits for the experimenter's start, as always.
  ASSERT_TRUE(pump([&] {
    return p.page() == QLatin1String("trial") || p.page() == QLatin1String("instructions");
  })) << "page "
      << p.page().toStdString();
  if (p.page() == QLatin1String("instructions")) {
    EXPECT_EQ(trial, "1");
    QTest::mouseClick(button(w, "study.start"), Qt::LeftButton);
    ASSERT_TRUE(pump([&] { return p.page() == QLatin1String("trial"); }));
  }
  EXPECT_EQ(std::to_string(dock.live()->progress().condition), condition);
  EXPECT_EQ(std::to_string(dock.live()->progress().trial), trial);
  EXPECT_THAT(w.findChild<QLabel*>(QStringLiteral("study.progress.trial"))->text().toStdString(),
              testing::AnyOf(testing::StartsWith(trial + " of 2"), testing::Eq("—")));
  // The trial runs to its time limit, live: its second attempt is in the log.
  ASSERT_TRUE(drive_until_trial_ends(w, dock, 4.0));
  const std::string attempts =
      "SELECT attempt, status FROM trials WHERE condition_position = " + condition +
      " AND trial_index = " + trial + " ORDER BY trial_id";
  EXPECT_TRUE(pump(
      [&] { return db_rows(db, attempts).size() == 2 && db_rows(db, attempts)[1] != "2|running"; },
      10.0));
  EXPECT_THAT(db_rows(db, attempts), ElementsAre("1|interrupted", "2|completed"));
  EXPECT_THAT(db_rows(db,
                      "SELECT COUNT(*) FROM trials WHERE status = 'completed' AND trial_id < "
                      "(SELECT MIN(trial_id) FROM trials WHERE status = 'interrupted')"),
              ElementsAre("2"))
      << "the completed trials stay as they were";
}

// --- answering by clicking ------------------------------------------------------------

bool shown(const QWidget* w) { return w->isVisibleTo(w->window()) && w->isEnabled(); }

// One page of the form: every unanswered choice (a group of checkable buttons: the middle
// one; a leaf widget that takes the focus, such as a scale: at its centre), as a mouse does.
void click_answers(ui::QuestionnaireForm& form) {
  std::map<QObject*, std::vector<QAbstractButton*>> groups;  // by button group, else parent
  for (QAbstractButton* b : form.findChildren<QAbstractButton*>()) {
    if (!b->isCheckable() || !shown(b)) continue;
    QObject* key = b->group() != nullptr ? static_cast<QObject*>(b->group()) : b->parent();
    groups[key].push_back(b);
  }
  for (auto& [key, buttons] : groups) {
    if (std::any_of(buttons.begin(), buttons.end(), [](auto* b) { return b->isChecked(); })) {
      continue;
    }
    // On the radio's indicator: a participant clicks the circle, not the empty space a
    // stretched row gives the button.
    QAbstractButton* b = buttons[buttons.size() / 2];
    QStyleOptionButton option;
    option.initFrom(b);
    const QRect indicator = b->style()->subElementRect(qobject_cast<QRadioButton*>(b) != nullptr
                                                           ? QStyle::SE_RadioButtonIndicator
                                                           : QStyle::SE_CheckBoxIndicator,
                                                       &option, b);
    QTest::mouseClick(b, Qt::LeftButton, Qt::NoModifier, indicator.center());
  }
  for (QWidget* c : form.findChildren<QWidget*>()) {
    if (!shown(c) || c->focusPolicy() == Qt::NoFocus || qobject_cast<QAbstractButton*>(c) ||
        !c->findChildren<QWidget*>().isEmpty()) {
      continue;
    }
    QTest::mouseClick(c, Qt::LeftButton, Qt::NoModifier, c->rect().center());
  }
}

std::map<std::string, std::string> answer_by_clicking(ui::QuestionnaireForm& form) {
  bool submitted = false;
  QObject::connect(&form, &ui::QuestionnaireForm::submitted, [&] { submitted = true; });
  std::map<std::string, std::string> answers;
  for (int page = 0; page < 20 && !submitted; ++page) {
    click_answers(form);
    answers = form.answers();
    QAbstractButton* next = nullptr;  // the page's submit (or next) button
    for (QAbstractButton* b : form.findChildren<QAbstractButton*>()) {
      if (!b->isCheckable() && shown(b)) next = b;
    }
    if (next == nullptr) break;
    QTest::mouseClick(next, Qt::LeftButton);
  }
  EXPECT_TRUE(submitted) << "the form was submitted by clicking";
  EXPECT_TRUE(form.complete());
  return answers;
}

}  // namespace
}  // namespace scs::test
