// The mobile base in the simulation (issue 19): the differential drive never slips
// sideways, the limits hold, no command means no motion, the base stops in front of what is
// in its way, and coupled joints follow their terms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/sim/scene.h"
#include "core/sim/simulation.h"
#include "support/mobile_arm.h"

namespace scs {
namespace {

using Kind = MobileBaseSpec::Kind;

std::string KindName(const ::testing::TestParamInfo<Kind>& c) {
  return c.param == Kind::holonomic ? "holonomic" : "differential";
}

struct BasePose {
  double x, y, yaw;
};
BasePose base_q(const test::MobileArm& r, const Eigen::VectorXd& q) {
  return {q[r.q_index("base_x")], q[r.q_index("base_y")], q[r.q_index("base_yaw")]};
}

// Body-frame velocity from the simulation's joint rates (the virtual joints are world x, y
// and yaw here).
Eigen::Vector2d body_velocity(const test::MobileArm& r, const Simulation& sim) {
  const double th = sim.q()[r.q_index("base_yaw")];
  const double vx = sim.qd()[r.q_index("base_x")], vy = sim.qd()[r.q_index("base_y")];
  return {std::cos(th) * vx + std::sin(th) * vy, -std::sin(th) * vx + std::cos(th) * vy};
}

TEST(MobileBase, DifferentialDriveHasNoLateralVelocityOverARandom60sDrive) {
  const test::MobileArm robot(Kind::differential);
  auto sim = robot.sim();
  const Eigen::VectorXd q_home = robot.home();
  const int base_link = robot.model.link_index("base_link");
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> v(-0.7, 0.7), w(-1.4, 1.4);  // beyond the limits too
  BaseVelocity u;
  double max_lateral_qd = 0.0, max_lateral_pose = 0.0, travelled_m = 0.0, turned_rad = 0.0;
  Eigen::Isometry3d X_prev = sim->link_pose(base_link);
  const double dt = sim->dt_s();
  for (int k = 0; k < 60000; ++k) {
    if (k % 500 == 0) u = {v(rng), 0.0, w(rng)};
    sim->set_joint_targets(q_home, Eigen::VectorXd::Zero(robot.model.dof));
    sim->set_base_velocity(u);
    sim->step();
    // The joint rates, and the motion of the base link itself between ticks: across the
    // heading at mid-step (the chord of an arc is along its middle tangent).
    max_lateral_qd = std::max(max_lateral_qd, std::abs(body_velocity(robot, *sim).y()));
    const Eigen::Isometry3d X = sim->link_pose(base_link);
    const Eigen::Vector3d f_mid = (X_prev.linear().col(0) + X.linear().col(0)).normalized();
    const Eigen::Vector3d n_mid = Eigen::Vector3d::UnitZ().cross(f_mid);
    const Eigen::Vector3d dp = X.translation() - X_prev.translation();
    max_lateral_pose = std::max(max_lateral_pose, std::abs(n_mid.dot(dp)) / dt);
    travelled_m += dp.norm();
    turned_rad += Eigen::AngleAxisd(X_prev.linear().transpose() * X.linear()).angle();
    X_prev = X;
  }
  EXPECT_LT(max_lateral_qd, 1e-6) << "m/s, from the joint rates, worst tick";
  EXPECT_LT(max_lateral_pose, 1e-6) << "m/s, from the base link's poses, worst tick";
  EXPECT_GT(travelled_m, 8.0) << "the drive went somewhere";
  EXPECT_GT(turned_rad, 10.0);
}

class MobileBaseKinds : public ::testing::TestWithParam<Kind> {};

TEST_P(MobileBaseKinds, SpeedAndAccelerationStayWithinTheLimits) {
  const test::MobileArm robot(GetParam());
  const MobileBaseSpec& lim = *robot.spec.mobile_base;
  auto sim = robot.sim();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> v(-3.0, 3.0), w(-5.0, 5.0);
  BaseVelocity u;
  Eigen::Vector2d v_prev = Eigen::Vector2d::Zero();
  double w_prev = 0.0, max_v = 0.0, max_w = 0.0, max_a = 0.0, max_alpha = 0.0;
  const double dt = sim->dt_s();
  for (int k = 0; k < 20000; ++k) {
    if (k % 300 == 0) u = {v(rng), v(rng), w(rng)};
    sim->set_base_velocity(k % 3000 < 2500 ? u : BaseVelocity{});  // and some braking
    sim->step();
    const Eigen::Vector2d vb = body_velocity(robot, *sim);
    const double wb = sim->qd()[robot.q_index("base_yaw")];
    max_v = std::max(max_v, vb.norm());
    max_w = std::max(max_w, std::abs(wb));
    max_a = std::max(max_a, (vb - v_prev).norm() / dt);
    max_alpha = std::max(max_alpha, std::abs(wb - w_prev) / dt);
    v_prev = vb;
    w_prev = wb;
  }
  EXPECT_LE(max_v, lim.max_linear_speed_mps + 1e-9);
  EXPECT_LE(max_w, lim.max_angular_speed_radps + 1e-9);
  EXPECT_LE(max_a, lim.max_linear_accel_mps2 * (1.0 + 1e-6));
  EXPECT_LE(max_alpha, lim.max_angular_accel_radps2 * (1.0 + 1e-6));
  EXPECT_GT(max_v, 0.99 * lim.max_linear_speed_mps) << "the commands were fast enough to test";
}

TEST_P(MobileBaseKinds, WithoutACommandTheBaseDoesNotMoveWhileTheArmSwings) {
  const test::MobileArm robot(GetParam());
  auto sim = robot.sim();
  const BasePose start = base_q(robot, sim->q());
  const int base_link = robot.model.link_index("base_link");
  const Eigen::Isometry3d X_start = sim->link_pose(base_link);
  Eigen::VectorXd q = robot.home();
  double max_arm_motion = 0.0;
  for (int k = 0; k < 3000; ++k) {
    // The arm's reaction pushes on the base; nobody commands the base.
    q[robot.q_index("arm_1")] = 0.7 * std::sin(0.004 * k);
    q[robot.q_index("arm_2")] = 0.8 + 0.6 * std::sin(0.003 * k);
    sim->set_joint_targets(q, Eigen::VectorXd::Zero(robot.model.dof));
    sim->step();
    const BasePose now = base_q(robot, sim->q());
    ASSERT_EQ(now.x, start.x) << "tick " << k;
    ASSERT_EQ(now.y, start.y) << "tick " << k;
    ASSERT_EQ(now.yaw, start.yaw) << "tick " << k;
    ASSERT_TRUE(sim->link_pose(base_link).isApprox(X_start, 0.0));
    max_arm_motion = std::max(max_arm_motion, std::abs(sim->q()[robot.q_index("arm_2")] - 0.8));
  }
  EXPECT_GT(max_arm_motion, 0.3) << "the arm did swing";
}

// A wall 0.7 m in front of the base: driving at it, the base stops just short of it and
// never presses on it.
TEST_P(MobileBaseKinds, TheBaseStopsInFrontOfAWall) {
  const test::MobileArm robot(GetParam());
  Scene scene;
  SceneObject wall;
  wall.name = "wall";
  Geometry box;
  box.type = Geometry::Type::kBox;
  box.box_size_m = {0.2, 3.0, 1.0};
  wall.parts = {box};
  wall.X_WO.translation() = Eigen::Vector3d(1.1, 0.0, 0.5);  // front face at x = 1.0
  scene.objects = {wall};
  auto sim = robot.sim(scene);
  const int base_link = robot.model.link_index("base_link");
  double max_force_N = 0.0;
  for (int k = 0; k < 5000; ++k) {
    sim->set_base_velocity({0.5, 0.0, k > 3000 ? 0.3 : 0.0});  // ahead, then turning into it
    sim->step();
    for (const ContactPoint& c : sim->contacts()) {
      if (c.object_a == 0 || c.object_b == 0) max_force_N = std::max(max_force_N, c.normal_force_N);
    }
  }
  // The footprint's corners (0.3 m ahead, 0.2 m aside) must stay in front of x = 1.0.
  const Eigen::Isometry3d X = sim->link_pose(base_link);
  double front_x = -1e9;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      front_x = std::max(front_x, (X * Eigen::Vector3d(0.3 * sx, 0.2 * sy, 0.0)).x());
    }
  }
  EXPECT_LT(front_x, 1.0) << "the base did not pass into the wall";
  EXPECT_GT(front_x, 0.95) << "it drove up to it";
  EXPECT_LT(max_force_N, 40.0);
  EXPECT_EQ(max_force_N, 0.0) << "it stops before touching";
}

INSTANTIATE_TEST_SUITE_P(Kinds, MobileBaseKinds,
                         ::testing::Values(Kind::holonomic, Kind::differential), KindName);

TEST(CoupledJoints, TheCoupledTorsoJointFollowsItsTermsInTheSimulation) {
  const test::MobileArm robot;
  auto sim = robot.sim();
  Eigen::VectorXd q = robot.home();
  const int t1 = robot.q_index("torso_1"), t2 = robot.q_index("torso_2"),
            t3 = robot.q_index("torso_3");
  double worst = 0.0, range = 0.0;
  for (int k = 0; k < 4000; ++k) {
    q[t1] = 0.4 * std::sin(0.002 * k);
    q[t2] = 0.3 + 0.5 * std::sin(0.0013 * k);
    q[t3] = 0.9;  // its own target says otherwise: ignored
    sim->set_joint_targets(q, Eigen::VectorXd::Zero(robot.model.dof));
    sim->step();
    const Eigen::VectorXd& s = sim->q();
    if (k > 300) worst = std::max(worst, std::abs(s[t3] + s[t1] + s[t2]));
    range = std::max(range, std::abs(s[t3]));
  }
  EXPECT_LT(worst, 0.01) << "rad: q3 = -q1 - q2 while both move";
  EXPECT_GT(range, 0.5) << "the coupled joint did move";
}

}  // namespace
}  // namespace scs
