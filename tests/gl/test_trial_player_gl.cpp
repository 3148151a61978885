// The Results window's replay, as an experimenter sees it (under xvfb-run, OpenGL): the
// logged trial is shown on the robot of its condition, in its scene, and scrubbing the
// player to a sample puts the shown robot's joints at that sample's logged values.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QSlider>
#include <QTabWidget>
#include <nlohmann/json.hpp>
#include <string>

#include "core/session/session.h"
#include "core/study/study_log.h"
#include "render/scene_view.h"
#include "support/offscreen_frames.h"
#include "support/test_paths.h"
#include "ui/results_view.h"
#include "ui/trial_player.h"
#include "ui/viewport_widget.h"

namespace scs::test {
namespace {

template <typename Done>
bool wait_for(Done done, int timeout_ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < timeout_ms) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  }
  return done();
}

// The Jaco's logged posture at sample k of 101: the arm turns about its base by up to
// 1.2 rad and bends its elbow, the fingers stay at home.
Eigen::VectorXd logged_q(const Robot& jaco, int k) {
  Eigen::VectorXd q = jaco.home_q();
  const std::vector<int> arm = jaco.arm_q_indices();
  q[arm[0]] += 0.012 * k;
  q[arm[3]] -= 0.005 * k;
  return q;
}

// A study of the shipped Jaco shelf protocol with one trial of condition "classic":
// 101 samples over 1 s, and at its end the first movable object moved 0.2 m along y.
struct LoggedJacoTrial {
  std::string db;
  std::string moved_object;
  Eigen::Isometry3d X_WO_end = Eigen::Isometry3d::Identity();
};

LoggedJacoTrial make_jaco_trial(const Robot& jaco, const Scene& shelf) {
  LoggedJacoTrial out;
  out.db = make_temp_dir("trial-player-gl") + "/study.db";
  const std::string protocol = read_file(assets_dir() + "/studies/dof-shelf-jaco.yaml");
  auto log = study::StudyLog::open(out.db, "dof-shelf-jaco", protocol);
  EXPECT_TRUE(log.ok()) << (log ? "" : log.error().str());
  EXPECT_TRUE((*log)->add_participant("P03").ok());
  const auto session = (*log)->begin_session({"P03", 1, "", "", ""}).value();
  const auto trial = (*log)->begin_trial(session, {"classic", 1, 1, false}, {}).value();
  for (int k = 0; k <= 100; ++k) {
    study::TickSample s;
    s.step = k;
    s.t_s = 0.01 * k;
    const Eigen::VectorXd q = logged_q(jaco, k);
    s.joints = static_cast<int>(q.size());
    for (int j = 0; j < q.size(); ++j) s.q_rad[static_cast<std::size_t>(j)] = q[j];
    (*log)->push_sample(s);
  }
  nlohmann::json objects = nlohmann::json::object();
  for (const SceneObject& o : shelf.objects) {
    if (o.is_static() || !out.moved_object.empty()) continue;
    out.moved_object = o.name;
    out.X_WO_end = o.X_WO;
    out.X_WO_end.translation().y() += 0.2;
    const Eigen::Vector3d p = out.X_WO_end.translation();
    const Eigen::Quaterniond r(out.X_WO_end.linear());
    objects[o.name] = {p.x(), p.y(), p.z(), r.w(), r.x(), r.y(), r.z()};
  }
  study::TrialResult r;
  r.duration_s = 1.0;
  r.final_state_json = nlohmann::json{{"objects_xyz_wxyz", objects}}.dump();
  EXPECT_TRUE((*log)->end_trial(trial, r).ok());
  return out;
}

TEST(TrialPlayerGl, ScrubbingShowsTheLoggedJointsOnTheConditionsRobot) {
  const Robot jaco = load_test_robot("jaco");
  const Scene shelf = load_test_scene("shelf");
  const LoggedJacoTrial logged = make_jaco_trial(jaco, shelf);
  ASSERT_FALSE(logged.moved_object.empty()) << "the shelf scene has a movable object";

  ui::ResultsView view;
  view.resize(1200, 700);
  view.show();
  ASSERT_TRUE(view.open_database(QString::fromStdString(logged.db)))
      << view.last_error().toStdString();
  view.findChild<QTabWidget*>(QStringLiteral("results.tabs"))->setCurrentIndex(1);
  ui::TrialPlayer& player = *view.player();
  auto* gl = dynamic_cast<ui::ViewportWidget*>(&player.viewport());
  ASSERT_NE(gl, nullptr) << "the player made the placeholder, not the OpenGL view";

  // The condition's robot and scene (the Jaco on the shelf), not a default one.
  ASSERT_NE(player.display().robot(), nullptr);
  EXPECT_EQ(player.display().robot()->spec.id, "jaco");
  ASSERT_NE(player.display().scene(), nullptr);
  EXPECT_EQ(player.display().scene()->name, "shelf");
  EXPECT_EQ(player.display().runner(), nullptr) << "a replay simulates nothing";
  EXPECT_EQ(player.display().loop(), nullptr);

  // Scrub as the slider does when dragged: to 0.73 s, the sample logged there.
  auto* slider = player.findChild<QSlider*>(QStringLiteral("player.scrub"));
  ASSERT_NE(slider, nullptr);
  Q_EMIT slider->sliderMoved(730);
  EXPECT_NEAR(player.time_s(), 0.73, 1e-9);
  const std::size_t k = player.samples().index_at(0.73);
  ASSERT_EQ(k, 73u);
  const Eigen::VectorXd q73 = logged_q(jaco, 73);
  EXPECT_TRUE(player.display().pose().isApprox(q73, 1e-12)) << player.display().pose().transpose();
  const render::FrameState expected = render::still_frame(jaco, &shelf, q73);
  ASSERT_EQ(player.shown_frame().X_WL.size(), expected.X_WL.size());
  for (std::size_t l = 0; l < expected.X_WL.size(); ++l) {
    EXPECT_TRUE(player.shown_frame().X_WL[l].isApprox(expected.X_WL[l], 1e-9))
        << jaco.model.links[l].name;
  }

  // On screen: the hand is drawn where sample 73 puts it, not where sample 0 did.
  ASSERT_TRUE(wait_for([&] { return gl->renderer_ready(); }));
  const QImage at73 = gl->grab_frame();
  Q_EMIT slider->sliderMoved(0);
  const QImage at0 = gl->grab_frame();
  ASSERT_EQ(at73.size(), at0.size());
  const auto hand =
      pixel_of(player.camera().camera(), at73, link_point_W(jaco, expected, jaco.flange_link));
  ASSERT_TRUE(hand) << "the hand is in view";
  EXPECT_GE(differing_around(at73, at0, *hand), 5) << "no arm drawn at sample 73's hand";

  // Objects: at their start poses during the trial, where it left them at its last sample.
  const auto object_index = [&] {
    for (std::size_t i = 0; i < shelf.objects.size(); ++i) {
      if (shelf.objects[i].name == logged.moved_object) return i;
    }
    return shelf.objects.size();
  }();
  EXPECT_TRUE(player.shown_frame().X_WO[object_index].isApprox(shelf.objects[object_index].X_WO));
  Q_EMIT slider->sliderMoved(1000);
  EXPECT_TRUE(player.shown_frame().X_WO[object_index].isApprox(logged.X_WO_end, 1e-9));
}

}  // namespace
}  // namespace scs::test
