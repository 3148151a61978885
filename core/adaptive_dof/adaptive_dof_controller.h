#pragma once
// Adaptive DoF control (adaptive-dof-heuristic-behaviors) and its classic baseline as a
// CommandSource: the glue between the input, the wrist camera's perception stand-in, the
// behaviors' mixture (core/adaptive_dof/heuristic_behavior_mixture.h, the paper's
// algorithm) and the mode logic (core/adaptive_dof/dof_modes.h). Per control tick:
//
//   input -> c in R^2 and the mode buttons
//   perception at its camera rate -> remembered targets, close pixels      (§4.2)
//   situation (E pose, base, holding, t_s, d_g, t_g, home, targets) -> mixture -> D  (eq. 14)
//   mode logic: u = D c with the controlled DoF (classic: a cardinal mode)  (§5)
//   u in E -> TCP twist in W (+ gripper command from u's gripper part)
//
// Safety (§4.3): u = D c, so no input gives exactly zero twist and no gripper command.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "core/adaptive_dof/adaptive_dof_settings.h"
#include "core/adaptive_dof/dof_modes.h"
#include "core/adaptive_dof/heuristic_behavior_mixture.h"
#include "core/common/diagnostic.h"
#include "core/control/command_source.h"
#include "core/input/input_pipeline.h"
#include "core/perception/perception.h"

namespace scs {

struct AdaptiveDofControllerOptions {
  adof::DofScheme scheme = adof::DofScheme::kAdaptive;
  adof::AdaptiveDofSettings settings;  // the shipped file by default (create() loads it)
  bool settings_given = false;         // true: use `settings` as is
  perception::PerceptionSettings perception;
  // A unit input along a pure translation of D moves the TCP at this speed; a pure rotation
  // turns it at speed / rotation_length_m (the mixture's metric, so both read alike).
  double speed_m_s = 0.08;
  // |u_gripper| above this (per unit of D's gripper part) closes or opens the hand.
  double gripper_threshold = 0.3;
  // The TCP counts as standing still below these (Grasp's t_s, eq. 23).
  double standstill_speed_m_s = 0.005;
  double standstill_rate_rad_s = 0.05;
};

class AdaptiveDofController final : public CommandSource {
 public:
  // The camera on the loop's TCP link; home (Approach Home, eq. 26) is the TCP pose now.
  // `pipeline` may be null (no input: the robot stays still).
  [[nodiscard]] static Expected<std::unique_ptr<AdaptiveDofController>> create(
      const ControlLoop& loop, std::shared_ptr<InputPipeline> pipeline,
      AdaptiveDofControllerOptions options = {});

  Command next_command(std::int64_t tick, double t_s, const ControlLoop& loop) override;
  void idle(double t_s) override;

  // A new trial: counters, axes and remembered objects start afresh.
  void reset();
  // The robot was put back at its start between two retrievals of one session: counters,
  // axes and the motion history start afresh; the camera keeps what it remembers (the
  // system runs on, only the arm was reset).
  void start_new_trial();

  // The 2-axis input and buttons come from here instead of the pipeline when set (tests,
  // scripted users); cleared after the tick that uses it.
  void set_command_override(const adof::DofCommand& command) { override_ = command; }

  [[nodiscard]] adof::DofScheme scheme() const { return modes_.scheme(); }
  [[nodiscard]] const adof::DofModeController& modes() const { return modes_; }
  [[nodiscard]] const adof::DofModeCounters& counters() const { return modes_.counters(); }
  [[nodiscard]] const adof::HeuristicBehaviorMixture& mixture() const { return mixture_; }
  [[nodiscard]] const adof::DofSuggestion& suggestion() const { return mixture_.suggestion(); }
  [[nodiscard]] const adof::DofSituation& situation() const { return situation_; }
  [[nodiscard]] const perception::Perception& perception() const { return *perception_; }
  [[nodiscard]] const adof::Motion& last_u() const { return modes_.last_u(); }
  [[nodiscard]] const InputCommand& last_input() const { return last_input_; }
  [[nodiscard]] const AdaptiveDofControllerOptions& options() const { return options_; }
  // D's columns (in E) as TCP twists in W for a unit input, for the 3-D arrows: the
  // controlled DoF's first column and the suggestion's first.
  [[nodiscard]] Vector6d controlled_twist_W() const;
  [[nodiscard]] Vector6d suggested_twist_W() const;

 private:
  AdaptiveDofController(AdaptiveDofControllerOptions options,
                        std::unique_ptr<perception::Perception> perception,
                        std::shared_ptr<InputPipeline> pipeline, const Eigen::Isometry3d& X_WH,
                        const Eigen::Isometry3d& X_WB);
  void observe(const ControlLoop& loop, double dt_s);
  [[nodiscard]] Vector6d twist_W_of(const adof::Motion& u) const;

  AdaptiveDofControllerOptions options_;
  std::unique_ptr<perception::Perception> perception_;
  std::shared_ptr<InputPipeline> pipeline_;
  adof::HeuristicBehaviorMixture mixture_;
  adof::DofModeController modes_;
  adof::DofSituation situation_;
  std::optional<adof::DofCommand> override_;
  InputCommand last_input_;
  // Motion history for t_s, d_g, t_g.
  bool have_last_pose_ = false;
  Eigen::Isometry3d X_WE_last_ = Eigen::Isometry3d::Identity();
  int grasped_last_ = -1;
  double t_last_s_ = 0.0;
};

}  // namespace scs
