#pragma once
// DoF modes for a 2-axis input (adaptive-dof-heuristic-behaviors §1, §4.3, §5): the study's
// classic baseline of cardinal modes cycled with a mode button, and the adaptive control's
// UI logic around the DoFs the mixture suggests (eq. (14), written elsewhere).
//
// Reading of §5 ("The DoF currently controlled is shown in the center, with the new
// suggestion being highlighted on the side"; §4.3 "the user can choose to select a new DoF
// at any point"): the controlled DoF is LATCHED. It does not follow the suggestion by
// itself; the suggestion is only offered on the side, and an accept gesture (the flick)
// makes it the controlled DoF. Were it to follow continuously there would be no "new
// suggestion" to show apart from the current one, and the study's adaptive mode switches
// (Fig. 6) would be zero by construction. The one automatic adoption is the very first
// suggestion of a trial, so the participant starts on the system's DoF, not on nothing.
//
// The fallback (the nod, §5 "the cardinal DoFs can be reached by nodding") cycles through
// the cardinal modes, starting at the first; accept returns to the (current) suggestion.
// So adaptive never restricts the user (Completeness, §4.3): every cardinal DoF stays
// reachable. Safety (§4.3): u = D c, so c = 0 gives exactly zero motion in every mode.
//
// Counters (Figs. 6-7). The paper tells the two apart: UI selection gestures are all the
// presses ("the user has to skim through various options to reach the desired control
// mode"), mode switches are changes of the mode actually controlled in. So a mode switch
// is counted when the user commands motion in a mode other than the one last driven in;
// skimming past modes counts gestures only. `mode_changes` counts every change of the
// controlled DoF (driven or not) for logs that want the raw number.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/adaptive_dof/motion.h"

namespace scs::adof {

inline constexpr int kInputAxes = 2;  // the study's input: head tilt, one stick

// One cardinal mode: which motion axis each input axis drives (-1: that input is unused).
struct CardinalMode {
  std::string name;                          // HUD label, "XY"
  std::array<int, kInputAxes> axes{-1, -1};  // MotionAxis per input axis c_j
};

// The study's baseline, as data: XY, Z+yaw, roll+pitch, gripper. Together they reach all
// seven motion axes.
[[nodiscard]] std::vector<CardinalMode> default_cardinal_modes();

// The unit motion along one cardinal axis.
[[nodiscard]] Motion cardinal_motion(int axis);

// The m <= 2 DoFs the input drives: column j (in E) is driven by c_j (eq. (10),
// u = D c with u_0 = 0). A fixed-size value, so a tick allocates nothing.
struct DofSet {
  std::array<Motion, kInputAxes> columns_E{Motion::Zero(), Motion::Zero()};
  int m = 0;

  [[nodiscard]] bool empty() const { return m == 0; }
  [[nodiscard]] std::span<const Motion> columns() const {
    return {columns_E.data(), static_cast<std::size_t>(m)};
  }
  // u = D c; inputs past m are ignored; a non-finite c gives zero (safety).
  [[nodiscard]] Motion apply(const Eigen::Vector2d& c) const;
  // The columns of a cardinal mode: scale[axis] along each of its axes.
  [[nodiscard]] static DofSet of_mode(const CardinalMode& mode,
                                      const Motion& scale = Motion::Ones());
  // The first kInputAxes finite, non-zero columns, as given: the mixture's D is in motion
  // units (heuristic_behavior_mixture.h: d = W^-1 d~), so its length is its gain.
  [[nodiscard]] static DofSet of_columns(std::span<const Motion> columns_E);
};

// The largest angle (rad, unsigned: a DoF is driven both ways) between the spans of a and
// b, either way round: 0 when they span the same space. pi/2 if exactly one is empty.
[[nodiscard]] double dof_difference_rad(const DofSet& a, const DofSet& b);

enum class DofScheme {
  kClassic,   // cardinal modes only, cycled with the mode button
  kAdaptive,  // the suggested DoFs, with the cardinal modes as fallback
};

struct DofModeSettings {
  // The suggestion is shown (highlighted on the side) once it differs from the controlled
  // DoF by more than this: below it the user would see the same arrow twice.
  double suggestion_shown_deg = 10.0;
  // Motion per unit input along each cardinal axis, per axis (x .. gripper). Ones: the
  // same as the mixture's pure translation (1 m/s); set the rotations to 1/L to match its
  // pure rotations (MixtureMetricSettings::rotation_length_m).
  Motion cardinal_scale = Motion::Ones();
};

// One tick's user input to the mode logic. Buttons are presses (went down this tick), as
// InputCommand::is_pressed(Action::kNextMode / kPreviousMode / kCardinalFallback /
// kAcceptDof) gives them.
struct DofCommand {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  // each in [-1, 1]
  // Classic: the next / previous cardinal mode (wraps). Adaptive: through the cardinal
  // fallback modes; from the adaptive DoF, next enters at the first, previous at the last.
  bool next_mode = false;
  bool previous_mode = false;
  // The study's one cardinal gesture (the nod): the same as next_mode in both schemes.
  bool fallback = false;
  // Adaptive: the suggestion becomes the controlled DoF (the flick). Classic: no such
  // gesture, ignored (and not counted).
  bool accept = false;
};

// Per trial, for the study log (Figs. 6-7). Plain data.
struct DofModeCounters {
  int mode_switches = 0;                // Fig. 6: motion commanded in another mode than before
  int selection_gestures = 0;           // Fig. 7: every mode/accept press that the scheme has
  int mode_changes = 0;                 // every change of the controlled DoF, driven or not
  int accepts = 0;                      // adaptive: suggestions adopted by the user
  double time_s = 0.0;                  // trial time stepped
  double time_adaptive_s = 0.0;         // in the adopted adaptive DoF
  std::vector<double> time_cardinal_s;  // per cardinal mode (classic, or fallback)
  bool operator==(const DofModeCounters&) const = default;
};

// The mode logic of one trial. Deterministic; no clock of its own (dt comes in).
class DofModeController {
 public:
  explicit DofModeController(DofScheme scheme,
                             std::vector<CardinalMode> modes = default_cardinal_modes(),
                             DofModeSettings settings = {});

  // A new trial: counters zero; classic in the first mode, adaptive waiting for its first
  // suggestion (adopted without a gesture).
  void reset();

  // One tick: take this tick's suggestion (the mixture's D columns, in E, sign and
  // identity kept continuous by the mixture; ignored in classic; empty: none), apply the
  // buttons, then u = D c with the controlled DoF. Counts and times the tick.
  Motion step(const DofCommand& command, std::span<const Motion> suggested_E, double dt_s);

  [[nodiscard]] DofScheme scheme() const { return scheme_; }
  // Adaptive and driving the adopted suggestion (not a fallback cardinal mode).
  [[nodiscard]] bool adaptive_active() const { return cardinal_ < 0; }
  // The cardinal mode driven now, -1 while the adaptive DoF is.
  [[nodiscard]] int cardinal_index() const { return cardinal_; }
  [[nodiscard]] const DofSet& controlled() const { return controlled_; }
  [[nodiscard]] const DofSet& suggestion() const { return suggestion_; }
  // The suggestion differs noticeably from the controlled DoF: show it on the side.
  [[nodiscard]] bool suggestion_shown() const { return suggestion_shown_; }
  [[nodiscard]] const Motion& last_u() const { return last_u_; }
  [[nodiscard]] const DofModeCounters& counters() const { return counters_; }
  [[nodiscard]] const std::vector<CardinalMode>& modes() const { return modes_; }
  [[nodiscard]] const DofModeSettings& settings() const { return settings_; }

 private:
  void set_cardinal(int index);
  void adopt_suggestion();
  // Which mode motion is commanded in, for mode switches: a cardinal index, or one key per
  // adopted suggestion (a new adoption is a new mode).
  [[nodiscard]] int mode_key() const { return cardinal_ >= 0 ? cardinal_ : -1 - epoch_; }

  DofScheme scheme_;
  std::vector<CardinalMode> modes_;
  DofModeSettings settings_;
  DofSet controlled_;
  DofSet suggestion_;
  int cardinal_ = 0;
  int epoch_ = 0;               // adopted suggestions so far
  bool first_pending_ = false;  // adaptive: the trial's first suggestion not yet adopted
  bool suggestion_shown_ = false;
  int driven_key_ = 0;  // the mode motion was last commanded in
  Motion last_u_ = Motion::Zero();
  DofModeCounters counters_;
};

}  // namespace scs::adof
