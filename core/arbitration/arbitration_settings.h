#pragma once
// Every constant of the adaptive arbitration study (adaptive-arbitration-expertise §III-V),
// as loaded from assets/settings/arbitration.yaml. The defaults here equal the shipped
// file (a test checks it). The paper gives only the 0.1 s response threshold; the other
// values are ours and the YAML says why. Units are in the names where they are not SI.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/common/diagnostic.h"

namespace scs::arb {

// Algorithm 1: correctness x response time -> e_x.
struct ExpertiseSettings {
  double response_threshold_s = 0.1;  // tau < this is fast; tau == this is slow (NOTES.md)
  double high = 1.0;                  // correct and fast
  double medium = 0.75;               // correct and slow
  double low = 0.5;                   // wrong and fast
  double very_low = 0.25;             // wrong and slow
  bool operator==(const ExpertiseSettings&) const = default;
};

// Algorithm 2: the search for alpha. Costs are distances (m), so temperatures are too.
struct AnnealingSettings {
  int iterations = 100;
  double initial_temperature_m = 0.01;
  double cooling = 0.93;   // geometric: T_{i+1} = cooling * T_i
  double step_size = 0.3;  // alpha' = alpha + U(-1, 1) * step_size, clipped to [0, 1]
  bool operator==(const AnnealingSettings&) const = default;
};

// The reach-and-grasp task (§III, §V): the state s is the TCP position in W, an action
// moves it one step of step_m (the blend normalised, NOTES.md), inside the workspace box.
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
