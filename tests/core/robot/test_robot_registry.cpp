// The robot registry: shipped robots are found and consistent with their URDFs; a
// robot.yaml with a mistake names file, line and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/robot_registry.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

TEST(RobotRegistry, ShippedRobotsLoadAndCrossCheck) {
  const RobotRegistry& reg = RobotRegistry::builtin();
  EXPECT_TRUE(reg.errors().empty()) << reg.errors().front().str();
  for (const char* id : {"panda", "jaco", "edan", "justin"}) {
    const RobotSpec* spec = reg.find(id);
    ASSERT_NE(spec, nullptr) << id;
    auto robot = load_robot(*spec);
    ASSERT_TRUE(robot.ok()) << robot.error().str();
    EXPECT_EQ(robot->spec.arm_joints.size(), 7u) << id;
    EXPECT_TRUE(robot->model.warnings.empty()) << id;
    // Home is inside the limits.
    const Eigen::VectorXd q = robot->home_q();
    const Eigen::VectorXd lo = robot->model.lower_limits(), hi = robot->model.upper_limits();
    EXPECT_TRUE(((q.array() >= lo.array()) && (q.array() <= hi.array())).all()) << id;
  }
}

std::string spec_yaml(const std::string& extra = "", const std::string& home = "[0, 0]") {
  return "id: tiny\n"
         "urdf: tiny.urdf\n"
         "base_link: base\n"
         "flange_link: l2\n"
         "arm_joints: [j1, j2]\n"
         "home: " +
         home + "\n" + extra;
}

constexpr const char* kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)";

Expected<RobotSpec> write_and_load(const std::string& yaml, std::string* path_out = nullptr) {
  const auto dir = test::make_temp_dir("spec");
  test::write_file(dir + "/tiny.urdf", kTinyUrdf);
  test::write_file(dir + "/robot.yaml", yaml);
  if (path_out) *path_out = dir + "/robot.yaml";
  return load_robot_spec(dir + "/robot.yaml");
}

TEST(RobotRegistry, ValidSpecLoadsTheRobot) {
  auto spec =
      write_and_load(spec_yaml("base_pose: {xyz: [1, 2, 0], rpy: [0, 0, 1.5707963267948966]}\n"));
  ASSERT_TRUE(spec.ok()) << spec.error().str();
  EXPECT_TRUE(spec->X_WB.translation().isApprox(Eigen::Vector3d(1, 2, 0)));
  auto robot = load_robot(spec.value());
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  EXPECT_EQ(robot->model.links[static_cast<std::size_t>(robot->flange_link)].name, "l2");
}

TEST(RobotRegistry, MisspeltKeyIsAnErrorWithASuggestion) {
  std::string path;
  auto spec = write_and_load(spec_yaml("tcp_lnk: l2\n"), &path);
  ASSERT_FALSE(spec.ok());
  EXPECT_EQ(spec.error().file, path);
  EXPECT_EQ(spec.error().line, 7);
  EXPECT_THAT(spec.error().message, HasSubstr("unknown key 'tcp_lnk'; did you mean 'tcp_link'?"));
}

TEST(RobotRegistry, HomeMustHaveOneNumberPerArmJoint) {
  auto spec = write_and_load(spec_yaml("", "[0, 0, 0]"));
  ASSERT_FALSE(spec.ok());
  EXPECT_THAT(spec.error().message, HasSubstr("expected a list of 2 numbers, got 3 entries"));
  EXPECT_EQ(spec.error().element, "home");
  spec = write_and_load(spec_yaml("", "[0, zero]"));
  ASSERT_FALSE(spec.ok());
  EXPECT_THAT(spec.error().str(), HasSubstr(":6:11: bad number 'zero' (home[1])"));
}

// The finger servos' bandwidth (the DLR hands' 80 rad/s): optional, positive.
TEST(RobotRegistry, GripperServoBandwidthIsReadAndMustBePositive) {
  const std::string gripper = "gripper: {joints: [j2], open: 0, closed: 1, finger_links: [l2]";
  auto spec = write_and_load(spec_yaml(gripper + ", servo_bandwidth_rad_s: 80}\n"));
  ASSERT_TRUE(spec.ok()) << spec.error().str();
  EXPECT_EQ(spec->gripper.servo_bandwidth_rad_s, 80.0);
  spec = write_and_load(spec_yaml(gripper + "}\n"));
  ASSERT_TRUE(spec.ok()) << spec.error().str();
  EXPECT_EQ(spec->gripper.servo_bandwidth_rad_s, 0.0) << "absent: the simulation's default";
  spec = write_and_load(spec_yaml(gripper + ", servo_bandwidth_rad_s: -5}\n"));
  ASSERT_FALSE(spec.ok());
  EXPECT_THAT(spec.error().str(),
              HasSubstr(":7:88: must be a positive bandwidth (gripper.servo_bandwidth_rad_s)"));
}

TEST(RobotRegistry, ArmJointsMustBeTheChainToTheFlange) {
  auto spec = write_and_load(spec_yaml());
  ASSERT_TRUE(spec.ok());
  RobotSpec wrong = spec.value();
  wrong.arm_joints = {"j2", "j1"};
  auto robot = load_robot(wrong);
  ASSERT_FALSE(robot.ok());
  EXPECT_THAT(robot.error().message, HasSubstr("arm_joints do not match the chain to 'l2'"));
  wrong = spec.value();
  wrong.flange_link = "hand";
  robot = load_robot(wrong);
  ASSERT_FALSE(robot.ok());
  EXPECT_THAT(robot.error().message,
              HasSubstr("flange_link link 'hand' not found in robot 'tiny'"));
}

TEST(RobotRegistry, BrokenEntryIsReportedAndOthersKept) {
  const auto dir = test::make_temp_dir("registry");
  test::write_file(dir + "/good/tiny.urdf", kTinyUrdf);
  test::write_file(dir + "/good/robot.yaml", spec_yaml());
  test::write_file(dir + "/bad/robot.yaml", "id: [unclosed\n");
  const RobotRegistry reg = RobotRegistry::scan(dir);
  ASSERT_EQ(reg.robots().size(), 1u);
  EXPECT_EQ(reg.robots()[0].id, "tiny");
  ASSERT_EQ(reg.errors().size(), 1u);
  EXPECT_THAT(reg.errors()[0].str(), HasSubstr("bad/robot.yaml:"));
  EXPECT_THAT(reg.errors()[0].message, HasSubstr("YAML syntax error"));
}

TEST(RobotRegistry, UnknownRobotIdListsTheKnownOnes) {
  auto robot = resolve_robot("r2d2");
  ASSERT_FALSE(robot.ok());
  EXPECT_THAT(robot.error().message, HasSubstr("known: edan, jaco, justin, panda"));
}

}  // namespace
}  // namespace scs
