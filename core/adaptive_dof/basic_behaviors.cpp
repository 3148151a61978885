#include "core/adaptive_dof/basic_behaviors.h"

#include <cmath>

#include "core/adaptive_dof/approach_object_behavior.h"

namespace scs::adof {
namespace {

Motion gripper_motion(double g) {
  Motion u = Motion::Zero();
  u[kGripper] = g;
  return u;
}

}  // namespace

Eigen::Vector3d vertical_in_E(const DofSituation& situation) {
  const Eigen::Matrix3d R_BW = situation.X_WB.rotation().transpose();
  const Eigen::Matrix3d R_EB = situation.X_WE.rotation().transpose() * situation.X_WB.rotation();
  return (R_EB * (R_BW * situation.vertical_W)).normalized();
}

void LookAroundBehavior::evaluate(const DofSituation& situation, SigmaPointSets& out) const {
  const Eigen::Vector3d a_E = vertical_in_E(situation);  // eq. (21)
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  out.add(BehaviorKind::kLookAround, SigmaPart::kWhole, -1, s_.weight,
          {make_motion(zero, a_E), make_motion(zero, -a_E)});
}

void ForwardBehavior::evaluate(const DofSituation& /*situation*/, SigmaPointSets& out) const {
  const Motion z = make_motion(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());  // eq. (22)
  out.add(BehaviorKind::kForward, SigmaPart::kWhole, -1, s_.weight, {z, z, -z});
}

void GraspBehavior::evaluate(const DofSituation& situation, SigmaPointSets& out) const {
  if (situation.holding) {  // eq. (23), first case: open once standing still after carrying
    out.add(BehaviorKind::kGrasp, SigmaPart::kWhole, -1,
            s_.open_weight_per_s_m * std::max(0.0, situation.t_standstill_s) *
                std::max(0.0, situation.d_since_grasp_m),
            {gripper_motion(-1.0)});
  } else {  // second case: close when something is between the fingers
    out.add(BehaviorKind::kGrasp, SigmaPart::kWhole, -1,
            s_.close_weight_per_pixel * std::max(0, situation.close_pixels), {gripper_motion(1.0)});
  }
}

UprightError upright_error(const DofSituation& situation, const RotateUprightSettings& s) {
  // Where E's x should point (up or down), in E. The shortest rotation taking E's x onto it
  // has its axis in E's yz-plane: a pitch (y) and a roll (z) part, no yaw, as eq. (24) says.
  Eigen::Vector3d target_E = vertical_in_E(situation);
  Eigen::Vector3d x_E = Eigen::Vector3d::UnitX();  // the hand's "up" axis
  if (situation.up_E && situation.up_E->norm() > 0.0) {
    x_E = situation.up_E->normalized();
  } else if (s.x_E_along_vertical < 0) {
    target_E = -target_E;
  }
  const Eigen::Vector3d axis = x_E.cross(target_E);  // (0, -t_z, t_y)
  const double sin_angle = axis.norm();
  const double angle = std::atan2(sin_angle, x_E.dot(target_E));
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();  // rotation vector in E
  if (sin_angle > 1e-12) {
    correction = axis * (angle / sin_angle);
  } else if (angle > 1.0) {
    correction = Eigen::Vector3d(0.0, angle, 0.0);  // upside down: pitch over
  }
  // The tilt is minus the correction (eq. (24) rotates by -(r, p)).
  return UprightError{-correction.z(), -correction.y(), correction};
}

void RotateUprightBehavior::evaluate(const DofSituation& situation, SigmaPointSets& out) const {
  const UprightError e = upright_error(situation, s_);
  // eq. (24): -(Rot(roll) r + Rot(pitch) p), omega = |r| + |p|. With the paper's reference
  // the correction has no x (yaw) part, so this is the equation as printed; with up_E the
  // two tilt components are those perpendicular to the hand's up axis.
  const Motion q = make_motion(Eigen::Vector3d::Zero(), e.correction_E);
  out.add(BehaviorKind::kRotateUpright, SigmaPart::kWhole, -1,
          s_.weight_per_rad * e.correction_E.lpNorm<1>(), {q});
}

void LiftoffBehavior::evaluate(const DofSituation& situation, SigmaPointSets& out) const {
  // v_{EE<-Base}: from E towards the base, in E.
  const Eigen::Vector3d v_E = situation.X_WE.rotation().transpose() *
                              (situation.X_WB.translation() - situation.X_WE.translation());
  const Eigen::Vector3d q_E = vertical_in_E(situation) + s_.base_gain * v_E;  // eq. (25)
  // Sign fixed (docs/paper-readings.md): positive, fading with time and distance since the grasp.
  const double weight =
      situation.holding
          ? s_.weight * std::exp(-std::max(0.0, situation.t_since_grasp_s) / s_.decay_time_s) *
                std::exp(-std::max(0.0, situation.d_since_grasp_m) / s_.decay_distance_m)
          : 0.0;
  out.add(BehaviorKind::kLiftoff, SigmaPart::kWhole, -1, weight,
          {make_motion(q_E, Eigen::Vector3d::Zero())});
}

void ApproachHomeBehavior::evaluate(const DofSituation& situation, SigmaPointSets& out) const {
  if (!situation.X_WH) return;
  // eq. (26): the home position, aimed at and approached like an object that is always seen.
  add_approach_sets(situation, situation.X_WH->translation(), 0.0, BehaviorKind::kApproachHome, -1,
                    s_.weight_scale, approach_, out);
}

}  // namespace scs::adof
