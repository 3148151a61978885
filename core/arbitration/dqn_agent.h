#pragma once
// The trained DQN as the reach task's autonomous agent a_R (adaptive-arbitration-expertise
// §IV-B): greedy in the learnt Q values, a_R = argmax_a Q(s, g*, a). Weights come from
// `scstudio train-agent` (core/arbitration/dqn_training.h) as a JSON file; the shipped one
// is assets/agents/reach_dqn.json.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/arbitration/dqn_training.h"
#include "core/arbitration/reach_agent.h"
#include "core/common/diagnostic.h"

namespace scs::arb {

inline constexpr int kDqnFileVersion = 1;
inline constexpr const char* kDqnFileFormat = "scstudio-reach-dqn";

// The acceptance: >= 99 % of random episodes reach the goal, in at most 10 % more
// steps than the greedy policy on the same episodes.
inline constexpr double kDqnRequiredSuccessRate = 0.99;
inline constexpr double kDqnMaxStepRatio = 1.10;
[[nodiscard]] inline bool meets_dqn_acceptance(const AgentEvaluation& e) {
  return e.episodes > 0 && e.success_rate >= kDqnRequiredSuccessRate &&
         e.step_ratio <= kDqnMaxStepRatio;
}

// Everything a weight file records.
struct DqnAgentFile {
  int version = kDqnFileVersion;
  std::string command;          // the exact command line that produced the file
  DqnTrainingOptions training;  // seed, episodes and the hyperparameters
  ReachTaskSettings task;       // the task trained for (step_m, goal tolerance, workspace)
  DqnFeatureScaling scaling;
  QNetwork network = QNetwork::zero();
  std::optional<AgentEvaluation> evaluation;  // as measured by train-agent, if it did
  std::uint64_t evaluation_seed = 0;
  int evaluation_max_steps = 300;
};

// The file's text: JSON, one weight-matrix row per line, numbers in their shortest form that
// reads back to the same double (so save -> load -> save is byte-identical).
[[nodiscard]] std::string dqn_agent_file_text(const DqnAgentFile& file);
// Writes the text; a diagnostic naming the path when that fails.
[[nodiscard]] std::optional<Diagnostic> save_dqn_agent_file(const DqnAgentFile& file,
                                                            const std::string& path);
// Reads and checks a weight file: format, version, layer sizes, every number. Errors name
// the file, line and key; never throws.
[[nodiscard]] Expected<DqnAgentFile> load_dqn_agent_file(const std::string& path);

// The task settings a file's weights would not fit, as an error message; nothing when they
// match (the features and the learnt values depend on step, tolerance and workspace).
[[nodiscard]] std::optional<std::string> dqn_task_mismatch(const ReachTaskSettings& file_task,
                                                           const ReachTaskSettings& task);

class DqnReachAgent final : public ReachAgent {
 public:
  DqnReachAgent(const QNetwork& network, const DqnFeatureScaling& scaling)
      : network_(network), scaling_(scaling) {}

  // Loads a weight file for `task`: a malformed, missing or wrong-shape file, or one trained
  // for other task settings, is a diagnostic naming the file.
  [[nodiscard]] static Expected<std::unique_ptr<DqnReachAgent>> load(const std::string& path,
                                                                     const ReachTask& task);

  // Greedy in Q (§IV-B); fixed-size Eigen only, no allocation.
  [[nodiscard]] DiscreteAction act(const Eigen::Vector3d& p_WS,
                                   const Eigen::Vector3d& p_WG) const override {
    return greedy_action(q_values(p_WS, p_WG));
  }
  // h(Q) of every action (dqn_value_rescale); argmax as Q.
  [[nodiscard]] DqnQValues q_values(const Eigen::Vector3d& p_WS,
                                    const Eigen::Vector3d& p_WG) const {
    return network_.q_values(dqn_features(scaling_, p_WS, p_WG));
  }
  [[nodiscard]] std::string name() const override { return "dqn"; }
  [[nodiscard]] const QNetwork& network() const { return network_; }
  [[nodiscard]] const DqnFeatureScaling& scaling() const { return scaling_; }

 private:
  QNetwork network_;
  DqnFeatureScaling scaling_;
};

[[nodiscard]] std::string shipped_dqn_agent_path();  // assets_dir()/agents/reach_dqn.json

}  // namespace scs::arb
