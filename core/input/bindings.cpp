#include "core/input/bindings.h"

#include <algorithm>
#include <filesystem>
#include <functional>

#include "core/common/shipped_files.h"
#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"

namespace scs {
namespace {

constexpr const char* kActionNames[kActionCount] = {
    "gripper_open",      "gripper_close",   "next_mode", "previous_mode", "accept_dof",
    "cardinal_fallback", "autonomy_toggle", "pause",     "abort"};
constexpr const char* kDiscreteNames[kDiscreteActionCount] = {"+x", "-x", "+y", "-y", "+z", "-z"};

// The analog axis a control names for `kind`, or false.
bool is_analog(DeviceKind kind, const std::string& control) {
  switch (kind) {
    case DeviceKind::kGamepad:
      return gamepad_axis_index(control) >= 0;
    case DeviceKind::kJoystick:
      return joystick_axis_index(control) >= 0;
    case DeviceKind::kKeyboard:
      return false;
  }
  return false;
}

bool is_digital(DeviceKind kind, const std::string& control) {
  if (control.size() > 1 && (control.back() == '+' || control.back() == '-') &&
      is_analog(kind, control.substr(0, control.size() - 1))) {
    return true;  // "lefttrigger+": the axis past half way
  }
  switch (kind) {
    case DeviceKind::kGamepad:
      return gamepad_button_index(control) >= 0;
    case DeviceKind::kJoystick:
      return joystick_button_index(control, 0) >= 0;
    case DeviceKind::kKeyboard:
      return !canonical_key_name(control).empty();
  }
  return false;
}

std::string control_examples(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kGamepad:
      return "gamepad controls are axes leftx lefty rightx righty lefttrigger righttrigger, "
             "buttons a b x y back guide start leftstick rightstick leftshoulder "
             "rightshoulder dpup dpdown dpleft dpright misc1 paddle1-4 touchpad, or an axis "
             "with + or - (past half way)";
    case DeviceKind::kJoystick:
      return "joystick controls are axis<N>, button<N>, hat<N>up|right|down|left, or an axis "
             "with + or -";
    case DeviceKind::kKeyboard:
      return "keyboard controls are SDL key names such as W, Space, Left Shift, Up, Keypad 8";
  }
  return {};
}

// Reads one bindings file, collecting every error instead of stopping at the first.
class Parser {
 public:
  Parser(const YamlReader& r, std::vector<Diagnostic>& errors) : r_(r), errors_(errors) {}

  // Runs `f`, turning its YamlError into a collected error.
  void guarded(const std::function<void()>& f) {
    try {
      f();
    } catch (const YamlError& e) {
      errors_.push_back(e.diagnostic);
    }
  }

  Bindings parse(const YAML::Node& root) {
    Bindings b;
    r_.expect_map(root, "");
    for (Diagnostic& d : r_.key_errors(root, "",
                                       {"name", "device", "deadzone", "curve", "gain", "deadman",
                                        "x", "c", "rotation", "discrete", "actions", "scan"})) {
      errors_.push_back(std::move(d));
    }
    guarded([&] { b.name = r_.string(r_.require(root, "name", ""), "name"); });
    bool have_device = false;
    guarded([&] {
      const YAML::Node node = r_.require(root, "device", "");
      const std::string s = r_.string(node, "device");
      const std::optional<DeviceKind> k = device_kind_from_name(s);
      if (!k)
        r_.fail(node, "unknown device '" + s + "'; expected gamepad, joystick or keyboard",
                "device");
      b.device = *k;
      have_device = true;
    });
    // Without a known device the controls cannot be checked: one error is enough.
    if (!have_device) return b;
    kind_ = b.device;

    if (root["deadzone"]) guarded([&] { b.deadzone = deadzone(root["deadzone"], "deadzone"); });
    if (root["curve"]) guarded([&] { b.curve = curve(root["curve"], "curve"); });
    if (root["gain"]) guarded([&] { b.gain = r_.positive(root["gain"], "gain", "gain"); });
    if (root["deadman"]) guarded([&] { b.deadman = digital(root["deadman"], "deadman"); });
    if (root["x"]) b.x = axes(root["x"], "x", {3});
    if (root["c"]) b.c = axes(root["c"], "c", {1, 2});
    if (root["rotation"]) b.rotation = axes(root["rotation"], "rotation", {3});
    if (root["discrete"]) named(root["discrete"], "discrete", kDiscreteNames, b.discrete);
    if (root["actions"]) named(root["actions"], "actions", kActionNames, b.actions);
    if (root["scan"]) guarded([&] { b.scan = scan(root["scan"], "scan"); });
    return b;
  }

 private:
  double deadzone(const YAML::Node& node, const std::string& path) {
    const double d = r_.number(node, path);
    if (d < 0.0 || d > 0.95) r_.fail(node, "dead-zone must lie in [0, 0.95]", path);
    return d;
  }

  ResponseCurve curve(const YAML::Node& node, const std::string& path) {
    r_.expect_map(node, path);
    r_.check_keys(node, path, {"type", "exponent", "expo"});
    ResponseCurve c;
    const YAML::Node type = r_.require(node, "type", path);
    const std::string t = r_.string(type, YamlReader::join(path, "type"));
    if (t == "linear") {
      c.kind = ResponseCurve::Kind::kLinear;
    } else if (t == "power") {
      c.kind = ResponseCurve::Kind::kPower;
    } else if (t == "expo") {
      c.kind = ResponseCurve::Kind::kExpo;
    } else {
      r_.fail(type, "unknown curve type '" + t + "'; expected linear, power or expo",
              YamlReader::join(path, "type"));
    }
    if (node["exponent"]) {
      if (c.kind != ResponseCurve::Kind::kPower) {
        r_.fail(node["exponent"], "'exponent' is for curves of type power",
                YamlReader::join(path, "exponent"));
      }
      c.exponent = r_.number(node["exponent"], YamlReader::join(path, "exponent"));
      if (c.exponent < 1.0 || c.exponent > 5.0) {
        r_.fail(node["exponent"], "exponent must lie in [1, 5]",
                YamlReader::join(path, "exponent"));
      }
    }
    if (node["expo"]) {
      if (c.kind != ResponseCurve::Kind::kExpo) {
        r_.fail(node["expo"], "'expo' is for curves of type expo", YamlReader::join(path, "expo"));
      }
      c.expo = r_.number(node["expo"], YamlReader::join(path, "expo"));
      if (c.expo < 0.0 || c.expo > 1.0) {
        r_.fail(node["expo"], "expo must lie in [0, 1]", YamlReader::join(path, "expo"));
      }
    }
    return c;
  }

  ControlRef control(const YAML::Node& node, const std::string& path, bool analog) {
    std::string s = r_.string(node, path);
    if (kind_ == DeviceKind::kKeyboard) {
      if (analog) {
        r_.fail(node, "a keyboard has no analog axes; bind a pair of keys with positive/negative",
                path);
      }
      const std::string key = canonical_key_name(s);
      if (key.empty()) r_.fail(node, "unknown key '" + s + "'; " + control_examples(kind_), path);
      return {key};
    }
    if (analog ? !is_analog(kind_, s) : !is_digital(kind_, s)) {
      std::string what = analog ? "not an axis" : "not a button";
      if (!analog && is_analog(kind_, s)) what = "an axis, not a button (add + or -)";
      if (analog && is_digital(kind_, s)) what = "a button, not an axis (use positive/negative)";
      r_.fail(node,
              "'" + s + "' is " + what + " of a " + device_kind_name(kind_) + "; " +
                  control_examples(kind_),
              path);
    }
    return {s};
  }

  ControlRef digital(const YAML::Node& node, const std::string& path) {
    return control(node, path, false);
  }

  AxisBinding axis(const YAML::Node& node, const std::string& path) {
    AxisBinding a;
    if (node.IsNull()) return a;  // an unbound component: always 0
    if (node.IsScalar()) {        // shorthand: "leftx"
      a.axis = control(node, path, true);
      return a;
    }
    r_.expect_map(node, path);
    r_.check_keys(node, path,
                  {"axis", "positive", "negative", "invert", "deadzone", "gain", "curve"});
    const bool has_axis = static_cast<bool>(node["axis"]);
    const bool has_pair = node["positive"] || node["negative"];
    if (has_axis == has_pair) {
      r_.fail(node, "give either 'axis' or 'positive'/'negative'", path);
    }
    if (has_axis) a.axis = control(node["axis"], YamlReader::join(path, "axis"), true);
    if (node["positive"])
      a.positive = digital(node["positive"], YamlReader::join(path, "positive"));
    if (node["negative"])
      a.negative = digital(node["negative"], YamlReader::join(path, "negative"));
    if (node["invert"]) a.invert = r_.boolean(node["invert"], YamlReader::join(path, "invert"));
    if (node["deadzone"])
      a.deadzone = deadzone(node["deadzone"], YamlReader::join(path, "deadzone"));
    if (node["gain"]) {
      a.gain = r_.positive(node["gain"], YamlReader::join(path, "gain"), "gain");
    }
    if (node["curve"]) a.curve = curve(node["curve"], YamlReader::join(path, "curve"));
    return a;
  }

  std::vector<AxisBinding> axes(const YAML::Node& node, const std::string& path,
                                std::initializer_list<std::size_t> sizes) {
    std::vector<AxisBinding> out;
    guarded([&] {
      if (!node.IsSequence()) {
        r_.fail(node, std::string("expected a list, got ") + YamlReader::kind_name(node), path);
      }
      if (std::find(sizes.begin(), sizes.end(), node.size()) == sizes.end()) {
        std::string allowed;
        for (std::size_t s : sizes) allowed += (allowed.empty() ? "" : " or ") + std::to_string(s);
        r_.fail(node, "expected " + allowed + " entries, got " + std::to_string(node.size()), path);
      }
      for (std::size_t i = 0; i < node.size(); ++i) {
        guarded([&] { out.push_back(axis(node[i], YamlReader::index(path, i))); });
      }
    });
    return out;
  }

  template <std::size_t N>
  void named(const YAML::Node& node, const std::string& path, const char* const (&names)[N],
             std::array<std::optional<ControlRef>, N>& out) {
    guarded([&] {
      r_.expect_map(node, path);
      std::vector<const char*> allowed(std::begin(names), std::end(names));
      for (Diagnostic& d : key_errors_any(node, path, names)) errors_.push_back(std::move(d));
      for (std::size_t i = 0; i < N; ++i) {
        if (node[names[i]]) {
          guarded([&] { out[i] = digital(node[names[i]], YamlReader::join(path, names[i])); });
        }
      }
    });
  }

  template <std::size_t N>
  std::vector<Diagnostic> key_errors_any(const YAML::Node& node, const std::string& path,
                                         const char* const (&names)[N]) {
    // key_errors takes an initializer_list; the arrays here have fixed sizes.
    if constexpr (N == kActionCount) {
      return r_.key_errors(node, path,
                           {names[0], names[1], names[2], names[3], names[4], names[5], names[6],
                            names[7], names[8]});
    } else {
      static_assert(N == kDiscreteActionCount);
      return r_.key_errors(node, path,
                           {names[0], names[1], names[2], names[3], names[4], names[5]});
    }
  }

  ScanBinding scan(const YAML::Node& node, const std::string& path) {
    r_.expect_map(node, path);
    r_.check_keys(node, path, {"next", "act", "items"});
    ScanBinding s;
    s.next = digital(r_.require(node, "next", path), YamlReader::join(path, "next"));
    s.act = digital(r_.require(node, "act", path), YamlReader::join(path, "act"));
    const YAML::Node items = r_.require(node, "items", path);
    s.items = r_.strings(items, YamlReader::join(path, "items"));
    if (s.items.empty()) r_.fail(items, "needs at least one item", YamlReader::join(path, "items"));
    static constexpr const char* kMotion[] = {"+x", "-x",  "+y",  "-y",  "+z",
                                              "-z", "+c1", "-c1", "+c2", "-c2"};
    for (std::size_t i = 0; i < s.items.size(); ++i) {
      const std::string& item = s.items[i];
      const bool motion =
          std::find(std::begin(kMotion), std::end(kMotion), item) != std::end(kMotion);
      if (!motion && !action_from_name(item)) {
        r_.fail(items[i],
                "unknown scan item '" + item +
                    "'; expected +x -x +y -y +z -z +c1 -c1 +c2 -c2 or "
                    "an action name (gripper_open, ...)",
                YamlReader::index(YamlReader::join(path, "items"), i));
      }
    }
    return s;
  }

  const YamlReader& r_;
  std::vector<Diagnostic>& errors_;
  DeviceKind kind_ = DeviceKind::kGamepad;
};

Expected<Bindings> parse_bindings(const YAML::Node& root, const std::string& source_name) {
  std::vector<Diagnostic> errors;
  Bindings b;
  const YamlReader reader(source_name);
  try {
    Parser parser(reader, errors);
    b = parser.parse(root);
  } catch (const YamlError& e) {
    errors.push_back(e.diagnostic);
  } catch (const YAML::Exception& e) {
    errors.push_back(Diagnostic{source_name, 0, 0, std::string("cannot read: ") + e.what(), ""});
  }
  if (!errors.empty()) {
    std::stable_sort(errors.begin(), errors.end(), [](const Diagnostic& l, const Diagnostic& r) {
      return std::tie(l.line, l.column) < std::tie(r.line, r.column);
    });
    Diagnostic first = errors.front();
    if (errors.size() > 1) {
      first.message += " (and " + std::to_string(errors.size() - 1) + " more error" +
                       (errors.size() > 2 ? "s" : "") + ")";
    }
    return first;
  }
  b.source = source_name;
  return b;
}

// --- writing -------------------------------------------------------------------------------

void emit_curve(YAML::Emitter& out, const ResponseCurve& c) {
  out << YAML::Flow << YAML::BeginMap;
  switch (c.kind) {
    case ResponseCurve::Kind::kLinear:
      out << YAML::Key << "type" << YAML::Value << "linear";
      break;
    case ResponseCurve::Kind::kPower:
      out << YAML::Key << "type" << YAML::Value << "power" << YAML::Key << "exponent" << YAML::Value
          << c.exponent;
      break;
    case ResponseCurve::Kind::kExpo:
      out << YAML::Key << "type" << YAML::Value << "expo" << YAML::Key << "expo" << YAML::Value
          << c.expo;
      break;
  }
  out << YAML::EndMap;
}

void emit_axes(YAML::Emitter& out, const char* key, const std::vector<AxisBinding>& axes) {
  if (axes.empty()) return;
  out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (const AxisBinding& a : axes) {
    if (!a.axis && !a.positive && !a.negative) {
      out << YAML::Null;
      continue;
    }
    out << YAML::Flow << YAML::BeginMap;
    if (a.axis) out << YAML::Key << "axis" << YAML::Value << a.axis->control;
    if (a.positive) out << YAML::Key << "positive" << YAML::Value << a.positive->control;
    if (a.negative) out << YAML::Key << "negative" << YAML::Value << a.negative->control;
    if (a.invert) out << YAML::Key << "invert" << YAML::Value << true;
    if (a.deadzone) out << YAML::Key << "deadzone" << YAML::Value << *a.deadzone;
    if (a.gain) out << YAML::Key << "gain" << YAML::Value << *a.gain;
    if (a.curve) {
      out << YAML::Key << "curve" << YAML::Value;
      emit_curve(out, *a.curve);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

template <std::size_t N>
void emit_named(YAML::Emitter& out, const char* key, const char* const (&names)[N],
                const std::array<std::optional<ControlRef>, N>& refs) {
  if (std::none_of(refs.begin(), refs.end(), [](const auto& r) { return r.has_value(); })) return;
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < N; ++i) {
    if (refs[i]) out << YAML::Key << names[i] << YAML::Value << refs[i]->control;
  }
  out << YAML::EndMap;
}

}  // namespace

const char* action_name(Action action) { return kActionNames[static_cast<int>(action)]; }

std::optional<Action> action_from_name(std::string_view name) {
  for (int i = 0; i < kActionCount; ++i) {
    if (name == kActionNames[i]) return static_cast<Action>(i);
  }
  return std::nullopt;
}

const char* discrete_action_name(DiscreteAction a) { return kDiscreteNames[static_cast<int>(a)]; }

std::optional<DiscreteAction> discrete_action_from_name(std::string_view name) {
  for (int i = 0; i < kDiscreteActionCount; ++i) {
    if (name == kDiscreteNames[i]) return static_cast<DiscreteAction>(i);
  }
  return std::nullopt;
}

bool is_valid_control(DeviceKind kind, const std::string& control) {
  return is_analog(kind, control) || is_digital(kind, control);
}

Expected<Bindings> load_bindings_string(const std::string& yaml, const std::string& source_name) {
  Expected<YAML::Node> root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  return parse_bindings(*root, source_name);
}

Expected<Bindings> load_bindings_file(const std::string& path) {
  Expected<YAML::Node> root = load_yaml_file(path);
  if (!root) return root.error();
  return parse_bindings(*root, path);
}

std::string bindings_to_yaml(const Bindings& b) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << b.name;
  out << YAML::Key << "device" << YAML::Value << device_kind_name(b.device);
  out << YAML::Key << "deadzone" << YAML::Value << b.deadzone;
  out << YAML::Key << "curve" << YAML::Value;
  emit_curve(out, b.curve);
  out << YAML::Key << "gain" << YAML::Value << b.gain;
  if (b.deadman) out << YAML::Key << "deadman" << YAML::Value << b.deadman->control;
  emit_axes(out, "x", b.x);
  emit_axes(out, "c", b.c);
  emit_axes(out, "rotation", b.rotation);
  emit_named(out, "discrete", kDiscreteNames, b.discrete);
  emit_named(out, "actions", kActionNames, b.actions);
  if (b.scan) {
    out << YAML::Key << "scan" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "next" << YAML::Value << b.scan->next.control;
    out << YAML::Key << "act" << YAML::Value << b.scan->act.control;
    out << YAML::Key << "items" << YAML::Value << YAML::Flow << b.scan->items;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string bindings_dir() { return assets_dir() + "/bindings"; }

std::vector<std::string> shipped_bindings_names() { return yaml_stems(bindings_dir()); }

Expected<Bindings> load_shipped_bindings(const std::string& name) {
  const std::string path = bindings_dir() + "/" + name + ".yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::string known;
    for (const std::string& n : shipped_bindings_names()) known += (known.empty() ? "" : ", ") + n;
    return Diagnostic{name, 0, 0, "no shipped bindings of that name (shipped: " + known + ")", ""};
  }
  return load_bindings_file(path);
}

Expected<Bindings> resolve_bindings(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_path, ec)) return load_bindings_file(name_or_path);
  return load_shipped_bindings(name_or_path);
}

}  // namespace scs
