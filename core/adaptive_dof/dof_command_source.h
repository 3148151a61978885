#pragma once
// Classic or adaptive DoF control (core/adaptive_dof/adaptive_dof_controller.h) as the GUI
// runner's command source. The controller is built lazily on the sim thread for the loop
// it ticks (and again after a runner reset). Qt-free; status() may be called from any
// thread: the smart-glasses panel and the 3-D arrows read it each frame.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/adaptive_dof/adaptive_dof_controller.h"
#include "core/adaptive_dof/dof_modes.h"
#include "core/common/overlay_shape.h"
#include "core/control/command_source.h"
#include "core/input/input_pipeline.h"

namespace scs {

struct DofControlStatus {
  adof::DofScheme scheme = adof::DofScheme::kAdaptive;
  // A copy of the mode logic (controlled DoF, suggestion, modes, counters) as of the last
  // refresh; empty before the first tick or when the controller could not be made.
  std::optional<adof::DofModeController> modes;
  double gripper_opening = 1.0;
  bool holding = false;
  int targets = 0;                   // remembered objects
  int close_pixels = 0;              // between the fingers (Grasp, eq. 23)
  std::vector<OverlayShape> arrows;  // controlled (green) and suggested (amber) DoF at E
  std::string error;
  std::int64_t ticks = 0;
};

// The status of `controller` on `loop` after its tick (`ticks`: DofControlStatus::ticks):
// what the Control Modes dock and the participant's smart glasses show, for the GUI's DoF
// scheme and a live study trial alike.
[[nodiscard]] DofControlStatus dof_control_status(const AdaptiveDofController& controller,
                                                  const ControlLoop& loop, std::int64_t ticks);

class DofCommandSource final : public CommandSource {
 public:
  // The status is refreshed every this many ticks (50 Hz at 1 kHz): the copy allocates.
  static constexpr int kRefreshEveryTicks = 20;

  DofCommandSource(adof::DofScheme scheme, std::shared_ptr<InputPipeline> pipeline);

  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;
  [[nodiscard]] DofControlStatus status() const;
  // Only the 3-D arrows of the status: what the viewport reads every frame (the whole
  // status copies the mode logic, which the dock reads at its own, slower rate).
  [[nodiscard]] std::vector<OverlayShape> arrows() const;
  // DofControlStatus::ticks of the latest refresh: the dock re-reads only when it moved.
  [[nodiscard]] std::int64_t status_ticks() const;
  [[nodiscard]] adof::DofScheme scheme() const { return scheme_; }

 private:
  adof::DofScheme scheme_;
  std::shared_ptr<InputPipeline> pipeline_;
  // Sim thread only.
  std::unique_ptr<AdaptiveDofController> controller_;
  LoopWatch loop_watch_;  // a new loop or a reset: a new controller
  std::string error_;
  std::int64_t ticks_ = 0;

  mutable std::mutex mutex_;
  DofControlStatus status_;  // guarded by mutex_
};

}  // namespace scs
