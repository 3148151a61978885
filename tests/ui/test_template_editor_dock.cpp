// The Template Editor dock (ui/template_editor_dock.h): live validation with the loader's
// exact diagnostics, the did-you-mean fix, Apply into a running template (a real control
// loop ticked by the test), and the prompts (unsaved edits, a file changed on disk).
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QAbstractItemView>
#include <QApplication>
#include <QCompleter>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBlock>
#include <QTreeWidget>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/sct/sct_controller.h"
#include "core/sct/sct_yaml.h"
#include "support/template_rig.h"
#include "support/ui_fixture.h"
#include "ui/code_editor.h"
#include "ui/problems_list.h"
#include "ui/template_editor_dock.h"

namespace scs::test {
namespace {

using ui::TemplateEditorDock;

QString read_text(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  return QString::fromUtf8(f.readAll());
}

void write_text(const QString& path, const QString& text) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text.toUtf8());
}

class TemplateEditor : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    ASSERT_TRUE(dir_.isValid());
  }
  // A dock whose prompts are answered by `answer` (and recorded in asked_).
  TemplateEditorDock& make_dock(std::shared_ptr<TemplateCommandSource> running = nullptr) {
    TemplateEditorDock::Hooks hooks;
    hooks.running = [running] { return running; };
    hooks.scene_objects = [] { return table_object_names(); };
    hooks.robot_id = [] { return std::string("panda"); };
    hooks.world = [this] { return world_ ? world_() : std::optional<sct::WorldState>(); };
    hooks.ask = [this](const QString&, const QString& text, QMessageBox::StandardButtons) {
      asked_ << text;
      return answer_;
    };
    hooks.open_file = [](const QString& caption, const QString&, const QString&) {
      ADD_FAILURE() << "unexpected file dialog: " << caption.toStdString();
      return QString();
    };
    hooks.save_file = hooks.open_file;
    dock_ = std::make_unique<TemplateEditorDock>(std::move(hooks));
    dock_->resize(700, 600);
    dock_->show();
    return *dock_;
  }
  // A copy of a shipped template in the temporary directory.
  QString copy_of(const std::string& name) {
    const QString path = dir_.filePath(QString::fromStdString(name + ".yaml"));
    write_text(path,
               read_text(QString::fromStdString(sct::templates_dir() + "/" + name + ".yaml")));
    return path;
  }
  // Puts the cursor at the first `needle` (+ offset characters).
  void place_cursor(const QString& needle, int offset = 0) {
    ui::CodeEditor* e = dock_->editor();
    const int at = static_cast<int>(e->toPlainText().indexOf(needle));
    ASSERT_GE(at, 0) << needle.toStdString();
    QTextCursor c = e->textCursor();
    c.setPosition(at + offset);
    e->setTextCursor(c);
    e->setFocus();
  }
  // Waits for the debounced validation after an edit; returns how many ran.
  int wait_for_validation(int before) {
    EXPECT_TRUE(QTest::qWaitFor([&] { return dock_->validations() > before; },
                                TemplateEditorDock::kValidateDelayMs * 10));
    QTest::qWait(TemplateEditorDock::kValidateDelayMs + 50);  // no second one follows
    return dock_->validations() - before;
  }

  QTemporaryDir dir_;
  std::function<std::optional<sct::WorldState>()> world_;  // Insert Pose reads it
  std::unique_ptr<TemplateEditorDock> dock_;
  QStringList asked_;
  QMessageBox::StandardButton answer_ = QMessageBox::Cancel;
};

TEST_F(TemplateEditor, TypingAMistakeShowsTheLoaderMessageAtItsPlaceAndFixingItClearsIt) {
  TemplateEditorDock& dock = make_dock();
  const QString path = copy_of("pour");
  ASSERT_TRUE(dock.open_file(path));
  EXPECT_TRUE(dock.diagnostics().empty());
  EXPECT_EQ(dock.problems()->count(), 0);

  // "    transitions:" of the first state; a stray 'x' typed after "tran".
  place_cursor(QStringLiteral("    transitions:"), 8);
  const int line = dock.editor()->cursor_line();
  const int before = dock.validations();
  QTest::keyClicks(dock.editor(), QStringLiteral("x"));
  EXPECT_EQ(dock.validations(), before) << "debounced: not on the keystroke itself";
  EXPECT_EQ(wait_for_validation(before), 1);

  // Exactly what the loader says of the same text.
  std::vector<Diagnostic> expected;
  ASSERT_FALSE(sct::load_template_string(dock.editor()->toPlainText().toStdString(),
                                         path.toStdString(), &expected)
                   .ok());
  ASSERT_EQ(expected.size(), 1u);
  EXPECT_EQ(expected[0].str(), path.toStdString() + ":" + std::to_string(line) +
                                   ":5: unknown key 'tranxsitions'; did you mean 'transitions'? "
                                   "(states.translate.tranxsitions)");
  ASSERT_EQ(dock.diagnostics().size(), 1u);
  EXPECT_EQ(dock.diagnostics()[0].str(), expected[0].str());
  ASSERT_EQ(dock.problems()->count(), 1);
  EXPECT_EQ(dock.problems()->place_text(0), QStringLiteral("%1:5").arg(line));
  EXPECT_EQ(dock.problems()->message_text(0),
            QStringLiteral("unknown key 'tranxsitions'; did you mean 'transitions'? "
                           "(states.translate.tranxsitions)"));
  // The underline covers the misspelt key at line:5.
  ASSERT_EQ(dock.editor()->marks().size(), 1u);
  const ui::CodeEditor::Mark& mark = dock.editor()->marks()[0];
  EXPECT_EQ(mark.position, dock.editor()->position_of(line, 5));
  EXPECT_EQ(mark.length, 12);
  EXPECT_TRUE(dock.status_label()->text().contains(QStringLiteral("1 problem")));

  // A click on the problem puts the cursor there.
  place_cursor(QStringLiteral("name: pour"));
  QTreeWidgetItem* row = dock.problems()->tree()->topLevelItem(0);
  const QRect r = dock.problems()->tree()->visualItemRect(row);
  QTest::mouseClick(dock.problems()->tree()->viewport(), Qt::LeftButton, {}, r.center());
  EXPECT_EQ(dock.editor()->cursor_line(), line);
  EXPECT_EQ(dock.editor()->cursor_column(), 5);

  // Deleting the 'x' again clears it in the next cycle.
  place_cursor(QStringLiteral("tranxsitions"), 5);
  const int again = dock.validations();
  QTest::keyClick(dock.editor(), Qt::Key_Backspace);
  EXPECT_EQ(wait_for_validation(again), 1);
  EXPECT_TRUE(dock.diagnostics().empty());
  EXPECT_EQ(dock.problems()->count(), 0);
  EXPECT_TRUE(dock.editor()->marks().empty());
  EXPECT_TRUE(dock.status_label()->text().startsWith(QStringLiteral("Valid: pour")));
}

TEST_F(TemplateEditor, TheDidYouMeanFixProducesAFileThatValidates) {
  TemplateEditorDock& dock = make_dock();
  const QString path = copy_of("pour");
  ASSERT_TRUE(dock.open_file(path));
  // A misspelt frame name in a flow map: "b: pour_piont".
  place_cursor(QStringLiteral("pour_point}"), 5);
  for (int i = 0; i < 5; ++i) QTest::keyClick(dock.editor(), Qt::Key_Delete);
  QTest::keyClicks(dock.editor(), QStringLiteral("piont"));
  dock.validate_now();
  ASSERT_EQ(dock.diagnostics().size(), 1u);
  EXPECT_EQ(dock.diagnostics()[0].message.rfind(
                "unknown frame 'pour_piont'; did you mean 'pour_point'?", 0),
            0u)
      << dock.diagnostics()[0].message;
  QWidget* fix = dock.problems()->fix_button(0);
  ASSERT_NE(fix, nullptr) << "the hint is a button";
  QTest::mouseClick(fix, Qt::LeftButton);
  EXPECT_TRUE(QTest::qWaitFor([&] { return dock.diagnostics().empty(); }, 1000));
  ASSERT_TRUE(dock.save());
  const Expected<sct::Template> saved = sct::load_template_file(path.toStdString());
  EXPECT_TRUE(saved.ok()) << saved.error().str();
  EXPECT_EQ(saved.value(), sct::resolve_template("pour").value());
  // One undo step takes the fix back.
  dock.editor()->undo();
  dock.validate_now();
  EXPECT_EQ(dock.diagnostics().size(), 1u);
}

// The tilt template of support/template_rig.h in a file, running on a real loop.
struct Running {
  QString path;
  std::shared_ptr<TemplateRig> rig;
};

Running run_tilt(const QTemporaryDir& dir, const std::string& keys) {
  Running r;
  r.path = dir.filePath(QStringLiteral("tilt.yaml"));
  write_text(r.path, QString::fromStdString(tilt_template(40)));
  r.rig =
      std::make_shared<TemplateRig>(keys, sct::load_template_file(r.path.toStdString()).value());
  return r;
}

void replace_in_editor(ui::CodeEditor* e, const QString& from, const QString& to) {
  QTextCursor c = e->document()->find(from);
  ASSERT_FALSE(c.isNull()) << from.toStdString();
  c.insertText(to);
}

TEST_F(TemplateEditor, ApplyWithAValidChangeAltersTheEngineOutputOnTheNextTicks) {
  Running run = run_tilt(dir_, "0.0 press W\n");
  std::shared_ptr<TemplateCommandSource> source(run.rig, run.rig->source.get());
  TemplateEditorDock& dock = make_dock(source);
  run.rig->step(3000);
  ASSERT_NEAR(run.rig->target_tilt_deg(), 40.0, 0.5);

  ASSERT_TRUE(dock.open_running());
  EXPECT_EQ(dock.path(), run.path);
  replace_in_editor(dock.editor(), QStringLiteral("max_deg: 40"), QStringLiteral("max_deg: 20"));
  EXPECT_EQ(dock.apply_action()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Return));
  dock.apply_action()->trigger();
  EXPECT_TRUE(dock.status_label()->text().startsWith(QStringLiteral("Applying tilt")));
  run.rig->step();  // the sim thread's next tick takes it
  ASSERT_TRUE(QTest::qWaitFor(
      [&] { return dock.status_label()->text().startsWith(QStringLiteral("Applied")); }, 2000))
      << dock.status_label()->text().toStdString();
  EXPECT_EQ(run.rig->source->status().revision, 1);
  run.rig->step(1500);
  EXPECT_NEAR(run.rig->target_tilt_deg(), 20.0, 0.5) << "the new limit bounds the hand";
}

TEST_F(TemplateEditor, ApplyWithAnInvalidFileLeavesThePreviousTemplateRunningAndSaysWhy) {
  Running run = run_tilt(dir_, "0.0 press W\n");
  std::shared_ptr<TemplateCommandSource> source(run.rig, run.rig->source.get());
  TemplateEditorDock& dock = make_dock(source);
  ASSERT_TRUE(dock.open_running());
  replace_in_editor(dock.editor(), QStringLiteral("max_deg: 40"), QStringLiteral("max_dge: 20"));
  dock.apply_action()->trigger();
  // The key max_tilt now lacks, and the misspelt one.
  ASSERT_EQ(dock.diagnostics().size(), 2u);
  const QString first = QString::fromStdString(dock.diagnostics()[0].str());
  EXPECT_TRUE(first.endsWith(QStringLiteral(
      "missing required key 'max_deg' (states.tilt.constraints[0].max_tilt.max_deg)")))
      << first.toStdString();
  EXPECT_EQ(dock.diagnostics()[1].message, "unknown key 'max_dge'; did you mean 'max_deg'?");
  EXPECT_EQ(dock.status_label()->text(),
            QStringLiteral("Not applied: 2 problem(s), first: %1. The running template stays.")
                .arg(first));
  // An object the scene lacks: valid YAML, but it cannot run here.
  replace_in_editor(dock.editor(), QStringLiteral("max_dge: 20"), QStringLiteral("max_deg: 20"));
  replace_in_editor(dock.editor(), QStringLiteral("[table]"), QStringLiteral("[table, kettle]"));
  EXPECT_FALSE(dock.apply());
  EXPECT_TRUE(dock.status_label()->text().startsWith(QStringLiteral("Not applied: ")));
  EXPECT_TRUE(dock.status_label()->text().contains(QStringLiteral("kettle")));
  EXPECT_EQ(dock.problems()->count(), 1);

  run.rig->step(3000);
  EXPECT_EQ(run.rig->source->status().revision, 0);
  EXPECT_EQ(run.rig->source->status().reload_requests_done, 0) << "nothing was sent";
  EXPECT_NEAR(run.rig->target_tilt_deg(), 40.0, 0.5) << "the previous template runs";
}

TEST_F(TemplateEditor, AFileChangedOnDiskPromptsAndReloadsWhenAsked) {
  TemplateEditorDock& dock = make_dock();
  const QString path = copy_of("grasp");
  ASSERT_TRUE(dock.open_file(path));
  const QString changed =
      read_text(path).replace(QStringLiteral("gain: 0.10"), QStringLiteral("gain: 0.05"));
  answer_ = QMessageBox::Yes;
  write_text(path, changed);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !asked_.isEmpty(); }, 5000)) << "no prompt";
  EXPECT_EQ(asked_.front(), QStringLiteral("grasp.yaml changed on disk. Reload it?"));
  EXPECT_EQ(dock.editor()->toPlainText(), changed);
  EXPECT_FALSE(dock.modified());

  // With unsaved edits, No keeps them (and says so next time the file is compared).
  asked_.clear();
  answer_ = QMessageBox::No;
  place_cursor(QStringLiteral("name: grasp"), 11);
  QTest::keyClicks(dock.editor(), QStringLiteral("2"));
  write_text(path, changed + QStringLiteral("# more\n"));
  ASSERT_TRUE(QTest::qWaitFor([&] { return !asked_.isEmpty(); }, 5000)) << "no prompt";
  EXPECT_EQ(asked_.front(), QStringLiteral("grasp.yaml changed on disk. Reload it and lose your "
                                           "unsaved edits here?"));
  EXPECT_TRUE(dock.editor()->toPlainText().contains(QStringLiteral("name: grasp2")));
  EXPECT_TRUE(dock.modified());
}

TEST_F(TemplateEditor, UnsavedEditsAskBeforeAnotherFileReplacesThem) {
  TemplateEditorDock& dock = make_dock();
  ASSERT_TRUE(dock.open_file(copy_of("grasp")));
  place_cursor(QStringLiteral("name: grasp"), 11);
  QTest::keyClicks(dock.editor(), QStringLiteral("2"));
  answer_ = QMessageBox::Cancel;
  EXPECT_FALSE(dock.open_file(copy_of("pour")));
  ASSERT_EQ(asked_.size(), 1);
  EXPECT_EQ(asked_.front(), QStringLiteral("grasp.yaml has unsaved changes. Save them?"));
  EXPECT_TRUE(dock.editor()->toPlainText().contains(QStringLiteral("name: grasp2")));
  answer_ = QMessageBox::Discard;
  EXPECT_TRUE(dock.open_file(dir_.filePath(QStringLiteral("pour.yaml"))));
  EXPECT_TRUE(dock.editor()->toPlainText().contains(QStringLiteral("name: pour")));
}

TEST_F(TemplateEditor, ReturnKeepsTheIndentationAndTabInsertsSpaces) {
  TemplateEditorDock& dock = make_dock();
  ASSERT_TRUE(dock.new_from_shipped(QStringLiteral("grasp")));
  EXPECT_TRUE(dock.modified()) << "a new file is not saved yet";
  place_cursor(QStringLiteral("    mapping:\n      axes:"), 12);  // after "mapping:"
  QTest::keyClick(dock.editor(), Qt::Key_Return);
  const QTextBlock block = dock.editor()->textCursor().block();
  EXPECT_EQ(block.text(), QStringLiteral("      ")) << "one level deeper after a ':'";
  QTest::keyClick(dock.editor(), Qt::Key_Tab);
  EXPECT_EQ(dock.editor()->textCursor().block().text(), QStringLiteral("        "));
  EXPECT_FALSE(dock.editor()->toPlainText().contains(QLatin1Char('\t')));
}

TEST_F(TemplateEditor, TheWindowHostsTheEditorAndApplyIsInTheSimulationMenu) {
  ui::MainWindow& w = make_window();
  auto* dock = w.findChild<QDockWidget*>(QStringLiteral("dock.editor"));
  ASSERT_NE(dock, nullptr);
  EXPECT_EQ(dock->widget(), &w.template_editor());
  auto* sim = w.menuBar()->findChild<QMenu*>(QStringLiteral("menu.simulation"));
  ASSERT_NE(sim, nullptr);
  EXPECT_TRUE(sim->actions().contains(w.template_editor().apply_action()));
  // Nothing runs: Apply says so, and opening the running template too.
  EXPECT_FALSE(w.template_editor().open_running());
  EXPECT_EQ(w.template_editor().status_label()->text(),
            QStringLiteral("No template runs: choose one in the Task dock."));
  w.choose_template(1, QStringLiteral("grasp"));
  ASSERT_TRUE(w.template_editor().open_running());
  EXPECT_TRUE(w.template_editor().path().endsWith(QStringLiteral("templates/grasp.yaml")));
  EXPECT_TRUE(w.template_editor().diagnostics().empty());
}

// The angle of the rotation between two poses, and the distance of their origins.
double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST_F(TemplateEditor, InsertPosePutsTheCurrentPoseRelativeToAFrameAtTheCursor) {
  // The Panda's hand after a second of W and R (forward and up): not at a round pose.
  TemplateRig rig(
      "0.0 press W\n0.0 press R\n0.0 press E\n1.0 release W\n1.0 release R\n"
      "1.0 release E\n",
      sct::resolve_template("push-cube").value());
  rig.step(1500);
  world_ = [&rig] { return std::optional<sct::WorldState>(world_state(*rig.loop)); };
  TemplateEditorDock& dock = make_dock();
  ASSERT_TRUE(dock.open_file(copy_of("push-cube")));
  ASSERT_TRUE(dock.frame_names().contains(QStringLiteral("behind"))) << "the template's frames";
  ASSERT_TRUE(dock.frame_names().contains(QStringLiteral("mug"))) << "the scene's objects";

  // Two new frames: the TCP relative to the cube, the cube relative to the world.
  place_cursor(QStringLiteral("  behind:"));
  dock.editor()->insertPlainText(QStringLiteral("  hand: "));
  ASSERT_TRUE(dock.insert_pose(QStringLiteral("tcp"), QStringLiteral("red_cube")));
  dock.editor()->insertPlainText(QStringLiteral("\n  cube: "));
  ASSERT_TRUE(dock.insert_pose(QStringLiteral("red_cube"), QStringLiteral("world")));
  dock.editor()->insertPlainText(QStringLiteral("\n"));
  EXPECT_TRUE(
      dock.editor()->toPlainText().contains(QStringLiteral("  hand: {parent: red_cube, xyz: [")))
      << dock.editor()->toPlainText().toStdString();
  dock.validate_now();
  ASSERT_TRUE(dock.valid_template().has_value())
      << (dock.diagnostics().empty() ? "" : dock.diagnostics()[0].str());

  const Eigen::Isometry3d X_WT = rig.loop->tcp_pose();
  const Eigen::Isometry3d X_WC = rig.object_pose("red_cube");
  const sct::FrameDef* hand = dock.valid_template()->frame("hand");
  const sct::FrameDef* cube = dock.valid_template()->frame("cube");
  ASSERT_NE(hand, nullptr);
  ASSERT_NE(cube, nullptr);
  EXPECT_EQ(hand->parent, "red_cube");
  EXPECT_EQ(cube->parent, "world");
  // Equal up to the rounding of the template's units: 0.1 mm per coordinate, 0.01 deg per
  // angle.
  const Eigen::Isometry3d X_CT = X_WC.inverse() * X_WT;
  EXPECT_LT((hand->X_PF.translation() - X_CT.translation()).norm(), 1e-4);
  EXPECT_LT(angle_between(hand->X_PF, X_CT), 3e-4);
  EXPECT_GT(angle_between(X_CT, Eigen::Isometry3d::Identity()), 0.1) << "a rotation to get right";
  EXPECT_LT((cube->X_PF.translation() - X_WC.translation()).norm(), 1e-4);
  EXPECT_LT(angle_between(cube->X_PF, X_WC), 3e-4);

  // A frame nobody defined: nothing inserted, the status says which.
  const QString before = dock.editor()->toPlainText();
  EXPECT_FALSE(dock.insert_pose(QStringLiteral("tcp"), QStringLiteral("kettle")));
  EXPECT_EQ(dock.status_label()->text(),
            QStringLiteral("Cannot insert the pose: unknown frame 'kettle'"));
  EXPECT_EQ(dock.editor()->toPlainText(), before);
}

TEST_F(TemplateEditor, CompletionOffersSchemaKeysAndTheNamesOfFramesStatesAndObjects) {
  TemplateEditorDock& dock = make_dock();
  ASSERT_TRUE(dock.open_file(copy_of("grasp")));
  ui::CodeEditor* e = dock.editor();

  // A key: "    tra" where "transitions:" of approach was; two letters open the popup.
  QTextCursor c = e->document()->find(QStringLiteral("transitions:"));
  ASSERT_FALSE(c.isNull());
  c.insertText(QStringLiteral("t"));
  e->setTextCursor(c);
  e->setFocus();
  QTest::keyClicks(e, QStringLiteral("ra"));
  EXPECT_EQ(e->completions(),
            (QStringList{QStringLiteral("transitions"), QStringLiteral("translate")}));
  ASSERT_TRUE(e->completer()->popup()->isVisible());
  // Return in the popup takes the first: the file is whole again.
  QTest::keyClick(e->completer()->popup(), Qt::Key_Return);
  EXPECT_FALSE(e->completer()->popup()->isVisible());
  EXPECT_EQ(e->textCursor().block().text(), QStringLiteral("    transitions"));
  QTest::keyClicks(e, QStringLiteral(":"));
  dock.validate_now();
  EXPECT_TRUE(dock.diagnostics().empty()) << dock.diagnostics()[0].str();

  // A value: after "to: " the states; after "b: " the template's frames.
  place_cursor(QStringLiteral("to: close"), 6);
  EXPECT_EQ(e->completions(), QStringList{QStringLiteral("close")}) << "state 'close', 'cl'";
  place_cursor(QStringLiteral("b: neck}"), 5);
  EXPECT_EQ(e->completions(), QStringList{QStringLiteral("neck")});
  // In a list of objects: the scene's, not only the template's (mug is not in grasp).
  place_cursor(QStringLiteral("objects: [bottle, table]"), 23);
  e->insertPlainText(QStringLiteral(", mu"));
  EXPECT_EQ(e->completions(), QStringList{QStringLiteral("mug")});
  // Where a key goes, names are not offered (and keys not where a value goes).
  place_cursor(QStringLiteral("  neck: {parent"), 4);
  EXPECT_TRUE(e->completions().isEmpty()) << e->completions().join(QLatin1Char(' ')).toStdString();
  // Ctrl+Space opens the popup on any prefix; Escape closes it.
  place_cursor(QStringLiteral("initial: approach"), 11);
  QTest::keyClick(e, Qt::Key_Space, Qt::ControlModifier);
  EXPECT_TRUE(e->completer()->popup()->isVisible());
  EXPECT_EQ(e->completions(), QStringList{QStringLiteral("approach")});
  QTest::keyClick(e->completer()->popup(), Qt::Key_Escape);
  EXPECT_FALSE(e->completer()->popup()->isVisible());
}

TEST_F(TemplateEditor, EveryKeyOfTheShippedTemplatesIsOfferedByCompletion) {
  // Keys as they appear in the shipped files ("  key:" or "{key:" / ", key:").
  const std::vector<std::string>& keys = sct::template_keys();
  const std::set<std::string> known(keys.begin(), keys.end());
  const QRegularExpression key(QStringLiteral("(?:^\\s*(?:- )?|[{,]\\s*)([a-z_0-9]+):"));
  int seen = 0;
  for (const std::string& name : sct::shipped_template_names()) {
    const QString text =
        read_text(QString::fromStdString(sct::templates_dir() + "/" + name + ".yaml"));
    const sct::Template t = sct::resolve_template(name).value();
    std::set<std::string> user_names;  // state and frame names are keys too, of the user's
    for (const sct::State& st : t.states) user_names.insert(st.name);
    for (const sct::FrameDef& f : t.frames) user_names.insert(f.name);
    for (const auto& [robot, o] : t.overrides) user_names.insert(robot);
    for (const QString& line : text.split(QLatin1Char('\n'))) {
      if (line.trimmed().startsWith(QLatin1Char('#'))) continue;
      auto it = key.globalMatch(line);
      while (it.hasNext()) {
        const std::string k = it.next().captured(1).toStdString();
        if (user_names.count(k) != 0) continue;
        ++seen;
        EXPECT_EQ(known.count(k), 1u) << name << ": " << k;
      }
    }
  }
  EXPECT_GT(seen, 100);
}

TEST_F(TemplateEditor, CtrlEBringsTheEditorToTheFrontFromTheViewMenu) {
  ui::MainWindow& w = make_window();
  w.show();
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  auto* editor_dock = w.findChild<QDockWidget*>(QStringLiteral("dock.editor"));
  ASSERT_NE(editor_dock, nullptr);
  EXPECT_TRUE(editor_dock->visibleRegion().isEmpty()) << "Plots is in front at start";
  auto* view = w.menuBar()->findChild<QMenu*>(QStringLiteral("menu.view"));
  auto* show = w.findChild<QAction*>(QStringLiteral("action.show_template_editor"));
  ASSERT_NE(show, nullptr);
  EXPECT_TRUE(view->actions().contains(show));
  QTest::keyClick(&w, Qt::Key_E, Qt::ControlModifier);
  EXPECT_FALSE(editor_dock->visibleRegion().isEmpty()) << "the editor's tab is in front";
  EXPECT_EQ(QApplication::focusWidget(), w.template_editor().editor());
}

}  // namespace
}  // namespace scs::test
