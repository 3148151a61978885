// `scstudio urdf-info` as a user runs it: real descriptions succeed, bad input
// gets exit code 2 and a message naming the problem, never a crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> with_package(std::vector<std::string> args) {
  args.push_back("--package-path");
  args.push_back("example-robot-data=" + test::example_robot_data_dir());
  return args;
}

TEST(CliUrdfInfo, ExternalPandaReportsSevenRevoluteTwoPrismatic) {
  SCS_NEEDS_EXTERNAL_DATA();
  const auto r = test::run_scstudio(with_package(
      {"urdf-info", test::external_robots_dir() + "/panda_description/urdf/panda.urdf"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("robot: panda"));
  EXPECT_THAT(r.out, HasSubstr("dof: 9 (7 revolute, 0 continuous, 2 prismatic"));
  EXPECT_THAT(r.out, HasSubstr("panda_joint4"));
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("warning")));  // loads as it is, no fallback
}

TEST(CliUrdfInfo, ExternalKinovaJsonListsJointsAndEndEffectorPose) {
  SCS_NEEDS_EXTERNAL_DATA();
  const auto r = test::run_scstudio(with_package(
      {"urdf-info", test::external_robots_dir() + "/kinova_description/robots/kinova.urdf",
       "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "kinova");
  EXPECT_EQ(j["dof"], 6);
  EXPECT_EQ(j["joint_counts"]["revolute"], 3);
  EXPECT_EQ(j["joint_counts"]["continuous"], 3);
  EXPECT_EQ(j["joints"].size(), 6u);
  EXPECT_TRUE(j["joints"][0]["lower"].is_null());  // continuous: unlimited
  EXPECT_EQ(j["end_effector"]["pose_at_zero"]["xyz"].size(), 3u);
  EXPECT_TRUE(j["warnings"].empty());
}

TEST(CliUrdfInfo, ShippedRobotByIdUsesItsFlange) {
  const auto r = test::run_scstudio({"urdf-info", "panda", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end_effector"]["link"], "panda_link8");
  // Panda flange at q = 0: 0.088 m forward, 0.926 m up (Franka's DH).
  EXPECT_NEAR(j["end_effector"]["pose_at_zero"]["xyz"][0].get<double>(), 0.088, 1e-9);
  EXPECT_NEAR(j["end_effector"]["pose_at_zero"]["xyz"][2].get<double>(), 0.926, 1e-9);
}

TEST(CliUrdfInfo, MobileRobotsListBaseJointsCouplingsAndArms) {
  auto r = test::run_scstudio({"urdf-info", "justin"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("justin_base_x"));
  EXPECT_THAT(r.out, HasSubstr("base yaw"));
  EXPECT_THAT(r.out, HasSubstr("mobile base: holonomic base: justin_base_x (x), justin_base_y "
                               "(y), justin_base_yaw (yaw)"));
  EXPECT_THAT(r.out, HasSubstr("couplings:\n  justin_torso_joint4 = -1 * justin_torso_joint2 - 1 "
                               "* justin_torso_joint3\n"));
  EXPECT_THAT(r.out, HasSubstr("torso joints: justin_torso_joint1 justin_torso_joint2 "
                               "justin_torso_joint3\n"));
  EXPECT_THAT(r.out, HasSubstr("arms: right (active, flange justin_right_flange), left (flange "
                               "justin_left_flange)"));
  r = test::run_scstudio({"urdf-info", "edan", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mobile_base"]["type"], "differential");
  EXPECT_EQ(j["mobile_base"]["joints"][0], "edan_base_x");
  EXPECT_EQ(j["joints"][2]["role"], "base yaw");
  EXPECT_EQ(j["joints"][3]["role"], "arm");
  EXPECT_TRUE(j["couplings"].empty());
}

TEST(CliUrdfInfo, MissingPackageIsBadInput) {
  SCS_NEEDS_EXTERNAL_DATA();
  const auto r = test::run_scstudio(
      {"urdf-info", test::external_robots_dir() + "/panda_description/urdf/panda.urdf"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("package 'example-robot-data' not found"));
  EXPECT_THAT(r.err, HasSubstr("panda.urdf:10:"));
}

struct BadCase {
  const char* name;
  std::string xml;
  const char* expected;
  bool strict_only = false;  // without --strict a warning, and the robot loads
};

std::string robot_with(const std::string& joint_type, const std::string& mass,
                       const std::string& geometry) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"bad\">\n  <link name=\"base\"/>\n"
         "  <link name=\"arm\">\n"
         "    <inertial><mass value=\"" +
         mass +
         "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n"
         "    <visual><geometry>" +
         geometry +
         "</geometry></visual>\n  </link>\n"
         "  <joint name=\"j\" type=\"" +
         joint_type +
         "\"><parent link=\"base\"/><child link=\"arm\"/>\n"
         "    <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
         "velocity=\"1\"/></joint>\n</robot>\n";
}

// The same robot, its moving link without <inertial>.
std::string no_inertial_robot(const std::string& geometry) {
  std::string xml = robot_with("revolute", "1", geometry);
  const auto from = xml.find("    <inertial>");
  xml.erase(from, xml.find("</inertial>\n") + 12 - from);
  return xml;
}

TEST(CliUrdfInfo, EachBadInputGetsASpecificMessageAndExitCode2) {
  const std::string box = "<box size=\"1 1 1\"/>";
  const std::vector<BadCase> cases = {
      {"malformed", "<?xml version=\"1.0\"?>\n<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n",
       "malformed XML"},
      {"joint_type", robot_with("hinge", "1", box),
       ":8: unknown joint type 'hinge' (joint 'j'@type)"},
      {"mesh", robot_with("revolute", "1", "<mesh filename=\"gone.stl\"/>"),
       ":6: mesh file not found", true},
      {"number", robot_with("revolute", "one", box),
       ":5: bad number 'one' (link 'arm' > inertial > mass@value)"},
      {"package", robot_with("revolute", "1", "<mesh filename=\"package://ghost/m.stl\"/>"),
       ":6: package 'ghost' not found"},
      {"zero_mass", robot_with("revolute", "0", box), "has mass 0"},
      {"no_inertial", no_inertial_robot(box),
       ":4: moving link (joint 'j') has no mass: add an <inertial> with a positive mass "
       "(link 'arm')",
       true},
  };
  const auto dir = test::make_temp_dir("cli-bad");
  for (const BadCase& c : cases) {
    const std::string path = dir + "/" + c.name + ".urdf";
    test::write_file(path, c.xml);
    for (const bool strict : {true, false}) {
      if (!strict && c.strict_only) continue;
      std::vector<std::string> args = {"urdf-info", path};
      if (strict) args.emplace_back("--strict");
      const auto r = test::run_scstudio(args);
      EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out << r.err;
      EXPECT_THAT(r.err, HasSubstr(path)) << c.name;
      EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.name;
      EXPECT_EQ(r.out, "") << c.name;
    }
  }
}

TEST(CliUrdfInfo, WithoutStrictAMissingMeshAndAMissingInertialAreWarningsAndExitIs0) {
  const auto dir = test::make_temp_dir("cli-warn");
  const std::string path = dir + "/robot.urdf";
  test::write_file(path, no_inertial_robot("<mesh filename=\"gone.stl\"/>"));
  const auto r = test::run_scstudio({"urdf-info", path});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("dof: 1 (1 revolute"));
  const std::string mesh = std::filesystem::weakly_canonical(dir + "/gone.stl").string();
  // The mesh first (the link is read), then the mass computed from the placeholder drawn
  // in its place: 5 cm of water.
  EXPECT_THAT(r.out, HasSubstr("warning: " + path + ":5: visual mesh file not found: " + mesh +
                               " (from 'gone.stl'); the link is drawn as a magenta placeholder "
                               "box (link 'arm' > visual > mesh@filename)\n"
                               "warning: " +
                               path +
                               ":4: moving link (joint 'j') has no <inertial>; mass 0.125 kg "
                               "and inertia computed from its visual geometry (box) at 1000 "
                               "kg/m^3 (link 'arm')\n"));
  const auto j = test::run_scstudio({"urdf-info", path, "--json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(nlohmann::json::parse(j.out)["warnings"].size(), 2u);
}

TEST(CliUrdfInfo, UnknownEndEffectorLinkIsBadInput) {
  SCS_NEEDS_EXTERNAL_DATA();
  const auto r = test::run_scstudio(
      with_package({"urdf-info", test::external_robots_dir() + "/panda_description/urdf/panda.urdf",
                    "--ee", "panda_link99"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("end-effector link 'panda_link99' not found"));
}

TEST(CliUrdfInfo, UsageErrorsAreBadInput) {
  EXPECT_EQ(test::run_scstudio({"urdf-info"}).exit_code, 2);
  EXPECT_EQ(test::run_scstudio({"urdf-info", "a.urdf", "--bogus"}).exit_code, 2);
  EXPECT_EQ(test::run_scstudio({"frobnicate"}).exit_code, 2);
  const auto help = test::run_scstudio({"urdf-info", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("usage: scstudio urdf-info"));
}

}  // namespace
}  // namespace scs
