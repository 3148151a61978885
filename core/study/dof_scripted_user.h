#pragma once
// The scripted participant of the Shelf task (adaptive-dof-heuristic-behaviors §5): it sees
// what a participant sees on the glasses (the controlled DoF, the suggestion when it is
// shown, the mode list) and knows what it wants the hand to do next; it chooses, each tick,
// between driving the 2-axis input, pressing "next mode" and (adaptive) accepting the
// suggestion:
//   drive    the controlled DoF while it still helps (what it can do of what is left is
//            more than `helps_min` and points within acos(helps_cos) of it, and it does not
//            take the hand down while it has to go up: people keep clear of what stands
//            below the hand);
//   accept   a shown suggestion that points within acos(good_cos) of what is left and
//            helps `accept_ratio` times as much as the DoF driven;
//   next     otherwise, one press at a time, until the controlled DoF helps (classic, and
//            the adaptive fallback through the cardinal modes).
// "What a DoF can do": the least-squares input for the wanted motion (clipped to [-1, 1])
// and the motion it gives, compared in the mixture's metric (metres; a radian counts as
// rotation_length_m).
//
// People differ and are no metronome: a seed draws the participant (how quick, how picky)
// and each press's reaction time, and how high it holds the hand over an object or the
// basket before going down (it lines up over them by eye: going down beside a can knocks it
// over). Deterministic for a seed.
#include <cstdint>
#include <random>

#include "core/adaptive_dof/dof_modes.h"
#include "core/adaptive_dof/motion.h"
#include "core/study/participant_model.h"

namespace scs::study {

struct DofUserProfile {
  double press_interval_s = 0.3;   // the fastest presses follow each other this far apart
  double press_extra_max_s = 0.0;  // a press comes U(0, this) after it is wanted (reaction)
  double helps_cos = 0.3;
  double helps_min = 0.004;  // metric metres
  double good_cos = 0.7;
  double accept_ratio = 2.0;
  double height_jitter_m = 0.0;  // approach heights: ± this (uniform)
};

// The participant of user seed `seed`, drawn from a participant model's Shelf ranges
// (core/study/participant_model.h; docs/synthetic-participants.md has each number's source).
[[nodiscard]] DofUserProfile draw_dof_user(std::uint64_t seed, const ShelfParticipant& model);
// The same from the built-in presets: practised (the paper's participants after their
// familiarisation) or a beginner (`beginner`: "very little experience with the control").
[[nodiscard]] DofUserProfile draw_dof_user(std::uint64_t seed, bool beginner = false);

// What a DoF set can do for a wanted motion (see above).
struct DofFit {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();   // the input, each in [-1, 1]
  double cos = -1.0;                             // of the motion it gives to the wanted one
  double amount = 0.0;                           // |the motion it gives| in the metric
  adof::Motion produced = adof::Motion::Zero();  // the motion it gives, in the metric
};
[[nodiscard]] DofFit fit_dof(const adof::DofSet& d, const adof::Motion& u_wanted,
                             const adof::Motion& metric);

class DofScriptedUser {
 public:
  // `metric`: per motion axis, what a unit of it counts in metres (1, 1, 1, L, L, L, g).
  DofScriptedUser(DofUserProfile profile, const adof::Motion& metric, std::uint64_t seed);

  // This tick's input. `u_wanted`: the motion the user wants now (in E, controller units);
  // `left`: what is left to do (in E: metres, radians, gripper travel); `up_E`: the
  // world's up in E.
  [[nodiscard]] adof::DofCommand act(double t_s, const adof::DofModeController& modes,
                                     const adof::Motion& u_wanted, const adof::Motion& left,
                                     const Eigen::Vector3d& up_E = Eigen::Vector3d::Zero());

  // How much higher (lower) than planned this user holds the hand before going down.
  [[nodiscard]] double height_jitter_m();

  [[nodiscard]] const DofUserProfile& profile() const { return profile_; }

 private:
  // How much a DoF with fit `f` (for `left`) helps; 0: it does not.
  [[nodiscard]] double helps(const DofFit& f, const adof::Motion& left,
                             const Eigen::Vector3d& up_E) const;

  DofUserProfile profile_;
  adof::Motion metric_;
  std::mt19937_64 rng_;
  double next_press_s_ = 0.0;  // the fastest the next press can come
  double press_at_s_ = -1.0;   // a press wanted: when it comes (reaction), else < 0
};

}  // namespace scs::study
