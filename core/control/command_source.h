#pragma once
// Where a tick's Command comes from when it is computed on the tick's own thread (input
// devices through bindings, later the SCT engine, the automaton, arbitration). The
// RealtimeRunner asks once per tick, so an input event reaches the very tick that polls it.
#include <cstdint>

#include "core/control/control_loop.h"

namespace scs {

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  // The command for control tick `tick` (0-based, +1 per call), at simulated time `t_s`.
  // `loop` is the loop about to tick (its state is that of the end of the previous tick).
  [[nodiscard]] virtual Command next_command(std::int64_t tick, double t_s,
                                             const ControlLoop& loop) = 0;
  // Called instead while the simulation is paused, about every wake: keep devices live.
  virtual void idle(double t_s) { (void)t_s; }
};

// For command sources that build per-loop state (a controller) lazily on the sim thread:
// is_new() is true on the first tick, on a tick of another loop, and after a runner reset
// (the same address may be reused, so a clock that went back counts too).
class LoopWatch {
 public:
  [[nodiscard]] bool is_new(const ControlLoop& loop) {
    const double t_s = loop.sim().time_s();
    const bool changed = loop_ != &loop || t_s < last_t_s_;
    loop_ = &loop;
    last_t_s_ = t_s;
    return changed;
  }

 private:
  const ControlLoop* loop_ = nullptr;
  double last_t_s_ = 0.0;
};

}  // namespace scs
