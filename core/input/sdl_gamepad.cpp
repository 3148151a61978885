// SDL2 GameController backend (see sdl_gamepad.h).
//
// Hot-plug is found by re-enumerating SDL's device list on every poll (after
// SDL_PumpEvents, which runs the drivers' detection), not from the SDL event queue: the
// queue is process-wide, so a second SdlGamepadSource (or any other SDL user) draining it
// would make this one miss events. The joystick/controller events SDL queues are dropped
// here so the queue stays bounded; other SDL events are left alone.
#include "core/input/sdl_gamepad.h"

#include <SDL.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <string_view>
#include <utility>

#include "core/robot/robot_registry.h"

namespace scs {

// The name tables in input_frame.h follow SDL's enums; the state vectors below are filled
// by index, so a mismatch would silently rename controls.
static_assert(SDL_CONTROLLER_AXIS_MAX == kGamepadAxisCount);
static_assert(SDL_CONTROLLER_BUTTON_MAX == kGamepadButtonCount);
static_assert(std::size(kGamepadAxisNames) == kGamepadAxisCount);
static_assert(std::size(kGamepadButtonNames) == kGamepadButtonCount);
static_assert(std::string_view(kGamepadAxisNames[SDL_CONTROLLER_AXIS_LEFTX]) == "leftx");
static_assert(std::string_view(kGamepadAxisNames[SDL_CONTROLLER_AXIS_RIGHTY]) == "righty");
static_assert(std::string_view(kGamepadAxisNames[SDL_CONTROLLER_AXIS_TRIGGERLEFT]) ==
              "lefttrigger");
static_assert(std::string_view(kGamepadAxisNames[SDL_CONTROLLER_AXIS_TRIGGERRIGHT]) ==
              "righttrigger");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_A]) == "a");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_Y]) == "y");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_START]) == "start");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_LEFTSHOULDER]) ==
              "leftshoulder");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_DPAD_UP]) == "dpup");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_DPAD_RIGHT]) == "dpright");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_MISC1]) == "misc1");
static_assert(std::string_view(kGamepadButtonNames[SDL_CONTROLLER_BUTTON_TOUCHPAD]) == "touchpad");

namespace {

constexpr Uint32 kSdlFlags = SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER | SDL_INIT_EVENTS;

float normalise_stick(Sint16 v) {
  return std::clamp(static_cast<float>(v) / 32767.0f, -1.0f, 1.0f);
}
float normalise_trigger(Sint16 v) {  // SDL reports triggers in [0, 32767]
  return std::clamp(static_cast<float>(v) / 32767.0f, 0.0f, 1.0f);
}

std::string sdl_error() {
  const char* e = SDL_GetError();
  return (e && *e) ? std::string(e) : std::string("unknown SDL error");
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t pos = s.find(sep, start);
    if (pos == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, pos - start));
    start = pos + 1;
  }
}

// 32 hex digits, or one of the two names SDL's mapping parser takes in place of a GUID:
// "xinput" (any XInput device; the community database has such a line for Linux) and
// "default" (every gamepad without a mapping of its own).
bool is_guid(std::string_view s) {
  if (iequals(s, "xinput") || iequals(s, "default")) return true;
  return s.size() == 32 && std::all_of(s.begin(), s.end(), [](char c) {
           return std::isxdigit(static_cast<unsigned char>(c)) != 0;
         });
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
}

// A joystick element as SDL's mapping parser accepts it: b3, a2, +a2, -a2, a2~, h0.4.
bool is_joystick_element(std::string_view v) {
  if (!v.empty() && (v.front() == '+' || v.front() == '-')) v.remove_prefix(1);
  if (v.size() < 2) return false;
  if (v.front() == 'b') return all_digits(v.substr(1));
  if (v.front() == 'a') {
    if (v.back() == '~') v.remove_suffix(1);
    return all_digits(v.substr(1));
  }
  if (v.front() == 'h') {
    const std::size_t dot = v.find('.');
    return dot != std::string_view::npos && all_digits(v.substr(1, dot - 1)) &&
           all_digits(v.substr(dot + 1));
  }
  return false;
}

bool is_controller_element(std::string_view k) {
  if (!k.empty() && (k.front() == '+' || k.front() == '-')) k.remove_prefix(1);
  for (const char* n : kGamepadAxisNames) {
    if (iequals(k, n)) return true;
  }
  for (const char* n : kGamepadButtonNames) {
    if (iequals(k, n)) return true;
  }
  return false;
}

// Buttons of newer SDLs (SDL 3's extra buttons) that the community database already uses.
// SDL 2.26 ignores them; any other unknown name is more likely a typo and gets a warning.
bool is_newer_sdl_element(std::string_view k) {
  for (const char* n : {"misc2", "misc3", "misc4", "misc5", "misc6"}) {
    if (iequals(k, n)) return true;
  }
  return false;
}

// Fields of a mapping line that are not controls.
bool is_meta_field(std::string_view k) {
  return k == "platform" || k == "crc" || k == "hint" || k == "sdk>=" || k == "sdk<=";
}

// "3 of them name elements SDL 2.26.5 does not know, which it ignores: misc2 (3), misc3 (1)"
std::string newer_elements_note(int mappings, const std::map<std::string, int>& elements) {
  SDL_version v;
  SDL_GetVersion(&v);
  std::string out = std::to_string(mappings) +
                    (mappings == 1 ? " of them names" : " of them name") + " elements SDL " +
                    std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
                    std::to_string(v.patch) + " does not know, which it ignores: ";
  bool first = true;
  for (const auto& [name, count] : elements) {
    out += (first ? "" : ", ") + name + " (" + std::to_string(count) + ")";
    first = false;
  }
  return out;
}

struct DeviceSlot {
  int id = 0;
  DeviceKind kind = DeviceKind::kGamepad;
  std::string name;
  SDL_GameController* controller = nullptr;  // kGamepad
  SDL_Joystick* joystick = nullptr;          // the controller's joystick, or the raw one
};

std::string describe(const DeviceSlot& d) {
  return "'" + d.name + "' (" + device_kind_name(d.kind) + ", id " + std::to_string(d.id) + ")";
}

}  // namespace

struct SdlGamepadSource::Impl {
  bool sdl_initialised = false;
  std::string user_file;                // named in the hint for unmapped joysticks
  std::vector<DeviceSlot> devices;      // ascending id
  std::vector<int> failed_ids;          // could not be opened; not retried
  std::vector<SDL_JoystickID> present;  // scratch for poll()

  mutable std::mutex messages_mutex;
  std::vector<std::string> messages;

  void message(std::string text) {
    const std::lock_guard lock(messages_mutex);
    messages.push_back(std::move(text));
  }

  // Adds the mappings of one file, line by line, so each bad line is reported with its
  // number and the others still load. Returns the number of mappings added or updated.
  int load_mapping_file(const std::string& path, bool optional);

  // Opens the device and reports it; false if SDL cannot open it.
  bool open_device(int device_index, SDL_JoystickID id, InputFrame& frame);
  void close_device(DeviceSlot& d);
};

int SdlGamepadSource::Impl::load_mapping_file(const std::string& path, bool optional) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    if (!optional) {
      message("mappings: " + path + " not found; using SDL's built-in mappings only");
    }
    return 0;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    message("mappings: cannot read " + path);
    return 0;
  }
  const char* platform = SDL_GetPlatform();
  int loaded = 0, other_platform = 0, errors = 0, with_newer = 0;
  // Newer SDLs' elements (misc2..misc6), which this SDL ignores: element -> mappings naming
  // it. Summarised in the info line, not one warning each.
  std::map<std::string, int> newer;
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";

    std::vector<std::string_view> fields = split(line, ',');
    if (!fields.empty() && trim(fields.back()).empty()) fields.pop_back();  // trailing comma
    bool shape_ok = fields.size() >= 3 && is_guid(trim(fields[0])) && !trim(fields[1]).empty();
    std::string_view line_platform;
    std::vector<std::string> unknown, unknown_element;
    for (std::size_t i = 2; shape_ok && i < fields.size(); ++i) {
      const std::string_view f = trim(fields[i]);
      const std::size_t colon = f.find(':');
      if (colon == std::string_view::npos || colon == 0 || colon + 1 == f.size()) {
        shape_ok = false;
        break;
      }
      const std::string_view key = f.substr(0, colon), value = f.substr(colon + 1);
      if (key == "platform") {
        line_platform = value;
      } else if (is_meta_field(key) || (is_controller_element(key) && is_joystick_element(value))) {
        continue;
      } else if (is_newer_sdl_element(key) && is_joystick_element(value)) {
        unknown_element.emplace_back(key);  // the community database's, for newer SDLs
      } else {
        unknown.emplace_back(f);
      }
    }
    if (!shape_ok) {
      message(where + "not a mapping (expected GUID,name,mappings), skipped");
      ++errors;
      continue;
    }
    // Like SDL_GameControllerAddMappingsFromFile: lines for other platforms do not apply.
    if (!line_platform.empty() && !iequals(line_platform, platform)) {
      ++other_platform;
      continue;
    }
    for (const std::string& u : unknown) {
      message(where + "'" + u + "' is not a controller element SDL understands, ignored");
    }
    SDL_ClearError();
    const std::string mapping(line);
    if (SDL_GameControllerAddMapping(mapping.c_str()) < 0) {
      message(where + "SDL rejected the mapping: " + sdl_error() + ", skipped");
      ++errors;
      continue;
    }
    ++loaded;
    if (!unknown_element.empty()) ++with_newer;
    std::sort(unknown_element.begin(), unknown_element.end());
    unknown_element.erase(std::unique(unknown_element.begin(), unknown_element.end()),
                          unknown_element.end());
    for (const std::string& e : unknown_element) ++newer[e];
  }
  std::string summary = "mappings: " + std::to_string(loaded) + " from " + path;
  if (other_platform > 0) {
    summary += " (" + std::to_string(other_platform) + " for other platforms skipped)";
  }
  if (errors > 0) summary += ", " + std::to_string(errors) + " bad line(s) skipped";
  if (with_newer > 0) summary += "; " + newer_elements_note(with_newer, newer);
  message(std::move(summary));
  return loaded;
}

bool SdlGamepadSource::Impl::open_device(int device_index, SDL_JoystickID id, InputFrame& frame) {
  DeviceSlot d;
  d.id = static_cast<int>(id);
  SDL_ClearError();
  if (SDL_IsGameController(device_index)) {
    d.kind = DeviceKind::kGamepad;
    d.controller = SDL_GameControllerOpen(device_index);
    if (d.controller) d.joystick = SDL_GameControllerGetJoystick(d.controller);
  } else {
    d.kind = DeviceKind::kJoystick;
    d.joystick = SDL_JoystickOpen(device_index);
  }
  if (!d.joystick) {
    const char* n = SDL_JoystickNameForIndex(device_index);
    message("cannot open '" + std::string(n ? n : "unnamed device") + "' (id " +
            std::to_string(d.id) + "): " + sdl_error());
    if (d.controller) SDL_GameControllerClose(d.controller);
    failed_ids.push_back(d.id);
    return false;
  }
  const char* n = d.controller ? SDL_GameControllerName(d.controller) : nullptr;
  if (!n || !*n) n = SDL_JoystickName(d.joystick);
  d.name = (n && *n) ? n : "unnamed device";

  if (d.kind == DeviceKind::kJoystick) {
    // The GUID to write a mapping for. Its CRC (bytes 2-3, from the name) is cleared:
    // SDL 2.26 matches mappings with the CRC removed from the device's GUID, and a
    // mapping that keeps it never applies to devices without USB ids.
    SDL_JoystickGUID guid = SDL_JoystickGetGUID(d.joystick);
    guid.data[2] = guid.data[3] = 0;
    char text[33] = {};
    SDL_JoystickGetGUIDString(guid, text, sizeof text);
    message("connected " + describe(d) + ": no gamepad mapping for GUID " + text +
            (user_file.empty() ? std::string()
                               : "; add one to " + user_file + " to use it as a gamepad"));
  } else {
    message("connected " + describe(d));
  }
  frame.events.push_back({DeviceEvent::Kind::kAdded, d.id, d.kind, d.name});
  const auto at = std::lower_bound(devices.begin(), devices.end(), d.id,
                                   [](const DeviceSlot& s, int v) { return s.id < v; });
  devices.insert(at, std::move(d));
  return true;
}

void SdlGamepadSource::Impl::close_device(DeviceSlot& d) {
  if (d.controller) {
    SDL_GameControllerClose(d.controller);  // also releases its joystick
  } else if (d.joystick) {
    SDL_JoystickClose(d.joystick);
  }
  d.controller = nullptr;
  d.joystick = nullptr;
}

SdlGamepadSource::SdlGamepadSource() : impl_(std::make_unique<Impl>()) {}

SdlGamepadSource::~SdlGamepadSource() {
  for (DeviceSlot& d : impl_->devices) impl_->close_device(d);
  impl_->devices.clear();
  if (impl_->sdl_initialised) SDL_QuitSubSystem(kSdlFlags);
}

Expected<std::unique_ptr<SdlGamepadSource>> SdlGamepadSource::create(
    const SdlGamepadOptions& options) {
  // Gamepads keep working while the window is not focused (the participant may click on
  // another window); there is no SDL window anyway, input comes from the device nodes.
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  // SDL_INIT_EVENTS otherwise installs SIGINT/SIGTERM handlers that turn Ctrl-C into an
  // SDL_QUIT event nobody reads, and a headless run could no longer be interrupted.
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  std::unique_ptr<SdlGamepadSource> source(new SdlGamepadSource());
  SDL_ClearError();
  if (SDL_InitSubSystem(kSdlFlags) != 0) {
    Diagnostic d;
    d.message = "cannot start SDL's joystick and game controller subsystems: " + sdl_error();
    return d;
  }
  source->impl_->sdl_initialised = true;

  const std::string default_file =
      options.default_mapping_file.empty() ? default_mapping_path() : options.default_mapping_file;
  const std::string user_file =
      options.user_mapping_file.empty() ? user_mapping_path() : options.user_mapping_file;
  source->mappings_loaded_ += source->impl_->load_mapping_file(default_file, false);
  source->impl_->user_file = user_file;
  if (!user_file.empty()) {
    source->mappings_loaded_ += source->impl_->load_mapping_file(user_file, true);
  }
  return source;
}

void SdlGamepadSource::poll(std::int64_t /*tick*/, double /*t_s*/, InputFrame& frame) {
  Impl& m = *impl_;
  // Runs the drivers' hot-plug detection and reads the devices (virtual ones included).
  SDL_PumpEvents();
  // Drop the joystick and controller events SDL queued (0x600-0x6ff); state is read
  // below. SDL_FlushEvents only touches this range.
  SDL_FlushEvents(SDL_JOYAXISMOTION, static_cast<Uint32>(SDL_FINGERDOWN) - 1);

  // Present devices by instance id.
  m.present.clear();
  const int count = SDL_NumJoysticks();
  for (int i = 0; i < count; ++i) m.present.push_back(SDL_JoystickGetDeviceInstanceID(i));

  // Removed first, so a device replaced within one poll gives removed then added.
  for (auto it = m.devices.begin(); it != m.devices.end();) {
    const bool still_there =
        SDL_JoystickGetAttached(it->joystick) &&
        std::find(m.present.begin(), m.present.end(), it->id) != m.present.end();
    if (still_there) {
      ++it;
      continue;
    }
    m.message("disconnected " + describe(*it));
    frame.events.push_back({DeviceEvent::Kind::kRemoved, it->id, it->kind, it->name});
    m.close_device(*it);
    it = m.devices.erase(it);
  }
  bool opened = false;
  for (int i = 0; i < count; ++i) {
    const SDL_JoystickID id = m.present[static_cast<std::size_t>(i)];
    if (id < 0) continue;
    const bool known =
        std::any_of(m.devices.begin(), m.devices.end(),
                    [id](const DeviceSlot& s) { return s.id == id; }) ||
        std::find(m.failed_ids.begin(), m.failed_ids.end(), id) != m.failed_ids.end();
    if (!known) opened |= m.open_device(i, id, frame);
  }
  // Opening a game controller resets its trigger axes to their rest value; read the
  // device once more so a trigger held while plugging in shows on this very poll.
  if (opened) SDL_JoystickUpdate();

  for (const DeviceSlot& d : m.devices) {
    DeviceState s;
    s.id = d.id;
    s.kind = d.kind;
    s.name = d.name;
    if (d.kind == DeviceKind::kGamepad) {
      s.axes.resize(kGamepadAxisCount);
      for (int a = 0; a < kGamepadAxisCount; ++a) {
        const Sint16 v =
            SDL_GameControllerGetAxis(d.controller, static_cast<SDL_GameControllerAxis>(a));
        s.axes[static_cast<std::size_t>(a)] =
            (a == SDL_CONTROLLER_AXIS_TRIGGERLEFT || a == SDL_CONTROLLER_AXIS_TRIGGERRIGHT)
                ? normalise_trigger(v)
                : normalise_stick(v);
      }
      s.buttons.resize(kGamepadButtonCount);
      for (int b = 0; b < kGamepadButtonCount; ++b) {
        s.buttons[static_cast<std::size_t>(b)] =
            SDL_GameControllerGetButton(d.controller, static_cast<SDL_GameControllerButton>(b)) ? 1
                                                                                                : 0;
      }
    } else {
      const int axes = std::max(0, SDL_JoystickNumAxes(d.joystick));
      const int buttons = std::max(0, SDL_JoystickNumButtons(d.joystick));
      const int hats = std::max(0, SDL_JoystickNumHats(d.joystick));
      s.hats = hats;
      s.axes.resize(static_cast<std::size_t>(axes));
      for (int a = 0; a < axes; ++a) {
        s.axes[static_cast<std::size_t>(a)] = normalise_stick(SDL_JoystickGetAxis(d.joystick, a));
      }
      s.buttons.reserve(static_cast<std::size_t>(buttons + 4 * hats));
      for (int b = 0; b < buttons; ++b) {
        s.buttons.push_back(SDL_JoystickGetButton(d.joystick, b) ? 1 : 0);
      }
      for (int h = 0; h < hats; ++h) {  // up, right, down, left (joystick_button_index)
        const Uint8 hat = SDL_JoystickGetHat(d.joystick, h);
        for (const Uint8 dir : {SDL_HAT_UP, SDL_HAT_RIGHT, SDL_HAT_DOWN, SDL_HAT_LEFT}) {
          s.buttons.push_back((hat & dir) ? 1 : 0);
        }
      }
    }
    const auto at = std::lower_bound(frame.devices.begin(), frame.devices.end(), s.id,
                                     [](const DeviceState& x, int v) { return x.id < v; });
    frame.devices.insert(at, std::move(s));
  }
}

std::vector<std::string> SdlGamepadSource::take_messages() {
  const std::lock_guard lock(impl_->messages_mutex);
  return std::exchange(impl_->messages, {});
}

std::string SdlGamepadSource::default_mapping_path() {
  return assets_dir() + "/input/gamecontrollerdb.txt";
}

std::string SdlGamepadSource::user_mapping_path() {
  // XDG base directory spec: a relative $XDG_CONFIG_HOME is invalid and ignored.
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && xdg[0] == '/') {
    return std::string(xdg) + "/scstudio/gamecontrollerdb.txt";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::string(home) + "/.config/scstudio/gamecontrollerdb.txt";
  }
  return {};
}

}  // namespace scs
