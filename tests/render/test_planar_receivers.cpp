// Which faces catch planar shadows, and which casters a face can skip (no GL): a table
// top receives its shadow, a tilted or tiny box does not, and an object standing on a
// shelf casts onto the shelf, not onto the floor under it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "render/planar_receivers.h"
#include "render/render_math.h"

namespace scs::render {
namespace {

// The matrix that draws the unit box as a box of `size_m` centred at `centre_W`.
Eigen::Matrix4f box_matrix(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& size_m,
                           const Eigen::Matrix3d& R_WB = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = R_WB;
  X_WB.translation() = centre_W;
  return scaled(X_WB, size_m);
}

TEST(PlanarReceivers, ATableTopReceivesOverItsWholeFootprint) {
  // A 1.2 m x 0.8 m table top 4 cm thick, its top at 0.75 m.
  const auto face = top_face(box_matrix({0.5, 0.0, 0.73}, {1.2, 0.8, 0.04}));
  ASSERT_TRUE(face.has_value());
  EXPECT_NEAR(face->z, 0.75f, 1e-5f);
  EXPECT_NEAR(face->xy.min().x(), -0.1f, 1e-5f);
  EXPECT_NEAR(face->xy.max().x(), 1.1f, 1e-5f);
  EXPECT_NEAR(face->xy.min().y(), -0.4f, 1e-5f);
  EXPECT_NEAR(face->xy.max().y(), 0.4f, 1e-5f);
  // The face frame R: the top's centre is its origin, its corners at +-half.
  const Eigen::Vector4f corner_R = face->X_RW * Eigen::Vector4f(1.1f, 0.4f, 0.75f, 1.0f);
  EXPECT_NEAR(std::abs(corner_R.x()), face->half.x(), 1e-5f);
  EXPECT_NEAR(std::abs(corner_R.y()), face->half.y(), 1e-5f);
  EXPECT_NEAR(corner_R.z(), 0.0f, 1e-5f);
}

TEST(PlanarReceivers, ABoxStandingOnItsSideStillOffersItsUpwardFace) {
  // The slab stood on its long edge (turned 90 degrees about x): its 0.8 m axis is
  // vertical, and the face on top is the 1.2 m x 0.04 m edge.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitX()).matrix();
  const auto face = top_face(box_matrix({0.0, 0.0, 0.4}, {1.2, 0.8, 0.04}, R));
  ASSERT_TRUE(face.has_value());
  EXPECT_NEAR(face->z, 0.8f, 1e-5f);
  EXPECT_NEAR(4.0f * face->half.x() * face->half.y(), 1.2f * 0.04f, 1e-5f);
}

TEST(PlanarReceivers, ATiltedOrSmallBoxReceivesNothing) {
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).matrix();
  EXPECT_FALSE(top_face(box_matrix({0.0, 0.0, 0.5}, {1.0, 1.0, 0.04}, tilted)).has_value());
  // A 6 cm cube on the table: a face under 0.01 m^2 shows no shadow worth drawing.
  EXPECT_FALSE(top_face(box_matrix({0.0, 0.0, 0.78}, {0.06, 0.06, 0.06})).has_value());
}

TEST(PlanarReceivers, AnObjectOnAShelfCastsOntoTheShelfNotTheFloorBelow) {
  const Eigen::Vector3f light_W = Eigen::Vector3f(0.30f, 0.40f, 1.0f).normalized();
  Receiver floor;
  floor.z = 0.0f;
  floor.half = Eigen::Vector2f(4.0f, 4.0f);
  const auto shelf = top_face(box_matrix({0.0, 0.0, 0.49}, {0.8, 0.6, 0.02}));
  ASSERT_TRUE(shelf.has_value());
  const std::vector<Receiver> receivers{floor, *shelf};
  // A 10 cm cube standing in the middle of the shelf: its whole shadow lands on it.
  const Eigen::AlignedBox3f on_shelf(Eigen::Vector3f(-0.05f, -0.05f, 0.5f),
                                     Eigen::Vector3f(0.05f, 0.05f, 0.6f));
  EXPECT_TRUE(shadowed_by_higher_face(on_shelf, floor, receivers, light_W));
  EXPECT_FALSE(shadowed_by_higher_face(on_shelf, *shelf, receivers, light_W));
  // At the shelf's edge part of the shadow falls past it, onto the floor.
  const Eigen::AlignedBox3f at_edge(Eigen::Vector3f(0.35f, -0.05f, 0.5f),
                                    Eigen::Vector3f(0.45f, 0.05f, 0.6f));
  EXPECT_FALSE(shadowed_by_higher_face(at_edge, floor, receivers, light_W));
  // Below the shelf (a box on the floor), the shelf cannot catch its shadow.
  const Eigen::AlignedBox3f under(Eigen::Vector3f(-0.05f, -0.05f, 0.0f),
                                  Eigen::Vector3f(0.05f, 0.05f, 0.1f));
  EXPECT_FALSE(shadowed_by_higher_face(under, floor, receivers, light_W));
}

}  // namespace
}  // namespace scs::render
