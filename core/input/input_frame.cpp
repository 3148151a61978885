#include "core/input/input_frame.h"

#include <SDL2/SDL_keyboard.h>
#include <SDL2/SDL_scancode.h>

#include <algorithm>
#include <charconv>
#include <iterator>

namespace scs {
namespace {

// "axis12" -> 12 for prefix "axis"; -1 if the rest is not a plain number.
int numbered(std::string_view name, std::string_view prefix) {
  if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return -1;
  const std::string_view digits = name.substr(prefix.size());
  int value = -1;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || value < 0) return -1;
  return value;
}

template <std::size_t N>
int index_in(const char* const (&names)[N], std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

const char* device_kind_name(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kGamepad:
      return "gamepad";
    case DeviceKind::kJoystick:
      return "joystick";
    case DeviceKind::kKeyboard:
      return "keyboard";
  }
  return "?";
}

std::optional<DeviceKind> device_kind_from_name(std::string_view name) {
  for (DeviceKind k : {DeviceKind::kGamepad, DeviceKind::kJoystick, DeviceKind::kKeyboard}) {
    if (name == device_kind_name(k)) return k;
  }
  return std::nullopt;
}

const DeviceState* InputFrame::find(int id) const {
  for (const DeviceState& d : devices) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

const DeviceState* InputFrame::first(DeviceKind kind) const {
  const DeviceState* best = nullptr;
  for (const DeviceState& d : devices) {
    if (d.kind == kind && (best == nullptr || d.id < best->id)) best = &d;
  }
  return best;
}

bool InputFrame::same_content(const InputFrame& other) const {
  return devices == other.devices && events == other.events && edges_reset == other.edges_reset;
}

int gamepad_axis_index(std::string_view name) { return index_in(kGamepadAxisNames, name); }
int gamepad_button_index(std::string_view name) { return index_in(kGamepadButtonNames, name); }

int joystick_axis_index(std::string_view name) { return numbered(name, "axis"); }

int joystick_button_index(std::string_view name, int raw_buttons) {
  if (const int b = numbered(name, "button"); b >= 0) return b;
  static constexpr const char* kHatDirections[] = {"up", "right", "down", "left"};
  if (name.substr(0, 3) != "hat") return -1;
  for (int dir = 0; dir < 4; ++dir) {
    const std::string_view suffix = kHatDirections[dir];
    if (name.size() > 3 + suffix.size() && name.substr(name.size() - suffix.size()) == suffix) {
      const int hat = numbered(name.substr(0, name.size() - suffix.size()), "hat");
      if (hat >= 0) return raw_buttons + 4 * hat + dir;
    }
  }
  return -1;
}

std::string canonical_key_name(std::string_view name) {
  if (name.empty()) return {};
  // A pure table lookup in SDL: no SDL_Init needed, case-insensitive.
  const SDL_Scancode code = SDL_GetScancodeFromName(std::string(name).c_str());
  if (code == SDL_SCANCODE_UNKNOWN) return {};
  return SDL_GetScancodeName(code);
}

}  // namespace scs
