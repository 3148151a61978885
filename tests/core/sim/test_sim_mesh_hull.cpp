// Collision hulls of mesh files, and a robot whose links collide through such hulls.
#include <gtest/gtest.h>

#include <memory>

#include "core/robot/robot_registry.h"
#include "core/robot/urdf_loader.h"
#include "core/sim/mesh_hull.h"
#include "core/sim/scene.h"
#include "core/sim/simulation.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

// A unit cube sampled densely on its faces: its hull is the 8 corners.
std::string dense_cube_obj() {
  std::string obj;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const double a = i / 10.0 - 0.5, b = j / 10.0 - 0.5;
      for (double c : {-0.5, 0.5}) {
        obj += "v " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
        obj += "v " + std::to_string(c) + " " + std::to_string(a) + " " + std::to_string(b) + "\n";
        obj += "v " + std::to_string(b) + " " + std::to_string(c) + " " + std::to_string(a) + "\n";
      }
    }
  }
  // Assimp keeps only vertices that faces use: one triangle per three vertices.
  for (int f = 0; f < 11 * 11 * 2; ++f) {
    obj += "f " + std::to_string(3 * f + 1) + " " + std::to_string(3 * f + 2) + " " +
           std::to_string(3 * f + 3) + "\n";
  }
  return obj;
}

TEST(MeshHull, ReducesADenseMeshToItsCornersAndScalesIt) {
  const std::string dir = test::make_temp_dir("scs-hull");
  test::write_file(dir + "/cube.obj", dense_cube_obj());
  const auto hull = convex_hull_points(dir + "/cube.obj", Eigen::Vector3d(2.0, 1.0, 1.0));
  ASSERT_TRUE(hull.ok()) << hull.error().str();
  EXPECT_LE(hull->size(), 16u) << "726 input points, a handful kept";
  EXPECT_GE(hull->size(), 8u);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3d& p : hull.value()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(-1.0, -0.5, -0.5), 1e-6)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(1.0, 0.5, 0.5), 1e-6)) << hi.transpose();
}

TEST(MeshHull, ReportsUnreadableFiles) {
  const auto missing = convex_hull_points("/nonexistent/link.stl");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "/nonexistent/link.stl");
  EXPECT_NE(missing.error().message.find("cannot read mesh"), std::string::npos);
}

TEST(MeshHull, ObjectsFallingOnAMeshCollidedArmHitIt) {
  SCS_NEEDS_EXTERNAL_DATA();
  // example-robot-data's Panda collides through convex hulls of its STL meshes.
  UrdfLoadOptions options;
  options.packages.add("example-robot-data", test::example_robot_data_dir());
  const auto model =
      load_urdf_file(test::external_robots_dir() + "/panda_description/urdf/panda.urdf", options);
  ASSERT_TRUE(model.ok()) << model.error().str();
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  auto scene = load_scene_by_name("table");
  ASSERT_TRUE(scene.ok());
  SimRobotConfig robot;
  robot.gripper = spec->gripper;
  robot.flange_link = spec->flange_link;
  robot.q_initial = Eigen::VectorXd::Zero(model->dof);
  for (std::size_t k = 0; k < spec->arm_joints.size(); ++k) {
    const int j = model->joint_index(spec->arm_joints[k]);
    robot.q_initial[model->joints[static_cast<std::size_t>(j)].q_index] =
        spec->home_arm[static_cast<Eigen::Index>(k)];
  }
  auto sim = Simulation::create(model.value(), robot, scene.value());
  ASSERT_TRUE(sim.ok()) << sim.error().str();
  Simulation& s = *sim.value();
  s.set_joint_targets(robot.q_initial, Eigen::VectorXd::Zero(model->dof));
  const int hand = model->link_index("panda_hand");
  const int cube = s.object_index("blue_cube");
  Eigen::Isometry3d X_WO = s.object_pose(cube);
  X_WO.translation() = s.link_pose(hand).translation() + Eigen::Vector3d(0, 0, 0.15);
  s.set_object_pose(cube, X_WO);
  bool hit_the_arm = false;
  for (int i = 0; i < 400 && !hit_the_arm; ++i) {
    s.step();
    for (const ContactPoint& c : s.contacts()) {
      hit_the_arm = hit_the_arm || ((c.object_a == cube && c.link_b >= 0) ||
                                    (c.object_b == cube && c.link_a >= 0));
    }
  }
  EXPECT_TRUE(hit_the_arm) << "the cube fell through the arm";
  EXPECT_GT(s.object_pose(cube).translation().z(), s.link_pose(hand).translation().z());
  EXPECT_TRUE(s.q().allFinite());
}

}  // namespace
}  // namespace scs
