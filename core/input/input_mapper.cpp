#include "core/input/input_mapper.h"

#include <algorithm>
#include <cmath>

namespace scs {
namespace {

double clamp1(double v) { return std::clamp(v, -1.0, 1.0); }

std::string describe(const DeviceState& d) {
  return std::string(device_kind_name(d.kind)) + " '" + d.name + "' (id " + std::to_string(d.id) +
         ")";
}

}  // namespace

bool InputCommand::motion_zero() const {
  return x.isZero(0.0) && (c.size() == 0 || c.isZero(0.0)) && rotation.isZero(0.0) &&
         discrete_held.none();
}

double shape_axis(double raw, double deadzone, const ResponseCurve& curve, double gain) {
  if (!std::isfinite(raw)) return 0.0;  // a broken driver value never moves the robot
  const double a = std::min(std::abs(raw), 1.0);
  if (a <= deadzone) return 0.0;
  // Rescaled so the output starts at 0 at the dead-zone's edge and reaches 1 at full scale.
  double v = (a - deadzone) / (1.0 - deadzone);
  switch (curve.kind) {
    case ResponseCurve::Kind::kLinear:
      break;
    case ResponseCurve::Kind::kPower:
      v = std::pow(v, curve.exponent);
      break;
    case ResponseCurve::Kind::kExpo:
      v = (1.0 - curve.expo) * v + curve.expo * v * v * v;
      break;
  }
  return clamp1(std::copysign(v * gain, raw));
}

InputMapper::InputMapper(Bindings bindings) : bindings_(std::move(bindings)) {}

bool InputMapper::read_digital(const DeviceState* d, const ControlRef& ref) const {
  if (d == nullptr) return false;
  const std::string& name = ref.control;
  if (d->kind == DeviceKind::kKeyboard) {
    return std::binary_search(d->keys.begin(), d->keys.end(), name);
  }
  // "lefttrigger+" / "axis2-": the axis past half way.
  if (name.size() > 1 && (name.back() == '+' || name.back() == '-')) {
    const std::string_view axis_name(name.data(), name.size() - 1);
    const int i = d->kind == DeviceKind::kGamepad ? gamepad_axis_index(axis_name)
                                                  : joystick_axis_index(axis_name);
    if (i >= 0) {
      if (static_cast<std::size_t>(i) >= d->axes.size()) return false;
      const float v = d->axes[static_cast<std::size_t>(i)];
      return name.back() == '+' ? v > 0.5f : v < -0.5f;
    }
  }
  const int raw_buttons = static_cast<int>(d->buttons.size()) - 4 * d->hats;
  const int i = d->kind == DeviceKind::kGamepad ? gamepad_button_index(name)
                                                : joystick_button_index(name, raw_buttons);
  return i >= 0 && static_cast<std::size_t>(i) < d->buttons.size() &&
         d->buttons[static_cast<std::size_t>(i)] != 0;
}

double InputMapper::read_axis(const DeviceState& d, const AxisBinding& b) const {
  if (b.axis) {
    const int i = d.kind == DeviceKind::kGamepad ? gamepad_axis_index(b.axis->control)
                                                 : joystick_axis_index(b.axis->control);
    if (i < 0 || static_cast<std::size_t>(i) >= d.axes.size()) return 0.0;
    double raw = d.axes[static_cast<std::size_t>(i)];
    if (b.invert) raw = -raw;
    return shape_axis(raw, b.deadzone.value_or(bindings_.deadzone),
                      b.curve.value_or(bindings_.curve), b.gain.value_or(bindings_.gain));
  }
  // A pair of digital controls: full scale, no dead-zone or curve (they are 0 or 1).
  double v = 0.0;
  if (b.positive && read_digital(&d, *b.positive)) v += 1.0;
  if (b.negative && read_digital(&d, *b.negative)) v -= 1.0;
  if (b.invert) v = -v;
  return clamp1(v * b.gain.value_or(1.0));
}

InputCommand InputMapper::apply(const InputFrame& frame) {
  InputCommand cmd;
  cmd.tick = frame.tick;
  cmd.c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(bindings_.c.size()));

  const DeviceState* d = frame.first(bindings_.device);
  const int id = d != nullptr ? d->id : -1;
  if (id != active_device_) {
    // The device that was driving is gone: this tick's command is zero (it reads nothing),
    // and the user is told at once.
    if (had_device_ && d == nullptr) {
      cmd.notices.push_back({InputNotice::Kind::kLost, bindings_.device, active_device_,
                             active_name_ + " disconnected: motion stopped"});
    } else if (d != nullptr && !had_device_ && lost_device_) {
      cmd.notices.push_back({InputNotice::Kind::kResumed, d->kind, d->id,
                             describe(*d) + " connected: input resumed"});
    } else if (d != nullptr && had_device_) {
      cmd.notices.push_back({InputNotice::Kind::kReplaced, d->kind, d->id,
                             active_name_ + " replaced by " + describe(*d)});
    }
    if (had_device_ && d == nullptr) lost_device_ = true;
    // Edges restart with the new device: what a re-plugged pad holds now is not a fresh
    // press. (Keys are events: a key down in the keyboard's first frame was pressed.)
    held_before_.reset();
    discrete_before_.reset();
    scan_next_before_ = false;
    if (d != nullptr && d->kind != DeviceKind::kKeyboard) {
      for (int a = 0; a < kActionCount; ++a) {
        const auto& ref = bindings_.actions[static_cast<std::size_t>(a)];
        if (ref) held_before_[static_cast<std::size_t>(a)] = read_digital(d, *ref);
      }
    }
    active_device_ = id;
    had_device_ = d != nullptr;
    active_name_ = d != nullptr ? describe(*d) : std::string();
  }
  cmd.device_connected = d != nullptr;
  cmd.scan_index = bindings_.scan ? scan_index_ : -1;
  if (d == nullptr) return cmd;
  if (frame.edges_reset) {
    // Ticks resume after a pause: what is held now was seen (and acted on) while paused.
    for (int a = 0; a < kActionCount; ++a) {
      const auto& ref = bindings_.actions[static_cast<std::size_t>(a)];
      held_before_[static_cast<std::size_t>(a)] = ref && read_digital(d, *ref);
    }
    for (int a = 0; a < kDiscreteActionCount; ++a) {
      const auto& ref = bindings_.discrete[static_cast<std::size_t>(a)];
      discrete_before_[static_cast<std::size_t>(a)] = ref && read_digital(d, *ref);
    }
    if (bindings_.scan) scan_next_before_ = read_digital(d, bindings_.scan->next);
  }

  // Actions and discrete moves: held now, pressed = went down this tick.
  for (int a = 0; a < kActionCount; ++a) {
    const auto& ref = bindings_.actions[static_cast<std::size_t>(a)];
    if (ref && read_digital(d, *ref)) cmd.held[static_cast<std::size_t>(a)] = true;
  }
  const bool blocked = bindings_.deadman && !read_digital(d, *bindings_.deadman);
  cmd.deadman_blocked = blocked;
  if (!blocked) {
    for (std::size_t i = 0; i < bindings_.x.size(); ++i) {
      cmd.x[static_cast<Eigen::Index>(i)] = read_axis(*d, bindings_.x[i]);
    }
    for (std::size_t i = 0; i < bindings_.c.size(); ++i) {
      cmd.c[static_cast<Eigen::Index>(i)] = read_axis(*d, bindings_.c[i]);
    }
    for (std::size_t i = 0; i < bindings_.rotation.size(); ++i) {
      cmd.rotation[static_cast<Eigen::Index>(i)] = read_axis(*d, bindings_.rotation[i]);
    }
    for (int a = 0; a < kDiscreteActionCount; ++a) {
      const auto& ref = bindings_.discrete[static_cast<std::size_t>(a)];
      if (ref && read_digital(d, *ref)) cmd.discrete_held[static_cast<std::size_t>(a)] = true;
    }
  }

  if (bindings_.scan) {
    // Scanning (one or two switches): `next` steps the selection, holding `act` performs it.
    const ScanBinding& scan = *bindings_.scan;
    const bool next = read_digital(d, scan.next);
    if (next && !scan_next_before_) {
      scan_index_ = (scan_index_ + 1) % static_cast<int>(scan.items.size());
    }
    scan_next_before_ = next;
    cmd.scan_index = scan_index_;
    if (read_digital(d, scan.act)) {
      const std::string& item = scan.items[static_cast<std::size_t>(scan_index_)];
      if (const std::optional<Action> a = action_from_name(item)) {
        cmd.held[static_cast<std::size_t>(*a)] = true;
      } else if (!blocked) {
        const double sign = item[0] == '+' ? 1.0 : -1.0;
        if (item[1] == 'c') {
          const auto k = static_cast<Eigen::Index>(item[2] - '1');
          if (k < cmd.c.size()) cmd.c[k] = clamp1(cmd.c[k] + sign);
        } else {
          const auto k = static_cast<Eigen::Index>(item[1] - 'x');
          cmd.x[k] = clamp1(cmd.x[k] + sign);
          if (k < cmd.c.size()) cmd.c[k] = clamp1(cmd.c[k] + sign);
        }
      }
    }
  }

  cmd.pressed = cmd.held & ~held_before_;
  held_before_ = cmd.held;
  const std::bitset<kDiscreteActionCount> went_down = cmd.discrete_held & ~discrete_before_;
  discrete_before_ = cmd.discrete_held;
  for (int a = 0; a < kDiscreteActionCount; ++a) {
    if (went_down[static_cast<std::size_t>(a)]) {
      cmd.discrete_pressed = static_cast<DiscreteAction>(a);
      break;
    }
  }
  return cmd;
}

InputCommand merge_commands(const std::vector<InputCommand>& commands, std::int64_t tick) {
  InputCommand out;
  out.tick = tick;
  Eigen::Index m = 0;
  for (const InputCommand& c : commands) m = std::max(m, c.c.size());
  out.c = Eigen::VectorXd::Zero(m);
  for (const InputCommand& c : commands) {
    out.x += c.x;
    out.c.head(c.c.size()) += c.c;
    out.rotation += c.rotation;
    out.discrete_held |= c.discrete_held;
    if (!out.discrete_pressed) out.discrete_pressed = c.discrete_pressed;
    out.held |= c.held;
    out.pressed |= c.pressed;
    out.device_connected = out.device_connected || c.device_connected;
    out.deadman_blocked = out.deadman_blocked || c.deadman_blocked;
    if (out.scan_index < 0) out.scan_index = c.scan_index;
    out.notices.insert(out.notices.end(), c.notices.begin(), c.notices.end());
  }
  out.x = out.x.cwiseMax(-1.0).cwiseMin(1.0);
  out.c = out.c.cwiseMax(-1.0).cwiseMin(1.0);
  out.rotation = out.rotation.cwiseMax(-1.0).cwiseMin(1.0);
  return out;
}

}  // namespace scs
