// URDF loading: real descriptions load as a user gives them; bad input gets a
// message naming file, line and element, never a crash or console spam.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/robot/urdf_loader.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

UrdfLoadOptions external_packages() {
  UrdfLoadOptions o;
  o.packages.add("example-robot-data", test::example_robot_data_dir());
  return o;
}

int count_type(const RobotModel& m, JointType t) {
  int n = 0;
  for (const Joint& j : m.joints) n += j.type == t;
  return n;
}

TEST(UrdfLoader, ExternalPandaHasSevenRevoluteAndTwoPrismaticJoints) {
  SCS_NEEDS_EXTERNAL_DATA();
  auto m = load_urdf_file(test::external_robots_dir() + "/panda_description/urdf/panda.urdf",
                          external_packages());
  ASSERT_TRUE(m.ok()) << m.error().str();
  EXPECT_EQ(m->name, "panda");
  EXPECT_EQ(m->dof, 9);
  EXPECT_EQ(count_type(*m, JointType::kRevolute), 7);
  EXPECT_EQ(count_type(*m, JointType::kPrismatic), 2);
  const Joint& j4 = m->joints[static_cast<std::size_t>(m->joint_index("panda_joint4"))];
  EXPECT_DOUBLE_EQ(j4.lower, -3.0718);
  EXPECT_DOUBLE_EQ(j4.upper, -0.0698);
  EXPECT_EQ(j4.q_index, 3);
  // Meshes resolved through the package map to existing files.
  const Link& l1 = m->links[static_cast<std::size_t>(m->link_index("panda_link1"))];
  ASSERT_EQ(l1.visuals.size(), 1u);
  EXPECT_TRUE(std::filesystem::is_regular_file(l1.visuals[0].mesh_path)) << l1.visuals[0].mesh_path;
  EXPECT_THAT(l1.visuals[0].mesh_path, HasSubstr("meshes/visual/link1.dae"));
  ASSERT_TRUE(l1.inertial.has_value());
  EXPECT_GT(l1.inertial->mass_kg, 0.0);
}

TEST(UrdfLoader, ExternalKinovaLoadsWithContinuousJointsUnlimited) {
  SCS_NEEDS_EXTERNAL_DATA();
  auto m = load_urdf_file(test::external_robots_dir() + "/kinova_description/robots/kinova.urdf",
                          external_packages());
  ASSERT_TRUE(m.ok()) << m.error().str();
  EXPECT_EQ(m->dof, 6);
  EXPECT_EQ(count_type(*m, JointType::kContinuous), 3);
  const Joint& j1 = m->joints[static_cast<std::size_t>(m->joint_index("j2s6s200_joint_1"))];
  EXPECT_TRUE(std::isinf(j1.lower) && std::isinf(j1.upper));
}

TEST(UrdfLoader, ParentsComeBeforeChildren) {
  SCS_NEEDS_EXTERNAL_DATA();
  auto m = load_urdf_file(test::external_robots_dir() + "/panda_description/urdf/panda.urdf",
                          external_packages());
  ASSERT_TRUE(m.ok());
  for (std::size_t i = 1; i < m->links.size(); ++i) {
    const Joint& j = m->joints[static_cast<std::size_t>(m->links[i].parent_joint)];
    EXPECT_LT(j.parent_link, static_cast<int>(i));
    EXPECT_EQ(j.child_link, static_cast<int>(i));
  }
}

TEST(UrdfLoader, RosPackagePathResolvesPackages) {
  SCS_NEEDS_EXTERNAL_DATA();
  // ROS_PACKAGE_PATH lists directories that hold packages, or are packages.
  const auto root = test::make_temp_dir("rospp");
  std::filesystem::create_directory_symlink(test::example_robot_data_dir(),
                                            root + "/example-robot-data");
  UrdfLoadOptions o;
  o.packages.add_search_path_list("/nonexistent:" + root);
  auto m = load_urdf_file(test::external_robots_dir() + "/panda_description/urdf/panda.urdf", o);
  ASSERT_TRUE(m.ok()) << m.error().str();
  EXPECT_EQ(m->dof, 9);
}

constexpr const char* kTwoLinkHeader = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"/>
)";

std::string tiny_robot(const std::string& joint_type = "revolute", const std::string& mass = "1.0",
                       const std::string& geometry = "<box size=\"0.1 0.1 0.1\"/>",
                       const std::string& lower = "-1") {
  return std::string(kTwoLinkHeader) +
         "  <link name=\"arm\">\n"
         "    <inertial><mass value=\"" +
         mass +
         "\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
         "izz=\"0.01\"/></inertial>\n"
         "    <visual><geometry>" +
         geometry +
         "</geometry></visual>\n"
         "  </link>\n"
         "  <joint name=\"j1\" type=\"" +
         joint_type +
         "\">\n"
         "    <parent link=\"base\"/><child link=\"arm\"/>\n"
         "    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>\n"
         "    <limit lower=\"" +
         lower +
         "\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n"
         "  </joint>\n"
         "</robot>\n";
}

Diagnostic load_error(const std::string& xml, const UrdfLoadOptions& o = {}) {
  const auto dir = test::make_temp_dir("urdf");
  const std::string path = dir + "/robot.urdf";
  test::write_file(path, xml);
  auto m = load_urdf_file(path, o);
  EXPECT_FALSE(m.ok());
  if (m.ok()) return {};
  EXPECT_EQ(m.error().file, path);
  return m.error();
}

TEST(UrdfLoader, TinyRobotLoads) {
  const auto dir = test::make_temp_dir("urdf");
  test::write_file(dir + "/robot.urdf", tiny_robot());
  auto m = load_urdf_file(dir + "/robot.urdf");
  ASSERT_TRUE(m.ok()) << m.error().str();
  EXPECT_EQ(m->dof, 1);
  EXPECT_TRUE(m->warnings.empty());
}

TEST(UrdfLoader, MalformedXmlNamesTheLine) {
  std::string xml = tiny_robot();
  xml.replace(xml.find("</joint>"), 8, "</jont>");
  const Diagnostic d = load_error(xml);
  EXPECT_THAT(d.message, HasSubstr("malformed XML"));
  EXPECT_EQ(d.line, 8);  // the <joint> that is never closed
  EXPECT_THAT(d.message, HasSubstr("joint"));
}

TEST(UrdfLoader, UnknownJointTypeNamesJointAndLine) {
  const Diagnostic d = load_error(tiny_robot("rotary"));
  EXPECT_THAT(d.message, HasSubstr("unknown joint type 'rotary'"));
  EXPECT_EQ(d.line, 8);
  EXPECT_THAT(d.element, HasSubstr("joint 'j1'"));
}

TEST(UrdfLoader, FloatingJointIsReportedUnsupported) {
  const Diagnostic d = load_error(tiny_robot("floating"));
  EXPECT_THAT(d.message, HasSubstr("not supported"));
}

TEST(UrdfLoader, BadNumberNamesAttributeAndLine) {
  const Diagnostic d = load_error(tiny_robot("revolute", "1.0kg"));
  EXPECT_THAT(d.message, HasSubstr("bad number '1.0kg'"));
  EXPECT_EQ(d.line, 5);
  EXPECT_THAT(d.element, HasSubstr("link 'arm' > inertial > mass@value"));
  EXPECT_THAT(d.str(), HasSubstr("robot.urdf:5: bad number"));
}

TEST(UrdfLoader, BadNumberInLimitIsCaught) {
  const Diagnostic d =
      load_error(tiny_robot("revolute", "1.0", "<box size=\"0.1 0.1 0.1\"/>", "-1..5"));
  EXPECT_THAT(d.message, HasSubstr("bad number '-1..5'"));
  EXPECT_THAT(d.element, HasSubstr("joint 'j1' > limit@lower"));
}

TEST(UrdfLoader, WrongNumberCountIsCaught) {
  const Diagnostic d = load_error(tiny_robot("revolute", "1.0", "<box size=\"0.1 0.1\"/>"));
  EXPECT_THAT(d.message, HasSubstr("expected 3 numbers"));
  EXPECT_THAT(d.element, HasSubstr("box@size"));
}

TEST(UrdfLoader, ZeroMassOnMovingLinkIsRejected) {
  const Diagnostic d = load_error(tiny_robot("revolute", "0"));
  EXPECT_THAT(d.message, HasSubstr("moving link (joint 'j1') has mass 0"));
  EXPECT_THAT(d.element, HasSubstr("link 'arm'"));
  EXPECT_EQ(d.line, 4);
}

TEST(UrdfLoader, NegativeMassIsRejected) {
  const Diagnostic d = load_error(tiny_robot("revolute", "-2"));
  EXPECT_THAT(d.message, HasSubstr("negative mass"));
}

TEST(UrdfLoader, MissingMeshNamesThePath) {
  const Diagnostic d =
      load_error(tiny_robot("revolute", "1", "<mesh filename=\"meshes/nothere.stl\"/>"));
  EXPECT_THAT(d.message, HasSubstr("mesh file not found"));
  EXPECT_THAT(d.message, HasSubstr("meshes/nothere.stl"));
  EXPECT_EQ(d.line, 6);
}

TEST(UrdfLoader, MissingPackageSaysHowToFixIt) {
  const Diagnostic d =
      load_error(tiny_robot("revolute", "1", "<mesh filename=\"package://nopkg/m.stl\"/>"));
  EXPECT_THAT(d.message, HasSubstr("package 'nopkg' not found"));
  EXPECT_THAT(d.message, HasSubstr("--package-path nopkg=DIR"));
  EXPECT_EQ(d.line, 6);
}

TEST(UrdfLoader, FileUriAndRelativeMeshPathsResolve) {
  const auto dir = test::make_temp_dir("urdfmesh");
  test::write_file(dir + "/meshes/part.stl", "solid x\nendsolid x\n");
  test::write_file(dir + "/rel.urdf",
                   tiny_robot("revolute", "1", "<mesh filename=\"meshes/part.stl\"/>"));
  test::write_file(
      dir + "/abs.urdf",
      tiny_robot("revolute", "1", "<mesh filename=\"file://" + dir + "/meshes/part.stl\"/>"));
  for (const char* f : {"/rel.urdf", "/abs.urdf"}) {
    auto m = load_urdf_file(dir + f);
    ASSERT_TRUE(m.ok()) << m.error().str();
    EXPECT_EQ(m->links[1].visuals[0].mesh_path,
              std::filesystem::canonical(dir + "/meshes/part.stl").string());
  }
}

TEST(UrdfLoader, UrdfdomErrorsAreCapturedNotPrinted) {
  // A joint naming a child link that does not exist: urdfdom rejects it through
  // console_bridge; the message must come back to us, not go to stderr.
  std::string xml = tiny_robot();
  xml.replace(xml.find("<child link=\"arm\"/>"), 19, "<child link=\"ghost\"/>");
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const Diagnostic d = load_error(xml);
  const std::string err = testing::internal::GetCapturedStderr();
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
  EXPECT_THAT(d.message, HasSubstr("ghost"));
  EXPECT_EQ(d.line, 8);
}

TEST(UrdfLoader, MissingFileAndNonRobotRootAreReported) {
  auto m = load_urdf_file("/nonexistent/robot.urdf");
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.error().str(), HasSubstr("/nonexistent/robot.urdf: file not found"));
  const Diagnostic d = load_error("<?xml version=\"1.0\"?>\n<world/>\n");
  EXPECT_THAT(d.message, HasSubstr("root element must be <robot>"));
  EXPECT_EQ(d.line, 2);
}

TEST(UrdfLoader, InvertedLimitsAreRejected) {
  const Diagnostic d = load_error(tiny_robot("revolute", "1", "<box size=\"0.1 0.1 0.1\"/>", "2"));
  EXPECT_THAT(d.message, HasSubstr("above upper limit"));
}

}  // namespace
}  // namespace scs
