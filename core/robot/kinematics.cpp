#include "core/robot/kinematics.h"

#include <cmath>

namespace scs {
namespace {

Eigen::Isometry3d joint_motion(const Joint& j, double q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (j.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(q, j.axis_J).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = j.axis_J * q;
      break;
    case JointType::kFixed:
      break;
  }
  return X;
}

}  // namespace

Kinematics::Kinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB)
    : model_(&model), X_WB_(X_WB) {}

void Kinematics::forward(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_WL) const {
  const auto& links = model_->links;
  X_WL->resize(links.size());
  (*X_WL)[0] = X_WB_;
  for (std::size_t i = 1; i < links.size(); ++i) {
    const Joint& j = model_->joints[static_cast<std::size_t>(links[i].parent_joint)];
    (*X_WL)[i] = (*X_WL)[static_cast<std::size_t>(j.parent_link)] * j.X_PJ *
                 joint_motion(j, model_->joint_position(j, q));
  }
}

std::vector<Eigen::Isometry3d> Kinematics::forward(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> X_WL;
  forward(q, &X_WL);
  return X_WL;
}

Eigen::Isometry3d Kinematics::link_pose(const Eigen::VectorXd& q, int link) const {
  // Walk only the path to the link.
  Eigen::Isometry3d X = X_WB_;
  for (int ji : model_->path_to_link(link)) {
    const Joint& j = model_->joints[static_cast<std::size_t>(ji)];
    X = X * j.X_PJ * joint_motion(j, model_->joint_position(j, q));
  }
  return X;
}

void Kinematics::jacobian(const std::vector<Eigen::Isometry3d>& X_WL, int link,
                          const Eigen::Vector3d& p_LQ, Matrix6Xd* J_WQ) const {
  J_WQ->setZero(6, model_->dof);
  const Eigen::Vector3d p_WQ = X_WL[static_cast<std::size_t>(link)] * p_LQ;
  for (int ji : model_->path_to_link(link)) {
    const Joint& j = model_->joints[static_cast<std::size_t>(ji)];
    if (j.q_index < 0) continue;
    // A mimic joint moves with its master: d(mult * q_m + offset)/dq_m adds to that column.
    int col = j.q_index;
    double scale = 1.0;
    if (j.mimic) {
      col = model_->joints[static_cast<std::size_t>(j.mimic->master_joint)].q_index;
      scale = j.mimic->multiplier;
    }
    // The joint frame J moves with the child; its axis and origin are the child's
    // frame composed back with the joint motion, which leaves both unchanged.
    const Eigen::Isometry3d X_WJ = X_WL[static_cast<std::size_t>(j.parent_link)] * j.X_PJ;
    const Eigen::Vector3d z_W = X_WJ.linear() * j.axis_J;
    if (j.type == JointType::kPrismatic) {
      J_WQ->col(col).head<3>() += scale * z_W;
    } else {
      J_WQ->col(col).head<3>() += scale * z_W.cross(p_WQ - X_WJ.translation());
      J_WQ->col(col).tail<3>() += scale * z_W;
    }
  }
}

Matrix6Xd Kinematics::jacobian(const Eigen::VectorXd& q, int link,
                               const Eigen::Vector3d& p_LQ) const {
  std::vector<Eigen::Isometry3d> X_WL;
  forward(q, &X_WL);
  Matrix6Xd J;
  jacobian(X_WL, link, p_LQ, &J);
  return J;
}

double Kinematics::manipulability(const Matrix6Xd& J) {
  const double det = (J * J.transpose()).determinant();
  return det > 0.0 ? std::sqrt(det) : 0.0;
}

Vector6d pose_error(const Eigen::Isometry3d& X_WA, const Eigen::Isometry3d& X_WT) {
  Vector6d e;
  e.head<3>() = X_WT.translation() - X_WA.translation();
  const Eigen::AngleAxisd aa(X_WT.linear() * X_WA.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

}  // namespace scs
