#include "core/sct/scia_automaton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/common/precondition.h"

namespace scs::sct {
namespace {

// Below this spread of the n losses the samples carry no direction (the metric does not
// depend on the pose: gripper, time, a state without a mapping).
constexpr double kFlatLoss = 1e-12;
// Below this the initial direction is undefined (no input axis changes the loss).
constexpr double kNoGradient = 1e-12;

std::string bad_option(const char* what, double value) {
  std::ostringstream os;
  os << "SciaOptions::" << what << ", got " << value;
  return os.str();
}

}  // namespace

const char* to_string(SciaStatus s) {
  switch (s) {
    case SciaStatus::kActive:
      return "active";
    case SciaStatus::kNoDirection:
      return "no direction";
    case SciaStatus::kSilenced:
      return "silenced";
    case SciaStatus::kGoalReached:
      return "goal reached";
    case SciaStatus::kNoPlan:
      return "no plan";
  }
  return "?";
}

SciaAutomaton::SciaAutomaton(SciaOptions options)
    : options_(std::move(options)), rng_(options_.seed), kappa_(options_.kappa_init) {
  SCS_PRECONDITION(options_.n_samples >= 1,
                   bad_option("n_samples must be >= 1", options_.n_samples));
  SCS_PRECONDITION(options_.gamma > 0.0 && options_.gamma <= 1.0,
                   bad_option("gamma must be in (0, 1]", options_.gamma));
  SCS_PRECONDITION(options_.p_elite > 0.0 && options_.p_elite <= 1.0,
                   bad_option("p_elite must be in (0, 1]", options_.p_elite));
  SCS_PRECONDITION(options_.kappa_min > 0.0 && options_.kappa_min <= options_.kappa_max,
                   bad_option("kappa_min must be in (0, kappa_max]", options_.kappa_min));
  const auto n = static_cast<std::size_t>(options_.n_samples);
  samples_.resize(n);
  losses_.resize(n);
  order_.resize(n);
  elite_.resize(n);
  last_.kappa = last_.kappa_sampled = kappa_;
  blocked_.reserve(kMaxBlocked);
  SCS_PRECONDITION(options_.blocked_penalty >= 0.0,
                   bad_option("blocked_penalty must be >= 0", options_.blocked_penalty));
}

void SciaAutomaton::block_direction(const Eigen::Vector3d& x) {
  if (!(options_.blocked_penalty > 0.0) || !(x.norm() > 0.0) || !x.allFinite()) return;
  const Eigen::Vector3d b = x.normalized();
  kappa_ = options_.kappa_init;
  for (Blocked& k : blocked_) {
    if (k.b.dot(b) > 0.9) {
      k = {b, options_.blocked_memory_ticks};
      return;
    }
  }
  if (blocked_.size() == kMaxBlocked) {
    // The oldest goes: the one with the fewest ticks left.
    auto oldest = std::min_element(
        blocked_.begin(), blocked_.end(),
        [](const Blocked& a, const Blocked& c) { return a.ticks_left < c.ticks_left; });
    *oldest = {b, options_.blocked_memory_ticks};
    return;
  }
  blocked_.push_back({b, options_.blocked_memory_ticks});
}

void SciaAutomaton::start(const SctEngine& engine) {
  // Alg. 1 input: "plan through states s, ..., m", queried once (§IV-B: no replanning).
  plan_ = engine.plan(engine.state());
  started_ = true;
  last_state_ = engine.state();
  blocked_.clear();
  reset(engine, engine.state(), engine.pose());
}

void SciaAutomaton::reset(const SctEngine& engine, int s, const Eigen::Isometry3d& H) {
  int k = -1;
  for (const auto& [ps, pk] : plan_) {
    if (ps == s) k = pk;
  }
  if (k < 0 && s != engine.goal()) {
    const auto p = engine.plan(s);
    if (!p.empty()) k = p.front().second;
  }
  // Step zero: mu towards the task target, kappa = 3.
  mu_ = k >= 0 ? initial_mu(engine, s, k, H) : mu_;
  kappa_ = options_.kappa_init;
}

void SciaAutomaton::set_distribution(const Eigen::Vector3d& mu, double kappa) {
  SCS_PRECONDITION(mu.norm() > 0.0 && mu.allFinite(),
                   "SciaAutomaton::set_distribution: mu must be finite and non-zero");
  mu_ = mu.normalized();
  kappa_ = clamp_kappa(kappa, options_.kappa_min, options_.kappa_max);
}

Eigen::Vector3d SciaAutomaton::initial_mu(const SctEngine& engine, int s, int k,
                                          const Eigen::Isometry3d& H) const {
  const Transition& tr =
      engine.templ().states[static_cast<std::size_t>(s)].transitions[static_cast<std::size_t>(k)];
  const double g = options_.gamma;
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * g;
    const Eigen::Isometry3d H_plus = engine.phi(s, e, H);
    const Eigen::Isometry3d H_minus = engine.phi(s, -e, H);
    if (tr.metric.kind == MetricKind::kForce) {
      // Wrench transitions: the input axis whose motion of the controlled frame follows
      // the expected motion (J^T e_expected).
      const Eigen::Vector3d expected = tr.expected_motion
                                           ? tr.expected_motion->normalized()
                                           : Eigen::Vector3d(-tr.metric.axis.normalized());
      d[i] = (engine.controlled_pose(s, H_plus).translation() -
              engine.controlled_pose(s, H_minus).translation())
                 .dot(expected);
    } else {
      // -dL/dx_i by central differences through phi_s (eq. 1, 3): towards the target.
      d[i] = engine.loss(s, k, H_minus, H) - engine.loss(s, k, H_plus, H);
    }
  }
  if (!(d.norm() > kNoGradient) || !d.allFinite()) {
    return mu_;  // undefined: the previous mu (+x3 before any)
  }
  return d.normalized();
}

int SciaAutomaton::target_transition(const SctEngine& engine, int s) {
  for (const auto& [ps, pk] : plan_) {
    if (ps == s) return pk;
  }
  // A transition the plan does not take led off it: the only way on is a plan from here.
  plan_ = engine.plan(s);
  ++replans_;
  return plan_.empty() ? -1 : plan_.front().second;
}

SciaStep SciaAutomaton::step(const SctEngine& engine, int s, const Eigen::Isometry3d& H_prev) {
  if (!started_) start(engine);
  SciaStep r;
  r.state = s;
  const bool new_state = s != last_state_;
  last_state_ = s;
  const auto finish = [&](SciaStatus status) -> SciaStep {
    r.status = status;
    r.mu = mu_;
    r.kappa = kappa_;
    last_ = r;
    return r;
  };

  if (s == engine.goal()) {
    // Alg. 1 line 2 ends; footnote 7: reset on task completion.
    kappa_ = options_.kappa_init;
    r.reset = true;
    r.kappa_sampled = kappa_;
    return finish(SciaStatus::kGoalReached);
  }
  const int k = target_transition(engine, s);
  if (k < 0) {
    r.kappa_sampled = kappa_;
    return finish(SciaStatus::kNoPlan);  // the robot does not move
  }
  r.transition = k;
  if (s == engine.state() && engine.silenced()) {
    // Footnote 7: reset while the user input is silenced. The automatic motion advances
    // only while a command comes in (safety rule); its direction is ignored.
    reset(engine, s, H_prev);
    r.reset = true;
    r.kappa_sampled = kappa_;
    r.x = options_.gamma * mu_;
    return finish(SciaStatus::kSilenced);
  }
  if (new_state) {
    reset(engine, s, H_prev);
    blocked_.clear();  // x means another motion under the new state's mapping
    r.reset = true;
  }

  // Alg. 1 line 3: n unit vectors from vMF(mu, kappa), eq. (5).
  r.kappa_sampled = kappa_;
  sample_vmf(mu_, kappa_, rng_, std::span<Eigen::Vector3d>(samples_));
  // Lines 4-7: H_i = phi_s(gamma x_i, H_{t-1}), L_i = D_s^{s+1}(H_i).
  const bool extra = options_.extra_loss && options_.extra_loss_weight != 0.0;
  // The blocked-direction memory ages by one tick per Alg. 1 run.
  for (Blocked& m : blocked_) --m.ticks_left;
  std::erase_if(blocked_, [](const Blocked& m) { return m.ticks_left <= 0; });
  // All n candidates in one call: the engine computes what they share once.
  const std::span<const Eigen::Isometry3d> H =
      engine.phi_and_loss(s, k, options_.gamma, samples_, H_prev, losses_);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    double L = losses_[i];
    if (extra) L += options_.extra_loss_weight * options_.extra_loss(H[i]);
    for (const Blocked& m : blocked_) {
      L += options_.blocked_penalty * std::max(0.0, samples_[i].dot(m.b));
    }
    if (std::isnan(L)) L = std::numeric_limits<double>::infinity();  // never the best
    losses_[i] = L;
    lo = std::min(lo, L);
    hi = std::max(hi, L);
  }
  // Lines 8-9: the best, then the elite (ties by index: deterministic).
  const int n = options_.n_samples;
  const int n_elite = std::clamp(static_cast<int>(std::lround(options_.p_elite * n)), 1, n);
  std::iota(order_.begin(), order_.end(), 0);
  std::partial_sort(order_.begin(), order_.begin() + n_elite, order_.end(), [&](int a, int b) {
    const double la = losses_[static_cast<std::size_t>(a)];
    const double lb = losses_[static_cast<std::size_t>(b)];
    return la < lb || (la == lb && a < b);
  });
  r.best_loss = lo;
  if (!(hi - lo > kFlatLoss * std::max(1.0, std::abs(lo)))) {
    return finish(SciaStatus::kNoDirection);  // nothing to learn, nowhere to go: wait
  }
  for (int j = 0; j < n_elite; ++j) {
    elite_[static_cast<std::size_t>(j)] = samples_[static_cast<std::size_t>(order_[j])];
  }
  const std::span<const Eigen::Vector3d> elite(elite_.data(), static_cast<std::size_t>(n_elite));
  // Line 10 (footnote 6): kappa from the elite's spread about the mean that generated
  // them; line 12: clipped. Line 11: the new mean from the elite alone.
  kappa_ =
      clamp_kappa(estimate_kappa_given_mean(elite, mu_), options_.kappa_min, options_.kappa_max);
  mu_ = estimate_mean(elite, mu_);
  r.elite_count = n_elite;
  // Line 13: issue gamma x*.
  r.x = options_.gamma * samples_[static_cast<std::size_t>(order_[0])];
  return finish(SciaStatus::kActive);
}

}  // namespace scs::sct
