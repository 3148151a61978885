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
//
// Collision avoidance of the body (base, torso, arm links outside the hand) against the
// scene: each point Q of a body nearer than d_i to an object (distance d, unit normal n
// from the object towards the body) bounds the step as a velocity damper (Faverjon &
// Tournassoud 1987; Kanoun, Lamiraux & Wieber 2011, eq. 10):
//   n^T J_Q dz >= -xi dt (d - d_s) / (d_i - d_s)
// so Q approaches at most at xi, slows to a stop at the safety distance d_s and backs away
// inside it. The constraints come first: the step is projected onto them in the W metric
// (dz += W^-1 a (b - a^T dz) / (a^T W^-1 a) for each a^T dz < b, a few sweeps), and the
// TCP makes up what it lost on the next ticks (best effort when the target lies behind an
// obstacle). J_Q needs no extra kinematics: with the tip's columns [v_c; w_c] at p_T,
// Q moves with v_c + w_c x (p_Q - p_T) for the chain columns above its link.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/ik.h"
#include "core/robot/joint_coupling.h"
#include "core/robot/robot_model.h"
#include "core/robot/robot_registry.h"
#include "core/sim/body_near.h"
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
  // The velocity damper (above); avoid_influence_m = 0 turns it off.
  double avoid_influence_m = 0.0;  // d_i
  double avoid_safety_m = 0.03;    // d_s
  double avoid_speed_m_s = 0.2;    // xi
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

  // One step towards X_WT_goal from q (model.dof), keeping the bodies in `near` away from
  // the scene; no allocation after the first call.
  void step(const Eigen::Isometry3d& X_WT_goal, const Eigen::VectorXd& q,
            const Eigen::VectorXd& q_posture, const WholeBodyIkOptions& options, WholeBodyStep* out,
            std::span<const BodyNear> near = {}) const;

  [[nodiscard]] bool has_base() const { return base_.has_value(); }
  [[nodiscard]] const std::optional<MobileBaseSpec>& base() const { return base_; }
  // q indices the solution moves (base, torso, arm, coupled) in that mode.
  [[nodiscard]] std::vector<int> moved_q_indices(bool whole_body) const;

 private:
  static constexpr int kMaxVars = 20;
  static constexpr int kMaxAvoid = 24;  // velocity-damper rows per step (the nearest kept)
  using VarJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxVars>;
  using VarVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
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
  // The variables' Jacobian of a chain Jacobian (6 x chain columns): the base's forward
  // motion along the heading f_W, coupled columns folded onto their terms.
  void variable_jacobian(const Mode& mode, const Matrix6Xd& J_chain, const Eigen::Vector3d& f_W,
                         VarJacobian* J) const;
  // Projects dz onto the velocity dampers of `near` (the header's comment).
  void avoid_scene(const Mode& mode, const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_WT,
                   const VarVector& winv, std::span<const BodyNear> near,
                   const WholeBodyIkOptions& options, VarVector& dz) const;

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
  std::vector<int> moving_cols_;  // per model link: chain columns [0, k) move it
  mutable Matrix6Xd J_chain_;     // scratch of step()
  mutable Matrix6Xd J_point_;     // scratch of avoid_scene()
};

}  // namespace scs
