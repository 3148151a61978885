#include "core/input/input_source.h"

#include <fstream>
#include <sstream>

#include "core/common/numbers.h"

namespace scs {
namespace {

void add_keyboard(const std::set<std::string>& down, InputFrame& frame) {
  DeviceState d;
  d.id = kKeyboardDeviceId;
  d.kind = DeviceKind::kKeyboard;
  d.name = "Keyboard";
  d.keys.assign(down.begin(), down.end());  // std::set: already sorted
  // Keep frame.devices in ascending id order whatever the source order.
  auto it = frame.devices.begin();
  while (it != frame.devices.end() && it->id < d.id) ++it;
  frame.devices.insert(it, std::move(d));
}

}  // namespace

bool KeyboardState::set_key(const std::string& name, bool down) {
  const std::string key = canonical_key_name(name);
  if (key.empty()) return false;
  const std::lock_guard lock(mutex_);
  if (down) {
    down_.insert(key);
    tapped_.insert(key);
  } else {
    down_.erase(key);
  }
  return true;
}

void KeyboardState::release_all() {
  const std::lock_guard lock(mutex_);
  down_.clear();
  tapped_.clear();  // focus lost: not even a tap survives
}

std::vector<std::string> KeyboardState::pressed() const {
  const std::lock_guard lock(mutex_);
  return {down_.begin(), down_.end()};
}

void KeyboardState::poll(std::int64_t, double, InputFrame& frame) {
  std::set<std::string> down;
  {
    const std::lock_guard lock(mutex_);
    down = down_;
    down.insert(tapped_.begin(), tapped_.end());
    tapped_.clear();
  }
  add_keyboard(down, frame);
}

Expected<KeyScript> KeyScript::parse(const std::string& text, const std::string& source_name) {
  KeyScript script;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  double last_t = 0.0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string t_text, verb;
    if (!(fields >> t_text)) continue;  // blank or comment
    auto fail = [&](const std::string& message) {
      return Diagnostic{source_name, line_no, 0, message,
                        "expected '<time_s> press|release <key>'"};
    };
    Event e;
    const std::optional<double> t = parse_double(t_text);
    e.t_s = t.value_or(-1.0);
    if (!t || e.t_s < 0.0) {
      return fail("bad time '" + t_text + "' (seconds >= 0)");
    }
    if (e.t_s < last_t) return fail("time " + t_text + " s is before the previous event");
    last_t = e.t_s;
    if (!(fields >> verb) || (verb != "press" && verb != "release")) {
      return fail("expected 'press' or 'release' after the time, got '" + verb + "'");
    }
    e.down = verb == "press";
    std::string key_text;
    std::getline(fields >> std::ws, key_text);
    while (!key_text.empty() && std::isspace(static_cast<unsigned char>(key_text.back()))) {
      key_text.pop_back();
    }
    e.key = canonical_key_name(key_text);
    if (e.key.empty()) {
      return fail("unknown key '" + key_text + "' (SDL key names: W, Space, Left Shift, Up, ...)");
    }
    script.events_.push_back(std::move(e));
  }
  return script;
}

Expected<KeyScript> KeyScript::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Diagnostic{path, 0, 0, "cannot open key script", ""};
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

double KeyScript::duration_s() const { return events_.empty() ? 0.0 : events_.back().t_s; }

void KeyScript::poll(std::int64_t, double t_s, InputFrame& frame) {
  // An event at t applies from the first tick starting at or after t. The tolerance keeps
  // "0.5" from missing the tick at 0.499999999 s that 500 steps of 1 ms add up to.
  while (next_ < events_.size() && events_[next_].t_s <= t_s + 1e-9) {
    const Event& e = events_[next_++];
    if (e.down) {
      down_.insert(e.key);
    } else {
      down_.erase(e.key);
    }
  }
  add_keyboard(down_, frame);
}

}  // namespace scs
