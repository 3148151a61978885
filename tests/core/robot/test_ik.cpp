// Inverse kinematics: reaches poses the arm can reach, within joint limits, and
// stays finite and bounded where the Jacobian loses rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/robot/ik.h"
#include "core/robot/robot_registry.h"

namespace scs {
namespace {

Robot load_builtin(const std::string& id) {
  const RobotSpec* spec = RobotRegistry::builtin().find(id);
  EXPECT_NE(spec, nullptr) << id;
  if (!spec) return {};
  auto r = load_robot(*spec);
  EXPECT_TRUE(r.ok()) << r.error().str();
  return r.ok() ? std::move(r.value()) : Robot{};
}

Eigen::VectorXd random_arm_q(const Robot& r, std::mt19937_64& rng) {
  Eigen::VectorXd q = r.home_q();
  const Eigen::VectorXd lo = r.model.lower_limits(), hi = r.model.upper_limits();
  for (int i : r.arm_q_indices()) {
    const double a = std::isfinite(lo[i]) ? lo[i] : -M_PI;
    const double b = std::isfinite(hi[i]) ? hi[i] : M_PI;
    q[i] = std::uniform_real_distribution<double>(a, b)(rng);
  }
  return q;
}

bool within_limits(const Robot& r, const Eigen::VectorXd& q) {
  const Eigen::VectorXd lo = r.model.lower_limits(), hi = r.model.upper_limits();
  for (int i = 0; i < r.model.dof; ++i) {
    if (!(q[i] >= lo[i] - 1e-12 && q[i] <= hi[i] + 1e-12)) return false;
  }
  return true;
}

class IkReach : public ::testing::TestWithParam<const char*> {};

TEST_P(IkReach, Reaches1000RandomReachablePosesWithinLimits) {
  const Robot r = load_builtin(GetParam());
  ASSERT_GE(r.flange_link, 0);
  const Kinematics kin(r.model, r.spec.X_WB);
  const IkSolver ik(kin, r.flange_link);
  std::mt19937_64 rng(2026);
  int failures = 0;
  double worst_p = 0.0, worst_r = 0.0;
  for (int n = 0; n < 1000; ++n) {
    // A pose is reachable when some configuration inside the limits produces it.
    const Eigen::Isometry3d X_WT = ik.tip_pose(random_arm_q(r, rng));
    IkOptions opt;
    opt.seed = static_cast<std::uint64_t>(n);
    const IkResult res = ik.solve(X_WT, r.home_q(), r.home_q(), opt);
    const Vector6d e = pose_error(ik.tip_pose(res.q), X_WT);
    worst_p = std::max(worst_p, e.head<3>().norm());
    worst_r = std::max(worst_r, e.tail<3>().norm());
    // Acceptance: within 1 mm and 0.5 degrees (the solver aims for 0.1 mm, 0.06 deg).
    if (e.head<3>().norm() >= 1e-3 || e.tail<3>().norm() >= 0.5 * M_PI / 180.0) ++failures;
    ASSERT_TRUE(within_limits(r, res.q)) << "solve " << n;
  }
  EXPECT_EQ(failures, 0) << "worst position error " << worst_p << " m, orientation " << worst_r
                         << " rad";
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, IkReach, ::testing::Values("panda", "jaco"));

TEST(Ik, StepStaysFiniteAndBoundedAtSingularConfiguration) {
  const Robot r = load_builtin("jaco");
  const Kinematics kin(r.model);
  const IkSolver ik(kin, r.flange_link);
  // Arm stretched straight: the Jacobian loses rank along the arm.
  Eigen::VectorXd q = r.home_q();
  const auto arm = r.arm_q_indices();
  for (std::size_t k = 0; k < arm.size(); ++k) q[arm[k]] = (k % 2 == 1) ? M_PI : 0.0;
  ASSERT_LT(Kinematics::manipulability(kin.jacobian(q, r.flange_link)), 1e-9);
  // Goal: pull the flange straight down along the singular direction, plus a twist.
  Eigen::Isometry3d goal = ik.tip_pose(q);
  goal.translation().z() -= 0.3;
  goal.linear() =
      goal.linear() * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  IkOptions opt;
  const double start_error = pose_error(ik.tip_pose(q), goal).norm();
  for (int it = 0; it < 300; ++it) {
    const Eigen::VectorXd dq = ik.step(goal, q, r.home_q(), opt);
    ASSERT_TRUE(dq.allFinite()) << "iteration " << it;
    ASSERT_LE(dq.cwiseAbs().maxCoeff(), opt.max_step_rad + 1e-12);
    q += dq;
    ASSERT_TRUE(within_limits(r, q));
  }
  // It leaves the singularity and makes progress instead of stalling.
  EXPECT_LT(pose_error(ik.tip_pose(q), goal).norm(), 0.01 * start_error);
}

TEST(Ik, UnreachableGoalGivesBoundedBestEffort) {
  const Robot r = load_builtin("panda");
  const Kinematics kin(r.model);
  const IkSolver ik(kin, r.flange_link);
  Eigen::Isometry3d goal = ik.tip_pose(r.home_q());
  goal.translation() = Eigen::Vector3d(3.0, 0.0, 0.5);  // 3 m away: beyond the ~0.85 m reach
  const IkResult res = ik.solve(goal, r.home_q(), r.home_q());
  EXPECT_FALSE(res.converged);
  EXPECT_TRUE(res.q.allFinite());
  EXPECT_TRUE(within_limits(r, res.q));
  // Best effort: the flange stretches towards the goal.
  const Eigen::Vector3d p = ik.tip_pose(res.q).translation();
  EXPECT_GT(p.x(), 0.7);
}

TEST(Ik, SameSeedSameSolution) {
  const Robot r = load_builtin("panda");
  const Kinematics kin(r.model);
  const IkSolver ik(kin, r.flange_link);
  std::mt19937_64 rng(5);
  const Eigen::Isometry3d goal = ik.tip_pose(random_arm_q(r, rng));
  const IkResult a = ik.solve(goal, r.home_q(), r.home_q());
  const IkResult b = ik.solve(goal, r.home_q(), r.home_q());
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

// A trial places a mobile robot's hand by its arm alone: the base and the torso held at
// the seed, not teleported (sct_trials' start draw).
TEST(Ik, HeldJointsStayAtTheSeedWhileTheArmReaches) {
  const Robot r = load_builtin("justin");
  const Kinematics kin(r.model);
  const IkSolver ik(kin, r.flange_link);
  IkOptions options;
  const std::vector<int> arm = r.arm_q_indices();
  for (const int qi : ik.chain_q_indices()) {
    if (std::find(arm.begin(), arm.end(), qi) == arm.end()) options.held_q.push_back(qi);
  }
  ASSERT_GE(options.held_q.size(), 6U);  // x, y, yaw and the torso
  std::mt19937_64 rng(7);
  const Eigen::Isometry3d goal = ik.tip_pose(random_arm_q(r, rng));
  const IkResult res = ik.solve(goal, r.home_q(), r.home_q(), options);
  EXPECT_TRUE(res.converged);
  for (const int qi : options.held_q) EXPECT_EQ(res.q[qi], r.home_q()[qi]) << "q index " << qi;
}

}  // namespace
}  // namespace scs
