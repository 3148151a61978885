#include "core/control/teleop.h"

namespace scs {

Command teleop_command(const InputCommand& input, const TeleopOptions& options,
                       const Eigen::Isometry3d& X_WT) {
  Command cmd;
  Eigen::Vector3d v = options.max_speed_m_s * input.x;
  Eigen::Vector3d w = options.max_rate_rad_s * input.rotation;
  if (options.in_tcp_frame) {
    v = X_WT.linear() * v;
    w = X_WT.linear() * w;
  }
  cmd.twist_W << v, w;
  // Discrete moves (held) as unit steps along the world axes, for keyboards bound that way.
  for (int a = 0; a < kDiscreteActionCount; ++a) {
    if (!input.discrete_held[static_cast<std::size_t>(a)]) continue;
    const double sign = a % 2 == 0 ? 1.0 : -1.0;
    cmd.twist_W[a / 2] += sign * options.max_speed_m_s;
  }
  cmd.twist_W.head<3>() =
      cmd.twist_W.head<3>().cwiseMax(-options.max_speed_m_s).cwiseMin(options.max_speed_m_s);
  if (input.is_held(Action::kGripperClose)) {
    cmd.gripper = GripperCommand::kClose;
  } else if (input.is_held(Action::kGripperOpen)) {
    cmd.gripper = GripperCommand::kOpen;
  }
  for (int a = 0; a < kActionCount && a < 32; ++a) {
    if (input.held[static_cast<std::size_t>(a)]) cmd.buttons |= 1u << a;
  }
  return cmd;
}

InputTeleop::InputTeleop(std::shared_ptr<InputPipeline> pipeline, TeleopOptions options)
    : pipeline_(std::move(pipeline)), options_(options) {}

Command InputTeleop::next_command(std::int64_t tick, double t_s, const ControlLoop& loop) {
  const InputCommand input = pipeline_->step(tick, t_s);
  return teleop_command(input, options_, loop.target_pose());
}

void InputTeleop::idle(double t_s) { pipeline_->poll_idle(t_s); }

}  // namespace scs
