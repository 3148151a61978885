// robot.yaml's whole-body keys (mobile_base, couplings, arms, whole_body): a valid file loads
// into the spec, and each mistake a user can make is named by file, line, column and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/robot_registry.h"
#include "support/test_paths.h"

namespace scs {
namespace {

// world -> bx -> by -> byaw -> base -> t1 (pan) -> t2 -> t3 -> t4 (coupled) -> chest, with
// two two-joint arms on the chest.
constexpr const char* kMiniUrdf = R"(<?xml version="1.0"?>
<robot name="mini">
  <link name="world"/>
  <link name="vx"><inertial><mass value="0.01"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
  <link name="vy"><inertial><mass value="0.01"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
  <link name="base"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="s1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="s2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="s3"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="chest"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm_base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="m1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="m2"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="bx" type="prismatic"><parent link="world"/><child link="vx"/><axis xyz="1 0 0"/><limit lower="-9" upper="9" effort="1" velocity="1"/></joint>
  <joint name="by" type="prismatic"><parent link="vx"/><child link="vy"/><axis xyz="0 1 0"/><limit lower="-9" upper="9" effort="1" velocity="1"/></joint>
  <joint name="byaw" type="continuous"><parent link="vy"/><child link="base"/><axis xyz="0 0 1"/><limit effort="1" velocity="1"/></joint>
  <joint name="t1" type="revolute"><parent link="base"/><child link="s1"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="t2" type="revolute"><parent link="s1"/><child link="s2"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="t3" type="revolute"><parent link="s2"/><child link="s3"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="t4" type="revolute"><parent link="s3"/><child link="chest"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="mount" type="fixed"><parent link="chest"/><child link="arm_base"/><origin xyz="0 -0.2 0.2"/></joint>
  <joint name="a1" type="revolute"><parent link="arm_base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="a2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="b1" type="revolute"><parent link="chest"/><child link="m1"/><origin xyz="0 0.2 0.2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="b2" type="revolute"><parent link="m1"/><child link="m2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)";

// One key per line so that a test can name the line it breaks.
std::vector<std::string> mini_lines() {
  return {
      "id: mini",                                                   // 1
      "urdf: mini.urdf",                                            // 2
      "base_link: arm_base",                                        // 3
      "flange_link: l2",                                            // 4
      "arm_joints: [a1, a2]",                                       // 5
      "active_arm: right",                                          // 6
      "mobile_base:",                                               // 7
      "  type: holonomic",                                          // 8
      "  joints: [bx, by, byaw]",                                   // 9
      "  max_linear_speed_mps: 0.4",                                // 10
      "  footprint_length_m: 0.6",                                  // 11
      "  footprint_width_m: 0.4",                                   // 12
      "couplings:",                                                 // 13
      "  - joint: t4",                                              // 14
      "    terms: [{joint: t2, gain: -1}, {joint: t3, gain: -1}]",  // 15
      "arms:",                                                      // 16
      "  - name: left",                                             // 17
      "    flange_link: m2",                                        // 18
      "    arm_joints: [b1, b2]",                                   // 19
      "whole_body:",                                                // 20
      "  torso_joints: [t1, t2, t3]",                               // 21
      "  base_weight: 5",                                           // 22
  };
}

struct Loaded {
  std::string yaml_path;
  Expected<RobotSpec> spec;
};

Loaded write_and_load(const std::vector<std::string>& lines) {
  const auto dir = test::make_temp_dir("wbspec");
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  test::write_file(dir + "/mini.urdf", kMiniUrdf);
  test::write_file(dir + "/robot.yaml", text);
  return {dir + "/robot.yaml", load_robot_spec(dir + "/robot.yaml")};
}

// The lines with line `n` (1-based) replaced by `text`.
std::vector<std::string> with_line(int n, const std::string& text) {
  auto lines = mini_lines();
  lines[static_cast<std::size_t>(n - 1)] = text;
  return lines;
}

// The diagnostic of a spec that parses but does not match its URDF.
std::string robot_error(const std::vector<std::string>& lines, std::string* yaml_path) {
  Loaded l = write_and_load(lines);
  *yaml_path = l.yaml_path;
  if (!l.spec.ok()) return "parse error: " + l.spec.error().str();
  auto robot = load_robot(l.spec.value());
  return robot.ok() ? "loaded" : robot.error().str();
}

std::string parse_error(const std::vector<std::string>& lines, std::string* yaml_path) {
  Loaded l = write_and_load(lines);
  *yaml_path = l.yaml_path;
  return l.spec.ok() ? "parsed" : l.spec.error().str();
}

TEST(RobotWholeBodySpec, ValidKeysLoadIntoTheSpec) {
  Loaded l = write_and_load(mini_lines());
  ASSERT_TRUE(l.spec.ok()) << l.spec.error().str();
  const RobotSpec& s = l.spec.value();
  ASSERT_TRUE(s.mobile_base.has_value());
  EXPECT_EQ(s.mobile_base->kind, MobileBaseSpec::Kind::holonomic);
  EXPECT_EQ(s.mobile_base->joints[2], "byaw");
  EXPECT_DOUBLE_EQ(s.mobile_base->max_linear_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(s.mobile_base->footprint_width_m, 0.4);
  ASSERT_EQ(s.couplings.size(), 1u);
  EXPECT_EQ(s.couplings[0].joint, "t4");
  ASSERT_EQ(s.couplings[0].terms.size(), 2u);
  EXPECT_EQ(s.couplings[0].terms[1].joint, "t3");
  EXPECT_DOUBLE_EQ(s.couplings[0].terms[1].gain, -1.0);
  EXPECT_EQ(s.active_arm_name, "right");
  ASSERT_EQ(s.other_arms.size(), 1u);
  EXPECT_EQ(s.other_arms[0].name, "left");
  EXPECT_EQ(s.other_arms[0].tcp_link, "m2");  // defaults to the flange
  EXPECT_EQ(s.other_arms[0].home.size(), 2);
  EXPECT_EQ(s.whole_body.torso_joints, (std::vector<std::string>{"t1", "t2", "t3"}));
  EXPECT_DOUBLE_EQ(s.whole_body.base_weight, 5.0);
  EXPECT_DOUBLE_EQ(s.whole_body.torso_weight, 3.0);  // default
  auto robot = load_robot(s);
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  // home_q follows the coupling: t4 = -t2 - t3 (both 0 here, so 0) and stays in range.
  EXPECT_EQ(robot->home_q().size(), robot->model.dof);
}

TEST(RobotWholeBodySpec, ParseMistakesNameLineColumnAndKey) {
  struct Case {
    int line;
    std::string text;
    std::string expected;  // after "<file>:"
  };
  const std::vector<Case> cases = {
      {10, "  max_linear_sped_mps: 0.4",
       "10:3: unknown key 'max_linear_sped_mps'; did you mean 'max_linear_speed_mps'? "
       "(mobile_base.max_linear_sped_mps)"},
      {8, "  type: holonomc",
       "8:9: unknown base type 'holonomc' (holonomic, differential); did you mean 'holonomic'? "
       "(mobile_base.type)"},
      {9, "  joints: [bx, byaw]",
       "9:11: expected 3 joints (x, y, yaw), got 2 (mobile_base.joints)"},
      {10, "  wheel_radius_m: 0.17",
       "10:19: wheel_radius_m is only for a differential base (mobile_base.wheel_radius_m)"},
      {8, "  type: differential",
       "8:3: missing required key 'wheel_radius_m' (mobile_base.wheel_radius_m)"},
      {10, "  max_linear_speed_mps: -1",
       "10:25: max_linear_speed_mps must be > 0, got -1 (mobile_base.max_linear_speed_mps)"},
      {15, "    terms: [{joint: t2, gian: -1}]",
       "15:25: unknown key 'gian'; did you mean 'gain'? (couplings[0].terms[0].gian)"},
      {15, "    terms: []",
       "15:12: expected a non-empty list of {joint, gain} (couplings[0].terms)"},
      {6, "active_arms: right",
       "6:1: unknown key 'active_arms'; did you mean 'active_arm'? (active_arms)"},
      {17, "  - name: right", "17:11: arm name 'right' is used twice (arms[0].name)"},
      {22, "  base_weigth: 5",
       "22:3: unknown key 'base_weigth'; did you mean 'base_weight'? (whole_body.base_weigth)"},
  };
  for (const Case& c : cases) {
    std::string path;
    const std::string got = parse_error(with_line(c.line, c.text), &path);
    EXPECT_EQ(got, path + ":" + c.expected) << c.text;
  }
  // arms without active_arm: the arms key is where the user looks.
  auto lines = mini_lines();
  lines.erase(lines.begin() + 5);
  std::string path;
  const std::string got = parse_error(lines, &path);
  EXPECT_EQ(got,
            path +
                ":16:3: arms needs active_arm: the name of the arm the top-level keys describe "
                "(active_arm)");
}

TEST(RobotWholeBodySpec, UrdfMismatchesNameTheRobotYamlKey) {
  struct Case {
    int line;
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {9, "  joints: [by, bx, byaw]",
       "9:12: base joint 'by' must be joint 1 on the chain from the URDF root 'world' to 'l2' "
       "(world -> x -> y -> yaw -> base link) (mobile_base.joints[0])"},
      {9, "  joints: [bx, by, bz]",
       "9:20: joint 'bz' not found in the URDF; did you mean 'bx', 'by', 'b1' or 'b2'? "
       "(mobile_base.joints[2])"},
      {14, "  - joint: a2",
       "14:12: coupled joint 'a2' is an arm or base joint; a coupled joint follows others and is "
       "never commanded (couplings[0].joint)"},
      {15, "    terms: [{joint: t2, gain: -1}, {joint: t33, gain: -1}]",
       "15:44: joint 't33' not found in the URDF; did you mean 't3'? "
       "(couplings[0].terms[1].joint)"},
      {15, "    terms: [{joint: t4, gain: -1}]",
       "15:21: term joint 't4' is itself coupled; couple to free joints only "
       "(couplings[0].terms[0].joint)"},
      {15, "    terms: [{joint: mount, gain: -1}]",
       "15:21: joint 'mount' is fixed (couplings[0].terms[0].joint)"},
      {19, "    arm_joints: [b2]", "loaded"},  // the tail of the chain to m2 is an arm too
      {19, "    arm_joints: [b1]",
       "19:17: arm_joints of arm 'left' are not the last movable joints of the chain to 'm2': "
       "[bx, by, byaw, t1, t2, t3, t4, b1, b2] (arms[0].arm_joints)"},
      {18, "    flange_link: m3", "18:18: link 'm3' not found in the URDF (arms[0].flange_link)"},
      {21, "  torso_joints: [t1, t2, t4]",
       "21:26: torso joint 't4' is an arm, base or coupled joint; list the free joints between "
       "the base and the shoulder (whole_body.torso_joints[2])"},
      {21, "  torso_joints: [t1, b1]",
       "21:22: torso joint 'b1' is an arm, base or coupled joint; list the free joints between "
       "the base and the shoulder (whole_body.torso_joints[1])"},
  };
  for (const Case& c : cases) {
    std::string path;
    const std::string got = robot_error(with_line(c.line, c.text), &path);
    EXPECT_EQ(got, c.expected == "loaded" ? c.expected : path + ":" + c.expected) << c.text;
  }
}

TEST(RobotWholeBodySpec, BaseJointsMustBeXYAndYawAxes) {
  // The same URDF with the y joint along x: a base that cannot move sideways is not (x, y).
  const auto dir = test::make_temp_dir("wbaxis");
  std::string urdf = kMiniUrdf;
  const std::string from = R"(<child link="vy"/><axis xyz="0 1 0"/>)";
  urdf.replace(urdf.find(from), from.size(), R"(<child link="vy"/><axis xyz="1 0 0"/>)");
  std::string text;
  for (const auto& l : mini_lines()) text += l + "\n";
  test::write_file(dir + "/mini.urdf", urdf);
  test::write_file(dir + "/robot.yaml", text);
  auto spec = load_robot_spec(dir + "/robot.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().str();
  auto robot = load_robot(spec.value());
  ASSERT_FALSE(robot.ok());
  EXPECT_EQ(robot.error().str(),
            dir +
                "/robot.yaml:9:16: base joint 'by' must be prismatic along y (is prismatic with "
                "axis in the root frame (1.000000, 0.000000, 0.000000)) (mobile_base.joints[1])");
}

}  // namespace
}  // namespace scs
