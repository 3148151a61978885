// What urdf-info prints about a robot's joints: Justin's base, torso, coupled joint, both
// arms, hands and neck each get their role, and the coupling reads as an equation.
#include <gtest/gtest.h>

#include "core/robot/robot_registry.h"
#include "core/robot/robot_summary.h"

namespace scs {
namespace {

TEST(RobotSummary, JustinJointRoles) {
  const RobotSpec* spec = RobotRegistry::builtin().find("justin");
  ASSERT_NE(spec, nullptr);
  auto robot = load_robot(*spec);
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  const std::vector<std::string> roles = joint_roles(robot.value());
  auto role = [&](const char* joint) {
    const int ji = robot->model.joint_index(joint);
    return ji < 0 ? std::string("missing") : roles[static_cast<std::size_t>(ji)];
  };
  EXPECT_EQ(role("justin_base_x"), "base x");
  EXPECT_EQ(role("justin_base_y"), "base y");
  EXPECT_EQ(role("justin_base_yaw"), "base yaw");
  EXPECT_EQ(role("justin_torso_joint1"), "torso");
  EXPECT_EQ(role("justin_torso_joint3"), "torso");
  EXPECT_EQ(role("justin_torso_joint4"), "coupled");
  EXPECT_EQ(role("justin_right_joint7"), "arm right");
  EXPECT_EQ(role("justin_left_joint1"), "arm left");
  EXPECT_EQ(role("justin_right_thumb_joint1"), "hand");
  EXPECT_EQ(role("justin_left_finger3_joint2"), "mimic of justin_left_thumb_joint1");
  EXPECT_EQ(role("justin_neck_tilt"), "other");
  EXPECT_EQ(role("justin_right_flange_joint"), "");  // fixed
  ASSERT_EQ(spec->couplings.size(), 1u);
  EXPECT_EQ(coupling_text(spec->couplings[0]),
            "justin_torso_joint4 = -1 * justin_torso_joint2 - 1 * justin_torso_joint3");
}

TEST(RobotSummary, EdanBaseIsDifferential) {
  const RobotSpec* spec = RobotRegistry::builtin().find("edan");
  ASSERT_NE(spec, nullptr);
  ASSERT_TRUE(spec->mobile_base.has_value());
  EXPECT_EQ(mobile_base_text(*spec->mobile_base),
            "differential base: edan_base_x (x), edan_base_y (y), edan_base_yaw (yaw); up to 0.8 "
            "m/s, 1 rad/s; footprint 1.1 x 0.65 m; wheel radius 0.17 m, track 0.55 m");
  JointCoupling c{"q", {{"a", 0.5}, {"b", -2.0}}, 0.1};
  EXPECT_EQ(coupling_text(c), "q = 0.1 + 0.5 * a - 2 * b");
}

}  // namespace
}  // namespace scs
