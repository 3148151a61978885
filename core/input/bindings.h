#pragma once
// Bindings: which control of which device kind feeds which command channel, and how
// (dead-zone, response curve, gain, inversion). Users write them as YAML files
// (assets/bindings/*.yaml, documented in docs/bindings.md); the loader is strict like
// every loader of user files: `file:line:col: message (key path)`, unknown keys are
// errors with a "did you mean".
//
// Channels the control methods read (docs/architecture.md, the control loop):
//   x         3 axes, the SCT command x in R^3
//   c         1 or 2 axes, the DoF-mode command c in R^m
//   rotation  3 axes (optional), angular command for direct teleoperation
//   discrete  the six actions +x -x +y -y +z -z of the arbitration study
//   actions   named buttons: gripper_open, gripper_close, next_mode, previous_mode,
//             accept_dof, cardinal_fallback, autonomy_toggle, pause, abort
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/input/input_frame.h"

namespace scs {

enum class Action : std::uint8_t {
  kGripperOpen,
  kGripperClose,
  kNextMode,
  kPreviousMode,
  kAcceptDof,
  kCardinalFallback,
  kAutonomyToggle,
  kPause,
  kAbort,
};
inline constexpr int kActionCount = 9;
[[nodiscard]] const char* action_name(Action action);  // "gripper_open", ...
[[nodiscard]] std::optional<Action> action_from_name(std::string_view name);

// The six discrete actions A = {+x, -x, +y, -y, +z, -z} (arbitration paper §V).
enum class DiscreteAction : std::uint8_t { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };
inline constexpr int kDiscreteActionCount = 6;
[[nodiscard]] const char* discrete_action_name(DiscreteAction a);  // "+x", ...
[[nodiscard]] std::optional<DiscreteAction> discrete_action_from_name(std::string_view name);

struct ResponseCurve {
  enum class Kind { kLinear, kPower, kExpo };
  Kind kind = Kind::kLinear;
  double exponent = 2.0;  // kPower: |v|^exponent
  double expo = 0.5;      // kExpo: (1 - expo) v + expo v^3
  bool operator==(const ResponseCurve&) const = default;
};

// One control of a device: an analog axis, or a digital one (button / key / hat /
// "axis past half way" as in "lefttrigger+"). `control` is the name as written.
struct ControlRef {
  std::string control;
  bool operator==(const ControlRef&) const = default;
};

// One channel component: either an analog axis with its shaping, or a pair of digital
// controls giving +1 / -1 (keys, buttons).
struct AxisBinding {
  std::optional<ControlRef> axis;
  std::optional<ControlRef> positive, negative;
  bool invert = false;
  // Per-axis overrides of the file-wide shaping; unset = the file's value.
  std::optional<double> deadzone, gain;
  std::optional<ResponseCurve> curve;
  bool operator==(const AxisBinding&) const = default;
};

// Scanning input for users with one or two switches: `next` steps through `items`,
// holding `act` performs the selected one. Items: "+x" ... "-z" (x channel and the same
// c channel component where it exists), "+c1" "-c1" "+c2" "-c2", or an action name.
struct ScanBinding {
  ControlRef next;
  ControlRef act;
  std::vector<std::string> items;
  bool operator==(const ScanBinding&) const = default;
};

struct Bindings {
  std::string name;    // shown in the UI
  std::string source;  // file it came from ("" = built in / edited)
  DeviceKind device = DeviceKind::kGamepad;
  double deadzone = 0.1;  // fraction of full scale, per axis, rescaled after
  ResponseCurve curve;
  double gain = 1.0;                  // after the curve; results are clamped to [-1, 1]
  std::optional<ControlRef> deadman;  // motion only while this is held
  std::vector<AxisBinding> x;         // 0 or 3
  std::vector<AxisBinding> c;         // 0, 1 or 2
  std::vector<AxisBinding> rotation;  // 0 or 3
  std::array<std::optional<ControlRef>, kDiscreteActionCount> discrete;
  std::array<std::optional<ControlRef>, kActionCount> actions;
  std::optional<ScanBinding> scan;

  bool operator==(const Bindings&) const = default;
};

// Parses a bindings file / YAML text. Every error in the file is collected; the first is
// returned with the count of the others in its message ("... (and 2 more errors)").
[[nodiscard]] Expected<Bindings> load_bindings_file(const std::string& path);
[[nodiscard]] Expected<Bindings> load_bindings_string(const std::string& yaml,
                                                      const std::string& source_name);
// YAML text that load_bindings_string() reads back to an equal Bindings (but `source`).
[[nodiscard]] std::string bindings_to_yaml(const Bindings& bindings);
// The shipped defaults in assets/bindings/ ("gamepad", "keyboard", "one-handed", "switch").
[[nodiscard]] std::string bindings_dir();
[[nodiscard]] Expected<Bindings> load_shipped_bindings(const std::string& name);
[[nodiscard]] std::vector<std::string> shipped_bindings_names();
// A bindings file if `name_or_path` is one, else the shipped bindings of that name.
[[nodiscard]] Expected<Bindings> resolve_bindings(const std::string& name_or_path);

// Whether `control` names a control of `kind` ("leftx", "a", "W", "axis2", "hat0up",
// "lefttrigger+"). Used by the loader and the editor.
[[nodiscard]] bool is_valid_control(DeviceKind kind, const std::string& control);

}  // namespace scs
