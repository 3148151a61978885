// The window shows a Session it is given: what the session already runs appears at once,
// a change made on the session (not through the window) shows up in the window, and the
// session outlives the window with its robot still loaded.
#include <QAction>
#include <memory>

#include "core/input/input_pipeline.h"
#include "core/session/session.h"
#include "support/ui_fixture.h"
#include "ui/control_modes_dock.h"

namespace scs::test {
namespace {

class MainWindowSession : public UiTest {};

TEST_F(MainWindowSession, TheWindowShowsTheSessionItIsGivenAndFollowsItsChanges) {
  Session session(std::make_shared<InputPipeline>());
  auto clock = std::make_shared<ManualClock>();
  session.set_clock(clock);
  ASSERT_TRUE(session.load_scene("table").ok());
  ASSERT_TRUE(session.load_robot("panda").ok());
  ASSERT_TRUE(session.choose_scheme({SchemeKind::kClassicModes, "", {}}).ok());
  {
    ui::MainWindow w(session, {});
    ASSERT_NE(w.robot(), nullptr);
    EXPECT_EQ(w.robot(), &session.robot()->model) << "the session's robot, not a copy";
    EXPECT_EQ(w.runner(), session.runner());
    EXPECT_EQ(w.scene(), QStringLiteral("table"));
    EXPECT_TRUE(w.windowTitle().startsWith(QString::fromStdString(w.robot()->name)));
    auto* classic = w.findChild<QAction*>(QStringLiteral("action.control.classic"));
    ASSERT_NE(classic, nullptr);
    EXPECT_TRUE(classic->isChecked()) << "the session's scheme is checked in Simulation > Control";

    // Changed on the session, behind the window's back: the window follows.
    ASSERT_TRUE(session.choose_scheme({SchemeKind::kArbitration, "", {}}).ok());
    auto* arbitration = w.findChild<QAction*>(QStringLiteral("action.control.arbitration"));
    ASSERT_NE(arbitration, nullptr);
    EXPECT_TRUE(arbitration->isChecked());
    EXPECT_EQ(w.arbitration_source(), session.arbitration_source());
    EXPECT_EQ(w.dof_source(), nullptr);

    // Through the window: the session changes.
    auto* direct = w.findChild<QAction*>(QStringLiteral("action.control.direct"));
    ASSERT_NE(direct, nullptr);
    direct->trigger();
    EXPECT_EQ(session.scheme().kind, SchemeKind::kDirect);
  }
  // The window is gone; the session and its robot are not.
  ASSERT_NE(session.robot(), nullptr);
  ASSERT_NE(session.runner(), nullptr);
  EXPECT_TRUE(session.load_scene("table").ok()) << "no listener left to call";
}

}  // namespace
}  // namespace scs::test
