#include "core/input/input_recording.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace scs {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "scstudio-input";
constexpr int kVersion = 1;

json device_json(const DeviceState& d) {
  json j{{"id", d.id}, {"kind", device_kind_name(d.kind)}, {"name", d.name}};
  if (!d.axes.empty()) j["axes"] = d.axes;
  if (!d.buttons.empty()) {
    std::string bits(d.buttons.size(), '0');
    for (std::size_t i = 0; i < d.buttons.size(); ++i) bits[i] = d.buttons[i] != 0 ? '1' : '0';
    j["buttons"] = bits;  // compact and readable: "000100..."
  }
  if (!d.keys.empty()) j["keys"] = d.keys;
  if (d.hats != 0) j["hats"] = d.hats;
  return j;
}

json event_json(const DeviceEvent& e) {
  return {{"event", e.kind == DeviceEvent::Kind::kAdded ? "added" : "removed"},
          {"id", e.id},
          {"device", device_kind_name(e.device)},
          {"name", e.name}};
}

// Thrown while reading one line; turned into a Diagnostic with file and line.
struct BadField {
  std::string message;
  std::string path;
};

const json& field(const json& j, const char* key, const std::string& path) {
  if (!j.is_object() || !j.contains(key))
    throw BadField{"missing '" + std::string(key) + "'", path};
  return j.at(key);
}

std::string text(const json& j, const std::string& path) {
  if (!j.is_string()) throw BadField{"expected a string", path};
  return j.get<std::string>();
}

std::int64_t integer(const json& j, const std::string& path) {
  if (!j.is_number_integer()) throw BadField{"expected an integer", path};
  return j.get<std::int64_t>();
}

DeviceKind kind(const json& j, const std::string& path) {
  const std::optional<DeviceKind> k = device_kind_from_name(text(j, path));
  if (!k) throw BadField{"unknown device kind", path};
  return *k;
}

DeviceState device_from(const json& j, const std::string& path) {
  DeviceState d;
  d.id = static_cast<int>(integer(field(j, "id", path), path + ".id"));
  d.kind = kind(field(j, "kind", path), path + ".kind");
  d.name = text(field(j, "name", path), path + ".name");
  if (j.contains("axes")) {
    const json& axes = j.at("axes");
    if (!axes.is_array()) throw BadField{"expected a list of numbers", path + ".axes"};
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const std::string p = path + ".axes[" + std::to_string(i) + "]";
      if (!axes[i].is_number()) throw BadField{"bad axis value", p};
      const double v = axes[i].get<double>();
      if (!std::isfinite(v) || std::abs(v) > 1.0) throw BadField{"axis value outside [-1, 1]", p};
      d.axes.push_back(static_cast<float>(v));
    }
  }
  if (j.contains("buttons")) {
    const std::string bits = text(j.at("buttons"), path + ".buttons");
    for (char b : bits) {
      if (b != '0' && b != '1')
        throw BadField{"buttons must be a string of 0 and 1", path + ".buttons"};
      d.buttons.push_back(b == '1' ? 1 : 0);
    }
  }
  if (j.contains("keys")) {
    const json& keys = j.at("keys");
    if (!keys.is_array()) throw BadField{"expected a list of key names", path + ".keys"};
    for (std::size_t i = 0; i < keys.size(); ++i) {
      d.keys.push_back(text(keys[i], path + ".keys[" + std::to_string(i) + "]"));
    }
  }
  if (j.contains("hats")) d.hats = static_cast<int>(integer(j.at("hats"), path + ".hats"));
  return d;
}

DeviceEvent event_from(const json& j, const std::string& path) {
  DeviceEvent e;
  const std::string what = text(field(j, "event", path), path + ".event");
  if (what != "added" && what != "removed")
    throw BadField{"expected added or removed", path + ".event"};
  e.kind = what == "added" ? DeviceEvent::Kind::kAdded : DeviceEvent::Kind::kRemoved;
  e.id = static_cast<int>(integer(field(j, "id", path), path + ".id"));
  e.device = kind(field(j, "device", path), path + ".device");
  e.name = text(field(j, "name", path), path + ".name");
  return e;
}

}  // namespace

Expected<std::unique_ptr<InputRecorder>> InputRecorder::open(const std::string& path,
                                                             const RecordingHeader& header) {
  std::unique_ptr<InputRecorder> r(new InputRecorder());
  r->path_ = path;
  r->out_.open(path, std::ios::out | std::ios::trunc);
  if (!r->out_) return Diagnostic{path, 0, 0, "cannot write input recording", ""};
  const json h{{"format", kFormat},
               {"version", kVersion},
               {"dt_s", header.dt_s},
               {"robot", header.robot},
               {"scene", header.scene},
               {"seed", header.seed},
               {"bindings", header.bindings_yaml}};
  json with_templates = h;
  if (!header.templates_yaml.empty()) with_templates["templates"] = header.templates_yaml;
  r->out_ << with_templates.dump() << "\n";
  r->out_.flush();
  if (!r->out_) return Diagnostic{path, 0, 0, "cannot write input recording", ""};
  return r;
}

InputRecorder::~InputRecorder() { finish(); }

void InputRecorder::write(const InputFrame& frame) {
  if (finished_) return;
  end_tick_ = frame.tick + 1;
  if (have_last_ && frame.events.empty() && !frame.edges_reset && frame.devices == last_.devices) {
    return;
  }
  json devices = json::array();
  for (const DeviceState& d : frame.devices) devices.push_back(device_json(d));
  json line{{"tick", frame.tick}, {"devices", std::move(devices)}};
  if (frame.edges_reset) line["edges_reset"] = true;
  if (!frame.events.empty()) {
    json events = json::array();
    for (const DeviceEvent& e : frame.events) events.push_back(event_json(e));
    line["events"] = std::move(events);
  }
  out_ << line.dump() << "\n";
  last_ = frame;
  have_last_ = true;
  if (!out_ && error_.empty()) error_ = "write failed (disk full?)";
}

bool InputRecorder::finish() {
  if (finished_) return error_.empty();
  finished_ = true;
  out_ << json{{"end_tick", end_tick_}}.dump() << "\n";
  out_.close();
  if (!out_ && error_.empty()) error_ = "write failed (disk full?)";
  return error_.empty();
}

Expected<InputRecording> load_input_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Diagnostic{path, 0, 0, "cannot open input recording", ""};
  InputRecording rec;
  std::string line;
  int line_no = 0;
  bool ended = false;
  std::int64_t last_tick = -1;
  try {
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      if (ended) throw BadField{"lines after the end line", ""};
      json j;
      try {
        j = json::parse(line);
      } catch (const json::parse_error& e) {
        throw BadField{std::string("not JSON: ") + e.what(), ""};
      }
      if (line_no == 1) {
        if (!j.is_object() || j.value("format", "") != kFormat) {
          throw BadField{"not an scstudio input recording (no \"format\": \"scstudio-input\")",
                         "format"};
        }
        if (integer(field(j, "version", ""), "version") != kVersion) {
          throw BadField{"unsupported version (this build reads version 1)", "version"};
        }
        const json& dt = field(j, "dt_s", "");
        if (!dt.is_number() || !(dt.get<double>() > 0.0)) throw BadField{"bad time step", "dt_s"};
        rec.header.dt_s = dt.get<double>();
        rec.header.robot = j.value("robot", "");
        rec.header.scene = j.value("scene", "");
        if (j.contains("seed")) rec.header.seed = integer(j.at("seed"), "seed");
        if (j.contains("bindings")) {
          const json& b = j.at("bindings");
          if (!b.is_array()) throw BadField{"expected a list of YAML texts", "bindings"};
          for (std::size_t i = 0; i < b.size(); ++i) {
            rec.header.bindings_yaml.push_back(text(b[i], "bindings[" + std::to_string(i) + "]"));
          }
        }
        if (j.contains("templates")) {
          const json& t = j.at("templates");
          if (!t.is_array()) throw BadField{"expected a list of YAML texts", "templates"};
          for (std::size_t i = 0; i < t.size(); ++i) {
            rec.header.templates_yaml.push_back(text(t[i], "templates[" + std::to_string(i) + "]"));
          }
        }
        continue;
      }
      if (j.is_object() && j.contains("end_tick")) {
        rec.end_tick = integer(j.at("end_tick"), "end_tick");
        if (rec.end_tick <= last_tick) throw BadField{"end before the last frame", "end_tick"};
        ended = true;
        continue;
      }
      InputFrame f;
      f.tick = integer(field(j, "tick", ""), "tick");
      if (f.tick <= last_tick) throw BadField{"ticks must increase", "tick"};
      last_tick = f.tick;
      const json& devices = field(j, "devices", "");
      if (!devices.is_array()) throw BadField{"expected a list", "devices"};
      for (std::size_t i = 0; i < devices.size(); ++i) {
        f.devices.push_back(device_from(devices[i], "devices[" + std::to_string(i) + "]"));
      }
      if (j.contains("edges_reset")) {
        if (!j.at("edges_reset").is_boolean())
          throw BadField{"expected true or false", "edges_reset"};
        f.edges_reset = j.at("edges_reset").get<bool>();
      }
      if (j.contains("events")) {
        const json& events = j.at("events");
        if (!events.is_array()) throw BadField{"expected a list", "events"};
        for (std::size_t i = 0; i < events.size(); ++i) {
          f.events.push_back(event_from(events[i], "events[" + std::to_string(i) + "]"));
        }
      }
      rec.frames.push_back(std::move(f));
    }
  } catch (const BadField& e) {
    return Diagnostic{path, line_no, 0, e.message, e.path};
  }
  if (line_no == 0) return Diagnostic{path, 0, 0, "empty file, not an input recording", ""};
  if (!ended) {
    return Diagnostic{path, line_no, 0,
                      "no end line: the recording was cut short (the run did not finish)", ""};
  }
  return rec;
}

InputPlayback::InputPlayback(std::shared_ptr<const InputRecording> recording)
    : recording_(std::move(recording)) {}

void InputPlayback::poll(std::int64_t tick, double, InputFrame& frame) {
  const std::vector<InputFrame>& frames = recording_->frames;
  while (next_ < frames.size() && frames[next_].tick <= tick) ++next_;
  if (next_ == 0) return;  // before the first recorded frame: no devices
  const InputFrame& f = frames[next_ - 1];
  frame.devices.insert(frame.devices.end(), f.devices.begin(), f.devices.end());
  if (f.tick == tick) {
    frame.events.insert(frame.events.end(), f.events.begin(), f.events.end());
    frame.edges_reset = frame.edges_reset || f.edges_reset;
  }
}

}  // namespace scs
