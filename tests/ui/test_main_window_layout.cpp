// Menus, shortcuts, docks, status bar and the saved layout of the main window.
#include <QAction>
#include <QDockWidget>
#include <QKeySequence>
#include <QLabel>
#include <QMap>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QSettings>
#include <QShortcut>
#include <QStatusBar>
#include <QTest>

#include "render/frame_state.h"
#include "support/ui_fixture.h"
#include "ui/viewport_placeholder.h"

namespace scs::test {
namespace {

const char* const kDockNames[] = {"dock.task",  "dock.autonomy", "dock.modes", "dock.plots",
                                  "dock.study", "dock.editor",   "dock.input", "dock.log"};

QDockWidget* dock(ui::MainWindow& w, const char* name) {
  return w.findChild<QDockWidget*>(QString::fromLatin1(name));
}

QAction* action(ui::MainWindow& w, const char* name) {
  return w.findChild<QAction*>(QString::fromLatin1(name));
}

QMenu* menu(ui::MainWindow& w, const char* name) {
  return w.menuBar()->findChild<QMenu*>(QString::fromLatin1(name));
}

using MainWindowLayout = UiTest;

TEST_F(MainWindowLayout, MenusHoldTheirActionsWithShortcuts) {
  ui::MainWindow& w = make_window();
  struct Expected {
    const char* menu;
    const char* action;
    QKeySequence shortcut;
  };
  const Expected expected[] = {
      {"menu.file", "action.open_robot", QKeySequence(Qt::CTRL | Qt::Key_O)},
      {"menu.file", "action.open_scene", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O)},
      {"menu.file.scenes", "action.scene.table", QKeySequence()},
      {"menu.file", "action.quit", QKeySequence(Qt::CTRL | Qt::Key_Q)},
      {"menu.view", "action.reset_layout", QKeySequence()},
      {"menu.view", "action.show_template_editor", QKeySequence(Qt::CTRL | Qt::Key_E)},
      {"menu.view.camera", "action.camera.front", QKeySequence(Qt::CTRL | Qt::Key_1)},
      {"menu.view.camera", "action.camera.side", QKeySequence(Qt::CTRL | Qt::Key_2)},
      {"menu.view.camera", "action.camera.top", QKeySequence(Qt::CTRL | Qt::Key_3)},
      {"menu.view.camera", "action.camera.over_shoulder", QKeySequence(Qt::CTRL | Qt::Key_4)},
      {"menu.view.camera", "action.camera.iso", QKeySequence(Qt::CTRL | Qt::Key_5)},
      {"menu.view.camera", "action.camera.follow", QKeySequence(Qt::CTRL | Qt::Key_F)},
      {"menu.view.aids", "action.aid.link_frames", QKeySequence()},
      {"menu.view.aids", "action.aid.target_ghost", QKeySequence()},
      {"menu.view.aids", "action.aid.collision_geometry", QKeySequence()},
      {"menu.view.aids", "action.aid.contact_points", QKeySequence()},
      {"menu.view.aids", "action.aid.workspace_bounds", QKeySequence()},
      {"menu.simulation", "action.pause", QKeySequence(Qt::Key_F5)},
      {"menu.simulation", "action.step", QKeySequence(Qt::Key_F6)},
      {"menu.simulation", "action.reset", QKeySequence(Qt::CTRL | Qt::Key_R)},
      {"menu.simulation.speed", "action.speed.x0_25", QKeySequence()},
      {"menu.simulation.speed", "action.speed.x0_5", QKeySequence()},
      {"menu.simulation.speed", "action.speed.x1", QKeySequence()},
      {"menu.simulation.speed", "action.speed.x2", QKeySequence()},
      {"menu.simulation.speed", "action.speed.x4", QKeySequence()},
      {"menu.simulation.speed", "action.speed.faster", QKeySequence(Qt::CTRL | Qt::Key_Equal)},
      {"menu.simulation.speed", "action.speed.slower", QKeySequence(Qt::CTRL | Qt::Key_Minus)},
      {"menu.help", "action.about", QKeySequence()},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.action);
    QMenu* m = menu(w, e.menu);
    ASSERT_NE(m, nullptr) << e.menu;
    QAction* a = action(w, e.action);
    ASSERT_NE(a, nullptr);
    EXPECT_TRUE(m->actions().contains(a)) << "not in " << e.menu;
    EXPECT_EQ(a->shortcut(), e.shortcut) << a->shortcut().toString().toStdString();
    EXPECT_FALSE(a->text().isEmpty());
  }
  // The menu bar reads File, View, Simulation, Help.
  QStringList titles;
  for (QAction* a : w.menuBar()->actions()) titles << a->text();
  EXPECT_EQ(titles, (QStringList{QStringLiteral("&File"), QStringLiteral("&View"),
                                 QStringLiteral("&Simulation"), QStringLiteral("&Help")}));
  // Visual aids and speeds are checkable; the aids start as render::VisualAids{} says.
  const render::VisualAids defaults;
  EXPECT_EQ(action(w, "action.aid.target_ghost")->isChecked(), defaults.target_ghost);
  EXPECT_EQ(action(w, "action.aid.link_frames")->isChecked(), defaults.link_frames);
  EXPECT_TRUE(action(w, "action.speed.x1")->isChecked());
  EXPECT_TRUE(action(w, "action.camera.follow")->isCheckable());
}

// Every shortcut of the window: its actions (menus and submenus) and any QShortcut.
QList<QKeySequence> all_shortcuts(ui::MainWindow& w, QStringList* owners) {
  QList<QKeySequence> out;
  for (QAction* a : w.findChildren<QAction*>()) {
    for (const QKeySequence& seq : a->shortcuts()) {
      out << seq;
      owners->append(a->objectName());
    }
  }
  for (QShortcut* s : w.findChildren<QShortcut*>()) {
    for (const QKeySequence& seq : s->keys()) {
      out << seq;
      owners->append(s->objectName());
    }
  }
  return out;
}

TEST_F(MainWindowLayout, NoShortcutTakesATeleoperationKey) {
  ui::MainWindow& w = make_window();
  // Teleoperation reads these keys unmodified (with or without Shift).
  QList<int> teleop = {Qt::Key_W,  Qt::Key_A,    Qt::Key_S,     Qt::Key_D,
                       Qt::Key_Q,  Qt::Key_E,    Qt::Key_Left,  Qt::Key_Right,
                       Qt::Key_Up, Qt::Key_Down, Qt::Key_Space, Qt::Key_Shift};
  for (int k = Qt::Key_1; k <= Qt::Key_9; ++k) teleop << k;
  QStringList owners;
  const QList<QKeySequence> shortcuts = all_shortcuts(w, &owners);
  ASSERT_GE(shortcuts.size(), 15) << "the camera and speed shortcuts are there";
  for (qsizetype n = 0; n < shortcuts.size(); ++n) {
    const QKeySequence& seq = shortcuts[n];
    for (int i = 0; i < seq.count(); ++i) {
      const QKeyCombination combo = seq[static_cast<uint>(i)];
      const Qt::KeyboardModifiers mods = combo.keyboardModifiers() & ~Qt::ShiftModifier;
      EXPECT_FALSE(mods == Qt::NoModifier && teleop.contains(combo.key()))
          << owners[n].toStdString() << " uses " << seq.toString().toStdString();
    }
  }
}

TEST_F(MainWindowLayout, EveryShortcutIsModifiedOrAFunctionKeyAndUnique) {
  // Stronger than the list above: whatever keys teleoperation adds later (a letter for
  // the gripper, say), a Ctrl/Alt combination or an F-key cannot take it.
  ui::MainWindow& w = make_window();
  QStringList owners;
  const QList<QKeySequence> shortcuts = all_shortcuts(w, &owners);
  QMap<QString, QString> seen;
  for (qsizetype n = 0; n < shortcuts.size(); ++n) {
    const QKeySequence& seq = shortcuts[n];
    SCOPED_TRACE(owners[n].toStdString() + ": " + seq.toString().toStdString());
    ASSERT_EQ(seq.count(), 1) << "no multi-key chords";
    const QKeyCombination combo = seq[0];
    const bool function_key = combo.key() >= Qt::Key_F1 && combo.key() <= Qt::Key_F35;
    const bool modified =
        (combo.keyboardModifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) !=
        Qt::NoModifier;
    EXPECT_TRUE(function_key || modified);
    const QString key = seq.toString(QKeySequence::PortableText);
    EXPECT_FALSE(seen.contains(key)) << "also used by " << seen.value(key).toStdString();
    seen.insert(key, owners[n]);
  }
}

TEST_F(MainWindowLayout, AllDocksExistAndToggleFromTheViewMenu) {
  ui::MainWindow& w = make_window();
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QMenu* view = menu(w, "menu.view");
  ASSERT_NE(view, nullptr);
  for (const char* name : kDockNames) {
    SCOPED_TRACE(name);
    QDockWidget* d = dock(w, name);
    ASSERT_NE(d, nullptr);
    EXPECT_FALSE(d->windowTitle().isEmpty());
    QAction* toggle = d->toggleViewAction();
    ASSERT_TRUE(view->actions().contains(toggle));
    EXPECT_TRUE(toggle->isChecked());
    EXPECT_FALSE(d->isHidden());

    toggle->trigger();
    EXPECT_TRUE(d->isHidden());
    EXPECT_FALSE(toggle->isChecked());

    toggle->trigger();
    EXPECT_FALSE(d->isHidden());
    EXPECT_TRUE(toggle->isChecked());
    EXPECT_TRUE(d->isVisible()) << "showing a tabbed dock raises it";
  }
}

TEST_F(MainWindowLayout, LogDockIsAReadOnlyTextView) {
  ui::MainWindow& w = make_window();
  auto* text = qobject_cast<QPlainTextEdit*>(dock(w, "dock.log")->widget());
  ASSERT_NE(text, nullptr);
  EXPECT_TRUE(text->isReadOnly());
  w.log(ui::LogLevel::kWarning, QStringLiteral("gripper is slipping"));
  const QString log = text->toPlainText();
  EXPECT_TRUE(log.contains(QStringLiteral("warning"))) << log.toStdString();
  EXPECT_TRUE(log.contains(QStringLiteral("gripper is slipping"))) << log.toStdString();
  EXPECT_EQ(w.log_text(), log);
}

TEST_F(MainWindowLayout, StatusBarHasPlaceholderLabels) {
  ui::MainWindow& w = make_window();
  for (const char* name : {"status.simtime", "status.rtf", "status.fps", "status.input"}) {
    SCOPED_TRACE(name);
    auto* label = w.statusBar()->findChild<QLabel*>(QString::fromLatin1(name));
    ASSERT_NE(label, nullptr);
    EXPECT_EQ(label->text(), QStringLiteral("—"));
    EXPECT_FALSE(label->toolTip().isEmpty()) << "a bare dash needs a tooltip";
  }
}

TEST_F(MainWindowLayout, OffscreenGetsThePlaceholderViewportSayingWhatIsLoaded) {
  ASSERT_EQ(QGuiApplication::platformName(), QStringLiteral("offscreen"));
  ui::MainWindow& w = make_window();  // GuiOptions::ViewportKind::kAuto
  auto* viewport = qobject_cast<ui::ViewportPlaceholder*>(w.centralWidget());
  ASSERT_NE(viewport, nullptr) << "QOpenGLWidget would crash on the offscreen platform";
  EXPECT_EQ(&w.viewport(), static_cast<ui::Viewport*>(viewport));
  EXPECT_EQ(viewport->objectName(), QStringLiteral("viewport"));
  EXPECT_TRUE(viewport->text().contains(QStringLiteral("Scene: none loaded")))
      << viewport->text().toStdString();
  EXPECT_TRUE(viewport->text().contains(QStringLiteral("needs OpenGL")));
  EXPECT_TRUE(viewport->robot().isEmpty());
  EXPECT_TRUE(w.scene().isEmpty()) << "nothing loads before load_startup_content()";

  ASSERT_TRUE(w.load_scene(QStringLiteral("table")));
  EXPECT_TRUE(viewport->text().contains(QStringLiteral("Scene: table")))
      << viewport->text().toStdString();
}

TEST_F(MainWindowLayout, ResetLayoutRedocksAndShowsEveryDock) {
  ui::MainWindow& w = make_window();
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  dock(w, "dock.plots")->close();
  dock(w, "dock.log")->setFloating(true);
  w.removeDockWidget(dock(w, "dock.task"));
  action(w, "action.reset_layout")->trigger();
  for (const char* name : kDockNames) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(dock(w, name)->isHidden());
    EXPECT_FALSE(dock(w, name)->isFloating());
  }
  EXPECT_EQ(w.dockWidgetArea(dock(w, "dock.task")), Qt::LeftDockWidgetArea);
  EXPECT_EQ(w.dockWidgetArea(dock(w, "dock.plots")), Qt::RightDockWidgetArea);
  EXPECT_EQ(w.dockWidgetArea(dock(w, "dock.log")), Qt::BottomDockWidgetArea);
  EXPECT_TRUE(w.tabifiedDockWidgets(dock(w, "dock.task")).contains(dock(w, "dock.modes")));
  EXPECT_EQ(w.dockWidgetArea(dock(w, "dock.input")), Qt::RightDockWidgetArea);
  EXPECT_TRUE(w.tabifiedDockWidgets(dock(w, "dock.plots")).contains(dock(w, "dock.input")));
}

TEST_F(MainWindowLayout, GeometryAndDockStateSurviveARestart) {
  {
    ui::MainWindow& first = make_window();
    first.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&first));
    first.resize(900, 640);
    dock(first, "dock.study")->close();
    first.addDockWidget(Qt::LeftDockWidgetArea, dock(first, "dock.log"));
    ASSERT_TRUE(first.close());
  }
  const QSettings settings(QStringLiteral("scstudio"), QStringLiteral("scstudio"));
  EXPECT_TRUE(settings.contains(QStringLiteral("main_window/geometry")));
  EXPECT_TRUE(settings.contains(QStringLiteral("main_window/state")));

  ui::MainWindow& second = make_window();
  EXPECT_TRUE(dock(second, "dock.study")->isHidden());
  EXPECT_FALSE(dock(second, "dock.plots")->isHidden());
  EXPECT_EQ(second.dockWidgetArea(dock(second, "dock.log")), Qt::LeftDockWidgetArea);
  EXPECT_EQ(second.size(), QSize(900, 640));
}

TEST_F(MainWindowLayout, AStateOfAnotherLayoutVersionIsIgnored) {
  {
    ui::MainWindow& first = make_window();
    first.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&first));
    dock(first, "dock.study")->close();
    ASSERT_TRUE(first.close());
  }
  QSettings settings(QStringLiteral("scstudio"), QStringLiteral("scstudio"));
  const QByteArray state = settings.value(QStringLiteral("main_window/state")).toByteArray();
  // saveState(version) is read back with the same version only; forge an older one.
  ui::MainWindow& probe = make_window();
  probe.restoreState(state, ui::MainWindow::kLayoutVersion);
  settings.setValue(QStringLiteral("main_window/state"), probe.saveState(0));
  settings.sync();

  ui::MainWindow& second = make_window();
  EXPECT_FALSE(dock(second, "dock.study")->isHidden()) << "old layout must not be applied";
}

TEST_F(MainWindowLayout, QuitClosesTheWindow) {
  ui::MainWindow& w = make_window();
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  action(w, "action.quit")->trigger();
  EXPECT_FALSE(w.isVisible());
}

}  // namespace
}  // namespace scs::test
