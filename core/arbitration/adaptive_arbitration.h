#pragma once
// Adaptive arbitration with an expertise factor and simulated annealing
// (adaptive-arbitration-expertise §IV-C, Algorithms 1 and 2, eqs. 1-2), and the paper's
// three baselines (§V-B): direct teleoperation, SA only, discretized.
//
// One step: the user's action a_H (answered tau seconds after the hand reached s_t) and
// the agent's a_R give beta; the blend a_E = beta a_H + (1 - beta) a_R (eq. 1) moves s_t one
// step (core/arbitration/reach_task.h).
//
// Algorithm 2 comes in two variants (AnnealingSettings::variant, docs/arbitration.md):
//   symmetric (default, our reading): the pseudo-code's acceptance (accept when dc < 0 or
//     rand < exp(-dc / T); the prose says otherwise), a symmetric proposal
//     alpha + U(-1, 1) step clipped to [0, 1] (line 8 as printed only ever grows alpha), the
//     best alpha seen kept, geometric cooling. One addition of ours: among alphas of equal
//     cost the larger wins (the user keeps authority, §I: "users prefer to retain as much
//     control ... as possible"), and alpha = 1 is scored before the random start, so that a
//     user action the agent agrees with is never blended for nothing.
//   printed: lines 4-14 as printed, alpha' = alpha + rand(0, 1) step, the last accepted
//     alpha; alpha is not bounded above, so beta is clipped to [0, 1] (eq. 2 "normalized so
//     that beta in [0, 1]"), in the cost as in the blend.
#include <Eigen/Core>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/arbitration/arbitration_settings.h"
#include "core/arbitration/reach_task.h"

namespace scs::arb {

enum class ArbitrationMethod {
  kDirect,       // beta = 1
  kAnnealing,    // SA only: beta = alpha, the cost of the blend at beta = alpha
  kDiscretized,  // beta = 1 if a_H passes the settings' rule (DiscretizedRule), else 0
  kAdaptive,     // the paper's method: beta = (alpha + e_x) / 2 (eq. 2)
};
inline constexpr int kArbitrationMethodCount = 4;
[[nodiscard]] const char* arbitration_method_name(ArbitrationMethod m);   // "direct", ...
[[nodiscard]] const char* arbitration_method_label(ArbitrationMethod m);  // "Direct teleoperation"
[[nodiscard]] std::optional<ArbitrationMethod> arbitration_method_from_name(std::string_view n);

// Algorithm 1: e_x from the correctness of a_H and the response time tau.
[[nodiscard]] double expertise_factor(bool correct, double tau_s, const ExpertiseSettings& s);

// eq. (1): a_E = beta a_H + (1 - beta) a_R.
[[nodiscard]] inline Eigen::Vector3d blend(double beta, const Eigen::Vector3d& a_H,
                                           const Eigen::Vector3d& a_R) {
  return beta * a_H + (1.0 - beta) * a_R;
}

struct AnnealingResult {
  double alpha = 1.0;
  double cost = 0.0;
  int accepted = 0;  // Metropolis acceptances, for diagnostics
};

[[nodiscard]] inline double clip_unit(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

// Algorithm 2 lines 4-14, our reading (AnnealingVariant::kSymmetric): minimises cost(alpha)
// over alpha in [0, 1]. `chain`, when given, receives alpha_0 and alpha_{i+1} of every
// iteration (for tests).
template <typename Cost>
[[nodiscard]] AnnealingResult anneal_alpha_symmetric(const AnnealingSettings& s,
                                                     std::mt19937_64& rng, Cost&& cost,
                                                     std::vector<double>* chain = nullptr) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  AnnealingResult best;
  best.alpha = 1.0;  // ours: the user's own action is scored first, ties go to it
  best.cost = cost(1.0);
  double alpha = unit(rng);  // line 5: a random start
  double c = cost(alpha);
  if (chain) chain->push_back(alpha);
  const auto consider = [&best](double a, double ca) {
    constexpr double kTie = 1e-12;  // m
    if (ca < best.cost - kTie || (ca <= best.cost + kTie && a > best.alpha)) {
      best.alpha = a;
      best.cost = ca;
    }
  };
  consider(alpha, c);
  double temperature = s.initial_temperature_m;  // line 4
  for (int i = 0; i < s.iterations; ++i) {       // line 7
    // line 8, symmetric: the printed rand(0, 1) would only ever grow alpha.
    const double proposal = clip_unit(alpha + (2.0 * unit(rng) - 1.0) * s.step_size);
    const double c_proposal = cost(proposal);
    const double dc = c_proposal - c;                       // line 9
    temperature *= s.cooling;                               // line 10
    const double metropolis = std::exp(-dc / temperature);  // line 11
    if (dc < 0.0 || unit(rng) < metropolis) {               // line 12
      alpha = proposal;
      c = c_proposal;
      ++best.accepted;
      consider(alpha, c);
    }
    if (chain) chain->push_back(alpha);
  }
  return best;  // ours: the best alpha seen, not the last
}

// Algorithm 2 lines 4-14 as printed (AnnealingVariant::kPrinted). alpha is not clipped:
// the caller clips beta. The result is the chain's last alpha (line 15 uses alpha after
// the loop; no best is kept).
template <typename Cost>
[[nodiscard]] AnnealingResult anneal_alpha_printed(const AnnealingSettings& s, std::mt19937_64& rng,
                                                   Cost&& cost,
                                                   std::vector<double>* chain = nullptr) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  AnnealingResult r;
  double temperature = s.initial_temperature_m;  // line 4
  double alpha = unit(rng);                      // line 5: "a random alpha", in [0, 1)
  double c = cost(alpha);
  if (chain) chain->push_back(alpha);
  for (int i = 0; i < s.iterations; ++i) {                    // line 7
    const double proposal = alpha + unit(rng) * s.step_size;  // line 8: alpha' >= alpha
    const double c_proposal = cost(proposal);
    const double dc = c_proposal - c;                       // line 9
    temperature *= s.cooling;                               // line 10
    const double metropolis = std::exp(-dc / temperature);  // line 11
    if (dc < 0.0 || unit(rng) < metropolis) {               // line 12: alpha_{i+1} = alpha'
      alpha = proposal;
      c = c_proposal;
      ++r.accepted;
    }  // line 13: else alpha_{i+1} = alpha_i. A flat cost (dc = 0) always accepts.
    if (chain) chain->push_back(alpha);
  }
  r.alpha = alpha;
  r.cost = c;
  return r;
}

// Algorithm 2 lines 4-14 in the settings' variant.
template <typename Cost>
[[nodiscard]] AnnealingResult anneal_alpha(const AnnealingSettings& s, std::mt19937_64& rng,
                                           Cost&& cost, std::vector<double>* chain = nullptr) {
  if (s.variant == AnnealingVariant::kPrinted) return anneal_alpha_printed(s, rng, cost, chain);
  return anneal_alpha_symmetric(s, rng, cost, chain);
}

struct ArbitrationInput {
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();  // s_t
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();  // g*
  DiscreteAction a_H = DiscreteAction::kPlusX;
  DiscreteAction a_R = DiscreteAction::kPlusX;
  double tau_s = 0.0;  // from the hand reaching s_t to this input
};

struct ArbitrationStep {
  double beta = 1.0;
  double alpha = 1.0;    // the annealer's alpha (1 where no annealing runs; > 1 possible
                         // with the printed variant)
  double e_x = 1.0;      // Algorithm 1 (computed for every method, used by kAdaptive)
  bool correct = false;  // a_H brings s closer to g* (Algorithm 1)
  bool optimal = false;  // a_H is a least-cost action of the six (the discretized rule)
  Eigen::Vector3d a_E = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WS_next = Eigen::Vector3d::Zero();  // f(s_t, a_E)
  // The step differs from the user's own, f(s_t, a_H): the assistance changed the motion.
  // Not the paper's measure (that is beta != 1, Fig. 7): a beta < 1 that blends a_H with an
  // agreeing a_R changes nothing.
  bool assisted = false;
  // Fig. 7, two ways: the amount of assistance (1 - beta, the agent's weight in eq. 1) and
  // whether there was any (beta != 1, the paper's count).
  [[nodiscard]] double robot_authority() const { return 1.0 - beta; }
  [[nodiscard]] bool intervened() const { return beta != 1.0; }
};

// Algorithms 1-2 and the baselines for one step at a time. Seeded: the same inputs give
// the same betas.
class Arbitrator {
 public:
  Arbitrator(const ArbitrationSettings& settings, ArbitrationMethod method);

  [[nodiscard]] ArbitrationStep step(const ArbitrationInput& in);

  void set_method(ArbitrationMethod m) { method_ = m; }
  [[nodiscard]] ArbitrationMethod method() const { return method_; }
  [[nodiscard]] const ReachTask& task() const { return task_; }
  [[nodiscard]] const ArbitrationSettings& settings() const { return settings_; }

 private:
  ArbitrationSettings settings_;
  ReachTask task_;
  ArbitrationMethod method_;
  std::mt19937_64 rng_;
};

}  // namespace scs::arb
