// The experimenter's console (ui/study_dock.h): a new study from a protocol, the
// participant's counterbalanced order before the start, the warning on an ID that is in the
// study already, shortcuts that leave every teleoperation key to the participant, and
// File > Record Input for free driving.
#include <gmock/gmock.h>

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QTest>
#include <algorithm>
#include <set>

#include "core/input/bindings.h"
#include "core/input/input_recording.h"
#include "core/study/study_log.h"
#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/study_dock.h"

namespace scs::test {
namespace {

constexpr const char* kTwo = R"(id: two
title: Two templates
design: within
order: latin_square
trials_per_condition: 1
conditions:
  - id: automaton
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: true}
    task: {kind: template_goal, time_limit_s: 30}
  - id: by_hand
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: false}
    task: {kind: template_goal, time_limit_s: 30}
)";

class StudyDockTest : public UiTest {
 protected:
  QString label(ui::MainWindow& w, const char* name) {
    auto* l = w.findChild<QLabel*>(QString::fromLatin1(name));
    return l != nullptr ? l->text() : QStringLiteral("<no %1>").arg(QString::fromLatin1(name));
  }
};

TEST_F(StudyDockTest, TheOrderIsShownBeforeTheStartAndAKnownIdIsWarnedAbout) {
  const std::string dir = make_temp_dir("study-dock");
  write_file(dir + "/two.yaml", kTwo);
  ui::MainWindow& w = make_window();
  ui::StudyDock& dock = w.study_dock();
  ASSERT_TRUE(dock.new_study(QString::fromStdString(dir + "/two.yaml"),
                             QString::fromStdString(dir + "/two.db")));
  EXPECT_THAT(label(w, "study.name").toStdString(), testing::HasSubstr("Two templates (two)"));
  auto* id = w.findChild<QLineEdit*>(QStringLiteral("study.participant"));
  ASSERT_NE(id, nullptr);
  auto* start = w.findChild<QPushButton*>(QStringLiteral("study.start"));
  EXPECT_FALSE(start->isEnabled()) << "no participant yet";
  QTest::keyClicks(id, QStringLiteral("P01"));
  EXPECT_EQ(label(w, "study.order"), QStringLiteral("P1: automaton → by_hand"));
  EXPECT_EQ(label(w, "study.duplicate"), QString());
  EXPECT_TRUE(start->isEnabled());

  // P01 gets into the study (as a headless session would put them), then P02 is next.
  {
    const Expected<study::Protocol> p = study::load_protocol_string(kTwo, "two.yaml");
    auto log = study::StudyLog::open(dir + "/two.db", p->id, p->text);
    ASSERT_TRUE(log);
    ASSERT_TRUE((*log)->add_participant("P01"));
    study::SessionInfo info;
    info.participant_id = "P01";
    const Expected<std::int64_t> s = (*log)->begin_session(info);
    ASSERT_TRUE(s);
    ASSERT_TRUE((*log)->end_session(*s, study::SessionStatus::kCompleted));
  }
  id->clear();
  QTest::keyClicks(id, QStringLiteral("P01"));
  EXPECT_EQ(label(w, "study.duplicate"),
            QStringLiteral("P01 is in this study already and has completed it: a new session "
                           "needs a new ID."));
  id->clear();
  QTest::keyClicks(id, QStringLiteral("P02"));
  EXPECT_EQ(label(w, "study.duplicate"), QString());
  EXPECT_EQ(label(w, "study.order"), QStringLiteral("P2: by_hand → automaton"));
}

// At the window's default size and layout the console fits its dock: every button and
// check box inside the dock's width (no horizontal scrolling), and the dock no wider than
// the layout gives it.
TEST_F(StudyDockTest, TheConsoleFitsTheDocksDefaultWidth) {
  const std::string dir = make_temp_dir("study-dock-fit");
  write_file(dir + "/two.yaml", kTwo);
  ui::MainWindow& w = make_window();
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(w.study_dock().new_study(QString::fromStdString(dir + "/two.yaml"),
                                       QString::fromStdString(dir + "/two.db")));
  w.study_dock().set_participant(QStringLiteral("P01"));
  auto* dock = w.findChild<QDockWidget*>(QStringLiteral("dock.study"));
  ASSERT_NE(dock, nullptr);
  dock->raise();
  QApplication::processEvents();
  auto* scroll = qobject_cast<QScrollArea*>(dock->widget());
  ASSERT_NE(scroll, nullptr);
  EXPECT_EQ(w.size(), QSize(1280, 800)) << "the default size";
  EXPECT_LE(dock->width(), 330) << "the right dock area's default width (320) or about";
  const QRect viewport = scroll->viewport()->rect();
  EXPECT_LE(w.study_dock().width(), viewport.width());
  int checked = 0;
  for (QAbstractButton* b : w.study_dock().findChildren<QAbstractButton*>()) {
    if (!b->isVisibleTo(&w.study_dock())) continue;
    SCOPED_TRACE(b->objectName().toStdString());
    const QRect r(b->mapTo(scroll->viewport(), QPoint(0, 0)), b->size());
    EXPECT_GE(r.left(), 0);
    EXPECT_LE(r.right(), viewport.right());
    EXPECT_GE(b->width(), b->sizeHint().width()) << "its label is not cut";
    ++checked;
  }
  EXPECT_GE(checked, 9) << "new, open, five session buttons, note, two check boxes";
}

TEST_F(StudyDockTest, AProtocolThatDoesNotLoadIsReportedWithItsFileAndLine) {
  const std::string dir = make_temp_dir("study-dock-bad");
  write_file(dir + "/bad.yaml", "id: bad\nconditions: 3\n");
  ui::MainWindow& w = make_window();
  EXPECT_FALSE(w.study_dock().new_study(QString::fromStdString(dir + "/bad.yaml"),
                                        QString::fromStdString(dir + "/bad.db")));
  ASSERT_EQ(errors_.size(), 1u);
  EXPECT_EQ(errors_[0].title, QStringLiteral("Cannot read the protocol"));
  EXPECT_THAT(errors_[0].text.toStdString(), testing::StartsWith(dir + "/bad.yaml:"));
  EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(dir + "/bad.db")));
}

// Every experimenter shortcut against every key the shipped keyboard bindings read: it
// needs Ctrl and Alt held, which no binding uses, so it never takes a key from the robot.
TEST_F(StudyDockTest, ExperimenterShortcutsTakeNoKeyOfTheShippedKeyboardBindings) {
  ui::MainWindow& w = make_window();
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
  for (const char* modifier : {"Left Ctrl", "Right Ctrl", "Left Alt", "Right Alt"}) {
    EXPECT_EQ(bound.count(modifier), 0u) << "a binding reads " << modifier;
  }
  const QList<QAction*> actions = w.study_dock().experimenter_actions();
  ASSERT_EQ(actions.size(), 6);
  std::set<QString> names;
  for (const QAction* a : actions) {
    SCOPED_TRACE(a->objectName().toStdString());
    names.insert(a->objectName());
    ASSERT_EQ(a->shortcuts().size(), 1);
    const QKeyCombination combo = a->shortcut()[0];
    const Qt::KeyboardModifiers mods = combo.keyboardModifiers();
    EXPECT_TRUE(mods.testFlag(Qt::ControlModifier) && mods.testFlag(Qt::AltModifier))
        << a->shortcut().toString().toStdString();
    // The window has it (so the menu-shortcut tests see it, and it works from the window).
    EXPECT_TRUE(w.findChildren<QAction*>().contains(const_cast<QAction*>(a)));
  }
  EXPECT_EQ(names.size(), 6u);
  EXPECT_TRUE(names.count(QStringLiteral("action.study.start")));
  EXPECT_TRUE(names.count(QStringLiteral("action.study.abort")));
}

TEST_F(StudyDockTest, RecordInputWritesTheFramesOfFreeDrivingToAFile) {
  const std::string dir = make_temp_dir("record-input");
  const QString path = QString::fromStdString(dir + "/free.jsonl");
  ui::MainWindow& w = make_window();
  ASSERT_TRUE(w.load_robot(QStringLiteral("panda")));
  w.set_save_file_chooser([&](const QString&, const QString&, const QString&) { return path; });
  auto* record = w.findChild<QAction*>(QStringLiteral("action.record_input"));
  ASSERT_NE(record, nullptr);
  EXPECT_TRUE(record->isCheckable());
  record->trigger();
  ASSERT_TRUE(record->isChecked());
  ASSERT_NE(w.input_recorder(), nullptr);
  run_wall_ms(w, 20);
  w.keyboard().set_key("W", true);
  run_wall_ms(w, 30);
  w.keyboard().set_key("W", false);
  run_wall_ms(w, 10);
  record->trigger();  // stop: the file is finished
  EXPECT_FALSE(record->isChecked());
  EXPECT_EQ(w.input_recorder(), nullptr);
  const Expected<InputRecording> r = load_input_recording(path.toStdString());
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_EQ(r->header.robot, "panda");
  EXPECT_FALSE(r->header.bindings_yaml.empty());
  EXPECT_GE(r->end_tick, 55);
  // The W press is in it: a frame with a key down, then one with it up again.
  std::vector<std::string> w_frames;  // per changed frame: whether W is down
  for (const InputFrame& f : r->frames) {
    bool down = false;
    for (const DeviceState& d : f.devices) {
      down = down || std::find(d.keys.begin(), d.keys.end(), "W") != d.keys.end();
    }
    w_frames.push_back(down ? "W" : "-");
  }
  EXPECT_NE(std::find(w_frames.begin(), w_frames.end(), "W"), w_frames.end());
  EXPECT_EQ(w_frames.back(), "-") << "released again";
  EXPECT_THAT(w.log_text().toStdString(), testing::HasSubstr("Recorded"));
}

}  // namespace
}  // namespace scs::test
