#pragma once
// Approach Object, adaptive-dof-heuristic-behaviors §4.2, eqs. (27)-(30): per remembered
// object o, a rotation point lambda(o) (turn E's z towards o) and a translation point
// v_{EE<-o} (move to o), each with its own weight theta_lambda / theta_v. Approach Home
// (eq. (26), basic_behaviors.h) uses the same points and weights.
#include "core/adaptive_dof/adaptive_dof_settings.h"
#include "core/adaptive_dof/behavior.h"

namespace scs::adof {

// lambda(o) of eq. (28) as a sigma point (docs/paper-readings.md): the rotation vector, axis times
// angle in E, that turns E's z-axis onto the direction of p_EO. Its norm is the angle of (28). Zero
// for p_EO = 0; for an object straight behind, the rotation about E's x (yaw).
[[nodiscard]] Eigen::Vector3d rotation_towards(const Eigen::Vector3d& p_EO);

// The forgetting factor of eq. (29), read as docs/paper-readings.md says: 1 while seen, decaying
// with the time since: exp(-t_o / forget_time_s).
[[nodiscard]] double forgetting(double t_since_seen_s, const ApproachObjectSettings& s);

// theta_v of eq. (29): weight_scale * forgetting * max(0, v_max - |v|) *
// ((cos|lambda| + 1) / 2)^3. Objects beyond reach get 0 rather than a negative weight.
[[nodiscard]] double theta_v(double distance_m, double angle_rad, double t_since_seen_s,
                             const ApproachObjectSettings& s);
// theta_lambda of eq. (30): theta_v, times f_rho once |lambda| <= rho.
[[nodiscard]] double theta_lambda(double distance_m, double angle_rad, double t_since_seen_s,
                                  const ApproachObjectSettings& s);

// Appends the two sets of eq. (27) for a target at p_WO to `out`, with both weights times
// `extra_scale` (Approach Home's weight scale).
void add_approach_sets(const DofSituation& situation, const Eigen::Vector3d& p_WO,
                       double t_since_seen_s, BehaviorKind kind, int target_id, double extra_scale,
                       const ApproachObjectSettings& s, SigmaPointSets& out);

class ApproachObjectBehavior final : public Behavior {
 public:
  explicit ApproachObjectBehavior(const ApproachObjectSettings& s) : s_(s) {}
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kApproachObject; }
  // Two sets per DofTarget of the situation, eq. (27).
  void evaluate(const DofSituation& situation, SigmaPointSets& out) const override;

 private:
  ApproachObjectSettings s_;
};

}  // namespace scs::adof
