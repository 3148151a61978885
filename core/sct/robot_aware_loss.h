#pragma once
// Beyond the paper (issue 6; sct-integrated-autonomy §VI future work, the failing
// "south-west" starts of Fig. 7A): robot-specific terms for the automaton's loss, so it
// prefers candidates the arm can follow. SCTs reason in task space; these terms look at
// the configuration that would reach a candidate TCP pose X_WT_i:
//
//   L_extra(X_WT_i) = w_m M(q_i) + w_j B(q_i),   q_i = q + dq_i,   dq_i = J^+ dx_i
//   dx_i = pose_error(X_WT(q), X_WT_i)           (clamped like one IK step)
//   J^+  = J^T (J J^T + lambda^2 I)^-1           (J = the chain Jacobian at the current q)
//   M(q) = -log( sqrt(w(q)^2 + eps^2) / w_home ),  w = sqrt(det(J J^T)) (Yoshikawa)
//   B(q) = sum over joints with a finite range r_j of max(0, (m - d_j) / m)^2,
//          d_j = min(q_j - lo_j, hi_j - q_j) / r_j, m = limit_margin (10 %)
//
// Approximation (docs/sct-engine.md "Beyond the paper: robot-aware loss"): q_i is one
// damped-least-squares step from the current joint command, not an IK solve, and M is
// first order about q: M(q_i) ~ M(q) + grad M(q) . dq_i, grad M by central differences
// over the chain joints (2 n Jacobians per tick, not per sample). Per sample: one pose
// error, a 6-dot for M, an n x 6 product and n barrier terms for B. No allocation.
//
// Scale: M is 0 at the home configuration and changes by O(1) over the workspace (1 when w
// falls by a factor e); B is 0 away from the limits and 1 per joint at a limit; so both are
// O(1) like the metric losses (metres, radians). The automaton only compares candidates,
// so what steers it is the gradient: w_m |dM/dx| against |dD/dx| = 1 for a distance metric.
//
// Cached per tick: prepare(q) computes everything that depends on q only (J, J^+, w,
// grad M); the automaton then calls operator() n times with the same robot state.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>

#include "core/robot/ik.h"

namespace scs {

class ControlLoop;

struct RobotAwareLossOptions {
  // Same for every task and robot. A first guess, not tuned: at these values the term
  // does not help the Panda's failing pour starts yet (docs/sct-engine.md, measured table).
  double manipulability_weight = 0.05;  // w_m, per unit of M
  double joint_limit_weight = 0.05;     // w_j, per unit of B
  double limit_margin = 0.1;            // m: the barrier acts within 10 % of a joint's range
  // eps = this * w_home keeps M finite (and smooth) at an exact singularity.
  double manipulability_floor = 1e-3;
  double damping = 1e-2;      // lambda of J^+
  double fd_step_rad = 1e-5;  // central differences of M
  double max_step_m = 0.2;    // dx clamp (ik.cpp's error clamp): the linearisation stays sane
  double max_step_rad = 0.6;
};

// The terms for one candidate (unweighted) and the weighted sum.
struct RobotAwareTerms {
  double manipulability = 0.0;  // M(q_i), first order
  double joint_limit = 0.0;     // B(q_i)
  double total = 0.0;           // w_m M + w_j B
};

class RobotAwareLoss {
 public:
  // Copies the loop's IK chain (its Jacobian needs nothing else) and joint limits; w_home
  // is w at the loop's home configuration.
  explicit RobotAwareLoss(const ControlLoop& loop, RobotAwareLossOptions options = {});

  // Per tick, before the automaton step: q (model.dof) is the current joint command.
  void prepare(const Eigen::VectorXd& q);
  [[nodiscard]] bool prepared() const { return prepared_; }

  // For a candidate TCP pose (the automaton's H_i). 0 before the first prepare().
  [[nodiscard]] RobotAwareTerms terms(const Eigen::Isometry3d& X_WT) const;
  [[nodiscard]] double operator()(const Eigen::Isometry3d& X_WT) const { return terms(X_WT).total; }

  // Exact values at a configuration (no linearisation): tests, plots.
  [[nodiscard]] double manipulability(const Eigen::VectorXd& q) const;       // w(q)
  [[nodiscard]] double manipulability_loss(const Eigen::VectorXd& q) const;  // M(q)
  [[nodiscard]] double joint_limit_loss(const Eigen::VectorXd& q) const;     // B(q)
  [[nodiscard]] double nominal_manipulability() const { return w_home_; }
  // w and M at the last prepare()'s q.
  [[nodiscard]] double current_manipulability() const { return w_; }
  [[nodiscard]] double current_manipulability_loss() const { return M_; }
  [[nodiscard]] const RobotAwareLossOptions& options() const { return options_; }

 private:
  static constexpr int kMaxChain = 16;  // ik.cpp's chain bound
  using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  using Pinv = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxChain, 6>;
  using ChainVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxChain, 1>;

  [[nodiscard]] double manipulability_loss_of(double w) const;
  [[nodiscard]] double barrier(const ChainVector& q_chain) const;

  RobotAwareLossOptions options_;
  IkSolver ik_;
  ChainVector lower_, upper_;  // per chain joint (+-inf: continuous)
  double w_home_ = 1.0;
  // Per-tick cache (prepare()).
  bool prepared_ = false;
  Eigen::Isometry3d X_WT_q_ = Eigen::Isometry3d::Identity();  // tip at q
  ChainVector q_chain_;
  Pinv J_pinv_;                                                              // n x 6
  Eigen::Matrix<double, 1, 6> dM_dx_ = Eigen::Matrix<double, 1, 6>::Zero();  // grad M^T J^+
  double w_ = 0.0, M_ = 0.0;
  mutable Jacobian J_scratch_;  // sized once
  Eigen::VectorXd q_scratch_;
};

// The automaton's SciaOptions::extra_loss for a shared loss (use extra_loss_weight = 1: the
// weights are the loss's own). The caller keeps `loss` prepared each tick.
[[nodiscard]] std::function<double(const Eigen::Isometry3d&)> make_extra_loss(
    std::shared_ptr<const RobotAwareLoss> loss);

}  // namespace scs
