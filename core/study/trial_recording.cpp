#include "core/study/trial_recording.h"

#include "core/control/control_loop.h"

namespace scs::study {
namespace {

std::vector<std::string> arbitration_buttons() {
  std::vector<std::string> names;
  for (int i = 0; i < kActionCount; ++i) names.emplace_back(action_name(static_cast<Action>(i)));
  for (int i = 0; i < kDiscreteActionCount; ++i) {
    names.push_back(std::string("held ") + discrete_action_name(static_cast<DiscreteAction>(i)));
  }
  for (int i = 0; i < kDiscreteActionCount; ++i) {
    names.push_back(std::string("press ") + discrete_action_name(static_cast<DiscreteAction>(i)));
  }
  return names;
}

}  // namespace

CommandRecordingHeader recording_header(const Condition& c, std::uint64_t seed) {
  CommandRecordingHeader h;
  h.dt_s = ControlLoopOptions{}.sim.dt_s;  // every study trial runs the default loop
  h.robot = c.robot;
  h.scene = c.scene;
  h.seed = static_cast<std::int64_t>(seed);
  switch (c.control.scheme) {
    case ControlScheme::kClassicModes:
    case ControlScheme::kAdaptiveDof:
      h.command = "dof";
      h.axes = {"c_1", "c_2"};
      h.buttons = {"next_mode", "previous_mode", "fallback", "accept"};
      break;
    case ControlScheme::kArbitration:
      h.command = "arbitration";
      h.buttons = arbitration_buttons();
      break;
    case ControlScheme::kTemplate:
      h.command = "template";
      h.axes = {"x_1", "x_2", "x_3"};
      h.buttons = {action_name(Action::kGripperClose), action_name(Action::kGripperOpen)};
      break;
    case ControlScheme::kDirect:
      h.command = "direct";
      h.axes = {"x_1", "x_2", "x_3"};
      h.buttons = {action_name(Action::kGripperClose), action_name(Action::kGripperOpen)};
      break;
  }
  return h;
}

void TrialRecorder::dof(const adof::DofCommand* command) {
  if (command == nullptr) {
    if (!settling_) recorder_.event(tick_, "settle");
    settling_ = true;
  } else {
    recorder_.command(
        tick_, {{command->c.x(), command->c.y()},
                {command->next_mode, command->previous_mode, command->fallback, command->accept}});
  }
  ++tick_;
}

void TrialRecorder::arbitration(const InputCommand& input) {
  // Each goal has its own control loop, whose ticks start at 0 again.
  if (input.tick == 0 && tick_ > 0) recorder_.event(tick_, "next_goal");
  CommandSample s;
  for (int i = 0; i < kActionCount; ++i) s.buttons.push_back(input.held[i] ? 1 : 0);
  for (int i = 0; i < kDiscreteActionCount; ++i) s.buttons.push_back(input.discrete_held[i]);
  for (int i = 0; i < kDiscreteActionCount; ++i) {
    s.buttons.push_back(input.discrete_pressed && static_cast<int>(*input.discrete_pressed) == i);
  }
  recorder_.command(tick_, s);
  ++tick_;
}

void TrialRecorder::template_x(const std::optional<Eigen::Vector3d>& x, bool gripper_close,
                               bool gripper_open) {
  if (x) recorder_.command(tick_, {{x->x(), x->y(), x->z()}, {gripper_close, gripper_open}});
  ++tick_;
}

bool TemplateInputApplier::apply_event(SctController& sct, const std::string& event) {
  if (event == "autonomy_on") {
    sct.hand_over();  // the participant's press
  } else if (event == "autonomy_off") {
    sct.set_autonomy(false);
  } else {
    return false;
  }
  return true;
}

void TemplateInputApplier::apply(SctController& sct, const CommandSample* s) {
  if (sct.autonomy_on()) {
    applied_x_.reset();  // the held x goes in again when the participant drives again
  } else if (s != nullptr && applied_x_ != s->axes) {
    sct.set_x_override(template_x(*s));
    applied_x_ = s->axes;
  }
  if (s != nullptr) {
    sct.set_gripper_buttons(s->buttons.size() > 0 && s->buttons[0] != 0,
                            s->buttons.size() > 1 && s->buttons[1] != 0);
  }
}

void TrialRecorder::direct(const InputCommand& input) {
  recorder_.command(tick_,
                    {{input.x.x(), input.x.y(), input.x.z()},
                     {input.is_held(Action::kGripperClose), input.is_held(Action::kGripperOpen)}});
  ++tick_;
}

adof::DofCommand dof_command(const CommandSample& s) {
  adof::DofCommand c;
  c.c = Eigen::Vector2d(s.axes[0], s.axes[1]);
  c.next_mode = s.buttons[0] != 0;
  c.previous_mode = s.buttons[1] != 0;
  c.fallback = s.buttons[2] != 0;
  c.accept = s.buttons[3] != 0;
  return c;
}

InputCommand arbitration_input(const CommandSample& s, std::int64_t loop_tick) {
  InputCommand input;
  input.tick = loop_tick;
  input.device_connected = true;  // the scripted user's device never goes away
  for (int i = 0; i < kActionCount; ++i) input.held.set(i, s.buttons[i] != 0);
  for (int i = 0; i < kDiscreteActionCount; ++i) {
    input.discrete_held.set(i, s.buttons[kActionCount + i] != 0);
    if (!input.discrete_pressed && s.buttons[kActionCount + kDiscreteActionCount + i] != 0)
      input.discrete_pressed = static_cast<DiscreteAction>(i);
  }
  return input;
}

Eigen::Vector3d template_x(const CommandSample& s) { return {s.axes[0], s.axes[1], s.axes[2]}; }

InputCommand direct_input(const CommandSample& s, std::int64_t loop_tick) {
  InputCommand input;
  input.tick = loop_tick;
  input.device_connected = true;
  input.x = template_x(s);
  input.held.set(static_cast<std::size_t>(Action::kGripperClose), s.buttons[0] != 0);
  input.held.set(static_cast<std::size_t>(Action::kGripperOpen), s.buttons[1] != 0);
  return input;
}

}  // namespace scs::study
