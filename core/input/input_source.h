#pragma once
// Input devices behind one small interface (interfaces in front of things
// tests must fake). A source adds its devices' state and hot-plug events to the frame of
// one control tick; the pipeline polls every source once per tick, on the tick's thread.
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/input/input_frame.h"

namespace scs {

class InputSource {
 public:
  virtual ~InputSource() = default;
  // Appends this source's connected devices and its events since the last poll.
  // `t_s` is the simulated time at the start of the tick (scripts are timed by it).
  virtual void poll(std::int64_t tick, double t_s, InputFrame& frame) = 0;
};

// The keyboard as the GUI sees it: key events from the UI thread, read by the tick.
// Thread-safe. Key names are canonicalised; unknown names are ignored (returns false).
// A tap shorter than the time between two polls still reaches one poll as held.
class KeyboardState final : public InputSource {
 public:
  bool set_key(const std::string& name, bool down);
  void release_all();  // focus lost: nothing stays held
  [[nodiscard]] std::vector<std::string> pressed() const;
  void poll(std::int64_t tick, double t_s, InputFrame& frame) override;

 private:
  mutable std::mutex mutex_;
  std::set<std::string> down_;
  std::set<std::string> tapped_;  // went down since the last poll
};

// A keyboard driven by a script, for headless runs. One event per line:
//   <time_s> press|release <key name>      e.g.  "0.5 press W", "1.25 release Left Shift"
// '#' starts a comment. Times must not decrease. An event at time t applies to the first
// tick that starts at or after t.
class KeyScript final : public InputSource {
 public:
  struct Event {
    double t_s = 0.0;
    bool down = false;
    std::string key;
  };
  [[nodiscard]] static Expected<KeyScript> load_file(const std::string& path);
  [[nodiscard]] static Expected<KeyScript> parse(const std::string& text,
                                                 const std::string& source_name);
  [[nodiscard]] const std::vector<Event>& events() const { return events_; }
  // Time of the last event (0 if none).
  [[nodiscard]] double duration_s() const;
  void poll(std::int64_t tick, double t_s, InputFrame& frame) override;

 private:
  std::vector<Event> events_;
  std::size_t next_ = 0;
  std::set<std::string> down_;
};

}  // namespace scs
