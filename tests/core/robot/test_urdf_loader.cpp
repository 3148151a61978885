// URDF loading: real descriptions load as a user gives them; bad input gets a
// message naming file, line and element, never a crash or console spam.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/robot/link_inertia.h"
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

// --- Real descriptions: fallbacks with warnings, refusals with --strict ------------------

// base + link 'arm' (line 4) with `body` inside, on revolute joint 'j1'.
std::string arm_robot(const std::string& body) {
  return std::string(kTwoLinkHeader) + "  <link name=\"arm\">\n" + body +
         "  </link>\n"
         "  <joint name=\"j1\" type=\"revolute\">\n"
         "    <parent link=\"base\"/><child link=\"arm\"/>\n"
         "    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>\n"
         "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n"
         "  </joint>\n"
         "</robot>\n";
}

std::string visual(const std::string& geometry, const std::string& origin = "") {
  return "    <visual>" + origin + "<geometry>" + geometry + "</geometry></visual>\n";
}
std::string collision(const std::string& geometry, const std::string& origin = "") {
  return "    <collision>" + origin + "<geometry>" + geometry + "</geometry></collision>\n";
}

struct Loaded {
  std::string path;
  RobotModel model;
};

Loaded load_ok(const std::string& xml, const std::string& dir = test::make_temp_dir("urdf")) {
  const std::string path = dir + "/robot.urdf";
  test::write_file(path, xml);
  auto m = load_urdf_file(path);
  if (!m.ok()) ADD_FAILURE() << m.error().str();
  return {path, m.ok() ? std::move(m.value()) : RobotModel{}};
}

const Inertial& arm_inertial(const Loaded& l) {
  static const Inertial kNone;
  const int i = l.model.link_index("arm");
  EXPECT_GE(i, 0);
  if (i < 0) return kNone;
  const Link& arm = l.model.links[static_cast<std::size_t>(i)];
  EXPECT_TRUE(arm.inertial.has_value());
  return arm.inertial ? *arm.inertial : kNone;
}

TEST(UrdfLoaderNoInertial, MassAndInertiaComeFromTheCollisionBox) {
  // The visual (a cylinder) is ignored when there is collision geometry.
  const Loaded l =
      load_ok(arm_robot(visual("<cylinder radius=\"0.5\" length=\"1\"/>") +
                        collision("<box size=\"0.1 0.2 0.3\"/>", "<origin xyz=\"0 0 0.15\"/>")));
  const Inertial& in = arm_inertial(l);
  EXPECT_NEAR(in.mass_kg, 1000.0 * 0.1 * 0.2 * 0.3, 1e-9);  // 6 kg of water
  EXPECT_TRUE(in.X_LC.translation().isApprox(Eigen::Vector3d(0, 0, 0.15), 1e-12));
  // m/12 (b^2 + c^2, a^2 + c^2, a^2 + b^2)
  const Eigen::Vector3d I_expected = 6.0 / 12.0 * Eigen::Vector3d(0.13, 0.10, 0.05);
  EXPECT_TRUE(in.I_C.diagonal().isApprox(I_expected, 1e-9)) << in.I_C;
  EXPECT_NEAR((in.I_C - Eigen::Matrix3d(in.I_C.diagonal().asDiagonal())).norm(), 0.0, 1e-12);
  EXPECT_THAT(
      l.model.warnings,
      ::testing::ElementsAre(
          l.path + ":4: moving link (joint 'j1') has no <inertial>; mass 6 kg and inertia "
                   "computed from its collision geometry (box) at 1000 kg/m^3 (link 'arm')"));
}

TEST(UrdfLoaderNoInertial, ACylinderAlongZ) {
  const Loaded l = load_ok(arm_robot(collision("<cylinder radius=\"0.05\" length=\"0.2\"/>")));
  const Inertial& in = arm_inertial(l);
  const double m = 1000.0 * M_PI * 0.05 * 0.05 * 0.2;  // 1.571 kg
  EXPECT_NEAR(in.mass_kg, m, 1e-9);
  const double lateral = m * (3 * 0.05 * 0.05 + 0.2 * 0.2) / 12.0;
  EXPECT_TRUE(in.I_C.diagonal().isApprox(Eigen::Vector3d(lateral, lateral, 0.5 * m * 0.0025), 1e-9))
      << in.I_C;
  EXPECT_THAT(
      l.model.warnings,
      ::testing::ElementsAre(
          l.path + ":4: moving link (joint 'j1') has no <inertial>; mass 1.571 kg and inertia "
                   "computed from its collision geometry (cylinder) at 1000 kg/m^3 (link 'arm')"));
}

TEST(UrdfLoaderNoInertial, ASphereAndABoxTogetherCombineAboutTheirCommonCentre) {
  // A 0.1 m sphere at the origin and a 0.2 m cube at x = 0.3.
  const Loaded l =
      load_ok(arm_robot(collision("<sphere radius=\"0.1\"/>") +
                        collision("<box size=\"0.2 0.2 0.2\"/>", "<origin xyz=\"0.3 0 0\"/>")));
  const Inertial& in = arm_inertial(l);
  const double ms = 1000.0 * 4.0 / 3.0 * M_PI * 1e-3, mb = 8.0;
  EXPECT_NEAR(in.mass_kg, ms + mb, 1e-9);
  const double xc = mb * 0.3 / (ms + mb);
  EXPECT_TRUE(in.X_LC.translation().isApprox(Eigen::Vector3d(xc, 0, 0), 1e-12));
  // About the common centre: each body's own inertia plus m d^2 off the x axis.
  const double Is = 0.4 * ms * 0.01, Ib = mb / 12.0 * 0.08;
  const double Iyy = Is + ms * xc * xc + Ib + mb * (0.3 - xc) * (0.3 - xc);
  EXPECT_TRUE(in.I_C.diagonal().isApprox(Eigen::Vector3d(Is + Ib, Iyy, Iyy), 1e-9)) << in.I_C;
  EXPECT_THAT(l.model.warnings[0], HasSubstr("mass 12.19 kg and inertia computed from its "
                                             "collision geometry (sphere, box)"));
}

// A tetrahedron with legs a along x, y, z: volume a^3/6 (a sixth of its bounding box),
// centroid (a/4, a/4, a/4), inertia about it m a^2 [3/40 on, 1/80 off the diagonal].
std::string tetrahedron_stl(double a) {
  const std::string p0 = "0 0 0", px = std::to_string(a) + " 0 0",
                    py = "0 " + std::to_string(a) + " 0", pz = "0 0 " + std::to_string(a);
  auto facet = [](const std::string& u, const std::string& v, const std::string& w) {
    return "facet normal 0 0 0\n outer loop\n  vertex " + u + "\n  vertex " + v + "\n  vertex " +
           w + "\n endloop\nendfacet\n";
  };
  return "solid tetra\n" + facet(p0, py, px) + facet(p0, px, pz) + facet(p0, pz, py) +
         facet(px, py, pz) + "endsolid tetra\n";
}

TEST(UrdfLoaderNoInertial, AMeshCountsAsTheVolumeOfItsHullNotItsBoundingBox) {
  const auto dir = test::make_temp_dir("urdf-tetra");
  test::write_file(dir + "/meshes/tetra.stl", tetrahedron_stl(0.3));
  const Loaded l = load_ok(arm_robot(collision("<mesh filename=\"meshes/tetra.stl\"/>")), dir);
  const Inertial& in = arm_inertial(l);
  const double m = 1000.0 * 0.3 * 0.3 * 0.3 / 6.0;  // 4.5 kg; the bounding box would give 27
  EXPECT_NEAR(in.mass_kg, m, 1e-5);
  EXPECT_TRUE(in.X_LC.translation().isApprox(Eigen::Vector3d::Constant(0.075), 1e-6));
  Eigen::Matrix3d I_expected = Eigen::Matrix3d::Constant(m * 0.09 / 80.0);
  I_expected.diagonal().setConstant(m * 0.09 * 3.0 / 40.0);
  EXPECT_TRUE(in.I_C.isApprox(I_expected, 1e-5)) << in.I_C;
  EXPECT_THAT(
      l.model.warnings,
      ::testing::ElementsAre(
          l.path + ":4: moving link (joint 'j1') has no <inertial>; mass 4.5 kg and inertia "
                   "computed from its collision geometry (mesh) at 1000 kg/m^3 (link 'arm')"));
}

TEST(UrdfLoaderNoInertial, WithoutCollisionTheVisualGeometryIsUsed) {
  const Loaded l = load_ok(arm_robot(visual("<box size=\"0.1 0.1 0.1\"/>")));
  EXPECT_NEAR(arm_inertial(l).mass_kg, 1.0, 1e-12);
  EXPECT_THAT(l.model.warnings,
              ::testing::ElementsAre(
                  l.path + ":4: moving link (joint 'j1') has no <inertial>; mass 1 kg and inertia "
                           "computed from its visual geometry (box) at 1000 kg/m^3 (link 'arm')"));
}

TEST(UrdfLoaderNoInertial, WithoutAnyGeometryItIsAWarningAndLoadingContinues) {
  const Loaded l = load_ok(arm_robot(""));
  ASSERT_EQ(l.model.links.size(), 2u);
  EXPECT_FALSE(l.model.links[1].inertial.has_value());
  EXPECT_THAT(
      l.model.warnings,
      ::testing::ElementsAre(l.path + ":4: moving link (joint 'j1') has no <inertial> and no "
                                      "geometry with a volume to compute one from; the "
                                      "simulation gives it its minimum mass (link 'arm')"));
}

TEST(UrdfLoaderNoInertial, StrictRefusesWithTodaysMessage) {
  const auto dir = test::make_temp_dir("urdf");
  test::write_file(dir + "/robot.urdf", arm_robot(collision("<box size=\"0.1 0.2 0.3\"/>")));
  UrdfLoadOptions strict;
  strict.strict = true;
  auto m = load_urdf_file(dir + "/robot.urdf", strict);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().str(), dir +
                                 "/robot.urdf:4: moving link (joint 'j1') has no mass: add an "
                                 "<inertial> with a positive mass (link 'arm')");
}

constexpr const char* kInertial =
    "    <inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" "
    "iyz=\"0\" izz=\"0.01\"/></inertial>\n";

std::string canonical(const std::string& p) {
  return std::filesystem::weakly_canonical(p).string();
}

TEST(UrdfLoaderMissingMesh, AMissingVisualMeshIsDrawnFromTheCollisionGeometry) {
  const auto dir = test::make_temp_dir("urdf");
  const Loaded l = load_ok(arm_robot(std::string(kInertial) +
                                     visual("<mesh filename=\"meshes/arm.dae\"/>",
                                            "<material name=\"blue\"><color rgba=\"0 0 1 1\"/>"
                                            "</material>") +
                                     collision("<cylinder radius=\"0.04\" length=\"0.3\"/>")),
                           dir);
  ASSERT_EQ(l.model.links.size(), 2u);
  const Link& arm = l.model.links[1];
  ASSERT_EQ(arm.visuals.size(), 1u);
  EXPECT_EQ(arm.visuals[0].type, Geometry::Type::kCylinder);
  EXPECT_DOUBLE_EQ(arm.visuals[0].radius_m, 0.04);
  EXPECT_EQ(arm.visuals[0].material.rgba, Eigen::Vector4d(0, 0, 1, 1));  // the visual's colour
  ASSERT_EQ(arm.collisions.size(), 1u);
  EXPECT_THAT(l.model.warnings,
              ::testing::ElementsAre(
                  l.path + ":6: visual mesh file not found: " + canonical(dir + "/meshes/arm.dae") +
                  " (from 'meshes/arm.dae'); the link is drawn from its "
                  "collision geometry (link 'arm' > visual > mesh@filename)"));
}

TEST(UrdfLoaderMissingMesh, WithoutCollisionGeometryItIsAMarkedPlaceholder) {
  const auto dir = test::make_temp_dir("urdf");
  const Loaded l = load_ok(arm_robot(std::string(kInertial) + visual("<mesh filename=\"arm.stl\"/>",
                                                                     "<origin xyz=\"0 0 0.2\"/>")),
                           dir);
  ASSERT_EQ(l.model.links.size(), 2u);
  const Link& arm = l.model.links[1];
  ASSERT_EQ(arm.visuals.size(), 1u);
  const Geometry& g = arm.visuals[0];
  EXPECT_EQ(g.type, Geometry::Type::kBox);
  EXPECT_EQ(g.box_size_m, Eigen::Vector3d::Constant(0.05));
  EXPECT_TRUE(g.X_LG.translation().isApprox(Eigen::Vector3d(0, 0, 0.2)));
  EXPECT_TRUE(g.material.has_color);
  EXPECT_EQ(g.material.rgba, Eigen::Vector4d(1, 0, 1, 1));  // magenta
  EXPECT_TRUE(arm.collisions.empty());
  EXPECT_THAT(l.model.warnings,
              ::testing::ElementsAre(
                  l.path + ":6: visual mesh file not found: " + canonical(dir + "/arm.stl") +
                  " (from 'arm.stl'); the link is drawn as a magenta "
                  "placeholder box (link 'arm' > visual > mesh@filename)"));
}

TEST(UrdfLoaderMissingMesh, AMissingCollisionMeshFallsBackToTheVisualOne) {
  const auto dir = test::make_temp_dir("urdf");
  const Loaded l =
      load_ok(arm_robot(std::string(kInertial) + visual("<box size=\"0.1 0.1 0.3\"/>") +
                        collision("<mesh filename=\"arm_collision.stl\"/>")),
              dir);
  ASSERT_EQ(l.model.links.size(), 2u);
  const Link& arm = l.model.links[1];
  ASSERT_EQ(arm.collisions.size(), 1u);
  EXPECT_EQ(arm.collisions[0].type, Geometry::Type::kBox);
  EXPECT_EQ(arm.collisions[0].box_size_m, Eigen::Vector3d(0.1, 0.1, 0.3));
  EXPECT_THAT(l.model.warnings,
              ::testing::ElementsAre(l.path + ":7: collision mesh file not found: " +
                                     canonical(dir + "/arm_collision.stl") +
                                     " (from 'arm_collision.stl'); the link collides as its "
                                     "visual geometry (link 'arm' > collision > mesh@filename)"));
}

TEST(UrdfLoaderMissingMesh, BothMissingGiveTwoWarningsAndPlaceholders) {
  // The same file for both, as many descriptions do: each warning names its own line.
  const auto dir = test::make_temp_dir("urdf");
  const Loaded l =
      load_ok(arm_robot(std::string(kInertial) + visual("<mesh filename=\"gone.dae\"/>") +
                        collision("<mesh filename=\"gone.dae\"/>")),
              dir);
  ASSERT_EQ(l.model.links.size(), 2u);
  const Link& arm = l.model.links[1];
  ASSERT_EQ(arm.visuals.size(), 1u);
  ASSERT_EQ(arm.collisions.size(), 1u);
  EXPECT_EQ(arm.collisions[0].box_size_m, Eigen::Vector3d::Constant(0.05));
  const std::string file = canonical(dir + "/gone.dae") + " (from 'gone.dae')";
  EXPECT_THAT(l.model.warnings,
              ::testing::ElementsAre(
                  l.path + ":6: visual mesh file not found: " + file +
                      "; the link is drawn as a magenta placeholder box (link 'arm' > visual > "
                      "mesh@filename)",
                  l.path + ":7: collision mesh file not found: " + file +
                      "; the link collides as a 5 cm placeholder box (link 'arm' > collision > "
                      "mesh@filename)"));
}

TEST(UrdfLoaderMissingMesh, StrictRefusesNamingThePathAndLine) {
  UrdfLoadOptions strict;
  strict.strict = true;
  const Diagnostic d =
      load_error(tiny_robot("revolute", "1", "<mesh filename=\"meshes/nothere.stl\"/>"), strict);
  EXPECT_EQ(d.line, 6);
  EXPECT_EQ(
      d.message,
      "mesh file not found: " +
          canonical(
              std::filesystem::path(d.file).parent_path().append("meshes/nothere.stl").string()) +
          " (from 'meshes/nothere.stl')");
  EXPECT_EQ(d.element, "link 'arm' > visual > mesh@filename");
}

TEST(UrdfLoaderMissingMesh, AnUnknownPackageIsStillAnError) {
  // Not a missing file but a missing setting: every mesh of the package would be gone.
  const Diagnostic d =
      load_error(tiny_robot("revolute", "1", "<mesh filename=\"package://nopkg/m.stl\"/>"));
  EXPECT_THAT(d.message, HasSubstr("package 'nopkg' not found"));
}

}  // namespace
}  // namespace scs
