#pragma once
// The logic of the Input dock's binding editor, without widgets so tests drive it with
// plain InputFrames: the rows of the table (one per bindable channel of a Bindings), what
// a captured control does to a row, and the capture itself ("press a button, key or move
// an axis").
#include <optional>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_frame.h"

namespace scs::ui {

// A control that became active during a capture.
struct CapturedControl {
  int device_id = 0;
  std::string device_name;
  std::string control;  // "a", "W", "hat0up" for digital ones; "leftx", "axis2" for axes
  bool analog = false;
  // Analog only: the way the axis moved, +1 or -1.
  int direction = 1;
};

// Watches the frames after start(): the first control of a device of the kind that goes
// down (button, key, hat) or moves more than `threshold` away from where it was when the
// capture started (or when the device first appeared) is the captured one.
class ControlCapture {
 public:
  static constexpr double kAxisThreshold = 0.5;

  // What is held at start does not count until released and pressed again.
  void start(DeviceKind kind, const InputFrame& frame);
  void cancel() { active_ = false; }
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] DeviceKind kind() const { return kind_; }
  // The captured control, which also ends the capture; nullopt while none yet.
  std::optional<CapturedControl> update(const InputFrame& frame);

 private:
  struct Baseline {
    int id = 0;
    std::vector<float> axes_at_start;
    std::vector<std::uint8_t> buttons_before;
    std::vector<std::string> keys_before;  // sorted
  };
  Baseline* baseline(int id);

  bool active_ = false;
  DeviceKind kind_ = DeviceKind::kKeyboard;
  std::vector<Baseline> baselines_;
};

// The name of button `index` of `device` ("a", "button3", "hat0left").
[[nodiscard]] std::string button_name(const DeviceState& device, int index);
// The name of axis `index` ("leftx", "axis2").
[[nodiscard]] std::string axis_name(const DeviceState& device, int index);

// One row of the editor table.
struct BindingRow {
  enum class Kind {
    kAxisPositive,  // x / c / rotation component, the control that gives +1
    kAxisNegative,  // ... -1
    kDiscrete,
    kAction,
    kDeadman,
    kScanNext,
    kScanAct,
  };
  enum class Channel { kX, kC, kRotation };
  Kind kind = Kind::kAction;
  Channel channel = Channel::kX;  // axis rows
  int index = 0;                  // component, DiscreteAction or Action
  std::string label;              // "x1 +", "c2 -", "rotation3 +", "discrete +x", "pause"
};

// Every row of `b`: x1..x3, c1..c2, rotation1..3 (each + and -), the six discrete
// actions, the nine actions, the dead-man, and the scan switches if it scans.
[[nodiscard]] std::vector<BindingRow> binding_rows(const Bindings& b);
// What the row is bound to now ("W", "leftx", "lefty (inverted)"); empty if nothing.
[[nodiscard]] std::string row_control(const Bindings& b, const BindingRow& row);
// Binds the row to the captured control. Axis rows take an axis as the axis of the
// component (inverted if it moved against the row's sign) and a digital control as the
// row's side of a +/- pair; other rows take digital controls, an axis as "<axis>+" or
// "<axis>-" (past half way, the way it moved). Returns the error, empty if bound.
[[nodiscard]] std::string assign_control(Bindings& b, const BindingRow& row,
                                         const CapturedControl& control);
// Unbinds the row (the other side of a +/- pair stays).
void clear_control(Bindings& b, const BindingRow& row);
// Labels of the other rows bound to `control` (to warn about double use).
[[nodiscard]] std::vector<std::string> rows_using(const Bindings& b, const std::string& control,
                                                  const BindingRow& except);

}  // namespace scs::ui
