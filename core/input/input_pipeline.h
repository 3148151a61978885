#pragma once
// Input sources -> InputFrame -> bindings -> one InputCommand per control tick.
//
// step() runs on the thread that ticks the control loop (the runner's sim thread, or the
// caller's in headless runs): it polls every source, records the frame, maps it and
// publishes what the UI shows. Everything else is thread-safe and takes effect on the
// next step, so a device event is in the command of the very tick that polls it.
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_frame.h"
#include "core/input/input_mapper.h"
#include "core/input/input_recording.h"
#include "core/input/input_source.h"

namespace scs {

// What the UI shows: the latest frame and command, and which devices feed which bindings.
struct InputStatus {
  InputFrame frame;
  InputCommand command;
  std::vector<std::string> bindings;  // names, in set_bindings() order
  std::vector<int> active_devices;    // per binding: device id read, -1 = none
  std::uint64_t steps = 0;            // step() calls so far
};

class InputPipeline {
 public:
  InputPipeline() = default;
  InputPipeline(const InputPipeline&) = delete;
  InputPipeline& operator=(const InputPipeline&) = delete;

  void add_source(std::shared_ptr<InputSource> source);
  void remove_source(const InputSource* source);
  // Replaces the bindings (one mapper each) from the next step on. Button edges restart:
  // a button held across the change does not count as a new press.
  void set_bindings(std::vector<Bindings> bindings);
  [[nodiscard]] std::vector<Bindings> bindings() const;
  // Records every frame step() sees from now on (null stops recording).
  void set_recorder(std::shared_ptr<InputRecorder> recorder);

  // One control tick: poll, record, map, merge. `tick` increases by one per call.
  InputCommand step(std::int64_t tick, double t_s);
  // Polls the sources without a tick (while the simulation is paused), so the UI still
  // sees live device state and actions (the pause button, to resume) still reach
  // take_pressed_actions(). Nothing is recorded and no motion results; the next step()'s
  // frame is marked edges_reset, so a control held across the pause is not pressed twice.
  void poll_idle(double t_s);

  [[nodiscard]] InputStatus status() const;
  // Notices of the mappers (device lost, ...) and actions pressed since the last call,
  // oldest first, for the UI thread.
  [[nodiscard]] std::vector<InputNotice> take_notices();
  [[nodiscard]] std::vector<Action> take_pressed_actions();

 private:
  InputFrame poll_sources(std::int64_t tick, double t_s);

  mutable std::mutex config_mutex_;  // sources_, pending bindings, recorder
  std::vector<std::shared_ptr<InputSource>> sources_;
  std::vector<Bindings> bindings_;
  bool bindings_changed_ = false;
  std::shared_ptr<InputRecorder> recorder_;

  void publish(const InputFrame& frame, const InputCommand& command, bool idle);

  // step() thread only
  std::vector<InputMapper> mappers_;
  std::vector<InputMapper> idle_mappers_;  // copies of mappers_ watching a pause
  bool idle_since_step_ = false;

  mutable std::mutex status_mutex_;
  InputStatus status_;
  std::deque<InputNotice> notices_;
  std::deque<Action> pressed_;
};

}  // namespace scs
