#include "core/sct/robot_aware_loss.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/common/precondition.h"
#include "core/control/control_loop.h"

namespace scs {

RobotAwareLoss::RobotAwareLoss(const ControlLoop& loop, RobotAwareLossOptions options)
    : options_(options), ik_(loop.ik()) {
  SCS_PRECONDITION(options_.limit_margin > 0.0 && options_.limit_margin <= 0.5,
                   "RobotAwareLossOptions::limit_margin must be in (0, 0.5]");
  SCS_PRECONDITION(options_.fd_step_rad > 0.0 && options_.damping >= 0.0,
                   "RobotAwareLossOptions: fd_step_rad > 0 and damping >= 0");
  const std::vector<int>& chain = ik_.chain_q_indices();
  const auto n = static_cast<Eigen::Index>(chain.size());
  const Eigen::VectorXd lo = loop.model().lower_limits();
  const Eigen::VectorXd hi = loop.model().upper_limits();
  lower_.resize(n);
  upper_.resize(n);
  q_chain_.setZero(n);
  J_pinv_.setZero(n, 6);
  for (Eigen::Index k = 0; k < n; ++k) {
    lower_[k] = lo[chain[static_cast<std::size_t>(k)]];
    upper_[k] = hi[chain[static_cast<std::size_t>(k)]];
  }
  J_scratch_.resize(6, n);
  q_scratch_ = loop.home();
  // The nominal: M = 0 at home, so M reads "e-folds of manipulability lost since home".
  const double det = [&] {
    ik_.jacobian(loop.home(), &J_scratch_);
    return (J_scratch_ * J_scratch_.transpose()).determinant();
  }();
  w_home_ = std::sqrt(std::max(det, 0.0));
  if (!(w_home_ > 0.0)) w_home_ = 1.0;  // a home at a singularity: M is absolute then
}

double RobotAwareLoss::manipulability(const Eigen::VectorXd& q) const {
  ik_.jacobian(q, &J_scratch_);
  const Eigen::Matrix<double, 6, 6> A = J_scratch_ * J_scratch_.transpose();
  return std::sqrt(std::max(A.determinant(), 0.0));
}

double RobotAwareLoss::manipulability_loss_of(double w) const {
  // -log(sqrt(w^2 + eps^2) / w_home): smooth through w = 0, where it saturates.
  const double eps = options_.manipulability_floor * w_home_;
  return -0.5 * std::log((w * w + eps * eps) / (w_home_ * w_home_));
}

double RobotAwareLoss::manipulability_loss(const Eigen::VectorXd& q) const {
  return manipulability_loss_of(manipulability(q));
}

double RobotAwareLoss::barrier(const ChainVector& q_chain) const {
  const double m = options_.limit_margin;
  double b = 0.0;
  for (Eigen::Index k = 0; k < q_chain.size(); ++k) {
    const double range = upper_[k] - lower_[k];
    if (!std::isfinite(range) || !(range > 0.0)) continue;  // continuous (or fixed) joint
    const double d = std::min(q_chain[k] - lower_[k], upper_[k] - q_chain[k]) / range;
    // Squared hinge: 0 outside the margin, 1 at the limit, growing past it (a candidate
    // the clipped IK could not follow).
    if (d < m) b += ((m - d) / m) * ((m - d) / m);
  }
  return b;
}

double RobotAwareLoss::joint_limit_loss(const Eigen::VectorXd& q) const {
  const std::vector<int>& chain = ik_.chain_q_indices();
  ChainVector qc(static_cast<Eigen::Index>(chain.size()));
  for (std::size_t k = 0; k < chain.size(); ++k) qc[static_cast<Eigen::Index>(k)] = q[chain[k]];
  return barrier(qc);
}

void RobotAwareLoss::prepare(const Eigen::VectorXd& q) {
  const std::vector<int>& chain = ik_.chain_q_indices();
  const auto n = static_cast<Eigen::Index>(chain.size());
  ik_.jacobian(q, &J_scratch_, &X_WT_q_);
  const Eigen::Matrix<double, 6, 6> A = J_scratch_ * J_scratch_.transpose();
  w_ = std::sqrt(std::max(A.determinant(), 0.0));
  M_ = manipulability_loss_of(w_);
  // Damped pseudo-inverse J^T (J J^T + lambda^2 I)^-1: the DLS step for any dx.
  Eigen::Matrix<double, 6, 6> A_damped = A;
  A_damped.diagonal().array() += options_.damping * options_.damping;
  const Eigen::Matrix<double, 6, 6> A_inv =
      A_damped.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  J_pinv_.noalias() = J_scratch_.transpose() * A_inv;
  // grad M by central differences over the chain joints: 2 n Jacobians, once per tick.
  ChainVector g(n);
  q_scratch_ = q;
  const double h = options_.fd_step_rad;
  for (Eigen::Index k = 0; k < n; ++k) {
    const int qi = chain[static_cast<std::size_t>(k)];
    q_scratch_[qi] = q[qi] + h;
    const double M_plus = manipulability_loss_of(manipulability(q_scratch_));
    q_scratch_[qi] = q[qi] - h;
    const double M_minus = manipulability_loss_of(manipulability(q_scratch_));
    q_scratch_[qi] = q[qi];
    g[k] = (M_plus - M_minus) / (2.0 * h);
    q_chain_[k] = q[qi];
  }
  // dM/dx = grad M^T J^+: the per-sample manipulability term is one 6-dot.
  dM_dx_.noalias() = g.transpose() * J_pinv_;
  prepared_ = true;
}

RobotAwareTerms RobotAwareLoss::terms(const Eigen::Isometry3d& X_WT) const {
  RobotAwareTerms r;
  if (!prepared_) return r;
  Vector6d dx = pose_error(X_WT_q_, X_WT);
  if (const double e = dx.head<3>().norm(); e > options_.max_step_m) {
    dx.head<3>() *= options_.max_step_m / e;
  }
  if (const double e = dx.tail<3>().norm(); e > options_.max_step_rad) {
    dx.tail<3>() *= options_.max_step_rad / e;
  }
  r.manipulability = M_ + dM_dx_.dot(dx);  // first order about q
  ChainVector q_i = q_chain_;
  q_i.noalias() += J_pinv_ * dx;  // one DLS step towards the candidate
  r.joint_limit = barrier(q_i);
  r.total = options_.manipulability_weight * r.manipulability +
            options_.joint_limit_weight * r.joint_limit;
  return r;
}

std::function<double(const Eigen::Isometry3d&)> make_extra_loss(
    std::shared_ptr<const RobotAwareLoss> loss) {
  return [loss = std::move(loss)](const Eigen::Isometry3d& X_WT) { return (*loss)(X_WT); };
}

}  // namespace scs
