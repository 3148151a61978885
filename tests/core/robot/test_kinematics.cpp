// Forward kinematics and Jacobians: the project's robots match their references,
// and the Jacobian is the derivative of forward kinematics.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include "core/robot/kinematics.h"
#include "core/robot/robot_registry.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd q(m.dof);
  const Eigen::VectorXd lo = m.lower_limits(), hi = m.upper_limits();
  for (int i = 0; i < m.dof; ++i) {
    const double a = std::isfinite(lo[i]) ? lo[i] : -M_PI;
    const double b = std::isfinite(hi[i]) ? hi[i] : M_PI;
    q[i] = std::uniform_real_distribution<double>(a, b)(rng);
  }
  return q;
}

Robot load_builtin(const std::string& id) {
  const RobotSpec* spec = RobotRegistry::builtin().find(id);
  EXPECT_NE(spec, nullptr) << "robot '" << id << "' missing from " << assets_dir();
  if (!spec) return {};
  auto r = load_robot(*spec);
  EXPECT_TRUE(r.ok()) << r.error().str();
  return r.ok() ? std::move(r.value()) : Robot{};
}

TEST(Kinematics, ProjectPandaFlangeMatchesExternalPandaOver1000Configurations) {
  SCS_NEEDS_EXTERNAL_DATA();
  const Robot ours = load_builtin("panda");
  ASSERT_GE(ours.flange_link, 0);
  UrdfLoadOptions o;
  o.packages.add("example-robot-data", test::example_robot_data_dir());
  auto ext = load_urdf_file(test::external_robots_dir() + "/panda_description/urdf/panda.urdf", o);
  ASSERT_TRUE(ext.ok()) << ext.error().str();
  const Kinematics k_ours(ours.model), k_ext(ext.value());
  const int flange_ext = ext->link_index("panda_link8");
  const int hand_ext = ext->link_index("panda_hand");
  const int hand_ours = ours.model.link_index("panda_hand");
  ASSERT_GE(flange_ext, 0);
  ASSERT_GE(hand_ours, 0);
  std::mt19937_64 rng(42);
  double worst_p = 0.0, worst_r = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Eigen::VectorXd q_ext = random_q(ext.value(), rng);
    // Same joint values by name in the project's model.
    Eigen::VectorXd q_ours = Eigen::VectorXd::Zero(ours.model.dof);
    for (const Joint& j : ext->joints) {
      if (j.q_index < 0) continue;
      const int ji = ours.model.joint_index(j.name);
      ASSERT_GE(ji, 0) << j.name;
      q_ours[ours.model.joints[static_cast<std::size_t>(ji)].q_index] = q_ext[j.q_index];
    }
    for (auto [l_ours, l_ext] :
         {std::pair{ours.flange_link, flange_ext}, std::pair{hand_ours, hand_ext}}) {
      const Vector6d e =
          pose_error(k_ours.link_pose(q_ours, l_ours), k_ext.link_pose(q_ext, l_ext));
      worst_p = std::max(worst_p, e.head<3>().norm());
      worst_r = std::max(worst_r, e.tail<3>().norm());
    }
  }
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_r, 1e-6);
}

TEST(Kinematics, JacobianIsTheDerivativeOfForwardKinematics) {
  for (const char* id : {"panda", "jaco"}) {
    const Robot r = load_builtin(id);
    ASSERT_GE(r.tcp_link, 0);
    const Kinematics kin(r.model);
    std::mt19937_64 rng(7);
    for (int n = 0; n < 20; ++n) {
      const Eigen::VectorXd q = random_q(r.model, rng);
      const Eigen::Vector3d p_LQ(0.01, -0.02, 0.03);
      const Matrix6Xd J = kin.jacobian(q, r.tcp_link, p_LQ);
      const Eigen::Isometry3d X0 = kin.link_pose(q, r.tcp_link);
      const double h = 1e-7;
      for (int i = 0; i < r.model.dof; ++i) {
        Eigen::VectorXd qp = q;
        qp[i] += h;
        const Eigen::Isometry3d X1 = kin.link_pose(qp, r.tcp_link);
        Vector6d numeric;
        numeric.head<3>() = (X1 * p_LQ - X0 * p_LQ) / h;
        numeric.tail<3>() = pose_error(X0, X1).tail<3>() / h;
        EXPECT_LT((numeric - J.col(i)).norm(), 1e-5) << id << " joint " << i;
      }
    }
  }
}

TEST(Kinematics, ForwardAllLinksAgreesWithSingleLinkPose) {
  const Robot r = load_builtin("jaco");
  const Kinematics kin(r.model, r.spec.X_WB);
  std::mt19937_64 rng(3);
  const Eigen::VectorXd q = random_q(r.model, rng);
  const auto X_WL = kin.forward(q);
  for (std::size_t i = 0; i < r.model.links.size(); ++i) {
    EXPECT_TRUE(X_WL[i].isApprox(kin.link_pose(q, static_cast<int>(i)), 1e-12))
        << r.model.links[i].name;
  }
}

TEST(Kinematics, ManipulabilityVanishesAtStretchedSingularity) {
  const Robot r = load_builtin("jaco");
  const Kinematics kin(r.model);
  Eigen::VectorXd q_home = r.home_q();
  const double w_home = Kinematics::manipulability(kin.jacobian(q_home, r.flange_link));
  // Jaco Gen2: joints 2, 4, 6 at pi stretch the arm straight up (their zero folds it).
  Eigen::VectorXd q_straight = q_home;
  const auto arm = r.arm_q_indices();
  for (std::size_t k = 0; k < arm.size(); ++k) q_straight[arm[k]] = (k % 2 == 1) ? M_PI : 0.0;
  const double w_straight = Kinematics::manipulability(kin.jacobian(q_straight, r.flange_link));
  EXPECT_GT(w_home, 1e-4);
  EXPECT_LT(w_straight, 1e-9);
}

}  // namespace
}  // namespace scs

namespace scs {
namespace {

// Kinova Gen2 7-DoF spherical wrist, classic DH from Kinova's user guide:
// T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), a_i = 0.
Eigen::Isometry3d kinova_dh_flange(const Eigen::VectorXd& q_arm) {
  constexpr double D1 = 0.2755, D2 = 0.2050, D3 = 0.2050, D4 = 0.2073, D5 = 0.1038, D6 = 0.1038,
                   D7 = 0.1600, e2 = 0.0098;
  const double alpha[7] = {M_PI / 2, M_PI / 2, M_PI / 2, M_PI / 2, M_PI / 2, M_PI / 2, M_PI};
  const double d[7] = {-D1, 0.0, -(D2 + D3), -e2, -(D4 + D5), 0.0, -(D6 + D7)};
  // Actuator angles (the URDF's q, as in kinova-ros) to DH angles.
  const double theta[7] = {q_arm[0], -q_arm[1], q_arm[2] + M_PI, q_arm[3],
                           q_arm[4], q_arm[5],  q_arm[6]};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // DH base frame: z down
  for (int i = 0; i < 7; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.rotate(Eigen::AngleAxisd(theta[i], Eigen::Vector3d::UnitZ()));
    T.translate(Eigen::Vector3d(0.0, 0.0, d[i]));
    T.rotate(Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()));
    X = X * T;
  }
  return X;
}

TEST(Kinematics, ProjectJacoMatchesKinovaPublishedDhTable) {
  const Robot r = load_builtin("jaco");
  ASSERT_GE(r.flange_link, 0);
  const Kinematics kin(r.model);
  const auto arm = r.arm_q_indices();
  std::mt19937_64 rng(99);
  std::optional<Eigen::Matrix3d> R_offset;  // tool frame vs DH frame 7: must be constant
  double worst_p = 0.0, worst_r = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Eigen::VectorXd q = random_q(r.model, rng);
    Eigen::VectorXd q_arm(7);
    for (int k = 0; k < 7; ++k) q_arm[k] = q[arm[static_cast<std::size_t>(k)]];
    const Eigen::Isometry3d X_dh = kinova_dh_flange(q_arm);
    const Eigen::Isometry3d X_urdf = kin.link_pose(q, r.flange_link);
    worst_p = std::max(worst_p, (X_dh.translation() - X_urdf.translation()).norm());
    const Eigen::Matrix3d R = X_dh.linear().transpose() * X_urdf.linear();
    if (!R_offset) R_offset = R;
    worst_r = std::max(worst_r, Eigen::AngleAxisd(R_offset->transpose() * R).angle());
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  // The constant offset is a quarter turn about the tool axis.
  ASSERT_TRUE(R_offset.has_value());
  const Eigen::AngleAxisd offset(*R_offset);
  EXPECT_NEAR(offset.angle(), M_PI / 2, 1e-9);
  EXPECT_NEAR(std::abs(offset.axis().z()), 1.0, 1e-9);
}

}  // namespace
}  // namespace scs
