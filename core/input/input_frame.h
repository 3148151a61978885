#pragma once
// What every input device looks like to the rest of the studio (docs/architecture.md, the control
// loop): one InputFrame per control tick with the state of each connected device, in a uniform
// shape that bindings map to commands and that a recording stores and replays exactly.
//
// Names are SDL's, so one bindings file covers a gamepad read through SDL and a keyboard
// read from Qt key events or a script:
//   gamepad  axes "leftx" ... "righttrigger", buttons "a" ... "touchpad"
//            (SDL_GameController order; sticks in [-1, 1], +y down as in SDL, triggers [0, 1])
//   joystick (no mapping) axes "axis0".., buttons "button0".. then "hat<h>up|right|down|left"
//   keyboard pressed keys by SDL scancode name ("W", "Left Shift", "Space", "Up")
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace scs {

enum class DeviceKind { kGamepad, kJoystick, kKeyboard };

[[nodiscard]] const char* device_kind_name(DeviceKind kind);  // "gamepad", ...
[[nodiscard]] std::optional<DeviceKind> device_kind_from_name(std::string_view name);

struct DeviceState {
  // Unique among the devices seen in a session (SDL instance ids for gamepads and
  // joysticks, which SDL never reuses; kKeyboardDeviceId for the keyboard).
  int id = 0;
  DeviceKind kind = DeviceKind::kGamepad;
  std::string name;  // "Xbox Wireless Controller", "Keyboard"
  std::vector<float> axes;
  std::vector<std::uint8_t> buttons;  // 0 / 1
  std::vector<std::string> keys;      // keyboard only: pressed keys, sorted, canonical names
  int hats = 0;                       // joystick only: the last 4 * hats buttons are hat directions

  bool operator==(const DeviceState&) const = default;
};

struct DeviceEvent {
  enum class Kind { kAdded, kRemoved };
  Kind kind = Kind::kAdded;
  int id = 0;
  DeviceKind device = DeviceKind::kGamepad;
  std::string name;

  bool operator==(const DeviceEvent&) const = default;
};

struct InputFrame {
  std::int64_t tick = 0;             // control tick this frame is for (0-based)
  std::vector<DeviceState> devices;  // connected devices, by ascending id
  std::vector<DeviceEvent> events;   // hot-plug events since the previous frame
  // Ticks resume after a pause during which the controls were watched (for the pause
  // button): controls held now are not fresh presses.
  bool edges_reset = false;

  [[nodiscard]] const DeviceState* find(int id) const;
  // The connected device of `kind` with the lowest id, or null.
  [[nodiscard]] const DeviceState* first(DeviceKind kind) const;
  // Devices and events equal (the tick is not compared).
  [[nodiscard]] bool same_content(const InputFrame& other) const;
};

inline constexpr int kKeyboardDeviceId = 1'000'000;

// --- names ------------------------------------------------------------------------------
// Gamepad axis/button names in SDL_GameControllerAxis / SDL_GameControllerButton order
// (the SDL backend checks the order at compile time).
inline constexpr const char* kGamepadAxisNames[] = {"leftx",  "lefty",       "rightx",
                                                    "righty", "lefttrigger", "righttrigger"};
inline constexpr const char* kGamepadButtonNames[] = {"a",
                                                      "b",
                                                      "x",
                                                      "y",
                                                      "back",
                                                      "guide",
                                                      "start",
                                                      "leftstick",
                                                      "rightstick",
                                                      "leftshoulder",
                                                      "rightshoulder",
                                                      "dpup",
                                                      "dpdown",
                                                      "dpleft",
                                                      "dpright",
                                                      "misc1",
                                                      "paddle1",
                                                      "paddle2",
                                                      "paddle3",
                                                      "paddle4",
                                                      "touchpad"};
inline constexpr int kGamepadAxisCount = 6;
inline constexpr int kGamepadButtonCount = 21;

// Index of a gamepad axis/button name, or -1.
[[nodiscard]] int gamepad_axis_index(std::string_view name);
[[nodiscard]] int gamepad_button_index(std::string_view name);
// Raw joystick controls: "axis3" -> 3, "button0" -> 0, "hat0left" -> index among the
// buttons given the raw button count (hats follow the buttons, 4 per hat). -1 if not.
[[nodiscard]] int joystick_axis_index(std::string_view name);
[[nodiscard]] int joystick_button_index(std::string_view name, int raw_buttons);
// The keyboard key with this SDL scancode name, canonical spelling ("left shift" ->
// "Left Shift"); empty if SDL has no such key.
[[nodiscard]] std::string canonical_key_name(std::string_view name);

}  // namespace scs
