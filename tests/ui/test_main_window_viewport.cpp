// The display loop, camera shortcuts and mouse, camera follow and the visual aids, seen
// through the placeholder viewport (offscreen: it records the frames the GL view would draw).
#include <QAction>
#include <QMouseEvent>
#include <QTest>
#include <QWheelEvent>

#include "support/test_paths.h"
#include "support/ui_fixture.h"
#include "ui/viewport_placeholder.h"

namespace scs::test {
namespace {

class MainWindowViewport : public UiTest {
 protected:
  void SetUp() override {
    UiTest::SetUp();
    w_ = &make_window();
    ASSERT_TRUE(w_->load_scene(QStringLiteral("table")));
    ASSERT_TRUE(w_->load_robot(QStringLiteral("panda")))
        << (errors_.empty() ? "" : errors_[0].text.toStdString());
    view_ = &dynamic_cast<ui::ViewportPlaceholder&>(w_->viewport());
    sync(*w_);  // the first wake is done, so 1 ms of wall time = exactly 1 tick from here
  }
  QAction* action(const char* name) { return w_->findChild<QAction*>(QString::fromLatin1(name)); }
  void show_active() {
    w_->show();
    w_->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(w_));
  }
  const render::Camera& shown_camera() {
    w_->display_tick();
    return view_->last_camera();
  }
  static void expect_same_view(const render::Camera& a, const render::Camera& b) {
    EXPECT_TRUE(a.focus_W.isApprox(b.focus_W, 1e-12));
    EXPECT_DOUBLE_EQ(a.azimuth_rad, b.azimuth_rad);
    EXPECT_DOUBLE_EQ(a.elevation_rad, b.elevation_rad);
    EXPECT_DOUBLE_EQ(a.distance_m, b.distance_m);
  }
  void send_mouse(QEvent::Type type, Qt::MouseButton button, Qt::MouseButtons buttons, QPointF pos,
                  Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QMouseEvent e(type, pos, view_->mapToGlobal(pos), button, buttons, mods);
    QApplication::sendEvent(view_, &e);
  }
  ui::MainWindow* w_ = nullptr;
  ui::ViewportPlaceholder* view_ = nullptr;
};

TEST_F(MainWindowViewport, TheViewportShowsTheLatestSnapshot) {
  const RobotModel* model = w_->robot();
  ASSERT_NE(model, nullptr);
  EXPECT_GE(view_->frames_shown(), 1) << "a frame right after loading";
  EXPECT_EQ(view_->last_frame().X_WL.size(), model->links.size());
  EXPECT_EQ(view_->last_frame().X_WO.size(), w_->scene_model()->objects.size());
  EXPECT_TRUE(view_->last_frame().X_WT_target.has_value()) << "the target ghost has a pose";

  run_wall_ms(*w_, 26);  // wakes every 2 ms: an even count is exact
  w_->display_tick();
  const std::shared_ptr<const SimSnapshot> snap = w_->runner()->snapshot();
  EXPECT_EQ(view_->last_frame().sim_time_s, snap->sample.t_s);
  EXPECT_DOUBLE_EQ(view_->last_frame().sim_time_s, 0.026);
  EXPECT_TRUE(view_->last_frame().X_WT.isApprox(snap->sample.X_WT, 0.0));

  // Paused and nothing moving: no new frames (rendering costs nothing while idle).
  action("action.pause")->trigger();
  sync(*w_);
  w_->display_tick();
  const long long frames = view_->frames_shown();
  run_wall_ms(*w_, 50);
  w_->display_tick();
  w_->display_tick();
  EXPECT_EQ(view_->frames_shown(), frames);
  // The display timer drives it by itself too.
  action("action.pause")->trigger();
  sync(*w_);
  run_wall_ms(*w_, 10);
  QTest::qWait(3 * ui::MainWindow::kDisplayIntervalMs);
  EXPECT_GT(view_->frames_shown(), frames);
  EXPECT_DOUBLE_EQ(view_->last_frame().sim_time_s, 0.036);
}

TEST_F(MainWindowViewport, CameraPresetShortcutsChangeTheCamera) {
  show_active();
  const ui::CameraController& cam = w_->camera_controller();
  struct Case {
    Qt::Key key;
    render::CameraPreset preset;
  };
  for (const Case c :
       {Case{Qt::Key_3, render::CameraPreset::kTop}, Case{Qt::Key_1, render::CameraPreset::kFront},
        Case{Qt::Key_2, render::CameraPreset::kSide},
        Case{Qt::Key_4, render::CameraPreset::kOverShoulder},
        Case{Qt::Key_5, render::CameraPreset::kIso}}) {
    SCOPED_TRACE(render::to_string(c.preset));
    const render::Camera before = shown_camera();
    QTest::keyClick(w_, c.key, Qt::ControlModifier);
    const render::Camera expected =
        render::Camera::preset(c.preset, cam.home_focus(), cam.home_size());
    expect_same_view(cam.camera(), expected);
    expect_same_view(shown_camera(), expected);
    EXPECT_FALSE(before.azimuth_rad == expected.azimuth_rad &&
                 before.elevation_rad == expected.elevation_rad)
        << "the shortcut changed the view";
  }
}

TEST_F(MainWindowViewport, TeleoperationKeysLeaveTheCameraAlone) {
  show_active();
  const render::Camera before = shown_camera();
  for (Qt::Key key :
       {Qt::Key_W, Qt::Key_A, Qt::Key_S, Qt::Key_D, Qt::Key_Q, Qt::Key_E, Qt::Key_Up, Qt::Key_Down,
        Qt::Key_Left, Qt::Key_Right, Qt::Key_1, Qt::Key_3, Qt::Key_5, Qt::Key_Space}) {
    QTest::keyClick(view_, key);
    QTest::keyClick(view_, key, Qt::ShiftModifier);
  }
  expect_same_view(shown_camera(), before);
  EXPECT_FALSE(w_->camera_controller().follow());
}

TEST_F(MainWindowViewport, MouseOnTheViewportOrbitsPansAndZooms) {
  w_->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(w_));
  const render::Camera start = shown_camera();
  send_mouse(QEvent::MouseButtonPress, Qt::LeftButton, Qt::LeftButton, {100, 100});
  send_mouse(QEvent::MouseMove, Qt::NoButton, Qt::LeftButton, {160, 100});
  send_mouse(QEvent::MouseButtonRelease, Qt::LeftButton, Qt::NoButton, {160, 100});
  const render::Camera orbited = shown_camera();
  EXPECT_NEAR(orbited.azimuth_rad, start.azimuth_rad - 60 * ui::CameraController::kOrbitRadPerPx,
              1e-12);
  EXPECT_TRUE(orbited.focus_W.isApprox(start.focus_W, 0.0));

  send_mouse(QEvent::MouseButtonPress, Qt::MiddleButton, Qt::MiddleButton, {100, 100});
  send_mouse(QEvent::MouseMove, Qt::NoButton, Qt::MiddleButton, {100, 140});
  send_mouse(QEvent::MouseButtonRelease, Qt::MiddleButton, Qt::NoButton, {100, 140});
  const render::Camera panned = shown_camera();
  EXPECT_GT((panned.focus_W - orbited.focus_W).norm(), 1e-3);
  EXPECT_DOUBLE_EQ(panned.azimuth_rad, orbited.azimuth_rad);

  QWheelEvent wheel(QPointF(100, 100), view_->mapToGlobal(QPointF(100, 100)), QPoint(),
                    QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view_, &wheel);
  EXPECT_LT(shown_camera().distance_m, panned.distance_m) << "wheel away from the user: in";
}

TEST_F(MainWindowViewport, FollowKeepsTheEndEffectorInFocus) {
  show_active();
  QTest::keyClick(w_, Qt::Key_F, Qt::ControlModifier);
  ASSERT_TRUE(action("action.camera.follow")->isChecked());
  EXPECT_TRUE(
      shown_camera().focus_W.isApprox(w_->runner()->snapshot()->sample.X_WT.translation(), 1e-12));
  // Drive the arm: the focus goes with the TCP.
  Command up;
  up.twist_W[2] = 0.1;
  w_->runner()->set_command(up);
  run_wall_ms(*w_, 300);
  const Eigen::Vector3d p_WT = w_->runner()->snapshot()->sample.X_WT.translation();
  EXPECT_TRUE(shown_camera().focus_W.isApprox(p_WT, 1e-12));
  EXPECT_GT((p_WT - w_->camera_controller().home_focus()).norm(), 0.01);

  QTest::keyClick(w_, Qt::Key_F, Qt::ControlModifier);
  EXPECT_FALSE(w_->camera_controller().follow());
  run_wall_ms(*w_, 100);
  EXPECT_TRUE(shown_camera().focus_W.isApprox(p_WT, 1e-12)) << "stays where it was";
}

TEST_F(MainWindowViewport, VisualAidTogglesReachTheRenderer) {
  struct Aid {
    const char* action;
    bool render::VisualAids::*flag;
  };
  for (const Aid aid :
       {Aid{"action.aid.link_frames", &render::VisualAids::link_frames},
        Aid{"action.aid.target_ghost", &render::VisualAids::target_ghost},
        Aid{"action.aid.collision_geometry", &render::VisualAids::collision_geometry},
        Aid{"action.aid.contact_points", &render::VisualAids::contact_points},
        Aid{"action.aid.workspace_bounds", &render::VisualAids::workspace_bounds}}) {
    SCOPED_TRACE(aid.action);
    QAction* a = action(aid.action);
    ASSERT_NE(a, nullptr);
    const bool was = w_->visual_aids().*aid.flag;
    EXPECT_EQ(a->isChecked(), was);
    const long long frames = view_->frames_shown();
    a->trigger();
    EXPECT_EQ(w_->visual_aids().*aid.flag, !was);
    w_->display_tick();
    EXPECT_EQ(view_->last_aids().*aid.flag, !was) << "the next frame draws it";
    EXPECT_EQ(view_->frames_shown(), frames + 1) << "a toggle redraws even when paused";
    a->trigger();
    EXPECT_EQ(w_->visual_aids().*aid.flag, was);
  }
}

TEST_F(MainWindowViewport, ContactPointsComeFromTheSnapshot) {
  // The mug, bottle and cubes rest on the table: contacts, shown as points in the frame.
  run_wall_ms(*w_, 100);
  w_->display_tick();
  const std::shared_ptr<const SimSnapshot> snap = w_->runner()->snapshot();
  EXPECT_EQ(view_->last_frame().contact_points_W.size(), snap->contacts.size());
  ASSERT_FALSE(snap->contacts.empty()) << "objects rest on the table";
  const ContactPoint& c = snap->contacts.front();
  EXPECT_TRUE(view_->last_frame().contact_points_W.front().isApprox(0.5 * (c.p_WA + c.p_WB)));
}

}  // namespace
}  // namespace scs::test
