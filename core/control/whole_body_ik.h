#pragma once
// Whole-body inverse kinematics (issue 19, the formulation of sct-integrated-autonomy's
// robots EDAN and Rollin' Justin): one TCP target resolved over the mobile base, the torso
// and the arm at once.
//
//   Differential base (EDAN): the base velocity xi_dot = (x_dot, y_dot, theta_dot) =
//   G(theta) u with u = (v, omega), G = [cos theta, 0; sin theta, 0; 0, 1], so the TCP
//   twist is  t = [J_b(q, theta) G(theta) | J_a(q)] (u, q_dot).
//   Holonomic base (Justin): the base's x, y, theta act as three more joints, t = [J_b | J_a].
//   Coupled joints (Justin's q4 = -q2 - q3): their columns are folded onto their terms'.
//
// With z the stacked unknowns (base, torso, arm; per step, in m and rad), the weighted,
// damped pseudo-inverse (W = diag of the per-robot weights, robot.yaml `whole_body:`; a
// larger weight moves that group less):
//   dz = W^-1 J^T (J W^-1 J^T + lambda I)^-1 e + (I - J#_W J) z0,   J#_W = W^-1 J^T (...)^-1
// e the TCP error (clamped, as core/robot/ik.h), lambda = |e|^2 / 2 + bias (Sugihara), and z0
// the null-space tasks: a pull towards the posture and a push away from joint limits inside
// a band near each limit (Liegeois-style gradient of a limit barrier). Arm-only mode keeps
// the base and torso still and solves over the arm's columns alone.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/ik.h"
#include "core/robot/joint_coupling.h"
#include "core/robot/robot_model.h"
#include "core/robot/robot_registry.h"
#include "core/sim/mobile_base.h"

namespace scs {

struct WholeBodyIkOptions {
  bool whole_body = true;             // false: arm joints only
  double posture_gain = 0.0;          // fraction of (q_posture - q) per step (torso and arm)
  double max_posture_step_rad = 0.0;  // per step and joint
  double limit_gain_rad = 0.0;        // per step: the push at a limit (falls to 0 at the band)
  double limit_band = 0.25;           // fraction of a joint's range, from each limit
  double max_step_rad = 0.3;          // per step and joint (bounds the step at singularities)
  double dt_s = 0.001;                // the base's speed limits per step
};

struct WholeBodyStep {
  Eigen::VectorXd dq;  // model.dof: chain joints; coupled ones follow; the base's as it moves
  BaseVelocity u_B;    // the base's share as its velocity command (zero without a base)
};

class WholeBodyIk {
 public:
  // The chain of `ik` (root -> flange) split into base (spec.mobile_base), coupled
  // (spec.couplings), arm (spec.arm_joints) and torso (the others) joints.
  [[nodiscard]] static Expected<WholeBodyIk> create(const IkSolver& ik, const Kinematics& kin,
                                                    const RobotSpec& spec);

  // One step towards X_WT_goal from q (model.dof); no allocation after the first call.
  void step(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q,
            const Eigen::VectorXd& q_posture, const WholeBodyIkOptions& options,
            WholeBodyStep* out) const;

  [[nodiscard]] bool has_base() const { return base_.has_value(); }
  [[nodiscard]] const std::optional<MobileBaseSpec>& base() const { return base_; }
  // q indices the solution moves (base, torso, arm, coupled) in that mode.
  [[nodiscard]] std::vector<int> moved_q_indices(bool whole_body) const;

 private:
  enum class Role { kBaseX, kBaseY, kBaseYaw, kTorso, kArm, kCoupled };
  struct Variable {
    int chain_col = -1;  // -1: the differential base's forward motion s
    int q_index = -1;
    double inv_weight = 1.0;
    double lower = 0.0, upper = 0.0;
    bool joint = true;  // a torso or arm joint (posture, limits)
  };
  struct Fold {  // J_z.col(variable) += gain * J_chain.col(chain_col)
    int chain_col;
    int variable;
    double gain;
  };
  // A coupled joint's own range (Justin's q4 in [-135, 0] deg, which is q3 in
  // [max(0, -q2), 135 deg - max(0, q2)]): limits on the sum of its moving terms.
  struct CoupledRange {
    int q_index;  // the coupled joint
    double lower, upper;
    std::vector<Fold> terms;  // chain_col unused: variable and gain of each moving term
  };
  struct Mode {
    std::vector<Variable> vars;
    std::vector<Fold> folds;
    std::vector<CoupledRange> ranges;
    int base_var = -1;  // first base variable, -1 without the base
  };
  WholeBodyIk() = default;
  void build_mode(bool whole_body, const RobotSpec& spec, Mode* mode) const;
  [[nodiscard]] double coupled_value(const CoupledRange& r, const Eigen::VectorXd& q) const;
  // Shortens the terms' steps (all by one factor) so each coupled joint stays in its range.
  void keep_coupled_ranges(const Mode& mode, const Eigen::VectorXd& q, Eigen::VectorXd& dq) const;

  const IkSolver* ik_ = nullptr;
  std::vector<int> chain_q_;
  std::vector<Role> role_;  // per chain column
  std::vector<ResolvedCoupling> couplings_;
  std::optional<MobileBaseSpec> base_;
  int col_x_ = -1, col_y_ = -1, col_yaw_ = -1;       // chain columns of the base joints
  Eigen::Vector3d f0_W_ = Eigen::Vector3d::UnitX();  // base heading at yaw = 0
  Eigen::VectorXd lower_, upper_;                    // per q index
  Mode whole_, arm_only_;
  int dof_ = 0;
  mutable Matrix6Xd J_chain_;  // scratch of step()
};

}  // namespace scs
