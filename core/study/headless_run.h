#pragma once
// A headless session run for a number of ticks, as `scstudio run` does it: the templates
// of the session's trial (if any) take over from each other at their goals, and the run
// measures what the safety rule and a replay check look at. Qt-free.
#include <cstddef>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/input/input_pipeline.h"
#include "core/session/session.h"

namespace scs::study {

struct HeadlessRunStats {
  std::vector<std::string> templates_completed;  // by name, in the order they reached goals
  std::vector<std::string> states_visited;       // of the templates, in turn, from the first
  std::vector<std::string> input_warnings;       // the devices' notices
  std::size_t states_restored = 0;               // numerical blow-ups the simulation undid
  double max_tcp_drift_m = 0.0;                  // from the TCP's start
  long long motion_ticks = 0;  // ticks with a twist, or a TCP target other than the last
  // Peaks of 10 ms means: the wrist sensor, the surroundings on hand and held object, and
  // the hand's squeeze on what it holds.
  double max_hand_force_N = 0.0, max_contact_force_N = 0.0, max_grip_force_N = 0.0;
  double max_joint_command_speed_ratio = 0.0;  // the commanded speed over the joint's limit
  double wall_s = 0.0;
};

// Ticks the headless `session` (a robot loaded) `steps` times. With `template_count` > 0 the
// session's trial is a template scheme (Session::start_trial) and its first template starts
// now, each next one when the one before reaches its goal. Without input every tick gets the
// zero command, so the robot holds still (the drift says whether it did). `pipeline` is the
// session's: its device notices are collected. On a template that cannot start, its
// diagnostic.
[[nodiscard]] Expected<HeadlessRunStats> run_headless(Session& session, InputPipeline& pipeline,
                                                      long long steps, std::size_t template_count);

}  // namespace scs::study
