// A display-only Session (SessionOptions::Driving::kDisplay): what `scstudio screenshot`,
// `bench render` and the Results window's replay show. It holds robot, scene and the pose
// it is given, and simulates nothing: no runner, no control loop, nothing moves by itself.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/input/input_pipeline.h"
#include "core/session/session.h"
#include "support/test_paths.h"

namespace scs {
namespace {

Session display_session() {
  SessionOptions options;
  options.driving = SessionOptions::Driving::kDisplay;
  return Session(std::make_shared<InputPipeline>(), options);
}

TEST(SessionDisplay, HoldsTheGivenPoseAndBuildsNoSimulation) {
  SessionOptions options;
  options.driving = SessionOptions::Driving::kDisplay;
  Session session(std::make_shared<InputPipeline>(), options);
  ASSERT_TRUE(session.load_scene("table").ok());
  const Expected<void> loaded = session.load_robot("panda");
  ASSERT_TRUE(loaded.ok()) << loaded.error().str();
  EXPECT_TRUE(session.display_only());
  EXPECT_EQ(session.runner(), nullptr) << "no realtime runner (and no Bullet world in it)";
  EXPECT_EQ(session.loop(), nullptr) << "no control loop";
  // At home after the load, objects where the scene puts them.
  const Robot& panda = *session.robot();
  EXPECT_EQ(session.pose(), panda.home_q());
  ASSERT_EQ(session.object_poses().size(), session.scene()->objects.size());
  ASSERT_FALSE(session.object_poses().empty());
  EXPECT_TRUE(session.object_poses()[0].isApprox(session.scene()->objects[0].X_WO));

  Eigen::VectorXd q = panda.home_q();
  q[0] += 0.4;
  q[3] -= 0.3;
  ASSERT_TRUE(session.set_pose(q).ok());
  EXPECT_EQ(session.pose(), q);
  // A pose of another robot is refused, and the shown pose stays.
  const Expected<void> wrong = session.set_pose(Eigen::VectorXd::Zero(2));
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().message, "a pose of 2 joint values for robot 'panda' of " +
                                       std::to_string(panda.home_q().size()));
  EXPECT_EQ(session.pose(), q);
  // Choosing a scheme or resetting builds nothing either; reset shows home again.
  ASSERT_TRUE(session.choose_scheme({SchemeKind::kTemplate, "grasp", {}}).ok());
  session.reset();
  EXPECT_EQ(session.runner(), nullptr);
  EXPECT_EQ(session.loop(), nullptr);
  EXPECT_EQ(session.pose(), panda.home_q());
  // A trial needs a simulation: refused.
  EXPECT_FALSE(session.start_trial({SchemeKind::kDirect, "", {}}).ok());
}

TEST(SessionDisplay, ANewRobotStartsAtHomeAnotherSceneKeepsThePoseNoSceneLeavesTheRobotAlone) {
  Session session = display_session();
  ASSERT_TRUE(session.load_scene("shelf").ok());
  ASSERT_TRUE(session.load_robot("panda").ok());
  Eigen::VectorXd q = session.robot()->home_q();
  q[1] += 0.5;
  ASSERT_TRUE(session.set_pose(q).ok());
  ASSERT_TRUE(session.load_scene("table").ok());
  EXPECT_EQ(session.pose(), q) << "another scene keeps the robot's pose";
  ASSERT_TRUE(session.load_robot("jaco").ok());
  EXPECT_EQ(session.robot()->spec.id, "jaco");
  EXPECT_EQ(session.pose(), session.robot()->home_q());
  ASSERT_TRUE(session.clear_scene().ok());
  EXPECT_EQ(session.scene(), nullptr);
  EXPECT_TRUE(session.object_poses().empty());
  EXPECT_FALSE(session.set_object_poses({Eigen::Isometry3d::Identity()}).ok());
}

// `--ee LINK`: a URDF without robot.yaml gets the end-effector it is told.
TEST(SessionDisplay, TheEndEffectorOptionPicksTheTcpOfAUrdfFile) {
  SessionOptions options;
  options.driving = SessionOptions::Driving::kDisplay;
  options.ee_link = "panda_link7";
  Session session(std::make_shared<InputPipeline>(), options);
  const std::string urdf = test::assets_dir() + "/robots/panda/panda.urdf";
  ASSERT_TRUE(session.load_robot(urdf).ok());
  EXPECT_EQ(session.robot()->spec.tcp_link, "panda_link7");
  EXPECT_EQ(session.robot()->tcp_link, session.robot()->model.link_index("panda_link7"));

  options.ee_link = "no_such_link";
  Session bad(std::make_shared<InputPipeline>(), options);
  const Expected<void> loaded = bad.load_robot(urdf);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().element, "--ee");
  EXPECT_EQ(bad.robot(), nullptr);
}

// The other drivings simulate: the pose is theirs, not the caller's.
TEST(SessionDisplay, ASimulatingSessionRefusesAPoseFromOutside) {
  SessionOptions options;
  options.driving = SessionOptions::Driving::kHeadless;
  Session session(std::make_shared<InputPipeline>(), options);
  ASSERT_TRUE(session.load_robot("panda").ok());
  ASSERT_NE(session.loop(), nullptr);
  EXPECT_FALSE(session.set_pose(session.robot()->home_q()).ok());
}

}  // namespace
}  // namespace scs
