// Simulation::ray_cast on cylinders and spheres: hit exactly (analytic), where a wrist
// camera's depth would otherwise be off by Bullet's convex-cast tolerance. Points, normals
// and distances against the geometry computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "support/perception_rig.h"

namespace scs::perception {
namespace {

using test::cylinder;
using test::panda_in;
using test::scene_with;
using test::sphere;

// One ray, the robot out of the way.
RayHit cast(const Simulation& sim, const Eigen::Vector3d& p_WA, const Eigen::Vector3d& p_WB) {
  std::vector<RayHit> hits;
  RayCastOptions no_robot;
  no_robot.hit_robot = false;
  sim.ray_cast({{p_WA, p_WB}}, &hits, no_robot);
  return hits.at(0);
}

TEST(SimRayCastPrimitives, CylinderSideAndCapAreHitExactly) {
  // A can of radius 3 cm and height 12 cm standing at (0.5, 0.3).
  auto loop = panda_in(scene_with({cylinder("can", 0.03, 0.12, 0.5, 0.3)}));
  const Simulation& sim = loop->sim();
  const int can = sim.object_index("can");

  const RayHit side = cast(sim, {0.2, 0.3, 0.06}, {0.8, 0.3, 0.06});
  ASSERT_TRUE(side.hit);
  EXPECT_EQ(side.object, can);
  EXPECT_NEAR(side.p_W.x(), 0.47, 1e-9);
  EXPECT_NEAR(side.distance_m, 0.27, 1e-9);
  EXPECT_NEAR((side.n_W - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-9);

  // Off the axis by 2 cm: the side at sqrt(0.03^2 - 0.02^2) before the axis.
  const RayHit chord = cast(sim, {0.2, 0.32, 0.06}, {0.8, 0.32, 0.06});
  ASSERT_TRUE(chord.hit);
  const double x = 0.5 - std::sqrt(0.03 * 0.03 - 0.02 * 0.02);
  EXPECT_NEAR(chord.p_W.x(), x, 1e-9);
  EXPECT_NEAR((chord.n_W - Eigen::Vector3d(x - 0.5, 0.02, 0.0) / 0.03).norm(), 0.0, 1e-9);

  const RayHit cap = cast(sim, {0.51, 0.29, 0.5}, {0.51, 0.29, -0.1});
  ASSERT_TRUE(cap.hit);
  EXPECT_EQ(cap.object, can);
  EXPECT_NEAR(cap.p_W.z(), 0.12, 1e-9);
  EXPECT_NEAR(cap.n_W.z(), 1.0, 1e-9);

  // Past the rim by a millimetre: the table, not the can.
  const RayHit past = cast(sim, {0.531, 0.3, 0.5}, {0.531, 0.3, -0.1});
  ASSERT_TRUE(past.hit);
  EXPECT_NE(past.object, can);
  EXPECT_NEAR(past.p_W.z(), 0.0, 1e-9);
}

TEST(SimRayCastPrimitives, ARayFromInsideAPrimitiveDoesNotHitIt) {
  auto loop = panda_in(
      scene_with({cylinder("can", 0.03, 0.12, 0.5, 0.3), sphere("ball", 0.04, {0.5, -0.3, 0.04})}));
  const Simulation& sim = loop->sim();
  EXPECT_FALSE(cast(sim, {0.5, 0.3, 0.06}, {0.9, 0.3, 0.06}).hit);
  EXPECT_FALSE(cast(sim, {0.5, -0.3, 0.04}, {0.9, -0.3, 0.04}).hit);
}

TEST(SimRayCastPrimitives, SphereIsHitOnItsSurfaceWithItsNormal) {
  const Eigen::Vector3d c(0.5, -0.3, 0.04);
  auto loop = panda_in(scene_with({sphere("ball", 0.04, c)}));
  const Simulation& sim = loop->sim();
  const int ball = sim.object_index("ball");

  const RayHit top = cast(sim, c + Eigen::Vector3d(0, 0, 0.5), c - Eigen::Vector3d(0, 0, 0.5));
  ASSERT_TRUE(top.hit);
  EXPECT_EQ(top.object, ball);
  EXPECT_NEAR(top.distance_m, 0.46, 1e-9);

  // An oblique ray off the centre: the point is on the sphere, the normal radial.
  const RayHit oblique =
      cast(sim, c + Eigen::Vector3d(-0.3, 0.01, 0.2), c + Eigen::Vector3d(0.3, 0.02, -0.2));
  ASSERT_TRUE(oblique.hit);
  EXPECT_EQ(oblique.object, ball);
  EXPECT_NEAR((oblique.p_W - c).norm(), 0.04, 1e-9);
  EXPECT_NEAR((oblique.n_W - (oblique.p_W - c) / 0.04).norm(), 0.0, 1e-9);
  EXPECT_LT(oblique.p_W.x(), c.x()) << "the near side, not the far one";
}

TEST(SimRayCastPrimitives, ALyingCylinderIsHitOnItsCurvedTop) {
  SceneObject bar = cylinder("bar", 0.02, 0.3, 0.5, 0.3);
  bar.X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  bar.X_WO.translation().z() = 0.02;
  auto loop = panda_in(scene_with({bar}));
  const Simulation& sim = loop->sim();
  // Down onto the bar 1 cm beside its axis (its axis is along y now).
  const RayHit h = cast(sim, {0.51, 0.35, 0.5}, {0.51, 0.35, -0.1});
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.object, sim.object_index("bar"));
  EXPECT_NEAR(h.p_W.z(), 0.02 + std::sqrt(0.02 * 0.02 - 0.01 * 0.01), 1e-9);
  EXPECT_NEAR(h.n_W.y(), 0.0, 1e-9) << "no component along the axis on the curved side";
  // Along the axis from beyond its end: the flat end face.
  const RayHit end = cast(sim, {0.5, 0.8, 0.02}, {0.5, 0.0, 0.02});
  ASSERT_TRUE(end.hit);
  EXPECT_NEAR(end.p_W.y(), 0.45, 1e-9);
  EXPECT_NEAR(end.n_W.y(), 1.0, 1e-9);
}

}  // namespace
}  // namespace scs::perception
