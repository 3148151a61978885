// The participant's screen (ui/participant_window.h): a top-level window of its own with
// the view, the instructions in large type, "please wait" and the questionnaires, and not
// one control of the experimenter's console on any of its pages.
#include <gmock/gmock.h>

#include <QAbstractButton>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QAction>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QShortcut>
#include <QTest>
#include <QTextEdit>

#include "support/ui_fixture.h"
#include "ui/participant_window.h"
#include "ui/questionnaire_form.h"
#include "ui/study_dock.h"

namespace scs::test {
namespace {

class ParticipantWindowTest : public UiTest {};

bool inside_form(const QObject* o) {
  for (; o != nullptr; o = o->parent()) {
    if (qobject_cast<const ui::QuestionnaireForm*>(o) != nullptr) return true;
  }
  return false;
}

// Everything in the window an experimenter could act through; empty is the pass.
QStringList experimenter_controls(const QWidget& window) {
  QStringList found;
  const auto name = [](const QObject* o) {
    return QString::fromLatin1(o->metaObject()->className()) + QStringLiteral(" '") +
           o->objectName() + QStringLiteral("'");
  };
  for (const QObject* o : window.findChildren<QObject*>()) {
    const bool control = qobject_cast<const QAction*>(o) || qobject_cast<const QShortcut*>(o) ||
                         qobject_cast<const QMenuBar*>(o) || qobject_cast<const QMenu*>(o);
    const bool input = qobject_cast<const QAbstractButton*>(o) ||
                       qobject_cast<const QLineEdit*>(o) || qobject_cast<const QComboBox*>(o) ||
                       qobject_cast<const QAbstractSpinBox*>(o) ||
                       qobject_cast<const QAbstractSlider*>(o) ||
                       qobject_cast<const QPlainTextEdit*>(o) || qobject_cast<const QTextEdit*>(o);
    const bool console = o->objectName().startsWith(QLatin1String("study.")) ||
                         o->objectName().startsWith(QLatin1String("action.")) ||
                         o->objectName().startsWith(QLatin1String("dock."));
    // The questionnaire's own answers and its submit are the participant's; a scroll bar
    // moves the page, nothing of the session.
    const bool scroll = qobject_cast<const QScrollBar*>(o) != nullptr;
    if (control || console || (input && !scroll && !inside_form(o))) found << name(o);
  }
  if (!window.actions().isEmpty()) found << QStringLiteral("the window's own actions");
  return found;
}

TEST_F(ParticipantWindowTest, NoPageShowsAnExperimenterControl) {
  ui::MainWindow& w = make_window();
  ui::ParticipantWindow& p = w.study_dock().participant_window();
  p.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&p));
  EXPECT_TRUE(p.isWindow());
  EXPECT_NE(p.window(), w.window()) << "a top-level window of its own";

  EXPECT_EQ(p.page(), QStringLiteral("wait"));
  EXPECT_EQ(p.message_text(), QStringLiteral("Please wait"));
  EXPECT_EQ(experimenter_controls(p), QStringList());

  p.show_instructions(QStringLiteral("Grasp the bottle."));
  EXPECT_EQ(p.page(), QStringLiteral("instructions"));
  EXPECT_EQ(p.message_text(), QStringLiteral("Grasp the bottle."));
  EXPECT_GE(p.findChild<QLabel*>(QStringLiteral("participant.message"))->font().pointSize(), 24)
      << "large type";
  EXPECT_EQ(experimenter_controls(p), QStringList());

  p.show_trial(QStringLiteral("Grasp the bottle."), true);
  EXPECT_EQ(p.page(), QStringLiteral("trial"));
  EXPECT_TRUE(p.view_widget()->isVisible());
  EXPECT_EQ(experimenter_controls(p), QStringList());

  study::Questionnaire tlx;
  tlx.id = "nasa_tlx";
  tlx.kind = study::QuestionnaireKind::kNasaTlx;
  ASSERT_NE(p.show_questionnaire(tlx), nullptr);
  EXPECT_EQ(p.page(), QStringLiteral("questionnaire"));
  EXPECT_EQ(experimenter_controls(p), QStringList());

  p.show_thanks();
  EXPECT_EQ(experimenter_controls(p), QStringList());
  // None of the console's widgets lives in it, and none of it in the console.
  for (QAction* a : w.study_dock().experimenter_actions()) {
    EXPECT_FALSE(p.isAncestorOf(qobject_cast<QWidget*>(a->parent())));
  }
  EXPECT_FALSE(w.isAncestorOf(&p));
}

// One page at a time, filling the window: the 3-D view is a native window that X11
// stacks above any widget laid over it, so a text shown over the view is never seen. On a
// message or questionnaire page the view is hidden; on the trial's page the message is.
TEST_F(ParticipantWindowTest, EachPageShowsAloneSoTheViewNeverCoversTheText) {
  ui::MainWindow& w = make_window();
  ui::ParticipantWindow& p = w.study_dock().participant_window();
  p.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&p));
  auto* message = p.findChild<QLabel*>(QStringLiteral("participant.message"));
  ASSERT_NE(message, nullptr);
  const auto only_message = [&](const char* page) {
    SCOPED_TRACE(page);
    EXPECT_TRUE(message->isVisible());
    EXPECT_FALSE(p.view_widget()->isVisible()) << "the view would cover the text";
    EXPECT_EQ(message->geometry(), p.rect()) << "the message fills the window";
  };
  only_message("wait");
  p.show_instructions(QStringLiteral("Grasp the bottle."));
  only_message("instructions");
  p.show_trial(QStringLiteral("Grasp the bottle."), false);
  EXPECT_TRUE(p.view_widget()->isVisible());
  EXPECT_FALSE(message->isVisible());
  p.show_wait();
  only_message("wait again");
  study::Questionnaire tlx;
  tlx.id = "nasa_tlx";
  tlx.kind = study::QuestionnaireKind::kNasaTlx;
  ASSERT_NE(p.show_questionnaire(tlx), nullptr);
  EXPECT_TRUE(p.form()->isVisible());
  EXPECT_FALSE(p.view_widget()->isVisible());
  EXPECT_FALSE(message->isVisible());
  p.show_thanks();
  only_message("thanks");
}

TEST_F(ParticipantWindowTest, FullScreenAndBack) {
  ui::MainWindow& w = make_window();
  ui::ParticipantWindow& p = w.study_dock().participant_window();
  p.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&p));
  p.set_full_screen(true);
  EXPECT_TRUE(p.windowState().testFlag(Qt::WindowFullScreen));
  p.set_full_screen(false);
  EXPECT_FALSE(p.windowState().testFlag(Qt::WindowFullScreen));
}

}  // namespace
}  // namespace scs::test
