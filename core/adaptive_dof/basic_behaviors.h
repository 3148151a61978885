#pragma once
// The six basic behaviors of adaptive-dof-heuristic-behaviors §4.1, eqs. (21)-(26), one
// class each. Sigma points are motions in E (motion.h); unit points (<Rot(a)>, <Trans(a)>,
// <Grasp>) have norm 1 in their unit (rad, m, gripper unit).
#include "core/adaptive_dof/adaptive_dof_settings.h"
#include "core/adaptive_dof/behavior.h"

namespace scs::adof {

// The vertical in E: T_{EE<-Base} * vertical^Base of eq. (21) (the base is fixed in W, so
// this is R_EW * vertical_W).
[[nodiscard]] Eigen::Vector3d vertical_in_E(const DofSituation& situation);

// eq. (21): {+Rot(vertical), -Rot(vertical)} in E, omega = constant.
class LookAroundBehavior final : public Behavior {
 public:
  explicit LookAroundBehavior(const LookAroundSettings& s) : s_(s) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kLookAround; }
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  LookAroundSettings s_;
};

// eq. (22): {+Trans(z), +Trans(z), -Trans(z)}: a DoF along E's z, leaning forwards.
class ForwardBehavior final : public Behavior {
 public:
  explicit ForwardBehavior(const ForwardSettings& s) : s_(s) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kForward; }
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  ForwardSettings s_;
};

// eq. (23): holding: {-Grasp} (open), omega = c * t_s * d_g; else {+Grasp} (close),
// omega = c * px. The only behavior that moves the gripper.
class GraspBehavior final : public Behavior {
 public:
  explicit GraspBehavior(const GraspSettings& s) : s_(s) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kGrasp; }
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  GraspSettings s_;
};

// E's tilt away from upright as (roll r about z, pitch p about y), rad: upright is E's x
// along +-vertical (RotateUprightSettings), which leaves E's z horizontal. The rotation
// that undoes the tilt is -(r, p) about (z, y); yaw about x does not change it.
struct UprightError {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  // The rotation (axis * angle, in E) that brings the hand upright; with the paper's
  // reference (E's x) it is (0, -pitch, -roll). With DofSituation::up_E it is
  // perpendicular to up_E (no rotation about the hand's own up axis), and roll_rad /
  // pitch_rad are its E z and y parts.
  Eigen::Vector3d correction_E = Eigen::Vector3d::Zero();
};
[[nodiscard]] UprightError upright_error(const DofSituation& situation,
                                         const RotateUprightSettings& s);

// eq. (24): {-(Rot(roll) r + Rot(pitch) p)}, omega = weight_per_rad * (|r| + |p|).
class RotateUprightBehavior final : public Behavior {
 public:
  explicit RotateUprightBehavior(const RotateUprightSettings& s) : s_(s) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kRotateUpright; }
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  RotateUprightSettings s_;
};

// eq. (25): {Trans(vertical) + base_gain * v_{EE<-Base}} in E while holding, with a positive
// weight that decays with t_g and d_g (docs/paper-readings.md); weight 0 otherwise.
class LiftoffBehavior final : public Behavior {
 public:
  explicit LiftoffBehavior(const LiftoffSettings& s) : s_(s) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kLiftoff; }
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  LiftoffSettings s_;
};

// eq. (26): {lambda(home), v_{home<-EE}} with Approach Object's weights (§4.2), the home
// never forgotten (t_o = 0). Nothing without a home pose.
class ApproachHomeBehavior final : public Behavior {
 public:
  ApproachHomeBehavior(const ApproachHomeSettings& s, const ApproachObjectSettings& approach)
      : s_(s), approach_(approach) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kApproachHome; }
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  ApproachHomeSettings s_;
  ApproachObjectSettings approach_;
};

}  // namespace scs::adof
