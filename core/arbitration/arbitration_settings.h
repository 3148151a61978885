#pragma once
// Every constant of the adaptive arbitration study (adaptive-arbitration-expertise §III-V),
// as loaded from assets/settings/arbitration.yaml. The defaults here equal the shipped
// file (a test checks it). The paper gives only the 0.1 s response threshold; the other
// values are ours and the YAML says why. Units are in the names where they are not SI.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/diagnostic.h"

namespace scs::arb {

// Algorithm 1: correctness x response time -> e_x.
struct ExpertiseSettings {
  double response_threshold_s = 0.1;  // tau < this is fast; == is slow (Alg. 1 leaves it open)
  double high = 1.0;                  // correct and fast
  double medium = 0.75;               // correct and slow
  double low = 0.5;                   // wrong and fast
  double very_low = 0.25;             // wrong and slow
  bool operator==(const ExpertiseSettings&) const = default;
};

// Algorithm 2 as we read it, or as printed (docs/arbitration.md, "Two readings of
// Algorithm 2"); the implementations are in adaptive_arbitration.h.
enum class AnnealingVariant {
  // "symmetric" (default): alpha' = alpha + U(-1, 1) step clipped to [0, 1], the best alpha
  // seen is kept, alpha = 1 is scored first and ties go to the larger alpha.
  kSymmetric,
  // "printed": line 8's alpha' = alpha + rand(0, 1) step (alpha never decreases, is not
  // bounded above), the last accepted alpha is the result, beta is clipped to [0, 1].
  kPrinted,
};
[[nodiscard]] const char* annealing_variant_name(AnnealingVariant v);  // "symmetric", "printed"
[[nodiscard]] std::optional<AnnealingVariant> annealing_variant_from_name(std::string_view n);

// Algorithm 2: the search for alpha. Costs are distances (m), so temperatures are too.
struct AnnealingSettings {
  AnnealingVariant variant = AnnealingVariant::kSymmetric;
  int iterations = 100;
  double initial_temperature_m = 0.01;
  double cooling = 0.93;   // geometric: T_{i+1} = cooling * T_i
  double step_size = 0.3;  // the proposal's scale (see AnnealingVariant)
  bool operator==(const AnnealingSettings&) const = default;
};

// When the discretized baseline (§V-B) gives the user full control (beta = 1); else the
// agent has it (beta = 0).
enum class DiscretizedRule {
  // "optimal_action" (default, §V-C: the agent takes over "if the user provides a
  // nonoptimal action"): a_H is a least-cost action of the six, ||f(s, a) - g*|| minimal.
  kOptimalAction,
  // "reduces_distance" (§V-B's sentence, Algorithm 1's correctness): a_H brings s closer.
  kReducesDistance,
};
[[nodiscard]] const char* discretized_rule_name(DiscretizedRule r);
[[nodiscard]] std::optional<DiscretizedRule> discretized_rule_from_name(std::string_view n);

struct DiscretizedSettings {
  DiscretizedRule rule = DiscretizedRule::kOptimalAction;
  bool operator==(const DiscretizedSettings&) const = default;
};

// The reach-and-grasp task (§III, §V): the state s is the TCP position in W, an action
// moves it one step of step_m (a blend normalised), inside the workspace box.
struct ReachTaskSettings {
  double step_m = 0.02;
  // A goal is reached within this distance; at least sqrt(3)/2 step_m so that axis steps
  // can always get there.
  double goal_tolerance_m = 0.018;
  Eigen::Vector3d workspace_min_W{0.15, -0.45, 0.02};
  Eigen::Vector3d workspace_max_W{0.75, 0.45, 0.60};
  // How fast the hand travels one step in the simulation, and how long it may take.
  double step_speed_m_s = 0.1;
  double step_timeout_s = 1.5;
  bool operator==(const ReachTaskSettings&) const = default;
};

struct ArbitrationSettings {
  ExpertiseSettings expertise;
  AnnealingSettings annealing;
  DiscretizedSettings discretized;
  ReachTaskSettings task;
  std::uint64_t seed = 1;  // the annealer's RNG and the goal order of a run
  bool operator==(const ArbitrationSettings&) const = default;
};

[[nodiscard]] Expected<ArbitrationSettings> load_arbitration_settings_string(
    const std::string& yaml, const std::string& source_name);
[[nodiscard]] Expected<ArbitrationSettings> load_arbitration_settings_file(const std::string& path);
[[nodiscard]] std::string shipped_arbitration_settings_path();
[[nodiscard]] Expected<ArbitrationSettings> load_shipped_arbitration_settings();

}  // namespace scs::arb
