#pragma once
// The reach task's state space and transition f of adaptive-arbitration-expertise §III:
// s in R^3 is the TCP position in W, A = {+x, -x, +y, -y, +z, -z}, and an action (or a
// blend of two, eq. 1) moves s one step of fixed length in its direction (normalised: the
// paper's actions are steps, so a blend is a step too), clipped to the workspace box. Pure
// geometry: the simulation then drives the hand to the new s.
#include <Eigen/Core>
#include <array>

#include "core/arbitration/arbitration_settings.h"
#include "core/input/bindings.h"

namespace scs::arb {

// The unit vector of a discrete action.
[[nodiscard]] Eigen::Vector3d action_vector(DiscreteAction a);

inline constexpr std::array<DiscreteAction, kDiscreteActionCount> kAllDiscreteActions = {
    DiscreteAction::kPlusX,  DiscreteAction::kMinusX, DiscreteAction::kPlusY,
    DiscreteAction::kMinusY, DiscreteAction::kPlusZ,  DiscreteAction::kMinusZ};

class ReachTask {
 public:
  explicit ReachTask(const ReachTaskSettings& settings = {}) : settings_(settings) {}

  // f(s, a): one step along a (any vector; zero = stay), clipped to the workspace.
  [[nodiscard]] Eigen::Vector3d step(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& a) const;
  [[nodiscard]] Eigen::Vector3d step(const Eigen::Vector3d& p_WS, DiscreteAction a) const {
    return step(p_WS, action_vector(a));
  }
  [[nodiscard]] Eigen::Vector3d clip(const Eigen::Vector3d& p_W) const;
  [[nodiscard]] bool reached(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG) const {
    return (p_WS - p_WG).norm() < settings_.goal_tolerance_m;
  }
  // Algorithm 1 line 4-5 / the discretized baseline: a is correct when it brings s closer
  // to the goal, ||f(s, a) - g*|| < ||s - g*||.
  [[nodiscard]] bool is_correct(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG,
                                DiscreteAction a) const {
    return (step(p_WS, a) - p_WG).norm() < (p_WS - p_WG).norm();
  }
  // The discretized baseline's test (§V-C, "a nonoptimal action"): a is a least-cost action
  // of the six, ||f(s, a) - g*|| <= min over A of ||f(s, a') - g*|| (ties within 1e-12 m
  // are all optimal: a goal on a diagonal has two or three).
  [[nodiscard]] bool is_optimal(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG,
                                DiscreteAction a) const;
  [[nodiscard]] const ReachTaskSettings& settings() const { return settings_; }

 private:
  ReachTaskSettings settings_;
};

}  // namespace scs::arb
