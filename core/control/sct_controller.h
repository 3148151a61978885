#pragma once
// Shared control through a template (sct-integrated-autonomy §III, DESIGN.md control
// loop): the input command x drives the SCT engine, whose H_t is the TCP target of the
// tick; the IK and the simulation follow. The gripper obeys the user's buttons and the
// states' on-enter actions. With no command the target stays put: the robot holds still.
#include <memory>
#include <optional>
#include <string>

#include "core/common/diagnostic.h"
#include "core/control/command_source.h"
#include "core/input/input_pipeline.h"
#include "core/sct/sct_engine.h"
#include "core/sct/sct_template.h"

namespace scs {

// What the SCT sees of the simulation: base, TCP, objects, the wrench on the hand (in W),
// the grasped object.
[[nodiscard]] sct::WorldState world_state(const ControlLoop& loop);

class SctController final : public CommandSource {
 public:
  // The engine is built for the loop's scene objects and robot id.
  [[nodiscard]] static Expected<std::unique_ptr<SctController>> create(
      sct::Template t, const ControlLoop& loop, std::shared_ptr<InputPipeline> pipeline);

  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;

  // A command that replaces the user's x for the next tick (the automaton, a test); the
  // user's buttons still count.
  void set_x_override(std::optional<Eigen::Vector3d> x) { x_override_ = x; }

  [[nodiscard]] const sct::SctEngine& engine() const { return *engine_; }
  [[nodiscard]] sct::SctEngine& engine() { return *engine_; }
  [[nodiscard]] const sct::StepResult& last() const { return last_; }
  [[nodiscard]] const InputCommand& last_input() const { return last_input_; }

 private:
  SctController() = default;
  std::unique_ptr<sct::SctEngine> engine_;
  std::shared_ptr<InputPipeline> pipeline_;
  std::optional<Eigen::Vector3d> x_override_;
  sct::StepResult last_;
  InputCommand last_input_;
};

}  // namespace scs
