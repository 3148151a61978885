// The real main window with its OpenGL viewport (not the placeholder of the ui tests),
// under xvfb-run: it presents frames while the simulation runs, it draws what the renderer
// draws for the same frame and camera, the robot's pixels are where its links project, and
// it chose its samples and shadows by the renderer it got.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QKeyEvent>
#include <QSettings>
#include <QTemporaryDir>
#include <cstdlib>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "render/view_quality.h"
#include "support/offscreen_frames.h"
#include "ui/main_window.h"
#include "ui/sim_frame.h"
#include "ui/viewport_widget.h"

namespace scs::test {
namespace {

// Processes events until `done` or `timeout_ms` of wall time; returns done().
template <typename Done>
bool wait_for(Done done, int timeout_ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < timeout_ms) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  }
  return done();
}

class ViewportWidgetGl : public ::testing::Test {
 protected:
  void SetUp() override {
    // The user's saved layout must not decide the window's size.
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir_.path());
    ui::GuiOptions options;
    options.viewport = ui::GuiOptions::ViewportKind::kOpenGl;
    window_ = std::make_unique<ui::MainWindow>(options);
    window_->set_error_reporter([this](const QString& title, const QString& text) {
      errors_.push_back(title.toStdString() + ": " + text.toStdString());
    });
    window_->resize(1100, 720);
    window_->show();
    ASSERT_TRUE(window_->load_scene(QStringLiteral("table"))) << log();
    ASSERT_TRUE(window_->load_robot(QStringLiteral("panda"))) << log();
    viewport_ = dynamic_cast<ui::ViewportWidget*>(&window_->viewport());
    ASSERT_NE(viewport_, nullptr) << "the window made the placeholder, not the GL viewport";
    QObject::connect(viewport_, &ui::ViewportWidget::frame_presented, [this] { ++presented_; });
  }
  void TearDown() override { EXPECT_TRUE(errors_.empty()) << errors_.front(); }
  std::string log() const { return window_->log_text().toStdString(); }

  QTemporaryDir settings_dir_;
  std::unique_ptr<ui::MainWindow> window_;
  ui::ViewportWidget* viewport_ = nullptr;
  std::vector<std::string> errors_;
  int presented_ = 0;
};

TEST_F(ViewportWidgetGl, PresentsFramesWhileTheSimulationRuns) {
  ASSERT_TRUE(wait_for([&] { return viewport_->renderer_ready() && presented_ > 0; }))
      << "no frame presented; log:\n"
      << log();
  const double t0_s = window_->runner()->status().sim_time_s;
  const int before = presented_;
  ASSERT_TRUE(wait_for([&] { return presented_ >= before + 5; }))
      << "the viewport stopped presenting frames of the running simulation";
  EXPECT_GT(window_->runner()->status().sim_time_s, t0_s);
  EXPECT_GT(viewport_->fps(), 0.0) << "the status bar's FPS counts the presented frames";
  EXPECT_FALSE(viewport_->gl_description().empty());
}

TEST_F(ViewportWidgetGl, ChoosesSamplesAndShadowsByTheRenderer) {
  ASSERT_TRUE(wait_for([&] { return presented_ > 0 && viewport_->msaa_samples() > 0; })) << log();
  const std::string& gl = viewport_->gl_description();
  const render::ViewQuality expected = render::view_quality_for(gl, 16);
  EXPECT_EQ(viewport_->msaa_samples(), expected.msaa_samples) << gl;
  EXPECT_EQ(viewport_->shadows(), render::to_string(expected.shadows)) << gl;
  if (render::is_software_renderer_name(gl)) {
    EXPECT_EQ(viewport_->msaa_samples(), 1) << "no 4x MSAA on a software rasteriser: " << gl;
  }
}

TEST_F(ViewportWidgetGl, ShowsTheRenderersFrameWithTheRobotWhereItsLinksProject) {
  ASSERT_TRUE(wait_for([&] { return viewport_->renderer_ready() && presented_ > 0; })) << log();
  // Paused: the snapshot stays, so the frame the widget holds draws the picture of the one
  // rebuilt here (the same frame, or an earlier one with the same picture).
  window_->findChild<QAction*>(QStringLiteral("action.pause"))->trigger();
  ASSERT_TRUE(wait_for([&] { return window_->runner()->status().paused; }));
  window_->display_tick();
  const QImage shown = viewport_->grab_frame().convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(shown.isNull());
  if (const char* dir = std::getenv("SCS_GL_TEST_OUT"))
    shown.save(QString::fromUtf8(dir) + QStringLiteral("/viewport_widget.png"));

  const render::FrameState frame = ui::frame_from_snapshot(*window_->runner()->snapshot());
  const render::Camera camera = window_->camera_controller().camera();
  const Robot& robot = window_->runner()->robot();
  const render::ViewQuality quality = render::view_quality_for(viewport_->gl_description(), 16);
  const render::RenderOptions options = fixed_options(quality.shadows, quality.msaa_samples);
  auto with_robot =
      make_offscreen(shown.width(), shown.height(), options, &robot, window_->scene_model());
  auto scene_only =
      make_offscreen(shown.width(), shown.height(), options, nullptr, window_->scene_model());
  ASSERT_TRUE(with_robot && scene_only);
  const QImage expected = with_robot->render(frame, camera, window_->visual_aids());
  render::FrameState no_robot = frame;
  no_robot.X_WL.clear();
  no_robot.X_WT_target.reset();
  const QImage background = scene_only->render(no_robot, camera, window_->visual_aids());

  const ImageDiff diff = compare_images(shown, expected, 24);
  EXPECT_FALSE(diff.size_mismatch);
  EXPECT_LT(diff.fraction, 0.01) << "the window draws another picture than the renderer: "
                                 << diff.differing << " pixels differ, up to "
                                 << diff.max_channel_diff;
  // The links show where they project: there the window differs from the same view
  // without the robot. (A link seen edge-on, hollow at its box centre or white on the
  // white table may not, as in test_render_robots.cpp; most must.)
  int checked = 0, drawn = 0;
  std::string missing;
  for (int l = 0; l < static_cast<int>(robot.model.links.size()); ++l) {
    if (visible_link(robot.model, l) != l) continue;
    const auto c_L = visual_centre_L(robot.model, l);
    if (!c_L) continue;
    const auto px = pixel_of(camera, shown, frame.X_WL[static_cast<std::size_t>(l)] * *c_L);
    if (!px) continue;
    ++checked;
    if (differing_around(shown, background, *px) >= 5) {
      ++drawn;
    } else {
      missing += " " + robot.model.links[static_cast<std::size_t>(l)].name + " at (" +
                 std::to_string(px->x()) + ", " + std::to_string(px->y()) + ")";
    }
  }
  EXPECT_GE(checked, 8) << "the Panda's links should be in view";
  EXPECT_GE(drawn, checked - 2) << "no robot where these links project:" << missing;
  // Far from the robot (the top corners: the background) the window matches that view.
  for (const QPoint corner : {QPoint(3, 3), QPoint(shown.width() - 4, 3)}) {
    EXPECT_EQ(differing_around(shown, background, corner), 0)
        << "at (" << corner.x() << ", " << corner.y() << ")";
  }
}

// Rollin' Justin in front of the table, driven sideways from the keyboard (A is +y) past
// his arm's reach: whole-body control moves the base, and the viewport shows it where it
// now is, drawn as the renderer draws that frame.
TEST_F(ViewportWidgetGl, TheMobileBaseMovesInTheViewport) {
  ASSERT_TRUE(window_->load_robot(QStringLiteral("justin"))) << log();
  ASSERT_TRUE(wait_for([&] { return viewport_->renderer_ready() && presented_ > 0; })) << log();
  const Robot& robot = window_->runner()->robot();
  const RobotModel& m = robot.model;
  const int yaw = m.joint_index(robot.spec.mobile_base->joints[2]);
  ASSERT_GE(yaw, 0);
  const int base = m.joints[static_cast<std::size_t>(yaw)].child_link;
  const auto shot = [&] {
    window_->findChild<QAction*>(QStringLiteral("action.pause"))->setChecked(true);
    EXPECT_TRUE(wait_for([&] { return window_->runner()->status().paused; }));
    window_->display_tick();
    const render::FrameState frame = ui::frame_from_snapshot(*window_->runner()->snapshot());
    const QImage image = viewport_->grab_frame().convertToFormat(QImage::Format_RGB32);
    const Eigen::Vector3d p_W = frame.X_WL[static_cast<std::size_t>(base)].translation();
    return std::make_tuple(frame, image, p_W);
  };
  const auto [frame0, image0, p0_W] = shot();
  const render::Camera camera = window_->camera_controller().camera();
  window_->findChild<QAction*>(QStringLiteral("action.pause"))->setChecked(false);
  const auto key = [&](QEvent::Type type) {
    QKeyEvent e(type, Qt::Key_A, Qt::NoModifier);
    QCoreApplication::sendEvent(viewport_, &e);
  };
  key(QEvent::KeyPress);
  const bool moved = wait_for(
      [&] {
        const auto snap = window_->runner()->snapshot();
        return snap &&
               (ui::frame_from_snapshot(*snap).X_WL[static_cast<std::size_t>(base)].translation() -
                p0_W)
                       .norm() > 0.25;
      },
      60000);
  key(QEvent::KeyRelease);
  ASSERT_TRUE(moved) << "the base did not move 25 cm; log:\n" << log();
  const auto [frame1, image1, p1_W] = shot();
  EXPECT_GT(p1_W.y() - p0_W.y(), 0.1) << "to the left, where the hand went";
  ASSERT_TRUE(window_->camera_controller().camera().eye_W().isApprox(camera.eye_W()))
      << "the view stood still";
  if (const char* dir = std::getenv("SCS_GL_TEST_OUT")) {
    image0.save(QString::fromUtf8(dir) + QStringLiteral("/justin_base_before.png"));
    image1.save(QString::fromUtf8(dir) + QStringLiteral("/justin_base_after.png"));
  }
  const auto px0 = pixel_of(camera, image0, p0_W);
  const auto px1 = pixel_of(camera, image1, p1_W);
  ASSERT_TRUE(px0 && px1);
  EXPECT_GT((*px1 - *px0).manhattanLength(), 20) << "the base moved on screen";
  // The window shows the frame the renderer draws for the base's new place.
  const render::ViewQuality quality = render::view_quality_for(viewport_->gl_description(), 16);
  auto offscreen = make_offscreen(image1.width(), image1.height(),
                                  fixed_options(quality.shadows, quality.msaa_samples), &robot,
                                  window_->scene_model());
  ASSERT_TRUE(offscreen);
  const ImageDiff diff =
      compare_images(image1, offscreen->render(frame1, camera, window_->visual_aids()), 24);
  EXPECT_LT(diff.fraction, 0.01) << diff.differing << " pixels differ";
  EXPECT_GT(compare_images(image0, image1, 24).fraction, 0.01) << "the picture changed";
}

}  // namespace
}  // namespace scs::test
