#pragma once
// Every constant of the adaptive-DoF behaviors and mixture (adaptive-dof-heuristic-behaviors
// §3-4), as loaded from assets/settings/adaptive_dof.yaml. The defaults here equal the
// shipped file (a test checks it), so code that builds settings by hand gets the same
// behaviour as the app. Units are in the names where they are not SI.
#include <string>

#include "core/common/diagnostic.h"

namespace scs::adof {

inline constexpr int kMaxSuggestedDofs = 4;  // m <= 4: the input devices have 1-2 axes
inline constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// eq. (21): two opposite rotations about the vertical, omega = constant.
struct LookAroundSettings {
  double weight = 0.002;
  bool operator==(const LookAroundSettings&) const = default;
};

// eq. (22): {+z, +z, -z} translations, omega = constant ("light-weighted").
struct ForwardSettings {
  double weight = 0.002;
  bool operator==(const ForwardSettings&) const = default;
};

// eq. (23): close with omega = close_weight_per_pixel * px; when holding, open with
// omega = open_weight_per_s_m * t_s * d_g.
struct GraspSettings {
  double close_weight_per_pixel = 0.005;
  double open_weight_per_s_m = 1.0;  // 1 / (s m)
  bool operator==(const GraspSettings&) const = default;
};

// eq. (24): rotate back to upright, omega = weight_per_rad * (|r| + |p|).
struct RotateUprightSettings {
  double weight_per_rad = 0.5;  // 1 / rad
  // Upright means E's z horizontal and E's x along `x_E_along_vertical` * vertical (+1 or
  // -1), so that yaw (about x, the paper's order) is the rotation about the vertical.
  int x_E_along_vertical = 1;
  bool operator==(const RotateUprightSettings&) const = default;
};

// eq. (25) with the sign fixed (docs/paper-readings.md): omega = weight * exp(-t_g / decay_time_s)
// * exp(-d_g / decay_distance_m) while holding, 0 otherwise.
struct LiftoffSettings {
  double weight = 0.05;
  double decay_time_s = 3.0;
  double decay_distance_m = 0.15;
  double base_gain = 1.0;  // the sigma point is vertical_E + base_gain * v_{EE<-Base}
  bool operator==(const LiftoffSettings&) const = default;
};

// eqs. (27)-(30).
struct ApproachObjectSettings {
  double reach_m = 0.9;                // v_max: the arm's reach (Jaco Gen2 ~0.9 m)
  double rho_rad = 40.0 * kRadPerDeg;  // rho: below it, the rotation point is weakened
  double f_rho = 0.1;                  // f_rho, in [0, 1]
  double forget_time_s = 10.0;         // the t_o factor of eq. (29): exp(-t_o / this)
  double weight_scale = 1.0;           // 1 / m: multiplies theta (metres) into a weight
  bool operator==(const ApproachObjectSettings&) const = default;
};

// eq. (26): the same theta as Approach Object (never forgotten), times weight_scale.
struct ApproachHomeSettings {
  double weight_scale = 1.0;  // 1 / m
  bool operator==(const ApproachHomeSettings&) const = default;
};

// How rotations and the gripper are measured against translations in eqs. (8)-(14).
struct MixtureMetricSettings {
  // A rotation of 1 rad counts as much as a translation of this many metres (the lever
  // arm at which it moves a point equally fast). Without it the eigenvectors of eq. (14)
  // would depend on the choice of m vs rad.
  double rotation_length_m = 0.21;
  // A unit gripper motion counts as this many metres. The gripper is its own eigenvector
  // (only Grasp moves it), so this only sets when it outranks the arm's DoFs.
  double gripper_length_m = 0.1;
  bool operator==(const MixtureMetricSettings&) const = default;
};

struct ContinuitySettings {
  // A suggested axis whose best |overlap| with last tick's axes is below this is a new
  // axis: its sign is chosen afresh (along E_M) instead of continued.
  double min_overlap = 0.5;
  bool operator==(const ContinuitySettings&) const = default;
};

struct AdaptiveDofSettings {
  int dof_count = 2;  // m of eq. (14): 1..kMaxSuggestedDofs
  MixtureMetricSettings metric;
  ContinuitySettings continuity;
  LookAroundSettings look_around;
  ForwardSettings forward;
  GraspSettings grasp;
  RotateUprightSettings rotate_upright;
  LiftoffSettings liftoff;
  ApproachObjectSettings approach_object;
  ApproachHomeSettings approach_home;
  bool operator==(const AdaptiveDofSettings&) const = default;
};

// Strict loaders: `file:line:col: message (key.path)`; unknown keys are errors with a
// did-you-mean hint; every key is optional and defaults as above.
[[nodiscard]] Expected<AdaptiveDofSettings> load_adaptive_dof_settings_string(
    const std::string& yaml, const std::string& source_name);
[[nodiscard]] Expected<AdaptiveDofSettings> load_adaptive_dof_settings_file(
    const std::string& path);
// assets/settings/adaptive_dof.yaml
[[nodiscard]] std::string shipped_adaptive_dof_settings_path();
[[nodiscard]] Expected<AdaptiveDofSettings> load_shipped_adaptive_dof_settings();

}  // namespace scs::adof
