#pragma once
// Forward kinematics, geometric Jacobians and manipulability on a RobotModel.
// Twists and Jacobian rows are ordered [v; w]: linear (rows 0-2), angular (3-5),
// both expressed in the world frame W.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/robot/robot_model.h"

namespace scs {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

class Kinematics {
 public:
  explicit Kinematics(const RobotModel& model,
                      const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

  [[nodiscard]] const RobotModel& model() const { return *model_; }
  [[nodiscard]] int dof() const { return model_->dof; }

  // X_WL for every link, indexed like model.links. q has model.dof entries; the entries
  // of mimic joints are not read (their masters' are).
  void forward(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_WL) const;
  [[nodiscard]] std::vector<Eigen::Isometry3d> forward(const Eigen::VectorXd& q) const;
  [[nodiscard]] Eigen::Isometry3d link_pose(const Eigen::VectorXd& q, int link) const;

  // 6 x dof geometric Jacobian of the point Q fixed in `link` (p_LQ in link frame),
  // given frames from forward(). Columns of joints not on the path are zero; a mimic
  // joint's motion is in its master's column (times the multiplier), its own is zero.
  void jacobian(const std::vector<Eigen::Isometry3d>& X_WL, int link, const Eigen::Vector3d& p_LQ,
                Matrix6Xd* J_WQ) const;
  [[nodiscard]] Matrix6Xd jacobian(const Eigen::VectorXd& q, int link,
                                   const Eigen::Vector3d& p_LQ = Eigen::Vector3d::Zero()) const;

  // Yoshikawa manipulability sqrt(det(J J^T)) of the 6-D Jacobian.
  [[nodiscard]] static double manipulability(const Matrix6Xd& J);

 private:
  const RobotModel* model_;
  Eigen::Isometry3d X_WB_;
};

// Pose error from X_WA to X_WT as [p_T - p_A; log(R_T R_A^T)] in W.
[[nodiscard]] Vector6d pose_error(const Eigen::Isometry3d& X_WA, const Eigen::Isometry3d& X_WT);

}  // namespace scs
