// <mimic> joints (coupled fingers): the follower is not a DoF of its own, in the
// kinematics (so in what is drawn) and in the simulation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "core/robot/kinematics.h"
#include "core/robot/robot_registry.h"
#include "core/robot/urdf_loader.h"
#include "core/sim/scene.h"
#include "core/sim/simulation.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

// A palm on a revolute wrist, two prismatic fingers sliding along y; finger_b mimics
// finger_a with `multiplier` and `offset`.
std::string hand_urdf(const std::string& mimic) {
  const std::string inertial =
      "<inertial><mass value='0.2'/><inertia ixx='1e-4' ixy='0' ixz='0' iyy='1e-4' iyz='0' "
      "izz='1e-4'/></inertial>";
  return "<?xml version='1.0'?>\n<robot name='hand'>\n"
         "  <link name='base'/>\n"
         "  <link name='palm'>" +
         inertial +
         "</link>\n"
         "  <link name='finger_a'>" +
         inertial +
         "</link>\n"
         "  <link name='finger_b'>" +
         inertial +
         "</link>\n"
         "  <joint name='wrist' type='revolute'><parent link='base'/><child link='palm'/>\n"
         "    <origin xyz='0 0 0.5'/><axis xyz='0 0 1'/>\n"
         "    <limit lower='-3' upper='3' effort='50' velocity='2'/></joint>\n"
         "  <joint name='finger_a_joint' type='prismatic'><parent link='palm'/>"
         "<child link='finger_a'/>\n"
         "    <origin xyz='0 0.01 0.1'/><axis xyz='0 1 0'/>\n"
         "    <limit lower='0' upper='0.05' effort='20' velocity='0.2'/></joint>\n"
         "  <joint name='finger_b_joint' type='prismatic'><parent link='palm'/>"
         "<child link='finger_b'/>\n"
         "    <origin xyz='0 -0.01 0.1'/><axis xyz='0 -1 0'/>\n"
         "    <limit lower='-0.1' upper='0.1' effort='20' velocity='0.4'/>\n"
         "    " +
         mimic +
         "\n  </joint>\n"
         "</robot>\n";
}

RobotModel load_hand(const std::string& mimic) {
  auto m = load_urdf_string(hand_urdf(mimic), "hand.urdf");
  if (!m.ok()) throw std::runtime_error(m.error().str());
  return std::move(m.value());
}

constexpr const char* kHalfPlusOffset =
    "<mimic joint='finger_a_joint' multiplier='0.5' offset='0.01'/>";

TEST(MimicJoints, AreReadWithTheirMasterMultiplierAndOffset) {
  const RobotModel m = load_hand(kHalfPlusOffset);
  EXPECT_EQ(m.dof, 3);  // the follower keeps its entry in q
  EXPECT_TRUE(m.warnings.empty());
  const Joint& b = m.joints[static_cast<std::size_t>(m.joint_index("finger_b_joint"))];
  ASSERT_TRUE(b.mimic.has_value());
  EXPECT_EQ(b.mimic->master_joint, m.joint_index("finger_a_joint"));
  EXPECT_DOUBLE_EQ(b.mimic->multiplier, 0.5);
  EXPECT_DOUBLE_EQ(b.mimic->offset, 0.01);
}

TEST(MimicJoints, TheExternalPandasSecondFingerFollowsTheFirstOneToOne) {
  SCS_NEEDS_EXTERNAL_DATA();
  UrdfLoadOptions o;
  o.packages.add("example-robot-data", test::example_robot_data_dir());
  auto m = load_urdf_file(test::external_robots_dir() + "/panda_description/urdf/panda.urdf", o);
  ASSERT_TRUE(m.ok()) << m.error().str();
  const Joint& f2 = m->joints[static_cast<std::size_t>(m->joint_index("panda_finger_joint2"))];
  ASSERT_TRUE(f2.mimic.has_value());  // <mimic joint="panda_finger_joint1"/>: 1 and 0
  EXPECT_EQ(f2.mimic->master_joint, m->joint_index("panda_finger_joint1"));
  EXPECT_DOUBLE_EQ(f2.mimic->multiplier, 1.0);
  EXPECT_DOUBLE_EQ(f2.mimic->offset, 0.0);
  EXPECT_EQ(m->dof, 9);
}

TEST(MimicJoints, KinematicsPlacesTheFollowerFromItsMasterNotFromItsOwnEntry) {
  const RobotModel m = load_hand(kHalfPlusOffset);
  const Kinematics kin(m);
  const int qa = m.joints[static_cast<std::size_t>(m.joint_index("finger_a_joint"))].q_index;
  const int qb = m.joints[static_cast<std::size_t>(m.joint_index("finger_b_joint"))].q_index;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.dof);
  q[qa] = 0.04;
  q[qb] = 0.09;  // a value of its own: must be ignored
  const auto X_WL = kin.forward(q);
  // finger_b slides along -y by 0.5 * 0.04 + 0.01 = 0.03 from y = -0.01.
  const Eigen::Vector3d p_b =
      X_WL[static_cast<std::size_t>(m.link_index("finger_b"))].translation();
  EXPECT_NEAR(p_b.y(), -0.01 - 0.03, 1e-12);
  EXPECT_NEAR(p_b.z(), 0.6, 1e-12);
  EXPECT_TRUE(kin.link_pose(q, m.link_index("finger_b"))
                  .isApprox(X_WL[static_cast<std::size_t>(m.link_index("finger_b"))], 1e-12));
  // The follower's motion is its master's column: d p_b / d q_a = 0.5 * (0, -1, 0).
  const Matrix6Xd J = kin.jacobian(q, m.link_index("finger_b"));
  EXPECT_TRUE(J.col(qb).isZero(0.0)) << J;
  EXPECT_NEAR(J(1, qa), -0.5, 1e-12) << J;
  // ... and matches a finite difference of the master.
  Eigen::VectorXd q2 = q;
  q2[qa] += 1e-6;
  const Eigen::Vector3d p_b2 = kin.link_pose(q2, m.link_index("finger_b")).translation();
  EXPECT_NEAR((p_b2 - p_b).y() / 1e-6, J(1, qa), 1e-6);
}

TEST(MimicJoints, ChainsResolveToTheJointThatMovesOnItsOwn) {
  // finger_b follows finger_a, which follows the wrist: q_b = 0.5 (2 q_w + 0.003) + 0.01.
  std::string urdf = hand_urdf(kHalfPlusOffset);
  urdf.replace(urdf.find("<limit lower='0' upper='0.05'"), 0,
               "<mimic joint='wrist' multiplier='2' offset='0.003'/>");
  auto m = load_urdf_string(urdf, "hand.urdf");
  ASSERT_TRUE(m.ok()) << m.error().str();
  const Joint& b = m->joints[static_cast<std::size_t>(m->joint_index("finger_b_joint"))];
  ASSERT_TRUE(b.mimic.has_value());
  EXPECT_EQ(b.mimic->master_joint, m->joint_index("wrist"));
  EXPECT_DOUBLE_EQ(b.mimic->multiplier, 1.0);
  EXPECT_DOUBLE_EQ(b.mimic->offset, 0.5 * 0.003 + 0.01);
}

TEST(MimicJoints, AMimicOfAJointTheRobotLacksIsAWarningAndTheJointMovesOnItsOwn) {
  const RobotModel m = load_hand("<mimic joint='thumb_joint'/>");
  EXPECT_FALSE(m.joints[static_cast<std::size_t>(m.joint_index("finger_b_joint"))].mimic);
  EXPECT_THAT(m.warnings,
              ::testing::ElementsAre("hand.urdf:13: mimics joint 'thumb_joint', which the robot "
                                     "does not have; the joint moves on its own (joint "
                                     "'finger_b_joint' > mimic@joint)"));
}

// The hand in an empty world, finger_a driven as the gripper.
std::unique_ptr<Simulation> hand_sim(const RobotModel& m, std::vector<std::string> gripper) {
  SimRobotConfig robot;
  robot.gripper.joints = std::move(gripper);
  robot.gripper.open_position = 0.05;
  robot.gripper.closed_position = 0.0;
  robot.gripper.finger_links = {"finger_a", "finger_b"};
  Expected<std::unique_ptr<Simulation>> s = Simulation::create(m, robot, Scene{});
  if (!s.ok()) throw std::runtime_error(s.error().str());
  return std::move(s.value());
}

TEST(MimicJoints, TheSimulationDrivesTheFollowerAfterItsMasterNotItsOwnTarget) {
  const RobotModel m = load_hand(kHalfPlusOffset);
  auto sim = hand_sim(m, {});
  const int qa = m.joints[static_cast<std::size_t>(m.joint_index("finger_a_joint"))].q_index;
  const int qb = m.joints[static_cast<std::size_t>(m.joint_index("finger_b_joint"))].q_index;
  // The follower starts where its master puts it, whatever q_initial said.
  EXPECT_NEAR(sim->q()[qb], 0.5 * 0.0 + 0.01, 1e-9);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(m.dof);
  target[qa] = 0.04;
  target[qb] = -0.08;  // its own target: ignored
  sim->set_joint_targets(target, Eigen::VectorXd::Zero(m.dof));
  for (int i = 0; i < 1000; ++i) sim->step();
  EXPECT_NEAR(sim->q()[qa], 0.04, 1e-4);
  EXPECT_NEAR(sim->q()[qb], 0.5 * 0.04 + 0.01, 1e-4);
  // What is drawn (kinematics of the simulated q) is where the body is in Bullet.
  const int lb = m.link_index("finger_b");
  EXPECT_TRUE(Kinematics(m)
                  .link_pose(sim->q(), lb)
                  .translation()
                  .isApprox(sim->link_pose(lb).translation(), 1e-4));
}

TEST(MimicJoints, AFollowerOfTheGripperJointOpensAndClosesWithIt) {
  const RobotModel m = load_hand(kHalfPlusOffset);
  auto sim = hand_sim(m, {"finger_a_joint"});
  const int qb = m.joints[static_cast<std::size_t>(m.joint_index("finger_b_joint"))].q_index;
  sim->set_gripper_command(GripperCommand::kOpen);
  for (int i = 0; i < 500; ++i) sim->step();
  EXPECT_NEAR(sim->q()[qb], 0.5 * 0.05 + 0.01, 1e-4);
  sim->set_gripper_command(GripperCommand::kClose);
  for (int i = 0; i < 500; ++i) sim->step();
  EXPECT_NEAR(sim->q()[qb], 0.01, 1e-4);
}

TEST(MimicJoints, ABareUrdfGripperListsTheMasterAndCountsBothFingers) {
  const auto dir = test::make_temp_dir("mimic");
  test::write_file(dir + "/hand.urdf", hand_urdf(kHalfPlusOffset));
  auto robot = load_robot_from_urdf(dir + "/hand.urdf", {}, "palm");
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  EXPECT_THAT(robot->spec.gripper.joints, ::testing::ElementsAre("finger_a_joint"));
  EXPECT_THAT(robot->spec.gripper.finger_links, ::testing::ElementsAre("finger_a", "finger_b"));
}

}  // namespace
}  // namespace scs
