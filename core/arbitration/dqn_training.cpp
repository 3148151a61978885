#include "core/arbitration/dqn_training.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scs::arb {
namespace {

// Our own draws from the raw 64-bit stream: std::uniform_real_distribution's algorithm is
// up to the standard library, these are the same bits everywhere.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}
int uniform_index(std::mt19937_64& rng, int n) {
  return static_cast<int>(rng() % static_cast<std::uint64_t>(n));
}

// He-uniform initialisation for ReLU layers, biases zero.
template <typename M>
void init_layer(M& W, std::mt19937_64& rng) {
  const double limit = std::sqrt(6.0 / static_cast<double>(W.cols()));
  for (Eigen::Index j = 0; j < W.cols(); ++j) {
    for (Eigen::Index i = 0; i < W.rows(); ++i) W(i, j) = uniform(rng, -limit, limit);
  }
}

// Applies f to each parameter of the networks side by side (weights, gradients, Adam
// moments share QNetwork's layout).
template <typename F>
void for_each_parameter(F&& f, QNetwork& a, QNetwork& b, QNetwork& c, QNetwork& d) {
  f(a.W1, b.W1, c.W1, d.W1);
  f(a.b1, b.b1, c.b1, d.b1);
  f(a.W2, b.W2, c.W2, d.W2);
  f(a.b2, b.b2, c.b2, d.b2);
  f(a.W3, b.W3, c.W3, d.W3);
  f(a.b3, b.b3, c.b3, d.b3);
}

// Q ~ -k ||s - g*||^2 spans three orders of magnitude between the far corners and the
// goal, and the decisions that end an episode differ by ~1e-3 of that range: a net fitting
// Q directly to the usual accuracy loops a few steps from the goal (measured: < 30 %
// success). h(Q) ~ -sqrt(k) ||s - g*|| is a cone, in which actions differ by about the
// same amount everywhere, and the same net and budget reach > 99.9 %.
constexpr double kRescaleEps = 1e-3;

using Transition = DqnTransition;

using Batch = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

class Trainer {
 public:
  Trainer(const ReachTask& task, const DqnTrainingOptions& o)
      : task_(task),
        o_(o),
        scaling_(DqnFeatureScaling::for_task(task.settings())),
        rng_(o.seed),
        net_(QNetwork::zero()),
        grad_(QNetwork::zero()),
        m_(QNetwork::zero()),
        v_(QNetwork::zero()) {
    init_layer(net_.W1, rng_);
    init_layer(net_.W2, rng_);
    init_layer(net_.W3, rng_);
    target_ = net_;
    replay_.reserve(static_cast<std::size_t>(o.replay_capacity));
    const int b = o.batch_size;
    X_.setZero(kDqnFeatureCount, b);
    Xn_.setZero(kDqnFeatureCount, b);
    Z1_.setZero(kDqnHiddenCount, b);
    A1_.setZero(kDqnHiddenCount, b);
    Z2_.setZero(kDqnHiddenCount, b);
    A2_.setZero(kDqnHiddenCount, b);
    Q_.setZero(kDqnActionCount, b);
    Qn_.setZero(kDqnActionCount, b);
    G_.setZero(kDqnActionCount, b);
    dH_.setZero(kDqnHiddenCount, b);
  }

  DqnTrainingResult run(const std::function<void(const DqnProgress&)>& progress) {
    int report_successes = 0;
    int report_episodes = 0;
    double report_loss = 0.0;
    long long report_updates = 0;
    for (int episode = 0; episode < o_.episodes; ++episode) {
      const double eps = epsilon(episode);
      const ReachEpisode e = sample_reach_episode(task_, rng_);
      Eigen::Vector3d p_WS = e.p_WS0;
      bool reached = false;
      for (int t = 0; t < o_.max_episode_steps && !reached; ++t) {
        // epsilon-greedy exploration (§IV-B trains with deep Q-learning [20]).
        const int a = uniform01(rng_) < eps
                          ? uniform_index(rng_, kDqnActionCount)
                          : static_cast<int>(
                                greedy_action(net_.q_values(dqn_features(scaling_, p_WS, e.p_WG))));
        const Transition tr =
            dqn_transition(task_, scaling_, p_WS, e.p_WG, static_cast<DiscreteAction>(a));
        p_WS = tr.p_WS_next;
        reached = tr.terminal;
        store(tr);
        ++transitions_;
        if (static_cast<int>(replay_.size()) >= std::max(o_.warmup_transitions, o_.batch_size)) {
          report_loss += update();
          ++report_updates;
        }
      }
      report_successes += reached ? 1 : 0;
      ++report_episodes;
      const bool last = episode + 1 == o_.episodes;
      if (progress && (last || (o_.progress_every_episodes > 0 &&
                                (episode + 1) % o_.progress_every_episodes == 0))) {
        progress(DqnProgress{episode + 1, eps,
                             static_cast<double>(report_successes) / report_episodes,
                             report_updates > 0 ? report_loss / report_updates : 0.0});
        report_successes = report_episodes = 0;
        report_loss = 0.0;
        report_updates = 0;
      }
    }
    return DqnTrainingResult{net_, scaling_, transitions_, updates_};
  }

 private:
  double epsilon(int episode) const {
    const double decay_episodes = o_.epsilon_decay_fraction * o_.episodes;
    if (!(decay_episodes > 0.0) || episode >= decay_episodes) return o_.epsilon_final;
    return o_.epsilon_start + (o_.epsilon_final - o_.epsilon_start) * (episode / decay_episodes);
  }

  double learning_rate() const {
    const double total = static_cast<double>(o_.episodes) * o_.max_episode_steps;
    const double f = std::min(1.0, static_cast<double>(transitions_) / std::max(1.0, total));
    return o_.learning_rate + (o_.learning_rate_final - o_.learning_rate) * f;
  }

  void store(const Transition& tr) {
    if (static_cast<int>(replay_.size()) < o_.replay_capacity) {
      replay_.push_back(tr);
    } else {
      replay_[next_slot_] = tr;
      next_slot_ = (next_slot_ + 1) % replay_.size();
    }
  }

  // One minibatch step of Q-learning with the target network; returns the mean loss.
  double update() {
    const int B = o_.batch_size;
    for (int i = 0; i < B; ++i) {
      const Transition& tr = replay_[uniform_index(rng_, static_cast<int>(replay_.size()))];
      batch_[static_cast<std::size_t>(i)] = &tr;
      X_.col(i) = tr.x;
      Xn_.col(i) = tr.x_next;
    }
    // y = h(r + gamma h^-1(max_a' Q_target(s', a'))), and y = h(r) at a terminal s'.
    forward(target_, Xn_, Qn_);
    forward(net_, X_, Q_);
    G_.setZero();
    double loss = 0.0;
    for (int i = 0; i < B; ++i) {
      const Transition& tr = *batch_[static_cast<std::size_t>(i)];
      const double q_next = tr.terminal ? 0.0 : dqn_value_unrescale(Qn_.col(i).maxCoeff());
      const double y = dqn_value_rescale(tr.reward + o_.gamma * q_next);
      const double d = Q_(tr.action, i) - y;
      const double ad = std::abs(d);
      // Huber loss: quadratic near 0, linear beyond huber_delta.
      if (ad <= o_.huber_delta) {
        loss += 0.5 * d * d;
        G_(tr.action, i) = d / B;
      } else {
        loss += o_.huber_delta * (ad - 0.5 * o_.huber_delta);
        G_(tr.action, i) = (d > 0 ? o_.huber_delta : -o_.huber_delta) / B;
      }
    }
    backward();
    adam_step();
    ++updates_;
    if (o_.target_sync_updates > 0 && updates_ % o_.target_sync_updates == 0) target_ = net_;
    return loss / B;
  }

  // Batched forward pass; keeps the activations of the online net for backward().
  void forward(const QNetwork& n, const Batch& X, Batch& Q) {
    Z1_.noalias() = n.W1 * X;
    Z1_.colwise() += n.b1;
    A1_ = Z1_.cwiseMax(0.0);
    Z2_.noalias() = n.W2 * A1_;
    Z2_.colwise() += n.b2;
    A2_ = Z2_.cwiseMax(0.0);
    Q.noalias() = n.W3 * A2_;
    Q.colwise() += n.b3;
  }

  void backward() {
    grad_.W3.noalias() = G_ * A2_.transpose();
    grad_.b3 = G_.rowwise().sum();
    dH_.noalias() = net_.W3.transpose() * G_;
    dH_ = (Z2_.array() > 0.0).select(dH_, 0.0);
    grad_.W2.noalias() = dH_ * A1_.transpose();
    grad_.b2 = dH_.rowwise().sum();
    Batch& dH1 = Z2_;  // Z2 is no longer needed: reuse its storage
    dH1.noalias() = net_.W2.transpose() * dH_;
    dH1 = (Z1_.array() > 0.0).select(dH1, 0.0);
    grad_.W1.noalias() = dH1 * X_.transpose();
    grad_.b1 = dH1.rowwise().sum();
  }

  void adam_step() {
    constexpr double kBeta1 = 0.9;
    constexpr double kBeta2 = 0.999;
    constexpr double kEps = 1e-8;
    ++adam_t_;
    const double c1 = 1.0 - std::pow(kBeta1, static_cast<double>(adam_t_));
    const double c2 = 1.0 - std::pow(kBeta2, static_cast<double>(adam_t_));
    const double lr = learning_rate();
    for_each_parameter(
        [&](auto& p, auto& g, auto& m, auto& v) {
          m = kBeta1 * m + (1.0 - kBeta1) * g;
          v = kBeta2 * v + (1.0 - kBeta2) * g.cwiseProduct(g);
          p.array() -= lr * (m.array() / c1) / ((v.array() / c2).sqrt() + kEps);
        },
        net_, grad_, m_, v_);
  }

  const ReachTask& task_;
  DqnTrainingOptions o_;
  DqnFeatureScaling scaling_;
  std::mt19937_64 rng_;
  QNetwork net_, target_, grad_, m_, v_;
  std::vector<Transition> replay_;
  std::size_t next_slot_ = 0;
  std::vector<const Transition*> batch_ =
      std::vector<const Transition*>(static_cast<std::size_t>(std::max(1, o_.batch_size)), nullptr);
  Batch X_, Xn_, Z1_, A1_, Z2_, A2_, Q_, Qn_, G_, dH_;
  long long transitions_ = 0;
  long long updates_ = 0;
  long long adam_t_ = 0;
};

}  // namespace

DqnFeatureScaling DqnFeatureScaling::for_task(const ReachTaskSettings& task) {
  DqnFeatureScaling s;
  s.workspace_min_W = task.workspace_min_W;
  s.workspace_max_W = task.workspace_max_W;
  return s;
}

DqnFeatures dqn_features(const DqnFeatureScaling& scaling, const Eigen::Vector3d& p_WS,
                         const Eigen::Vector3d& p_WG) {
  DqnFeatures x;
  x.head<3>() = (p_WG - p_WS) / scaling.delta_scale_m;
  const Eigen::Vector3d extent = scaling.workspace_max_W - scaling.workspace_min_W;
  x.tail<3>() = (2.0 * (p_WS - scaling.workspace_min_W).array() / extent.array() - 1.0).matrix();
  return x;
}

double dqn_reward_scale(const ReachTaskSettings& task) { return 1.0 / (task.step_m * task.step_m); }

double dqn_reward(const ReachTaskSettings& task, const Eigen::Vector3d& p_WS,
                  const Eigen::Vector3d& p_WG) {
  return -dqn_reward_scale(task) * (p_WS - p_WG).squaredNorm();
}

DqnTransition dqn_transition(const ReachTask& task, const DqnFeatureScaling& scaling,
                             const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG,
                             DiscreteAction a) {
  DqnTransition tr;
  tr.x = dqn_features(scaling, p_WS, p_WG);
  tr.action = static_cast<int>(a);
  tr.p_WS_next = task.step(p_WS, a);
  tr.reward = dqn_reward(task.settings(), tr.p_WS_next, p_WG);
  tr.terminal = task.reached(tr.p_WS_next, p_WG);
  tr.x_next = dqn_features(scaling, tr.p_WS_next, p_WG);
  return tr;
}

// h(x) = sign(x) (sqrt(|x| + 1) - 1) + eps x and its closed-form inverse.
double dqn_value_rescale(double q) {
  return std::copysign(std::sqrt(std::abs(q) + 1.0) - 1.0, q) + kRescaleEps * q;
}

double dqn_value_unrescale(double h) {
  const double e = kRescaleEps;
  const double r = (std::sqrt(1.0 + 4.0 * e * (std::abs(h) + 1.0 + e)) - 1.0) / (2.0 * e);
  return std::copysign(r * r - 1.0, h);
}

QNetwork QNetwork::zero() {
  QNetwork n;
  n.W1.setZero();
  n.b1.setZero();
  n.W2.setZero();
  n.b2.setZero();
  n.W3.setZero();
  n.b3.setZero();
  return n;
}

DqnQValues QNetwork::q_values(const DqnFeatures& x) const {
  const Eigen::Matrix<double, kDqnHiddenCount, 1> h1 = (W1 * x + b1).cwiseMax(0.0);
  const Eigen::Matrix<double, kDqnHiddenCount, 1> h2 = (W2 * h1 + b2).cwiseMax(0.0);
  return W3 * h2 + b3;
}

bool QNetwork::operator==(const QNetwork& o) const {
  return W1 == o.W1 && b1 == o.b1 && W2 == o.W2 && b2 == o.b2 && W3 == o.W3 && b3 == o.b3;
}

DiscreteAction greedy_action(const DqnQValues& q) {
  int best = 0;
  for (int i = 1; i < kDqnActionCount; ++i) {
    if (q[i] > q[best]) best = i;
  }
  return static_cast<DiscreteAction>(best);
}

ReachEpisode sample_reach_episode(const ReachTask& task, std::mt19937_64& rng) {
  const ReachTaskSettings& s = task.settings();
  auto draw = [&] {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) p[i] = uniform(rng, s.workspace_min_W[i], s.workspace_max_W[i]);
    return p;
  };
  ReachEpisode e;
  do {
    e.p_WS0 = draw();
    e.p_WG = draw();
  } while (task.reached(e.p_WS0, e.p_WG));
  return e;
}

DqnTrainingResult train_dqn(const ReachTask& task, const DqnTrainingOptions& options,
                            const std::function<void(const DqnProgress&)>& progress) {
  Trainer trainer(task, options);
  return trainer.run(progress);
}

AgentEvaluation evaluate_reach_agent(const ReachAgent& agent, const ReachTask& task, int episodes,
                                     std::uint64_t seed, int max_steps) {
  const GreedyReachAgent greedy(task);
  auto run = [&](const ReachAgent& a, const ReachEpisode& e) {
    Eigen::Vector3d p_WS = e.p_WS0;
    int steps = 0;
    while (!task.reached(p_WS, e.p_WG) && steps < max_steps) {
      p_WS = task.step(p_WS, a.act(p_WS, e.p_WG));
      ++steps;
    }
    return task.reached(p_WS, e.p_WG) ? steps : -1;
  };
  std::mt19937_64 rng(seed);
  AgentEvaluation r;
  r.episodes = std::max(0, episodes);
  long long agent_steps = 0;
  long long greedy_steps = 0;
  for (int i = 0; i < r.episodes; ++i) {
    const ReachEpisode e = sample_reach_episode(task, rng);
    const int n = run(agent, e);
    if (n < 0) continue;
    ++r.successes;
    agent_steps += n;
    greedy_steps += std::max(0, run(greedy, e));
  }
  if (r.episodes > 0) r.success_rate = static_cast<double>(r.successes) / r.episodes;
  if (r.successes > 0) {
    r.mean_steps = static_cast<double>(agent_steps) / r.successes;
    r.greedy_mean_steps = static_cast<double>(greedy_steps) / r.successes;
    if (greedy_steps > 0) r.step_ratio = static_cast<double>(agent_steps) / greedy_steps;
  }
  return r;
}

}  // namespace scs::arb
