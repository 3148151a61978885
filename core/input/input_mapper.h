#pragma once
// Bindings applied to InputFrames, tick by tick: the uniform command every control
// method reads. Stateful only for what needs the previous tick (button edges, the scan
// selection, which device was driving), so a replayed frame stream gives the same
// commands.
//
// Safety (sct-integrated-autonomy §III, adaptive-dof §5): no input gives exactly zero;
// the device that was driving disappearing gives zero on that same tick and a warning;
// a dead-man control, when bound, must be held for any motion.
#include <Eigen/Core>
#include <bitset>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_frame.h"

namespace scs {

// A change of the device a mapper reads, for the log and the UI's banner.
struct InputNotice {
  enum class Kind {
    kLost,      // the driving device disappeared: motion stopped on this tick
    kResumed,   // a device of the kind is back after a loss
    kReplaced,  // another device of the kind took over
  };
  Kind kind = Kind::kLost;
  DeviceKind device = DeviceKind::kGamepad;
  int id = 0;        // the device lost / now read
  std::string text;  // "gamepad 'Pad' (id 3) disconnected: motion stopped"
  bool operator==(const InputNotice&) const = default;
};

struct InputCommand {
  std::int64_t tick = 0;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();         // SCT command, each in [-1, 1]
  Eigen::VectorXd c;                                   // DoF-mode command (m = bindings' c)
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  // direct teleoperation
  std::bitset<kDiscreteActionCount> discrete_held;
  // The discrete action whose control went down this tick (the lowest if several).
  std::optional<DiscreteAction> discrete_pressed;
  std::bitset<kActionCount> held;
  std::bitset<kActionCount> pressed;  // went down this tick
  // Some bound device is connected (the keyboard always is, when bound).
  bool device_connected = false;
  // A dead-man is bound and not held: all motion channels are zero.
  bool deadman_blocked = false;
  int scan_index = -1;  // selected scan item, -1 without a scan binding
  // New this tick: device lost / resumed / replaced.
  std::vector<InputNotice> notices;

  [[nodiscard]] bool is_pressed(Action a) const { return pressed[static_cast<int>(a)]; }
  [[nodiscard]] bool is_held(Action a) const { return held[static_cast<int>(a)]; }
  // No motion on any channel (x, c, rotation, discrete).
  [[nodiscard]] bool motion_zero() const;
};

// Shapes one analog value: dead-zone (rescaled so output starts at 0 at the edge),
// curve, gain, clamp to [-1, 1]. Exposed for tests and the dock's curve preview.
[[nodiscard]] double shape_axis(double raw, double deadzone, const ResponseCurve& curve,
                                double gain);

class InputMapper {
 public:
  explicit InputMapper(Bindings bindings);
  [[nodiscard]] const Bindings& bindings() const { return bindings_; }

  // One tick. Frames must come in tick order.
  [[nodiscard]] InputCommand apply(const InputFrame& frame);

  // The id of the device this mapper reads (the lowest-id connected device of its kind),
  // -1 if none is connected.
  [[nodiscard]] int active_device() const { return active_device_; }

 private:
  [[nodiscard]] double read_axis(const DeviceState& d, const AxisBinding& b) const;
  [[nodiscard]] bool read_digital(const DeviceState* d, const ControlRef& ref) const;

  Bindings bindings_;
  int active_device_ = -1;
  DeviceKind active_kind_ = DeviceKind::kGamepad;
  bool had_device_ = false;
  bool lost_device_ = false;  // the driving device went away (reconnect is reported)
  std::string active_name_;
  std::bitset<kActionCount> held_before_;
  std::bitset<kDiscreteActionCount> discrete_before_;
  bool scan_next_before_ = false;
  int scan_index_ = 0;
};

// Several mappers (one per bound device kind, say gamepad and keyboard together) merged
// into one command: motion channels summed and clamped to [-1, 1], buttons or-ed.
[[nodiscard]] InputCommand merge_commands(const std::vector<InputCommand>& commands,
                                          std::int64_t tick);

}  // namespace scs
