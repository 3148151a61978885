#include "ui/binding_edit.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace scs::ui {

namespace {

constexpr int kXComponents = 3;
constexpr int kCComponents = 2;
constexpr int kRotationComponents = 3;

const char* channel_name(BindingRow::Channel c) {
  switch (c) {
    case BindingRow::Channel::kX:
      return "x";
    case BindingRow::Channel::kC:
      return "c";
    case BindingRow::Channel::kRotation:
      return "rotation";
  }
  return "?";
}

// Bindings or const Bindings: the components of a channel.
template <typename B>
auto& components(B& b, BindingRow::Channel c) {
  switch (c) {
    case BindingRow::Channel::kX:
      break;
    case BindingRow::Channel::kC:
      return b.c;
    case BindingRow::Channel::kRotation:
      return b.rotation;
  }
  return b.x;
}

bool is_axis_row(const BindingRow& row) {
  return row.kind == BindingRow::Kind::kAxisPositive || row.kind == BindingRow::Kind::kAxisNegative;
}

// x and rotation come in threes; c grows to the component bound.
void ensure_component(Bindings& b, const BindingRow& row) {
  std::vector<AxisBinding>& axes = components(b, row.channel);
  std::size_t needed = static_cast<std::size_t>(row.index) + 1;
  if (row.channel == BindingRow::Channel::kX) needed = kXComponents;
  if (row.channel == BindingRow::Channel::kRotation) needed = kRotationComponents;
  if (axes.size() < needed) axes.resize(needed);
}

// A +/- pair with `invert` set reads its controls swapped: make the sides literal.
void normalize_pair(AxisBinding& a) {
  if (a.axis || !a.invert) return;
  std::swap(a.positive, a.negative);
  a.invert = false;
}

// The single digital control a non-axis row holds, or null.
template <typename B>
auto* digital_slot(B& b, const BindingRow& row) {
  decltype(&b.deadman) slot = nullptr;
  switch (row.kind) {
    case BindingRow::Kind::kDiscrete:
      slot = &b.discrete[static_cast<std::size_t>(row.index)];
      break;
    case BindingRow::Kind::kAction:
      slot = &b.actions[static_cast<std::size_t>(row.index)];
      break;
    case BindingRow::Kind::kDeadman:
      slot = &b.deadman;
      break;
    default:
      break;
  }
  return slot;
}

// The raw control of a row ("W", "leftx"), empty if unbound.
std::string raw_control(const Bindings& b, const BindingRow& row, bool* inverted_axis = nullptr) {
  if (inverted_axis != nullptr) *inverted_axis = false;
  if (is_axis_row(row)) {
    const std::vector<AxisBinding>& axes = components(b, row.channel);
    if (static_cast<std::size_t>(row.index) >= axes.size()) return {};
    const AxisBinding& a = axes[static_cast<std::size_t>(row.index)];
    if (a.axis) {
      if (inverted_axis != nullptr) *inverted_axis = a.invert;
      return a.axis->control;
    }
    // With `invert` the negative control gives +1.
    const bool plus = (row.kind == BindingRow::Kind::kAxisPositive) != a.invert;
    const std::optional<ControlRef>& side = plus ? a.positive : a.negative;
    return side ? side->control : std::string();
  }
  switch (row.kind) {
    case BindingRow::Kind::kScanNext:
      return b.scan ? b.scan->next.control : std::string();
    case BindingRow::Kind::kScanAct:
      return b.scan ? b.scan->act.control : std::string();
    default: {
      const std::optional<ControlRef>* slot = digital_slot(b, row);
      return slot != nullptr && *slot ? (*slot)->control : std::string();
    }
  }
}

std::string kind_text(DeviceKind kind) { return device_kind_name(kind); }

}  // namespace

// --- capture ---------------------------------------------------------------------------

void ControlCapture::start(DeviceKind kind, const InputFrame& frame) {
  kind_ = kind;
  active_ = true;
  baselines_.clear();
  for (const DeviceState& d : frame.devices) {
    if (d.kind != kind) continue;
    baselines_.push_back({d.id, d.axes, d.buttons, d.keys});
  }
}

ControlCapture::Baseline* ControlCapture::baseline(int id) {
  for (Baseline& b : baselines_) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

std::optional<CapturedControl> ControlCapture::update(const InputFrame& frame) {
  if (!active_) return std::nullopt;
  for (const DeviceState& d : frame.devices) {
    if (d.kind != kind_) continue;
    Baseline* base = baseline(d.id);
    if (base == nullptr) {
      // Plugged in during the capture: what it reads now is its rest state.
      baselines_.push_back({d.id, d.axes, d.buttons, d.keys});
      continue;
    }
    std::optional<CapturedControl> found;
    for (const std::string& key : d.keys) {
      if (!std::binary_search(base->keys_before.begin(), base->keys_before.end(), key)) {
        found = CapturedControl{d.id, d.name, key, false, 1};
        break;
      }
    }
    for (std::size_t i = 0; !found && i < d.buttons.size(); ++i) {
      const bool was_down = i < base->buttons_before.size() && base->buttons_before[i] != 0;
      if (d.buttons[i] != 0 && !was_down) {
        found = CapturedControl{d.id, d.name, button_name(d, static_cast<int>(i)), false, 1};
      }
    }
    for (std::size_t i = 0; !found && i < d.axes.size(); ++i) {
      if (i >= base->axes_at_start.size()) base->axes_at_start.push_back(d.axes[i]);
      const double moved = static_cast<double>(d.axes[i]) - base->axes_at_start[i];
      if (std::isfinite(moved) && std::abs(moved) > kAxisThreshold) {
        found = CapturedControl{d.id, d.name, axis_name(d, static_cast<int>(i)), true,
                                moved > 0 ? 1 : -1};
      }
    }
    base->keys_before = d.keys;
    base->buttons_before = d.buttons;
    if (found) {
      active_ = false;
      return found;
    }
  }
  return std::nullopt;
}

std::string button_name(const DeviceState& device, int index) {
  if (device.kind == DeviceKind::kGamepad && index >= 0 && index < kGamepadButtonCount) {
    return kGamepadButtonNames[index];
  }
  const int raw = static_cast<int>(device.buttons.size()) - 4 * device.hats;
  if (index < raw || device.hats <= 0) return "button" + std::to_string(index);
  static constexpr const char* kHatDirections[] = {"up", "right", "down", "left"};
  const int hat = (index - raw) / 4;
  return "hat" + std::to_string(hat) + kHatDirections[(index - raw) % 4];
}

std::string axis_name(const DeviceState& device, int index) {
  if (device.kind == DeviceKind::kGamepad && index >= 0 && index < kGamepadAxisCount) {
    return kGamepadAxisNames[index];
  }
  return "axis" + std::to_string(index);
}

// --- rows ------------------------------------------------------------------------------

std::vector<BindingRow> binding_rows(const Bindings& b) {
  std::vector<BindingRow> rows;
  const auto add_axes = [&](BindingRow::Channel channel, int n) {
    for (int i = 0; i < n; ++i) {
      const std::string base = channel_name(channel) + std::to_string(i + 1);
      rows.push_back({BindingRow::Kind::kAxisPositive, channel, i, base + " +"});
      rows.push_back({BindingRow::Kind::kAxisNegative, channel, i, base + " -"});
    }
  };
  add_axes(BindingRow::Channel::kX, kXComponents);
  add_axes(BindingRow::Channel::kC, kCComponents);
  add_axes(BindingRow::Channel::kRotation, kRotationComponents);
  for (int i = 0; i < kDiscreteActionCount; ++i) {
    rows.push_back(
        {BindingRow::Kind::kDiscrete, BindingRow::Channel::kX, i,
         std::string("discrete ") + discrete_action_name(static_cast<DiscreteAction>(i))});
  }
  for (int i = 0; i < kActionCount; ++i) {
    rows.push_back({BindingRow::Kind::kAction, BindingRow::Channel::kX, i,
                    action_name(static_cast<Action>(i))});
  }
  rows.push_back({BindingRow::Kind::kDeadman, BindingRow::Channel::kX, 0, "deadman"});
  if (b.scan) {
    rows.push_back({BindingRow::Kind::kScanNext, BindingRow::Channel::kX, 0, "scan next"});
    rows.push_back({BindingRow::Kind::kScanAct, BindingRow::Channel::kX, 0, "scan act"});
  }
  return rows;
}

std::string row_control(const Bindings& b, const BindingRow& row) {
  bool inverted = false;
  const std::string control = raw_control(b, row, &inverted);
  if (control.empty()) return {};
  if (is_axis_row(row)) {
    const AxisBinding& a = components(b, row.channel)[static_cast<std::size_t>(row.index)];
    if (a.axis) return control + (inverted ? " (axis, inverted)" : " (axis)");
  }
  return control;
}

std::string assign_control(Bindings& b, const BindingRow& row, const CapturedControl& control) {
  const std::string kind = kind_text(b.device);
  if (is_axis_row(row) && control.analog) {
    if (!is_valid_control(b.device, control.control)) {
      return "'" + control.control + "' is not an axis of a " + kind;
    }
    ensure_component(b, row);
    AxisBinding& a = components(b, row.channel)[static_cast<std::size_t>(row.index)];
    a.axis = ControlRef{control.control};
    a.positive.reset();
    a.negative.reset();
    // The way the user moved it is the row's direction.
    const bool plus_row = row.kind == BindingRow::Kind::kAxisPositive;
    a.invert = plus_row ? control.direction < 0 : control.direction > 0;
    return {};
  }
  std::string name = control.control;
  if (control.analog) name += control.direction > 0 ? "+" : "-";  // past half way
  if (!is_valid_control(b.device, name)) {
    return "'" + name + "' is not a " + kind + " control";
  }
  if (is_axis_row(row)) {
    ensure_component(b, row);
    AxisBinding& a = components(b, row.channel)[static_cast<std::size_t>(row.index)];
    if (a.axis) {
      // From an axis to a pair of buttons: the other side starts unbound.
      a.axis.reset();
      a.invert = false;
    }
    normalize_pair(a);
    (row.kind == BindingRow::Kind::kAxisPositive ? a.positive : a.negative) = ControlRef{name};
    return {};
  }
  switch (row.kind) {
    case BindingRow::Kind::kScanNext:
      if (!b.scan) return "these bindings do not scan";
      b.scan->next = ControlRef{name};
      return {};
    case BindingRow::Kind::kScanAct:
      if (!b.scan) return "these bindings do not scan";
      b.scan->act = ControlRef{name};
      return {};
    default:
      break;
  }
  if (std::optional<ControlRef>* slot = digital_slot(b, row)) *slot = ControlRef{name};
  return {};
}

void clear_control(Bindings& b, const BindingRow& row) {
  if (is_axis_row(row)) {
    std::vector<AxisBinding>& axes = components(b, row.channel);
    if (static_cast<std::size_t>(row.index) >= axes.size()) return;
    AxisBinding& a = axes[static_cast<std::size_t>(row.index)];
    if (a.axis) {
      a.axis.reset();
      a.invert = false;
      return;
    }
    normalize_pair(a);
    (row.kind == BindingRow::Kind::kAxisPositive ? a.positive : a.negative).reset();
    return;
  }
  // The scan switches are required by a scanning layout: they can be remapped, not cleared.
  if (std::optional<ControlRef>* slot = digital_slot(b, row)) slot->reset();
}

std::vector<std::string> rows_using(const Bindings& b, const std::string& control,
                                    const BindingRow& except) {
  std::vector<std::string> labels;
  if (control.empty()) return labels;
  for (const BindingRow& row : binding_rows(b)) {
    if (row.label == except.label) continue;
    if (raw_control(b, row) == control) labels.push_back(row.label);
  }
  return labels;
}

}  // namespace scs::ui
