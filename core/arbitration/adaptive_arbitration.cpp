#include "core/arbitration/adaptive_arbitration.h"

#include <array>
#include <cmath>

namespace scs::arb {

namespace {
constexpr std::array<const char*, kArbitrationMethodCount> kNames = {"direct", "sa", "discretized",
                                                                     "adaptive"};
constexpr std::array<const char*, kArbitrationMethodCount> kLabels = {
    "Direct teleoperation", "Simulated annealing only", "Discretized arbitration",
    "Adaptive (expertise + SA)"};
}  // namespace

const char* arbitration_method_name(ArbitrationMethod m) { return kNames[static_cast<int>(m)]; }
const char* arbitration_method_label(ArbitrationMethod m) { return kLabels[static_cast<int>(m)]; }

std::optional<ArbitrationMethod> arbitration_method_from_name(std::string_view n) {
  for (int i = 0; i < kArbitrationMethodCount; ++i) {
    if (n == kNames[static_cast<std::size_t>(i)]) return static_cast<ArbitrationMethod>(i);
  }
  return std::nullopt;
}

double expertise_factor(bool correct, double tau_s, const ExpertiseSettings& s) {
  const bool fast = tau_s < s.response_threshold_s;  // Alg. 1 has tau < and tau > only: == is slow
  if (correct) return fast ? s.high : s.medium;      // Alg. 1 lines 5-8
  return fast ? s.low : s.very_low;                  // lines 9-12
}

Arbitrator::Arbitrator(const ArbitrationSettings& settings, ArbitrationMethod method)
    : settings_(settings), task_(settings.task), method_(method), rng_(settings.seed) {}

ArbitrationStep Arbitrator::step(const ArbitrationInput& in) {
  ArbitrationStep out;
  const Eigen::Vector3d a_H = action_vector(in.a_H);
  const Eigen::Vector3d a_R = action_vector(in.a_R);
  out.correct = task_.is_correct(in.p_WS, in.p_WG, in.a_H);
  out.e_x = expertise_factor(out.correct, in.tau_s, settings_.expertise);  // Alg. 2 line 3
  out.optimal = task_.is_optimal(in.p_WS, in.p_WG, in.a_H);
  // c(alpha) = ||s_{t+1} - g*|| with s_{t+1} = f(s_t, a_E(beta(alpha))) (§IV-C 2), at the
  // beta that would be executed: clipped to [0, 1] (a no-op for the symmetric variant,
  // whose alpha stays in [0, 1]).
  const auto cost_at_beta = [&](double beta) {
    return (task_.step(in.p_WS, blend(clip_unit(beta), a_H, a_R)) - in.p_WG).norm();
  };
  switch (method_) {
    case ArbitrationMethod::kDirect:
      out.beta = 1.0;
      break;
    case ArbitrationMethod::kDiscretized: {
      const bool user_keeps =
          settings_.discretized.rule == DiscretizedRule::kOptimalAction ? out.optimal : out.correct;
      out.beta = user_keeps ? 1.0 : 0.0;
      break;
    }
    case ArbitrationMethod::kAnnealing: {
      const AnnealingResult r = anneal_alpha(settings_.annealing, rng_, cost_at_beta);
      out.alpha = r.alpha;
      out.beta = clip_unit(r.alpha);
      break;
    }
    case ArbitrationMethod::kAdaptive: {
      // Alg. 2 line 9: c(alpha, e_x), the cost of the blend at beta = (alpha + e_x) / 2.
      const double e_x = out.e_x;
      const AnnealingResult r = anneal_alpha(settings_.annealing, rng_, [&](double alpha) {
        return cost_at_beta(0.5 * (alpha + e_x));
      });
      out.alpha = r.alpha;
      out.beta = clip_unit(0.5 * (r.alpha + e_x));  // eq. (2), line 15
      break;
    }
  }
  out.a_E = blend(out.beta, a_H, a_R);  // eq. (1), line 16
  out.p_WS_next = task_.step(in.p_WS, out.a_E);
  out.assisted = (out.p_WS_next - task_.step(in.p_WS, a_H)).norm() > 1e-9;
  return out;
}

}  // namespace scs::arb
