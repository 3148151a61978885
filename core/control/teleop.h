#pragma once
// Direct teleoperation: the input command as a TCP twist, the studio's default controller
// until a shared-control method is chosen. x drives translation, `rotation` rotation,
// both scaled to the maximum speeds; the gripper buttons open and close the hand.
// Zero input gives the zero command: the robot holds still (safety rule).
#include <memory>

#include "core/control/command_source.h"
#include "core/input/input_mapper.h"
#include "core/input/input_pipeline.h"

namespace scs {

struct TeleopOptions {
  double max_speed_m_s = 0.15;
  double max_rate_rad_s = 0.6;
  // Axes of x and rotation: the world frame (default) or the TCP frame.
  bool in_tcp_frame = false;
};

// X_WT is the current TCP pose (for in_tcp_frame).
[[nodiscard]] Command teleop_command(const InputCommand& input, const TeleopOptions& options,
                                     const Eigen::Isometry3d& X_WT);

// The pipeline stepped once per tick, its command turned into a twist.
class InputTeleop final : public CommandSource {
 public:
  InputTeleop(std::shared_ptr<InputPipeline> pipeline, TeleopOptions options = {});
  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;
  [[nodiscard]] InputPipeline& pipeline() { return *pipeline_; }
  [[nodiscard]] const TeleopOptions& options() const { return options_; }

 private:
  std::shared_ptr<InputPipeline> pipeline_;
  TeleopOptions options_;
};

}  // namespace scs
