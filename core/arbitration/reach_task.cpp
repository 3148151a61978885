#include "core/arbitration/reach_task.h"

namespace scs::arb {

Eigen::Vector3d action_vector(DiscreteAction a) {
  const int i = static_cast<int>(a);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[i / 2] = i % 2 == 0 ? 1.0 : -1.0;  // {+x, -x, +y, -y, +z, -z}
  return v;
}

Eigen::Vector3d ReachTask::clip(const Eigen::Vector3d& p_W) const {
  return p_W.cwiseMax(settings_.workspace_min_W).cwiseMin(settings_.workspace_max_W);
}

bool ReachTask::is_optimal(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG,
                           DiscreteAction a) const {
  constexpr double kTie_m = 1e-12;
  const double cost = (step(p_WS, a) - p_WG).norm();
  for (DiscreteAction other : kAllDiscreteActions) {
    if ((step(p_WS, other) - p_WG).norm() < cost - kTie_m) return false;
  }
  return true;
}

Eigen::Vector3d ReachTask::step(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& a) const {
  const double n = a.norm();
  if (!(n > 1e-9)) return p_WS;  // a zero blend (a_H = -a_R at beta = 1/2) does not move
  return clip(p_WS + settings_.step_m / n * a);
}

}  // namespace scs::arb
