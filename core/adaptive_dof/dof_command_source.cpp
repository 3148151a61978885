#include "core/adaptive_dof/dof_command_source.h"

#include <utility>

#include "core/adaptive_dof/dof_arrows.h"
#include "core/control/control_loop.h"

namespace scs {

DofControlStatus dof_control_status(const AdaptiveDofController& controller,
                                    const ControlLoop& loop, std::int64_t ticks) {
  DofControlStatus status;
  const adof::DofModeController& modes = controller.modes();
  status.scheme = modes.scheme();
  status.arrows = adof::dof_arrows(
      modes.controlled().columns(),
      modes.suggestion_shown() ? modes.suggestion().columns() : std::span<const adof::Motion>{},
      loop.tcp_pose());
  const GripperState gripper = loop.sim().gripper_state();
  status.modes = modes;
  status.gripper_opening = gripper.opening;
  status.holding = gripper.grasped_object >= 0;
  status.targets = static_cast<int>(controller.situation().targets.size());
  status.close_pixels = controller.situation().close_pixels;
  status.ticks = ticks;
  return status;
}

DofCommandSource::DofCommandSource(adof::DofScheme scheme, std::shared_ptr<InputPipeline> pipeline)
    : scheme_(scheme), pipeline_(std::move(pipeline)) {
  status_.scheme = scheme;
}

Command DofCommandSource::next_command(std::int64_t tick, double t_s, const ControlLoop& loop) {
  if (loop_watch_.is_new(loop)) {
    // First tick, or the runner was reset: a new loop, a new trial.
    controller_.reset();
    error_.clear();
    ticks_ = 0;
    AdaptiveDofControllerOptions options;
    options.scheme = scheme_;
    Expected<std::unique_ptr<AdaptiveDofController>> made =
        AdaptiveDofController::create(loop, pipeline_, options);
    if (made) {
      controller_ = std::move(made.value());
    } else {
      error_ = made.error().str();
    }
  }
  if (!controller_) {
    if (pipeline_) (void)pipeline_->step(tick, t_s);  // devices stay live; the robot holds
    const std::lock_guard<std::mutex> lock(mutex_);
    status_.error = error_;
    status_.modes.reset();
    return Command{};
  }
  const Command cmd = controller_->next_command(tick, t_s, loop);
  if (ticks_++ % kRefreshEveryTicks == 0) {
    DofControlStatus status = dof_control_status(*controller_, loop, ticks_);
    status.scheme = scheme_;
    const std::lock_guard<std::mutex> lock(mutex_);
    status_ = std::move(status);
  }
  return cmd;
}

void DofCommandSource::idle(double t_s) {
  if (pipeline_) pipeline_->poll_idle(t_s);
}

DofControlStatus DofCommandSource::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::vector<OverlayShape> DofCommandSource::arrows() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_.arrows;
}

std::int64_t DofCommandSource::status_ticks() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_.ticks;
}

}  // namespace scs
