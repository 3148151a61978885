#include "core/adaptive_dof/approach_object_behavior.h"

#include <algorithm>
#include <cmath>

namespace scs::adof {

Eigen::Vector3d rotation_towards(const Eigen::Vector3d& p_EO) {
  const double distance = p_EO.norm();
  if (!(distance > 1e-12)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d z_E = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = z_E.cross(p_EO);  // |axis| = distance * sin(angle)
  // atan2 keeps the angle accurate near 0 and pi, where acos of the dot product is not.
  const double angle = std::atan2(axis.norm(), z_E.dot(p_EO));
  const double sin_norm = axis.norm();
  if (sin_norm < 1e-12 * distance) {
    // Straight ahead: no rotation. Straight behind: any axis in E's xy-plane works; yaw
    // (about x) keeps the paper's "look around" motion.
    return angle < 1.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(angle, 0.0, 0.0);
  }
  return axis * (angle / sin_norm);
}

double forgetting(double t_since_seen_s, const ApproachObjectSettings& s) {
  return std::exp(-std::max(0.0, t_since_seen_s) / s.forget_time_s);
}

double theta_v(double distance_m, double angle_rad, double t_since_seen_s,
               const ApproachObjectSettings& s) {
  const double alignment = 0.5 * (std::cos(angle_rad) + 1.0);  // eq. (29): 1 aligned, 0 behind
  return s.weight_scale * forgetting(t_since_seen_s, s) * std::max(0.0, s.reach_m - distance_m) *
         alignment * alignment * alignment;
}

double theta_lambda(double distance_m, double angle_rad, double t_since_seen_s,
                    const ApproachObjectSettings& s) {
  const double f = std::abs(angle_rad) > s.rho_rad ? 1.0 : s.f_rho;  // eq. (30)
  return f * theta_v(distance_m, angle_rad, t_since_seen_s, s);
}

void add_approach_sets(const DofSituation& situation, const Eigen::Vector3d& p_WO,
                       double t_since_seen_s, BehaviorKind kind, int target_id, double extra_scale,
                       const ApproachObjectSettings& s, SigmaPointSets& out) {
  // v_{EE<-o}: from E to the object, in E (motion is in E, §3.1).
  const Eigen::Vector3d v_E =
      situation.X_WE.rotation().transpose() * (p_WO - situation.X_WE.translation());
  const Eigen::Vector3d lambda_E = rotation_towards(v_E);  // eq. (28)
  const double distance = v_E.norm();
  const double angle = lambda_E.norm();
  out.add(kind, SigmaPart::kRotation, target_id,
          extra_scale * theta_lambda(distance, angle, t_since_seen_s, s),
          {make_motion(Eigen::Vector3d::Zero(), lambda_E)});
  out.add(kind, SigmaPart::kTranslation, target_id,
          extra_scale * theta_v(distance, angle, t_since_seen_s, s),
          {make_motion(v_E, Eigen::Vector3d::Zero())});
}

void ApproachObjectBehavior::evaluate(const DofSituation& situation, SigmaPointSets& out) const {
  for (const DofTarget& o : situation.targets) {  // eq. (27), one sub-behavior per object
    add_approach_sets(situation, o.p_WO, o.t_since_seen_s, BehaviorKind::kApproachObject, o.id, 1.0,
                      s_, out);
  }
}

}  // namespace scs::adof
