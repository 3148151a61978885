// The SDL2 gamepad backend with SDL virtual joysticks (no hardware, no display): hot-plug,
// normalised state, raw joysticks, mapping files, and the whole path to InputCommand.
//
// SDL state is process-wide. Every test creates its own SdlGamepadSource (which holds an
// SDL init reference) before attaching its virtual devices, and the devices are detached
// before the source goes (declaration order). Devices in different tests get different
// USB ids, so a mapping one test adds cannot change what another test sees.
#include <SDL.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/input/bindings.h"
#include "core/input/input_mapper.h"
#include "core/input/input_pipeline.h"
#include "core/input/sdl_gamepad.h"
#include "core/robot/robot_registry.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// Axis and button numbers of SDL's automatic mapping for a virtual
// SDL_JOYSTICK_TYPE_GAMECONTROLLER device: raw axis i -> SDL_GameControllerAxis i,
// raw button i -> SDL_GameControllerButton i (a, b, x, y, ..., dpright = 14).
constexpr int kLeftX = SDL_CONTROLLER_AXIS_LEFTX;
constexpr int kLeftY = SDL_CONTROLLER_AXIS_LEFTY;
constexpr int kRightY = SDL_CONTROLLER_AXIS_RIGHTY;
constexpr int kLeftTrigger = SDL_CONTROLLER_AXIS_TRIGGERLEFT;
constexpr int kRightTrigger = SDL_CONTROLLER_AXIS_TRIGGERRIGHT;
constexpr int kButtonA = SDL_CONTROLLER_BUTTON_A;
constexpr int kButtonB = SDL_CONTROLLER_BUTTON_B;
constexpr int kDpadUp = SDL_CONTROLLER_BUTTON_DPAD_UP;
constexpr int kDpadDown = SDL_CONTROLLER_BUTTON_DPAD_DOWN;
constexpr int kDpadRight = SDL_CONTROLLER_BUTTON_DPAD_RIGHT;

// An SDL virtual joystick, with the handle the test drives it through.
class VirtualDevice {
 public:
  struct Spec {
    SDL_JoystickType type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    int axes = 6;
    int buttons = 15;  // a .. dpright
    int hats = 0;
    const char* name = "Test Pad";
    Uint16 vendor = 0;
    Uint16 product = 0;
  };

  explicit VirtualDevice(const Spec& spec) {
    SDL_VirtualJoystickDesc desc;
    SDL_zero(desc);
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = static_cast<Uint16>(spec.type);
    desc.naxes = static_cast<Uint16>(spec.axes);
    desc.nbuttons = static_cast<Uint16>(spec.buttons);
    desc.nhats = static_cast<Uint16>(spec.hats);
    desc.vendor_id = spec.vendor;
    desc.product_id = spec.product;
    desc.name = spec.name;
    const int index = SDL_JoystickAttachVirtualEx(&desc);
    if (index < 0) {
      ADD_FAILURE() << "SDL_JoystickAttachVirtualEx: " << SDL_GetError();
      return;
    }
    id_ = SDL_JoystickGetDeviceInstanceID(index);
    char guid[33] = {};
    SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(index), guid, sizeof guid);
    guid_ = guid;
    handle_ = SDL_JoystickOpen(index);
    if (!handle_) ADD_FAILURE() << "SDL_JoystickOpen: " << SDL_GetError();
  }
  ~VirtualDevice() { detach(); }
  VirtualDevice(const VirtualDevice&) = delete;
  VirtualDevice& operator=(const VirtualDevice&) = delete;

  [[nodiscard]] int id() const { return static_cast<int>(id_); }
  [[nodiscard]] const std::string& guid() const { return guid_; }

  void set_axis(int axis, Sint16 value) {
    ASSERT_EQ(SDL_JoystickSetVirtualAxis(handle_, axis, value), 0) << SDL_GetError();
  }
  void set_button(int button, bool down) {
    ASSERT_EQ(SDL_JoystickSetVirtualButton(handle_, button, down ? 1 : 0), 0) << SDL_GetError();
  }
  void set_hat(int hat, Uint8 value) {
    ASSERT_EQ(SDL_JoystickSetVirtualHat(handle_, hat, value), 0) << SDL_GetError();
  }
  // Unplugs the device (its device index changes as others come and go).
  void detach() {
    if (handle_) SDL_JoystickClose(handle_);
    handle_ = nullptr;
    if (id_ < 0) return;
    for (int i = 0; i < SDL_NumJoysticks(); ++i) {
      if (SDL_JoystickGetDeviceInstanceID(i) == id_) {
        EXPECT_EQ(SDL_JoystickDetachVirtual(i), 0) << SDL_GetError();
        break;
      }
    }
    id_ = -1;
  }

 private:
  SDL_JoystickID id_ = -1;
  std::string guid_;
  SDL_Joystick* handle_ = nullptr;
};

// Raw joysticks: SDL_JOYSTICK_TYPE_UNKNOWN gets no automatic mapping.
VirtualDevice::Spec raw_stick(Uint16 product, const char* name) {
  VirtualDevice::Spec s;
  s.type = SDL_JOYSTICK_TYPE_UNKNOWN;
  s.axes = 3;
  s.buttons = 4;
  s.hats = 1;
  s.name = name;
  s.vendor = 0x1209;  // pid.codes test ids
  s.product = product;
  return s;
}

std::string bundled_mappings() { return test::assets_dir() + "/input/gamecontrollerdb.txt"; }

// Options that read the bundled file and no user file (the developer's own mappings
// must not change test results).
SdlGamepadOptions test_options(const std::string& user_file = "") {
  SdlGamepadOptions o;
  o.default_mapping_file = bundled_mappings();
  static const std::string absent =
      test::make_temp_dir("scs-sdl-user") + "/absent/gamecontrollerdb.txt";
  o.user_mapping_file = user_file.empty() ? absent : user_file;
  return o;
}

std::unique_ptr<SdlGamepadSource> make_source(const SdlGamepadOptions& options = test_options()) {
  auto source = SdlGamepadSource::create(options);
  if (!source.ok()) {
    ADD_FAILURE() << source.error().str();
    return nullptr;
  }
  return std::move(source.value());
}

std::string bundled_summary() { return "mappings: 2 from " + bundled_mappings(); }

std::string connected(const std::string& name, const char* kind, int id) {
  return "connected '" + name + "' (" + kind + ", id " + std::to_string(id) + ")";
}

InputFrame poll(SdlGamepadSource& source, std::int64_t tick = 0) {
  InputFrame frame;
  frame.tick = tick;
  source.poll(tick, 0.001 * static_cast<double>(tick), frame);
  return frame;
}

// A real controller plugged into the machine running the tests would be the mapper's
// lowest-id device and take over the command.
bool only_virtual_devices() {
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    if (!SDL_JoystickIsVirtual(i)) return false;
  }
  return true;
}

AxisBinding analog(const std::string& control, bool invert = false) {
  AxisBinding b;
  b.axis = ControlRef{control};
  b.invert = invert;
  return b;
}
AxisBinding digital(const std::string& positive, const std::string& negative) {
  AxisBinding b;
  b.positive = ControlRef{positive};
  b.negative = ControlRef{negative};
  return b;
}

// Sticks straight through (no dead-zone, linear): the command shows the raw value.
Bindings linear_pad_bindings() {
  Bindings b;
  b.name = "Test pad";
  b.device = DeviceKind::kGamepad;
  b.deadzone = 0.0;
  b.curve.kind = ResponseCurve::Kind::kLinear;
  b.gain = 1.0;
  b.x = {analog("leftx"), analog("lefty", true), digital("dpup", "dpdown")};
  b.actions[static_cast<int>(Action::kGripperOpen)] = ControlRef{"a"};
  b.actions[static_cast<int>(Action::kGripperClose)] = ControlRef{"b"};
  return b;
}

struct PadPipeline {
  std::shared_ptr<SdlGamepadSource> source;
  InputPipeline pipeline;
  std::int64_t tick = 0;

  explicit PadPipeline(const Bindings& bindings) : source(make_source()) {
    if (source) pipeline.add_source(source);
    pipeline.set_bindings({bindings});
  }
  InputCommand step() {
    const std::int64_t t = tick++;
    return pipeline.step(t, 0.001 * static_cast<double>(t));
  }
};

// --- the source on its own --------------------------------------------------------------

TEST(SdlGamepadSource, VirtualGamepadAppearsOnTheNextPollWithNormalisedAxesAndButtons) {
  auto source = make_source();
  ASSERT_TRUE(source);
  EXPECT_THAT(source->take_messages(), ElementsAre(bundled_summary()));
  EXPECT_EQ(source->mappings_loaded(), 2);
  (void)poll(*source);  // a real controller, if any, is reported here

  VirtualDevice pad({});
  const InputFrame added = poll(*source, 1);
  ASSERT_EQ(added.events.size(), 1u);
  EXPECT_EQ(added.events[0],
            (DeviceEvent{DeviceEvent::Kind::kAdded, pad.id(), DeviceKind::kGamepad, "Test Pad"}));
  const DeviceState* state = added.find(pad.id());
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->kind, DeviceKind::kGamepad);
  EXPECT_EQ(state->name, "Test Pad");
  ASSERT_EQ(state->axes.size(), std::size_t{kGamepadAxisCount});
  ASSERT_EQ(state->buttons.size(), std::size_t{kGamepadButtonCount});
  EXPECT_THAT(state->axes, ::testing::Each(0.0f));  // triggers rest at 0, not half way
  EXPECT_THAT(state->buttons, ::testing::Each(0));
  EXPECT_THAT(source->take_messages(), ElementsAre(connected("Test Pad", "gamepad", pad.id())));

  pad.set_axis(kLeftX, 16384);
  pad.set_axis(kLeftY, -32768);  // full scale negative clamps to exactly -1
  pad.set_axis(kRightY, 32767);
  pad.set_axis(kRightTrigger, 32767);  // virtual trigger axes span the full raw range
  pad.set_button(kButtonA, true);
  pad.set_button(kDpadRight, true);
  const InputFrame moved = poll(*source, 2);
  EXPECT_THAT(moved.events, IsEmpty());
  state = moved.find(pad.id());
  ASSERT_NE(state, nullptr);
  EXPECT_FLOAT_EQ(state->axes[kLeftX], 16384.0f / 32767.0f);
  EXPECT_EQ(state->axes[kLeftY], -1.0f);
  EXPECT_EQ(state->axes[kRightY], 1.0f);
  EXPECT_EQ(state->axes[kLeftTrigger], 0.0f);
  EXPECT_EQ(state->axes[kRightTrigger], 1.0f);
  for (int b = 0; b < kGamepadButtonCount; ++b) {
    EXPECT_EQ(state->buttons[static_cast<std::size_t>(b)], b == kButtonA || b == kDpadRight)
        << kGamepadButtonNames[b];
  }
  EXPECT_THAT(source->take_messages(), IsEmpty());
}

TEST(SdlGamepadSource, UnplugGivesRemovedEventAndMessageOnTheNextPoll) {
  auto source = make_source();
  ASSERT_TRUE(source);
  (void)source->take_messages();
  VirtualDevice pad({.name = "Unplugged Pad"});
  const int id = pad.id();
  ASSERT_NE(poll(*source).find(id), nullptr);
  (void)source->take_messages();

  pad.detach();
  const InputFrame frame = poll(*source, 1);
  EXPECT_EQ(frame.find(id), nullptr);
  EXPECT_THAT(frame.events, ElementsAre(DeviceEvent{DeviceEvent::Kind::kRemoved, id,
                                                    DeviceKind::kGamepad, "Unplugged Pad"}));
  EXPECT_THAT(source->take_messages(),
              ElementsAre("disconnected 'Unplugged Pad' (gamepad, id " + std::to_string(id) + ")"));
  EXPECT_THAT(poll(*source, 2).events, IsEmpty());
}

TEST(SdlGamepadSource, DevicesAreListedByAscendingIdAndBeforeTheKeyboard) {
  auto source = make_source();
  ASSERT_TRUE(source);
  VirtualDevice first({.name = "First Pad"});
  VirtualDevice second({.name = "Second Pad"});
  ASSERT_LT(first.id(), second.id());

  InputFrame frame;
  DeviceState keyboard;
  keyboard.id = kKeyboardDeviceId;
  keyboard.kind = DeviceKind::kKeyboard;
  keyboard.name = "Keyboard";
  frame.devices.push_back(keyboard);
  source->poll(0, 0.0, frame);

  std::vector<int> ids;
  for (const DeviceState& d : frame.devices) ids.push_back(d.id);
  ASSERT_GE(ids.size(), 3u);
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  EXPECT_EQ(ids.back(), kKeyboardDeviceId);
  EXPECT_EQ(frame.first(DeviceKind::kGamepad)->id, only_virtual_devices() ? first.id() : ids[0]);
  EXPECT_NE(frame.find(second.id()), nullptr);
}

TEST(SdlGamepadSource, LeavesCtrlCToTheApplication) {
  // SDL_INIT_EVENTS would otherwise turn SIGINT into an SDL_QUIT event nobody reads.
  struct sigaction before {
  }, during{};
  ASSERT_EQ(::sigaction(SIGINT, nullptr, &before), 0);
  auto source = make_source();
  ASSERT_TRUE(source);
  ASSERT_EQ(::sigaction(SIGINT, nullptr, &during), 0);
  EXPECT_EQ(during.sa_handler, before.sa_handler);
}

TEST(SdlGamepadSource, UserMappingPathFollowsXdgConfigHome) {
  const auto restore = [](const char* name, const std::optional<std::string>& value) {
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  };
  const auto get = [](const char* name) -> std::optional<std::string> {
    const char* v = std::getenv(name);
    return v ? std::optional<std::string>(v) : std::nullopt;
  };
  const std::optional<std::string> xdg = get("XDG_CONFIG_HOME"), home = get("HOME");

  ::setenv("HOME", "/home/participant", 1);
  ::setenv("XDG_CONFIG_HOME", "/srv/config", 1);
  EXPECT_EQ(SdlGamepadSource::user_mapping_path(), "/srv/config/scstudio/gamecontrollerdb.txt");
  ::setenv("XDG_CONFIG_HOME", "relative/is/ignored", 1);
  EXPECT_EQ(SdlGamepadSource::user_mapping_path(),
            "/home/participant/.config/scstudio/gamecontrollerdb.txt");
  ::unsetenv("XDG_CONFIG_HOME");
  EXPECT_EQ(SdlGamepadSource::user_mapping_path(),
            "/home/participant/.config/scstudio/gamecontrollerdb.txt");

  restore("XDG_CONFIG_HOME", xdg);
  restore("HOME", home);
}

// --- through bindings to the command ----------------------------------------------------

TEST(SdlGamepadPipeline, StickMotionReachesCommandXOnTheStepThatPollsIt) {
  PadPipeline p(linear_pad_bindings());
  ASSERT_TRUE(p.source);
  VirtualDevice pad({});
  if (!only_virtual_devices()) GTEST_SKIP() << "a real joystick is connected";

  InputCommand c = p.step();
  EXPECT_TRUE(c.device_connected);
  EXPECT_TRUE(c.motion_zero());
  EXPECT_THAT(c.notices, IsEmpty());

  pad.set_axis(kLeftX, 16384);
  pad.set_axis(kLeftY, -32768);  // up on the stick; bound inverted, so +1
  pad.set_button(kDpadUp, true);
  c = p.step();
  EXPECT_NEAR(c.x[0], 16384.0 / 32767.0, 1e-6);
  EXPECT_DOUBLE_EQ(c.x[1], 1.0);
  EXPECT_DOUBLE_EQ(c.x[2], 1.0);

  pad.set_button(kDpadUp, false);
  pad.set_button(kDpadDown, true);
  pad.set_axis(kLeftX, -32768);
  c = p.step();
  EXPECT_DOUBLE_EQ(c.x[0], -1.0);
  EXPECT_DOUBLE_EQ(c.x[2], -1.0);
  EXPECT_EQ(p.pipeline.status().active_devices, std::vector<int>{pad.id()});
}

TEST(SdlGamepadPipeline, ButtonPressesItsActionOnlyOnTheTickItGoesDown) {
  PadPipeline p(linear_pad_bindings());
  ASSERT_TRUE(p.source);
  VirtualDevice pad({});
  if (!only_virtual_devices()) GTEST_SKIP() << "a real joystick is connected";
  const auto open = Action::kGripperOpen, close = Action::kGripperClose;

  EXPECT_FALSE(p.step().is_held(open));
  pad.set_button(kButtonA, true);
  InputCommand c = p.step();
  EXPECT_TRUE(c.is_pressed(open));
  EXPECT_TRUE(c.is_held(open));
  EXPECT_FALSE(c.is_pressed(close));
  c = p.step();  // still held: no new press
  EXPECT_FALSE(c.is_pressed(open));
  EXPECT_TRUE(c.is_held(open));
  pad.set_button(kButtonA, false);
  pad.set_button(kButtonB, true);
  c = p.step();
  EXPECT_FALSE(c.is_held(open));
  EXPECT_TRUE(c.is_pressed(close));
  pad.set_button(kButtonA, true);  // down again: a new press
  EXPECT_TRUE(p.step().is_pressed(open));
  EXPECT_THAT(p.pipeline.take_pressed_actions(), ElementsAre(open, close, open));
}

TEST(SdlGamepadPipeline, DeadZoneGivesExactZeroAndPowerCurveShapesHalfDeflection) {
  const Expected<Bindings> bindings = load_bindings_string(R"(name: Shaped pad
device: gamepad
deadzone: 0.1
curve: {type: power, exponent: 2}
gain: 1.0
x: [{axis: leftx}, {axis: lefty, invert: true}, {positive: dpup, negative: dpdown}]
)",
                                                           "test.yaml");
  ASSERT_TRUE(bindings.ok()) << bindings.error().str();
  PadPipeline p(bindings.value());
  ASSERT_TRUE(p.source);
  VirtualDevice pad({});
  if (!only_virtual_devices()) GTEST_SKIP() << "a real joystick is connected";

  pad.set_axis(kLeftX, 3000);   // 0.0916 < 0.1
  pad.set_axis(kLeftY, -3000);  // inside on the other side too
  InputCommand c = p.step();
  EXPECT_EQ(c.x[0], 0.0);
  EXPECT_EQ(c.x[1], 0.0);
  EXPECT_TRUE(c.motion_zero());

  // Half way: rescaled past the dead-zone, then squared, sign kept.
  const double half = static_cast<double>(16384.0f / 32767.0f);
  const double shaped = std::pow((half - 0.1) / 0.9, 2.0);  // 0.19755
  pad.set_axis(kLeftX, 16384);
  pad.set_axis(kLeftY, 16384);  // down on the stick, bound inverted
  c = p.step();
  EXPECT_NEAR(c.x[0], shaped, 1e-6);
  EXPECT_NEAR(c.x[1], -shaped, 1e-6);
  EXPECT_NEAR(shape_axis(half, 0.1, bindings->curve, 1.0), shaped, 1e-9);

  pad.set_axis(kLeftX, 32767);  // full deflection stays full
  EXPECT_DOUBLE_EQ(p.step().x[0], 1.0);
}

TEST(SdlGamepadPipeline, UnplugMidMotionGivesZeroAndAWarningOnThatStepAndReplugResumes) {
  PadPipeline p(linear_pad_bindings());
  ASSERT_TRUE(p.source);
  auto pad = std::make_unique<VirtualDevice>(VirtualDevice::Spec{.name = "Study Pad"});
  if (!only_virtual_devices()) GTEST_SKIP() << "a real joystick is connected";
  const int first_id = pad->id();
  pad->set_axis(kLeftX, 32767);
  InputCommand c = p.step();
  EXPECT_DOUBLE_EQ(c.x[0], 1.0);
  EXPECT_TRUE(c.device_connected);
  EXPECT_THAT(c.notices, IsEmpty());
  (void)p.pipeline.take_notices();

  pad->detach();  // mid-motion: the stick was still deflected
  c = p.step();
  EXPECT_TRUE(c.motion_zero());
  EXPECT_EQ(c.x, Eigen::Vector3d::Zero());
  EXPECT_FALSE(c.device_connected);
  ASSERT_EQ(c.notices.size(), 1u);
  EXPECT_EQ(c.notices[0].kind, InputNotice::Kind::kLost);
  EXPECT_THAT(c.notices[0].text, HasSubstr("Study Pad"));
  EXPECT_THAT(c.notices[0].text, HasSubstr("disconnected"));
  EXPECT_THAT(p.pipeline.take_notices(), ElementsAre(c.notices[0]));
  const InputStatus status = p.pipeline.status();
  EXPECT_THAT(status.frame.events, ElementsAre(DeviceEvent{DeviceEvent::Kind::kRemoved, first_id,
                                                           DeviceKind::kGamepad, "Study Pad"}));
  // Later steps stay at zero without repeating the warning.
  c = p.step();
  EXPECT_TRUE(c.motion_zero());
  EXPECT_THAT(c.notices, IsEmpty());

  // Plugged in again: a new SDL instance id, same source, pipeline and bindings.
  pad = std::make_unique<VirtualDevice>(VirtualDevice::Spec{.name = "Study Pad"});
  EXPECT_NE(pad->id(), first_id);
  pad->set_axis(kLeftX, 16384);
  c = p.step();
  EXPECT_TRUE(c.device_connected);
  EXPECT_NEAR(c.x[0], 16384.0 / 32767.0, 1e-6);
  ASSERT_EQ(c.notices.size(), 1u);  // the mapper says input resumed
  EXPECT_EQ(c.notices[0].kind, InputNotice::Kind::kResumed);
  EXPECT_THAT(c.notices[0].text, HasSubstr("'Study Pad' (id " + std::to_string(pad->id()) + ")"));
  EXPECT_THAT(c.notices[0].text, HasSubstr("connected"));
  EXPECT_EQ(p.pipeline.status().active_devices, std::vector<int>{pad->id()});
}

// --- raw joysticks ----------------------------------------------------------------------

TEST(SdlJoystick, UnmappedJoystickReportsRawAxesButtonsAndHatDirections) {
  const std::string user_file = test::make_temp_dir("scs-sdl-user") + "/gamecontrollerdb.txt";
  auto source = make_source(test_options(user_file));
  ASSERT_TRUE(source);
  (void)source->take_messages();
  VirtualDevice stick(raw_stick(0x0005, "Raw Stick"));
  const InputFrame added = poll(*source);
  ASSERT_EQ(added.events.size(), 1u);
  EXPECT_EQ(added.events[0].device, DeviceKind::kJoystick);
  const DeviceState* state = added.find(stick.id());
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->kind, DeviceKind::kJoystick);
  EXPECT_EQ(state->name, "Raw Stick");
  EXPECT_EQ(state->axes.size(), 3u);
  EXPECT_EQ(state->buttons.size(), 4u + 4u);  // 4 buttons, then up/right/down/left of hat 0
  EXPECT_EQ(state->hats, 1);
  // The message says how to map it, with the GUID SDL matches (name CRC cleared).
  std::string guid = stick.guid();
  guid.replace(4, 4, "0000");
  EXPECT_THAT(source->take_messages(),
              ElementsAre(connected("Raw Stick", "joystick", stick.id()) +
                          ": no gamepad mapping for GUID " + guid + "; add one to " + user_file +
                          " to use it as a gamepad"));

  stick.set_axis(1, -32768);
  stick.set_axis(2, 8192);
  stick.set_button(2, true);
  stick.set_hat(0, SDL_HAT_RIGHTUP);
  const InputFrame moved = poll(*source, 1);
  state = moved.find(stick.id());
  ASSERT_NE(state, nullptr);
  EXPECT_THAT(state->axes, ElementsAre(0.0f, -1.0f, 8192.0f / 32767.0f));
  EXPECT_THAT(state->buttons, ElementsAre(0, 0, 1, 0, /*hat up*/ 1, /*right*/ 1, 0, 0));
  stick.set_hat(0, SDL_HAT_LEFTDOWN);
  const InputFrame moved_again = poll(*source, 2);
  state = moved_again.find(stick.id());
  ASSERT_NE(state, nullptr);
  EXPECT_THAT(state->buttons, ElementsAre(0, 0, 1, 0, 0, 0, /*down*/ 1, /*left*/ 1));
}

TEST(SdlJoystick, JoystickBindingsFileDrivesTheCommandWithRawControls) {
  const Expected<Bindings> bindings = load_bindings_string(R"(name: Raw stick
device: joystick
deadzone: 0.0
curve: {type: linear}
x: [{axis: axis0}, {axis: axis1, invert: true}, {positive: hat0up, negative: hat0down}]
actions: {gripper_open: button0, gripper_close: hat0left}
)",
                                                           "stick.yaml");
  ASSERT_TRUE(bindings.ok()) << bindings.error().str();
  ASSERT_EQ(bindings->device, DeviceKind::kJoystick);
  PadPipeline p(bindings.value());
  ASSERT_TRUE(p.source);
  VirtualDevice stick(raw_stick(0x0006, "Raw Stick"));
  if (!only_virtual_devices()) GTEST_SKIP() << "a real joystick is connected";

  InputCommand c = p.step();
  EXPECT_TRUE(c.device_connected);
  EXPECT_TRUE(c.motion_zero());
  stick.set_axis(0, 32767);
  stick.set_axis(1, -32768);
  stick.set_hat(0, SDL_HAT_UP);
  stick.set_button(0, true);
  c = p.step();
  EXPECT_DOUBLE_EQ(c.x[0], 1.0);
  EXPECT_DOUBLE_EQ(c.x[1], 1.0);
  EXPECT_DOUBLE_EQ(c.x[2], 1.0);
  EXPECT_TRUE(c.is_pressed(Action::kGripperOpen));
  EXPECT_FALSE(c.is_held(Action::kGripperClose));
  stick.set_hat(0, SDL_HAT_LEFTDOWN);
  c = p.step();
  EXPECT_DOUBLE_EQ(c.x[2], -1.0);
  EXPECT_TRUE(c.is_pressed(Action::kGripperClose));
  EXPECT_FALSE(c.is_pressed(Action::kGripperOpen));
}

// --- mapping files ----------------------------------------------------------------------

TEST(SdlGamepadMappings, UserMappingFileTurnsRawJoystickIntoGamepad) {
  auto sdl = make_source();  // keeps SDL up while the device is attached and the file written
  ASSERT_TRUE(sdl);
  VirtualDevice stick(raw_stick(0x0003, "Raw Stick"));
  const std::string file = test::make_temp_dir("scs-sdl-map") + "/gamecontrollerdb.txt";
  test::write_file(file, stick.guid() +
                             ",Mapped Raw Stick,a:b0,b:b1,x:b2,y:b3,leftx:a0,lefty:a1,"
                             "righttrigger:a2,dpup:h0.1,dpright:h0.2,dpdown:h0.4,dpleft:h0.8,"
                             "platform:Linux,\n");

  auto source = make_source(test_options(file));
  ASSERT_TRUE(source);
  EXPECT_EQ(source->mappings_loaded(), 3);
  EXPECT_THAT(source->take_messages(), ElementsAre(bundled_summary(), "mappings: 1 from " + file));
  stick.set_axis(0, -32768);
  stick.set_axis(2, 32767);
  stick.set_hat(0, SDL_HAT_UP);
  stick.set_button(1, true);
  const InputFrame frame = poll(*source);
  const DeviceState* state = frame.find(stick.id());
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->kind, DeviceKind::kGamepad);
  EXPECT_EQ(state->name, "Mapped Raw Stick");
  ASSERT_EQ(state->axes.size(), std::size_t{kGamepadAxisCount});
  EXPECT_EQ(state->axes[kLeftX], -1.0f);
  EXPECT_EQ(state->axes[kRightTrigger], 1.0f);
  EXPECT_EQ(state->buttons[kDpadUp], 1);
  EXPECT_EQ(state->buttons[kButtonB], 1);
  EXPECT_EQ(state->buttons[kButtonA], 0);
  EXPECT_THAT(source->take_messages(),
              ElementsAre(connected("Mapped Raw Stick", "gamepad", stick.id())));
}

TEST(SdlGamepadMappings, MalformedLinesAreReportedWithFileAndLineAndTheRestStillLoads) {
  auto sdl = make_source();
  ASSERT_TRUE(sdl);
  VirtualDevice stick(raw_stick(0x0004, "Raw Stick"));
  const std::string file = test::make_temp_dir("scs-sdl-map") + "/gamecontrollerdb.txt";
  test::write_file(file,
                   "# my controllers\n"                                                      // 1
                   "\n"                                                                      // 2
                   "this line is not a mapping\n"                                            // 3
                   "0300000000000000000000000000000,Short GUID,a:b0,platform:Linux,\n"       // 4
                   "03000000000000000000000000000001,No mappings,\n"                         // 5
                   "03000000000000000000000000000002,Windows only,a:b0,platform:Windows,\n"  // 6
                   "03000000000000000000000000000003,Typo,a:b0,lefx:a0,platform:Linux,\n"    // 7
                       + stick.guid() +
                       ",Mapped Raw Stick,a:b0,leftx:a0,platform:Linux,\r\n");  // 8

  auto source = make_source(test_options(file));
  ASSERT_TRUE(source);
  const std::string skipped = ": not a mapping (expected GUID,name,mappings), skipped";
  EXPECT_THAT(
      source->take_messages(),
      ElementsAre(
          bundled_summary(), file + ":3" + skipped, file + ":4" + skipped, file + ":5" + skipped,
          file + ":7: 'lefx:a0' is not a controller element SDL understands, ignored",
          "mappings: 2 from " + file + " (1 for other platforms skipped), 3 bad line(s) skipped"));
  EXPECT_EQ(source->mappings_loaded(), 2 + 2);
  const InputFrame frame = poll(*source);
  const DeviceState* state = frame.find(stick.id());
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->kind, DeviceKind::kGamepad);  // line 8, after the bad ones
  EXPECT_EQ(state->name, "Mapped Raw Stick");
}

TEST(SdlGamepadMappings, CommunityDatabaseLinesLoadAsSdlTakesThemWithOneInfoLine) {
  auto sdl = make_source();
  ASSERT_TRUE(sdl);
  // Lines of SDL_GameControllerDB's gamecontrollerdb.txt: a Windows one, two Linux ones as
  // they are there (the "xinput" line: a GUID SDL's parser takes), and two Linux mappings
  // written like the database's newer entries, naming SDL 3's extra buttons (misc2...),
  // which this SDL ignores.
  const std::string file = test::make_temp_dir("scs-sdl-map") + "/gamecontrollerdb.txt";
  test::write_file(
      file,
      "# Game Controller DB for SDL in 2.0.16 format\n"
      "# Windows\n"
      "03000000c82d00000360000000000000,8BitDo Pro 2,a:b1,b:b0,back:b10,dpdown:h0.4,"
      "dpleft:h0.8,dpright:h0.2,dpup:h0.1,guide:b12,leftshoulder:b6,leftstick:b13,"
      "lefttrigger:b8,leftx:a0,lefty:a1,rightshoulder:b7,rightstick:b14,righttrigger:b9,"
      "rightx:a3,righty:a4,start:b11,x:b4,y:b3,platform:Windows,\n"
      "\n"
      "# Linux\n"
      "03000000c82d00000031000011010000,8BitDo Wireless Adapter (DInput),a:b0,b:b1,back:b10,"
      "dpdown:h0.4,dpleft:h0.8,dpright:h0.2,dpup:h0.1,guide:b2,leftshoulder:b6,leftstick:b13,"
      "lefttrigger:b8,leftx:a0,lefty:a1,rightshoulder:b7,rightstick:b14,righttrigger:b9,"
      "rightx:a2,righty:a3,start:b11,x:b3,y:b4,platform:Linux,\n"
      "xinput,XInput Controller,a:b0,b:b1,back:b6,dpdown:h0.4,dpleft:h0.8,dpright:h0.2,"
      "dpup:h0.1,guide:b8,leftshoulder:b4,leftstick:b9,lefttrigger:a2,leftx:a0,lefty:a1,"
      "rightshoulder:b5,rightstick:b10,righttrigger:a5,rightx:a3,righty:a4,start:b7,x:b2,y:b3,"
      "platform:Linux,\n"
      "030000004c050000e60c000011010000,PS5 Controller,a:b1,b:b2,back:b8,dpdown:h0.4,"
      "dpleft:h0.8,dpright:h0.2,dpup:h0.1,guide:b12,leftshoulder:b4,leftstick:b10,"
      "lefttrigger:a3,leftx:a0,lefty:a1,misc1:b13,misc2:b14,rightshoulder:b5,rightstick:b11,"
      "righttrigger:a4,rightx:a2,righty:a5,start:b9,x:b0,y:b3,platform:Linux,\n"
      "03000000de2800000512000011010000,Steam Deck,a:b3,b:b4,back:b11,dpdown:b17,dpleft:b18,"
      "dpright:b19,dpup:b16,guide:b13,leftshoulder:b7,leftstick:b14,lefttrigger:a9,leftx:a0,"
      "lefty:a1,misc1:b2,misc2:b21,misc3:b22,paddle1:b21,paddle2:b20,rightshoulder:b8,"
      "rightstick:b15,righttrigger:a8,rightx:a2,righty:a3,start:b12,x:b5,y:b6,platform:Linux,\n");

  auto source = make_source(test_options(file));
  ASSERT_TRUE(source);
  SDL_version v;
  SDL_GetVersion(&v);
  const std::string sdl_version =
      std::to_string(v.major) + "." + std::to_string(v.minor) + "." + std::to_string(v.patch);
  // No warnings: the summary is the one line, and info (it says nothing went wrong).
  EXPECT_THAT(
      source->take_messages(),
      ElementsAre(bundled_summary(),
                  "mappings: 4 from " + file +
                      " (1 for other platforms skipped); 2 of them name elements SDL " +
                      sdl_version + " does not know, which it ignores: misc2 (2), misc3 (1)"));
  EXPECT_EQ(source->mappings_loaded(), 2 + 4);  // the xinput line included
}

TEST(SdlGamepadMappings, BundledDefaultFileLoadsWithoutErrorsAndMapsItsTestSticks) {
  EXPECT_EQ(SdlGamepadSource::default_mapping_path(), assets_dir() + "/input/gamecontrollerdb.txt");
  ASSERT_TRUE(std::filesystem::exists(SdlGamepadSource::default_mapping_path()));
  SdlGamepadOptions options = test_options();
  options.default_mapping_file.clear();  // the real default
  auto source = make_source(options);
  ASSERT_TRUE(source);
  EXPECT_THAT(source->take_messages(),
              ElementsAre("mappings: 2 from " + SdlGamepadSource::default_mapping_path()));
  EXPECT_EQ(source->mappings_loaded(), 2);

  VirtualDevice::Spec generic = raw_stick(0x0001, "Generic Stick");
  generic.axes = 6;
  generic.buttons = 8;
  VirtualDevice::Spec one_handed = raw_stick(0x0002, "One-handed Stick");
  VirtualDevice stick(generic);
  VirtualDevice one(one_handed);
  stick.set_hat(0, SDL_HAT_DOWN);
  stick.set_axis(4, 32767);
  one.set_axis(1, 32767);   // lefty:a1~
  one.set_axis(2, -32768);  // righttrigger:-a2
  const InputFrame frame = poll(*source);

  const DeviceState* s = frame.find(stick.id());
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->kind, DeviceKind::kGamepad);
  EXPECT_EQ(s->name, "scstudio test stick");
  EXPECT_EQ(s->buttons[kDpadDown], 1);
  EXPECT_EQ(s->buttons[kDpadUp], 0);
  EXPECT_EQ(s->axes[kLeftTrigger], 1.0f);

  s = frame.find(one.id());
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->kind, DeviceKind::kGamepad);
  EXPECT_EQ(s->name, "scstudio one-handed test stick");
  EXPECT_EQ(s->axes[kLeftY], -1.0f);
  EXPECT_EQ(s->axes[kLeftTrigger], 0.0f);
  EXPECT_EQ(s->axes[kRightTrigger], 1.0f);
  EXPECT_THAT(source->take_messages(),
              ElementsAre(connected("scstudio test stick", "gamepad", stick.id()),
                          connected("scstudio one-handed test stick", "gamepad", one.id())));
}

TEST(SdlGamepadMappings, MissingDefaultFileIsAWarningAndMissingUserFileIsSilent) {
  const std::string dir = test::make_temp_dir("scs-sdl-missing");
  SdlGamepadOptions options;
  options.default_mapping_file = dir + "/default/gamecontrollerdb.txt";
  options.user_mapping_file = dir + "/user/gamecontrollerdb.txt";
  auto source = make_source(options);
  ASSERT_TRUE(source);  // not a failure: SDL's built-in mappings still apply
  EXPECT_THAT(source->take_messages(),
              ElementsAre("mappings: " + options.default_mapping_file +
                          " not found; using SDL's built-in mappings only"));
  EXPECT_EQ(source->mappings_loaded(), 0);
  VirtualDevice pad({});
  const InputFrame frame = poll(*source);
  ASSERT_NE(frame.find(pad.id()), nullptr);
  EXPECT_EQ(frame.find(pad.id())->kind, DeviceKind::kGamepad);
}

}  // namespace
}  // namespace scs
