#pragma once
// Damped-least-squares inverse kinematics on one serial chain of a RobotModel.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/robot/kinematics.h"

namespace scs {

struct IkOptions {
  int max_iterations = 200;
  double position_tolerance_m = 1e-4;
  double orientation_tolerance_rad = 1e-3;
  double max_step_rad = 0.3;          // per iteration, per joint (bounds the step at singularities)
  double posture_gain = 0.05;         // null-space pull towards the posture, fraction per step
  double max_posture_step_rad = 0.3;  // per step and joint, before the null-space projection
  int random_restarts = 40;  // seeded restarts when a solve stalls (first from the posture)
  std::uint64_t seed = 1;
  // solve(): joints (q indices) held at their q_seed values, e.g. a mobile robot's base
  // and torso when only its arm may move. Empty: every chain joint moves.
  std::vector<int> held_q;
};

struct IkResult {
  Eigen::VectorXd q;  // full configuration (model.dof), chain joints updated
  bool converged = false;
  int iterations = 0;
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

class IkSolver {
 public:
  // Chain from the root to `tip_link`; joints listed in q order along the path.
  IkSolver(const Kinematics& kinematics, int tip_link,
           const Eigen::Isometry3d& X_LT = Eigen::Isometry3d::Identity());

  // Solves X_WT(q) = X_WT_goal starting at q_seed (Levenberg-Marquardt with joint
  // limits as an active set). If that stalls it restarts from `q_posture`, then from
  // seeded random configurations. Joints outside the chain keep their q_seed values.
  [[nodiscard]] IkResult solve(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q_seed,
                               const Eigen::VectorXd& q_posture,
                               const IkOptions& options = {}) const;

  // One DLS step towards X_WT_goal for continuous tracking in the control loop, with
  // a null-space pull towards `q_posture` (model.dof): returns dq (model.dof) that
  // keeps q + dq inside the limits and |dq| within max_step_rad.
  [[nodiscard]] Eigen::VectorXd step(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& q_posture,
                                     const IkOptions& options = {}) const;

  [[nodiscard]] const std::vector<int>& chain_q_indices() const { return chain_q_; }
  [[nodiscard]] Eigen::Isometry3d tip_pose(const Eigen::VectorXd& q) const;
  // The 6 x n chain Jacobian [v; w] of the tip in W at q (model.dof), columns in
  // chain_q_indices() order; J must be 6 x chain size (no allocation). Also the tip pose.
  void jacobian(const Eigen::VectorXd& q, Eigen::Matrix<double, 6, Eigen::Dynamic>* J,
                Eigen::Isometry3d* X_WT = nullptr) const;
  [[nodiscard]] Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Eigen::VectorXd& q) const;

 private:
  struct ChainJoint {
    Eigen::Isometry3d X_PJ;  // fixed transform from the previous chain frame
    Eigen::Vector3d axis_J;
    JointType type;
    int q_index;
  };
  // Fills tip pose and the 6 x n chain Jacobian.
  void chain_fk_jacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* X_WT,
                         Eigen::Matrix<double, 6, Eigen::Dynamic>* J) const;

  const Kinematics* kin_;
  std::vector<ChainJoint> chain_;
  std::vector<int> chain_q_;
  Eigen::Isometry3d X_Wroot_;  // world pose of the chain's root link
  Eigen::Isometry3d X_LT_;     // tip offset after the last chain frame
  Eigen::VectorXd lower_, upper_;
};

}  // namespace scs
