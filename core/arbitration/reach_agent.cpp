#include "core/arbitration/reach_agent.h"

#include <limits>

namespace scs::arb {

DiscreteAction GreedyReachAgent::act(const Eigen::Vector3d& p_WS,
                                     const Eigen::Vector3d& p_WG) const {
  DiscreteAction best = DiscreteAction::kPlusX;
  double best_d = std::numeric_limits<double>::infinity();
  for (DiscreteAction a : kAllDiscreteActions) {
    const double d = (task_.step(p_WS, a) - p_WG).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  return best;
}

}  // namespace scs::arb
