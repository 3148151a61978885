#pragma once
// A study trial's input recording: what the participant (a scripted user) gave the
// condition's controller at every tick, and what the experimenter did between ticks, in
// the command-level recording format (core/input/command_recording.h). The recording is
// all a replay needs besides the protocol: core/study/trial_replay.h feeds it back as the
// only source of user input.
//
// Per scheme (docs/input-recording.md):
// - classic modes / adaptive DoF: axes c_1, c_2; buttons next_mode, previous_mode,
//   fallback, accept (adof::DofCommand). Events: reset_arm (the experimenter puts the arm
//   back at home before the next object), settle (from here on nobody commands).
// - arbitration: buttons, one per held action, one per held discrete action and one per
//   discrete press (InputCommand). Event: next_goal (the next goal's control loop, a fresh
//   scene, starts at this tick).
// - template: axes x_1, x_2, x_3 (the stick, by hand); buttons gripper_close, gripper_open
//   (held; recordings before them have none: never held). The stick's x is the engine's
//   only while the automaton is off (a scripted user writes no line while it drives).
//   Events: template (the next SCT of the condition's sequence starts), autonomy_on (the
//   participant presses the autonomy button: the automaton drives), autonomy_off (pressed
//   again while it drives: the participant's x drives again).
// - direct: axes x_1, x_2, x_3 (the stick: the TCP's velocity); buttons gripper_close,
//   gripper_open. Event: next_goal (as arbitration).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/adaptive_dof/dof_modes.h"
#include "core/input/command_recording.h"
#include "core/input/input_mapper.h"
#include "core/sct/sct_controller.h"
#include "core/study/protocol.h"

namespace scs::study {

// The header a condition's recordings have (names of the axes and buttons).
[[nodiscard]] CommandRecordingHeader recording_header(const Condition& c, std::uint64_t seed);

class TrialRecorder {
 public:
  TrialRecorder(const Condition& c, std::uint64_t seed) : recorder_(recording_header(c, seed)) {}
  // One of these per tick, before the tick: ticks are counted by them.
  void dof(const adof::DofCommand* command);  // null: nobody commands
  void arbitration(const InputCommand& input);
  // The template's command of the tick: the stick's x (none: no line) and the gripper
  // buttons held.
  void template_x(const std::optional<Eigen::Vector3d>& x, bool gripper_close = false,
                  bool gripper_open = false);
  void direct(const InputCommand& input);
  void next_goal() { recorder_.event(tick_, "next_goal"); }
  // Before the next tick.
  void arm_reset() { recorder_.event(tick_, "reset_arm"); }
  void template_start() { recorder_.event(tick_, "template"); }
  void autonomy_press() { recorder_.event(tick_, "autonomy_on"); }
  void autonomy_release() { recorder_.event(tick_, "autonomy_off"); }
  [[nodiscard]] std::string finish() { return recorder_.finish(tick_); }

 private:
  CommandRecorder recorder_;
  std::int64_t tick_ = 0;
  bool settling_ = false;
};

// A template recording's tick applied to the running SctController: its autonomy events,
// then its command (the held one) — the gripper buttons always, the stick's x while the
// automaton is off, each once when it changed (the controller holds both) and the held x
// again after the automaton. A live template trial applies its person's input through it
// as its replay applies the recording, so the two cannot differ. reset() when the next
// template's controller starts.
class TemplateInputApplier {
 public:
  // False for an event it does not know (the caller's: "template").
  [[nodiscard]] bool apply_event(SctController& sct, const std::string& event);
  void apply(SctController& sct, const CommandSample* s);
  void reset() { applied_x_.reset(); }

 private:
  std::optional<std::vector<double>> applied_x_;
};

// The recorded command, as the controller takes it.
[[nodiscard]] adof::DofCommand dof_command(const CommandSample& s);
[[nodiscard]] InputCommand arbitration_input(const CommandSample& s, std::int64_t loop_tick);
[[nodiscard]] Eigen::Vector3d template_x(const CommandSample& s);
[[nodiscard]] InputCommand direct_input(const CommandSample& s, std::int64_t loop_tick);

}  // namespace scs::study
