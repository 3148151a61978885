#pragma once
// The autonomous agent a_R of adaptive-arbitration-expertise §IV-B: a policy that moves
// the TCP to a known goal with the discrete actions. Two ship: the analytic greedy policy
// (the action whose step ends closest to the goal, the optimum of r_t = -||s_t - g*||^2)
// and the trained DQN (core/arbitration/dqn_agent.h).
#include <Eigen/Core>
#include <string>

#include "core/arbitration/reach_task.h"

namespace scs::arb {

class ReachAgent {
 public:
  virtual ~ReachAgent() = default;
  [[nodiscard]] virtual DiscreteAction act(const Eigen::Vector3d& p_WS,
                                           const Eigen::Vector3d& p_WG) const = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

class GreedyReachAgent final : public ReachAgent {
 public:
  explicit GreedyReachAgent(const ReachTask& task) : task_(task) {}
  // Ties go to the first action in A's order (+x, -x, +y, ...): deterministic.
  [[nodiscard]] DiscreteAction act(const Eigen::Vector3d& p_WS,
                                   const Eigen::Vector3d& p_WG) const override;
  [[nodiscard]] std::string name() const override { return "greedy"; }

 private:
  ReachTask task_;
};

}  // namespace scs::arb
