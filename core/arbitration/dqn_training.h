#pragma once
// Deep Q-learning of the reach task's autonomous agent a_R (adaptive-arbitration-expertise
// §IV-B): a small MLP maps (s, g*) to one Q value per action of A, trained with the
// reward r_t = -||s_t - g*||^2 on episodes with random starts and goals, experience
// replay, a target network and a decaying epsilon-greedy exploration. After training the
// agent is greedy in Q (core/arbitration/dqn_agent.h).
//
// The network is a 6 -> 64 -> 64 -> 6 ReLU MLP written directly in Eigen rather than
// with libtorch: Debian's libtorch is a very large dependency for a two-layer net, while
// Eigen is already linked, single-threaded and deterministic (same seed, same bits) and
// trains this net in under a minute. Sizes are compile-time constants so that inference
// is allocation-free.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "core/arbitration/reach_agent.h"
#include "core/arbitration/reach_task.h"

namespace scs::arb {

inline constexpr int kDqnFeatureCount = 6;
inline constexpr int kDqnHiddenCount = 64;
inline constexpr int kDqnActionCount = kDiscreteActionCount;

using DqnFeatures = Eigen::Matrix<double, kDqnFeatureCount, 1>;
using DqnQValues = Eigen::Matrix<double, kDqnActionCount, 1>;

// How (s, g*) become the network's input, fixed at training time and stored with the
// weights. Features: (g* - s) / delta_scale_m, one scale for all axes so that "which axis
// is farthest" stays a comparison of raw inputs, and s mapped into [-1, 1]^3 by the
// workspace box, because the transition clips at the walls and only s tells the net where
// they are (Q is not a function of g* - s alone there).
struct DqnFeatureScaling {
  double delta_scale_m = 0.2;
  Eigen::Vector3d workspace_min_W{0.15, -0.45, 0.02};
  Eigen::Vector3d workspace_max_W{0.75, 0.45, 0.60};
  [[nodiscard]] static DqnFeatureScaling for_task(const ReachTaskSettings& task);
  bool operator==(const DqnFeatureScaling&) const = default;
};

[[nodiscard]] DqnFeatures dqn_features(const DqnFeatureScaling& scaling,
                                       const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG);

// §IV-B's reward r = -||s - g*||^2, times the constant c = 1 / step_m^2: distances count in
// steps, so the last steps before the goal earn rewards of about -1. A positive constant
// factor scales every return alike and does not change the optimal (or greedy) policy.
[[nodiscard]] double dqn_reward_scale(const ReachTaskSettings& task);
[[nodiscard]] double dqn_reward(const ReachTaskSettings& task, const Eigen::Vector3d& p_WS,
                                const Eigen::Vector3d& p_WG);

// One transition (s_t, a_t, r_t, s_t+1) as the replay memory stores it. The reward scores
// the state the action leads to, r_t = -c ||s_t+1 - g*||^2: summed over an episode this is
// the paper's sum over the states left, minus the constant first term and plus the last,
// sub-tolerance one, so it ranks policies alike, but it credits each action in its own
// transition. Terminal when s_t+1 reaches the goal.
struct DqnTransition {
  DqnFeatures x;
  DqnFeatures x_next;
  double reward = 0.0;
  int action = 0;
  bool terminal = false;
  Eigen::Vector3d p_WS_next = Eigen::Vector3d::Zero();
};
[[nodiscard]] DqnTransition dqn_transition(const ReachTask& task, const DqnFeatureScaling& scaling,
                                           const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG,
                                           DiscreteAction a);

// The value rescaling of Pohlen et al. 2018 ("Observe and look further", used with deep
// Q-learning): the net outputs h(Q), not Q. h is strictly increasing, so the greedy action
// argmax_a h(Q) = argmax_a Q is unchanged; see dqn_training.cpp for why it is needed.
[[nodiscard]] double dqn_value_rescale(double q);
[[nodiscard]] double dqn_value_unrescale(double h);

// The MLP: h(Q) = W3 relu(W2 relu(W1 x + b1) + b2) + b3, one output per action of A.
struct QNetwork {
  Eigen::Matrix<double, kDqnHiddenCount, kDqnFeatureCount> W1;
  Eigen::Matrix<double, kDqnHiddenCount, 1> b1;
  Eigen::Matrix<double, kDqnHiddenCount, kDqnHiddenCount> W2;
  Eigen::Matrix<double, kDqnHiddenCount, 1> b2;
  Eigen::Matrix<double, kDqnActionCount, kDqnHiddenCount> W3;
  Eigen::Matrix<double, kDqnActionCount, 1> b3;

  [[nodiscard]] static QNetwork zero();
  [[nodiscard]] DqnQValues q_values(const DqnFeatures& x) const;  // no heap allocation
  bool operator==(const QNetwork& o) const;
};

// argmax_a Q (of h(Q), the same); ties go to the first action in A's order.
[[nodiscard]] DiscreteAction greedy_action(const DqnQValues& q);

// One reach episode: a start and a goal drawn uniformly in the workspace box, the start
// not already within the goal tolerance.
struct ReachEpisode {
  Eigen::Vector3d p_WS0;
  Eigen::Vector3d p_WG;
};
[[nodiscard]] ReachEpisode sample_reach_episode(const ReachTask& task, std::mt19937_64& rng);

struct DqnTrainingOptions {
  std::uint64_t seed = 1;
  int episodes = 3000;
  int max_episode_steps = 150;  // then the episode is cut off (not terminal: bootstrapped)
  double gamma = 0.9;           // discount
  int batch_size = 64;
  int replay_capacity = 100000;
  int warmup_transitions = 2000;   // random transitions before the first update
  int target_sync_updates = 1000;  // hard copy of the online net into the target net
  double learning_rate = 1e-3;     // Adam, decayed linearly to learning_rate_final
  double learning_rate_final = 1e-4;
  double epsilon_start = 1.0;
  double epsilon_final = 0.02;
  double epsilon_decay_fraction = 0.4;  // of the episodes, linear decay to epsilon_final
  double huber_delta = 1.0;
  int progress_every_episodes = 250;
};

struct DqnProgress {
  int episode = 0;            // episodes done
  double epsilon = 0.0;       // of the last episode
  double success_rate = 0.0;  // over the episodes since the last report (with exploration)
  double mean_loss = 0.0;     // over the updates since the last report
};

struct DqnTrainingResult {
  QNetwork network;
  DqnFeatureScaling scaling;
  long long transitions = 0;
  long long updates = 0;
};

// Deterministic for a seed: one std::mt19937_64 drives starts, goals, exploration, replay
// sampling and the initial weights; no threads.
[[nodiscard]] DqnTrainingResult train_dqn(
    const ReachTask& task, const DqnTrainingOptions& options,
    const std::function<void(const DqnProgress&)>& progress = {});

struct AgentEvaluation {
  int episodes = 0;
  int successes = 0;
  double success_rate = 0.0;
  // Over the agent's successful episodes: its mean steps, and the greedy policy's mean
  // steps on the same starts and goals.
  double mean_steps = 0.0;
  double greedy_mean_steps = 0.0;
  double step_ratio = 0.0;  // mean_steps / greedy_mean_steps
};

// An episode succeeds when the agent is within the goal tolerance within max_steps.
[[nodiscard]] AgentEvaluation evaluate_reach_agent(const ReachAgent& agent, const ReachTask& task,
                                                   int episodes, std::uint64_t seed,
                                                   int max_steps = 300);

}  // namespace scs::arb
