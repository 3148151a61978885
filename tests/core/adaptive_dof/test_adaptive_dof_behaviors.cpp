// Each behavior of adaptive-dof-heuristic-behaviors §4, eqs. (21)-(30): its sigma points and
// weights against cases worked out by hand from the equations.
#include <gtest/gtest.h>

#include <cmath>

#include "core/adaptive_dof/approach_object_behavior.h"
#include "core/adaptive_dof/basic_behaviors.h"
#include "support/upright_poses.h"

namespace scs::adof {
namespace {

using test::kPi;
using test::upright_pose;

constexpr double kTol = 1e-12;

SigmaPointSets evaluate(const Behavior& b, const DofSituation& s) {
  SigmaPointSets out;
  b.evaluate(s, out);
  return out;
}

Motion m(double x, double y, double z, double yaw, double pitch, double roll, double g = 0.0) {
  Motion u;
  u << x, y, z, yaw, pitch, roll, g;
  return u;
}

void expect_motion(const Motion& actual, const Motion& expected, double tol = kTol) {
  EXPECT_LT((actual - expected).norm(), tol)
      << "actual   " << actual.transpose() << "\nexpected " << expected.transpose();
}

TEST(AdaptiveDofBehaviors, LookAroundYawsBothWaysAboutTheVertical) {
  const LookAroundBehavior b(LookAroundSettings{0.3});
  DofSituation s;
  s.X_WE = upright_pose({0.4, 0.1, 0.3}, 0.7);  // upright: the vertical is E's x
  SigmaPointSets out = evaluate(b, s);
  ASSERT_EQ(out.sets().size(), 1u);
  const SigmaSet& set = out.sets()[0];
  EXPECT_EQ(set.behavior, BehaviorKind::kLookAround);
  EXPECT_DOUBLE_EQ(set.weight, 0.3);  // eq. (21): constant
  ASSERT_EQ(set.count, 2);
  expect_motion(out.point(set, 0), m(0, 0, 0, 1, 0, 0));
  expect_motion(out.point(set, 1), m(0, 0, 0, -1, 0, 0));

  // E pointing straight down (z_E = -z_W, x_E = +x_W): the vertical is -z in E, a roll.
  s.X_WE.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, 0, -1));
  // The base's orientation does not matter: T_{EE<-Base} vertical^Base is the same vector.
  s.X_WB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  s.vertical_W = Eigen::Vector3d::UnitZ();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, 0, -1));
}

TEST(AdaptiveDofBehaviors, ForwardIsADofAlongEzLeaningForwards) {
  const ForwardBehavior b(ForwardSettings{0.05});
  DofSituation s;
  s.X_WE = upright_pose({0.2, 0.0, 0.5}, 1.0);
  const SigmaPointSets out = evaluate(b, s);
  ASSERT_EQ(out.sets().size(), 1u);
  const SigmaSet& set = out.sets()[0];
  EXPECT_DOUBLE_EQ(set.weight, 0.05);
  ASSERT_EQ(set.count, 3);  // eq. (22): {+z, +z, -z}
  expect_motion(out.point(set, 0), m(0, 0, 1, 0, 0, 0));
  expect_motion(out.point(set, 1), m(0, 0, 1, 0, 0, 0));
  expect_motion(out.point(set, 2), m(0, 0, -1, 0, 0, 0));
}

TEST(AdaptiveDofBehaviors, GraspClosesWithWeightFromThePixelsBetweenTheFingers) {
  const GraspBehavior b(GraspSettings{0.005, 1.0});
  DofSituation s;
  s.close_pixels = 240;
  SigmaPointSets out = evaluate(b, s);
  ASSERT_EQ(out.sets().size(), 1u);
  ASSERT_EQ(out.sets()[0].count, 1);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, 0, 0, 1));  // <Grasp>
  EXPECT_DOUBLE_EQ(out.sets()[0].weight, 0.005 * 240);                 // eq. (23)
  s.close_pixels = 0;
  EXPECT_EQ(evaluate(b, s).sets()[0].weight, 0.0);
}

TEST(AdaptiveDofBehaviors, GraspOpensWhenHoldingWithWeightFromStandstillAndTravel) {
  const GraspBehavior b(GraspSettings{0.005, 2.0});
  DofSituation s;
  s.holding = true;
  s.close_pixels = 500;  // the held object fills the view: ignored while holding
  s.t_standstill_s = 1.5;
  s.d_since_grasp_m = 0.4;
  SigmaPointSets out = evaluate(b, s);
  ASSERT_EQ(out.sets()[0].count, 1);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, 0, 0, -1));  // <-Grasp>
  EXPECT_DOUBLE_EQ(out.sets()[0].weight, 2.0 * 1.5 * 0.4);              // c t_s d_g
  // Just grasped (d_g = 0) or still moving (t_s = 0): no reason to let go.
  s.d_since_grasp_m = 0.0;
  EXPECT_EQ(evaluate(b, s).sets()[0].weight, 0.0);
  s.d_since_grasp_m = 0.4;
  s.t_standstill_s = 0.0;
  EXPECT_EQ(evaluate(b, s).sets()[0].weight, 0.0);
}

TEST(AdaptiveDofBehaviors, RotateUprightUndoesRollAndPitchButNotYaw) {
  const RotateUprightBehavior b(RotateUprightSettings{0.5, 1});
  DofSituation s;
  const Eigen::Isometry3d upright = upright_pose({0.5, 0.0, 0.4}, 0.3);
  s.X_WE = upright;
  SigmaPointSets out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), Motion::Zero());
  EXPECT_EQ(out.sets()[0].weight, 0.0);

  // Rolled by 0.3 rad about E's z: the point rolls back, omega = 0.5 (|r| + |p|).
  s.X_WE.linear() = upright.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).matrix();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, 0, -0.3));
  EXPECT_NEAR(out.sets()[0].weight, 0.5 * 0.3, kTol);
  // Pitched by -0.2 rad about E's y (tool pointing up a little).
  s.X_WE.linear() = upright.linear() * Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).matrix();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, 0.2, 0));
  EXPECT_NEAR(out.sets()[0].weight, 0.5 * 0.2, kTol);
  // Yaw (about E's x, the vertical here) changes nothing.
  s.X_WE.linear() = upright.linear() * Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitX()).matrix();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), Motion::Zero());
  // Both: the point is the rotation vector that takes E's x back onto the vertical, in E.
  s.X_WE.linear() =
      upright.linear() * Eigen::AngleAxisd(0.25, Eigen::Vector3d(0, 0.6, 0.8)).matrix();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, 0, -0.25 * 0.6, -0.25 * 0.8));
  EXPECT_NEAR(out.sets()[0].weight, 0.5 * 0.25 * (0.6 + 0.8), kTol);
  // With upright meaning "E's x down", the upright pose above is upside down: a half turn.
  const RotateUprightBehavior down(RotateUprightSettings{0.5, -1});
  s.X_WE = upright;
  out = evaluate(down, s);
  EXPECT_NEAR(out.point(out.sets()[0], 0).segment<3>(3).norm(), kPi, 1e-9);
  EXPECT_NEAR(out.point(out.sets()[0], 0)[kYaw], 0.0, kTol);
}

// The shipped robots hold the hand tool-down at home: with up_E = -z (E's z points down),
// upright is that pose, a tilt about E's x or y is undone, a turn about the vertical is not.
TEST(AdaptiveDofBehaviors, RotateUprightWithAToolDownHandUndoesItsTilt) {
  const RotateUprightBehavior b(RotateUprightSettings{0.5, 1});
  DofSituation s;
  s.up_E = Eigen::Vector3d(0, 0, -1);
  s.X_WE.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).matrix();  // z down
  SigmaPointSets out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), Motion::Zero());
  EXPECT_EQ(out.sets()[0].weight, 0.0) << "tool-down is upright for this hand";
  const Eigen::Matrix3d down = s.X_WE.linear();
  s.X_WE.linear() = down * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).matrix();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, -0.3, 0, 0));
  EXPECT_NEAR(out.sets()[0].weight, 0.5 * 0.3, kTol);
  s.X_WE.linear() = down * Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()).matrix();
  out = evaluate(b, s);
  expect_motion(out.point(out.sets()[0], 0), Motion::Zero());  // about its own up axis
}

TEST(AdaptiveDofBehaviors, LiftoffLiftsAndRetreatsTowardsTheBaseWhileHolding) {
  const LiftoffBehavior b(LiftoffSettings{0.05, 3.0, 0.15, 1.0});
  DofSituation s;
  s.X_WE = upright_pose({0.6, 0.0, 0.4}, 0.0);  // x_E up, z_E = +x_W, y_E = -y_W... see below
  s.X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);
  SigmaPointSets out = evaluate(b, s);
  EXPECT_EQ(out.sets()[0].weight, 0.0);  // eq. (25): nothing held, no weight
  s.holding = true;
  s.t_since_grasp_s = 0.0;
  s.d_since_grasp_m = 0.0;
  out = evaluate(b, s);
  EXPECT_DOUBLE_EQ(out.sets()[0].weight, 0.05);
  // Trans(vertical) = E's x; v_{EE<-Base} = (0, 0, 0.1) - (0.6, 0, 0.4) = (-0.6, 0, -0.3) in
  // W, which is -0.3 along x_E and -0.6 along z_E.
  expect_motion(out.point(out.sets()[0], 0), m(1.0 - 0.3, 0, -0.6, 0, 0, 0));
  // Positive and decaying in t_g and d_g (the sign of eq. (25) fixed, docs/paper-readings.md).
  s.t_since_grasp_s = 3.0;
  s.d_since_grasp_m = 0.15;
  out = evaluate(b, s);
  EXPECT_NEAR(out.sets()[0].weight, 0.05 * std::exp(-1.0) * std::exp(-1.0), kTol);
  s.t_since_grasp_s = 30.0;
  EXPECT_GT(evaluate(b, s).sets()[0].weight, 0.0);
  EXPECT_LT(evaluate(b, s).sets()[0].weight, 1e-5);
}

TEST(AdaptiveDofBehaviors, RotationTowardsTurnsEzOntoTheTarget) {
  // Straight ahead: nothing to turn.
  EXPECT_LT(rotation_towards({0, 0, 2}).norm(), kTol);
  // 45 deg towards +x in E: a rotation about +y by pi/4.
  EXPECT_LT((rotation_towards({1, 0, 1}) - Eigen::Vector3d(0, kPi / 4, 0)).norm(), kTol);
  // Towards +y: about -x.
  EXPECT_LT((rotation_towards({0, 3, 0}) - Eigen::Vector3d(-kPi / 2, 0, 0)).norm(), kTol);
  // Behind: a half turn about E's x.
  EXPECT_LT((rotation_towards({0, 0, -1}) - Eigen::Vector3d(kPi, 0, 0)).norm(), kTol);
  EXPECT_LT(rotation_towards(Eigen::Vector3d::Zero()).norm(), kTol);
  // The rotation really turns z onto the target.
  const Eigen::Vector3d p(0.3, -0.2, 0.4);
  const Eigen::Vector3d r = rotation_towards(p);
  const Eigen::Vector3d z_turned =
      Eigen::AngleAxisd(r.norm(), r.normalized()) * Eigen::Vector3d::UnitZ();
  EXPECT_LT((z_turned - p.normalized()).norm(), 1e-12);
}

TEST(AdaptiveDofBehaviors, ApproachObjectGivesATurnAndATranslationPerTarget) {
  ApproachObjectSettings a;
  a.reach_m = 0.9;
  a.rho_rad = 40.0 * kRadPerDeg;
  a.f_rho = 0.1;
  a.forget_time_s = 10.0;
  a.weight_scale = 2.0;
  const ApproachObjectBehavior b(a);
  DofSituation s;
  s.X_WE = upright_pose({0.0, 0.0, 0.3}, 0.0);  // z_E = +x_W, x_E = +z_W, y_E = -y_W
  // Target 1: 0.3 m ahead and 0.3 m to the left (+y_W = -y_E): 45 deg off, 0.3 sqrt(2) away.
  // Target 2: 0.5 m ahead, 0.1 m down, unseen for 5 s.
  s.targets = {{7, {0.3, 0.3, 0.3}, 0.0}, {9, {0.5, 0.0, 0.2}, 5.0}};
  const SigmaPointSets out = evaluate(b, s);
  ASSERT_EQ(out.sets().size(), 4u);  // eq. (27): two sets per target

  const double r1 = 0.3 * std::sqrt(2.0);
  const double c45 = std::pow(0.5 * (std::cos(kPi / 4) + 1.0), 3);
  const SigmaSet& rot1 = out.sets()[0];
  const SigmaSet& tra1 = out.sets()[1];
  EXPECT_EQ(rot1.target_id, 7);
  EXPECT_EQ(rot1.part, SigmaPart::kRotation);
  EXPECT_EQ(tra1.part, SigmaPart::kTranslation);
  // lambda: turn z_E towards -y_E by 45 deg, i.e. about +x_E (z x -y = +x).
  expect_motion(out.point(rot1, 0), m(0, 0, 0, kPi / 4, 0, 0));
  expect_motion(out.point(tra1, 0), m(0, -0.3, 0.3, 0, 0, 0));
  // eq. (29): theta_v = scale * t_o factor * (v_max - |v|) * ((cos|lambda| + 1) / 2)^3;
  // eq. (30): 45 deg > rho = 40 deg, so theta_lambda = theta_v.
  EXPECT_NEAR(tra1.weight, 2.0 * 1.0 * (0.9 - r1) * c45, kTol);
  EXPECT_NEAR(rot1.weight, tra1.weight, kTol);

  // Target 2: 0.1 m below and 0.5 m ahead: lambda = atan(0.1 / 0.5) about -y_E... z_E
  // turned towards -x_E (down) is a rotation about -y_E.
  const double angle2 = std::atan2(0.1, 0.5);
  const double r2 = std::hypot(0.5, 0.1);
  const SigmaSet& rot2 = out.sets()[2];
  const SigmaSet& tra2 = out.sets()[3];
  EXPECT_EQ(rot2.target_id, 9);
  expect_motion(out.point(rot2, 0), m(0, 0, 0, 0, -angle2, 0));
  expect_motion(out.point(tra2, 0), m(-0.1, 0, 0.5, 0, 0, 0));
  const double theta_v2 =
      2.0 * std::exp(-5.0 / 10.0) * (0.9 - r2) * std::pow(0.5 * (std::cos(angle2) + 1.0), 3);
  EXPECT_NEAR(tra2.weight, theta_v2, kTol);
  EXPECT_NEAR(rot2.weight, 0.1 * theta_v2, kTol);  // 11 deg < rho: times f_rho
}

TEST(AdaptiveDofBehaviors, ApproachObjectForgetsUnseenTargetsAndIgnoresOnesOutOfReach) {
  ApproachObjectSettings a;  // reach 0.9 m, forget over 10 s
  EXPECT_DOUBLE_EQ(forgetting(0.0, a), 1.0);
  EXPECT_GT(forgetting(1.0, a), forgetting(5.0, a));  // decreasing with t_o (forgetting)
  EXPECT_NEAR(forgetting(a.forget_time_s, a), std::exp(-1.0), kTol);
  EXPECT_EQ(theta_v(1.2, 0.0, 0.0, a), 0.0);                        // beyond v_max: 0, not negative
  EXPECT_GT(theta_v(0.2, 0.0, 0.0, a), theta_v(0.5, 0.0, 0.0, a));  // closer: likelier
  EXPECT_GT(theta_v(0.3, 0.1, 0.0, a), theta_v(0.3, 1.0, 0.0, a));  // better aligned: likelier
  EXPECT_EQ(theta_v(0.3, kPi, 0.0, a), 0.0);                        // straight behind
  EXPECT_DOUBLE_EQ(theta_lambda(0.3, 0.5, 2.0, a), a.f_rho * theta_v(0.3, 0.5, 2.0, a));
  EXPECT_DOUBLE_EQ(theta_lambda(0.3, 0.8, 2.0, a), theta_v(0.3, 0.8, 2.0, a));
}

TEST(AdaptiveDofBehaviors, ApproachHomeAimsAtTheHomePositionWithApproachWeights) {
  ApproachObjectSettings a;
  const ApproachHomeBehavior b(ApproachHomeSettings{0.5}, a);
  DofSituation s;
  s.X_WE = upright_pose({0.3, 0.0, 0.3}, 0.0);
  EXPECT_TRUE(evaluate(b, s).sets().empty());  // no home, no behavior
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(0.3, -0.4, 0.3);  // 0.4 m to the right: +y_E
  s.X_WH = X_WH;
  const SigmaPointSets out = evaluate(b, s);
  ASSERT_EQ(out.sets().size(), 2u);
  EXPECT_EQ(out.sets()[0].behavior, BehaviorKind::kApproachHome);
  // eq. (26): turn z_E towards +y_E (about -x_E) by 90 deg, and v_{home<-EE} = 0.4 y_E.
  expect_motion(out.point(out.sets()[0], 0), m(0, 0, 0, -kPi / 2, 0, 0));
  expect_motion(out.point(out.sets()[1], 0), m(0, 0.4, 0, 0, 0, 0));
  const double theta = (a.reach_m - 0.4) * std::pow(0.5 * (0.0 + 1.0), 3);
  EXPECT_NEAR(out.sets()[1].weight, 0.5 * theta, kTol);
  EXPECT_NEAR(out.sets()[0].weight, 0.5 * theta, kTol);  // 90 deg > rho
}

TEST(AdaptiveDofBehaviors, EveryBehaviorHasAName) {
  EXPECT_EQ(behavior_name(BehaviorKind::kLookAround), "Look Around");
  EXPECT_EQ(behavior_name(BehaviorKind::kApproachObject), "Approach Object");
  for (int k = 0; k < kBehaviorKindCount; ++k) {
    EXPECT_NE(behavior_name(static_cast<BehaviorKind>(k)), "?");
  }
}

}  // namespace
}  // namespace scs::adof
