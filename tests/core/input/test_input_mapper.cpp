// Bindings applied to frames: shaping, edges, dead-man, scanning, merging, and the safety
// rule that no input (or a lost device) is exactly zero motion.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/input/input_mapper.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

Bindings parse(const std::string& yaml) {
  Expected<Bindings> b = load_bindings_string(yaml, "test.yaml");
  EXPECT_TRUE(b.ok()) << b.error().str();
  return b.ok() ? b.value() : Bindings{};
}

DeviceState pad(int id, float leftx = 0.f, float lefty = 0.f) {
  DeviceState d;
  d.id = id;
  d.kind = DeviceKind::kGamepad;
  d.name = "Pad";
  d.axes.assign(kGamepadAxisCount, 0.f);
  d.axes[0] = leftx;
  d.axes[1] = lefty;
  d.buttons.assign(kGamepadButtonCount, 0);
  return d;
}

DeviceState keyboard(std::vector<std::string> keys) {
  DeviceState d;
  d.id = kKeyboardDeviceId;
  d.kind = DeviceKind::kKeyboard;
  d.name = "Keyboard";
  std::sort(keys.begin(), keys.end());
  d.keys = std::move(keys);
  return d;
}

InputFrame frame(std::int64_t tick, std::vector<DeviceState> devices) {
  InputFrame f;
  f.tick = tick;
  f.devices = std::move(devices);
  return f;
}

const char* kPad =
    "name: p\ndevice: gamepad\ndeadzone: 0.1\ncurve: {type: linear}\n"
    "x: [{axis: leftx}, {axis: lefty, invert: true}, {positive: dpup, negative: dpdown}]\n"
    "c: [{axis: leftx}]\n"
    "discrete: {+x: leftx+, -x: leftx-}\n"
    "actions: {gripper_close: a, pause: start}\n";

TEST(InputMapper, NoDeviceAndNoDeflectionGiveExactlyZero) {
  InputMapper m(parse(kPad));
  InputCommand none = m.apply(frame(0, {}));
  EXPECT_TRUE(none.motion_zero());
  EXPECT_FALSE(none.device_connected);
  InputCommand rest = m.apply(frame(1, {pad(3, 0.05f, -0.08f)}));  // inside the dead-zone
  EXPECT_TRUE(rest.device_connected);
  EXPECT_TRUE(rest.motion_zero());
  EXPECT_EQ(rest.x, Eigen::Vector3d::Zero());
}

TEST(InputMapper, ShapingRescalesTheDeadzoneThenCurvesAndClamps) {
  EXPECT_EQ(shape_axis(0.1, 0.1, {}, 1.0), 0.0);
  EXPECT_NEAR(shape_axis(0.55, 0.1, {}, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(shape_axis(-0.55, 0.1, {}, 1.0), -0.5, 1e-12);
  ResponseCurve power{ResponseCurve::Kind::kPower, 2.0, 0.0};
  EXPECT_NEAR(shape_axis(0.55, 0.1, power, 1.0), 0.25, 1e-12);
  ResponseCurve expo{ResponseCurve::Kind::kExpo, 2.0, 0.5};
  EXPECT_NEAR(shape_axis(0.5, 0.0, expo, 1.0), 0.5 * 0.5 + 0.5 * 0.125, 1e-12);
  EXPECT_EQ(shape_axis(1.0, 0.1, {}, 3.0), 1.0);  // gain never exceeds full scale
  EXPECT_EQ(shape_axis(std::nan(""), 0.1, {}, 1.0), 0.0);
}

TEST(InputMapper, AxesInversionAndButtonPairsReachX) {
  InputMapper m(parse(kPad));
  DeviceState d = pad(3, 1.0f, 1.0f);
  d.buttons[static_cast<std::size_t>(gamepad_button_index("dpup"))] = 1;
  const InputCommand c = m.apply(frame(0, {d}));
  EXPECT_DOUBLE_EQ(c.x[0], 1.0);
  EXPECT_DOUBLE_EQ(c.x[1], -1.0);  // inverted: SDL's +y is down
  EXPECT_DOUBLE_EQ(c.x[2], 1.0);
  ASSERT_EQ(c.c.size(), 1);
  EXPECT_DOUBLE_EQ(c.c[0], 1.0);
  EXPECT_TRUE(c.discrete_held[static_cast<int>(DiscreteAction::kPlusX)]);
  EXPECT_EQ(c.discrete_pressed, DiscreteAction::kPlusX);
}

TEST(InputMapper, AButtonIsPressedOnTheTickItGoesDownOnly) {
  InputMapper m(parse(kPad));
  DeviceState up = pad(3);
  DeviceState down = pad(3);
  down.buttons[static_cast<std::size_t>(gamepad_button_index("a"))] = 1;
  EXPECT_FALSE(m.apply(frame(0, {up})).is_pressed(Action::kGripperClose));
  const InputCommand first = m.apply(frame(1, {down}));
  EXPECT_TRUE(first.is_pressed(Action::kGripperClose));
  EXPECT_TRUE(first.is_held(Action::kGripperClose));
  const InputCommand second = m.apply(frame(2, {down}));
  EXPECT_FALSE(second.is_pressed(Action::kGripperClose));
  EXPECT_TRUE(second.is_held(Action::kGripperClose));
}

TEST(InputMapper, LosingTheDrivingDeviceStopsMotionOnThatTickAndWarns) {
  InputMapper m(parse(kPad));
  EXPECT_GT(m.apply(frame(0, {pad(3, 0.9f)})).x[0], 0.5);
  const InputCommand lost = m.apply(frame(1, {}));
  EXPECT_TRUE(lost.motion_zero());
  ASSERT_EQ(lost.notices.size(), 1u);
  EXPECT_EQ(lost.notices[0].kind, InputNotice::Kind::kLost);
  EXPECT_EQ(lost.notices[0].device, DeviceKind::kGamepad);
  EXPECT_EQ(lost.notices[0].id, 3);
  EXPECT_EQ(lost.notices[0].text, "gamepad 'Pad' (id 3) disconnected: motion stopped");
  EXPECT_TRUE(m.apply(frame(2, {})).notices.empty());  // said once
  // Re-plugged (SDL gives it a new id): input resumes, and the user is told.
  const InputCommand back = m.apply(frame(3, {pad(4, 0.9f)}));
  EXPECT_GT(back.x[0], 0.5);
  ASSERT_EQ(back.notices.size(), 1u);
  EXPECT_EQ(back.notices[0].kind, InputNotice::Kind::kResumed);
  EXPECT_EQ(back.notices[0].id, 4);
  EXPECT_THAT(back.notices[0].text, HasSubstr("connected: input resumed"));
}

TEST(InputMapper, AButtonHeldWhileReconnectingIsNotAFreshPress) {
  InputMapper m(parse(kPad));
  DeviceState held = pad(5);
  held.buttons[static_cast<std::size_t>(gamepad_button_index("start"))] = 1;
  EXPECT_FALSE(m.apply(frame(0, {held})).is_pressed(Action::kPause));
}

TEST(InputMapper, AfterAPauseAControlHeldThroughItIsNotPressedAgain) {
  InputMapper m(parse(kPad));
  DeviceState up = pad(3);
  DeviceState start = pad(3);
  start.buttons[static_cast<std::size_t>(gamepad_button_index("start"))] = 1;
  (void)m.apply(frame(0, {up}));
  InputFrame resumed = frame(1, {start});
  resumed.edges_reset = true;  // the press was seen (it resumed the run) while paused
  EXPECT_FALSE(m.apply(resumed).is_pressed(Action::kPause));
  (void)m.apply(frame(2, {up}));
  EXPECT_TRUE(m.apply(frame(3, {start})).is_pressed(Action::kPause));
}

TEST(InputMapper, DeadmanMustBeHeldForAnyMotion) {
  InputMapper m(parse(std::string(kPad) + "deadman: leftshoulder\n"));
  const InputCommand blocked = m.apply(frame(0, {pad(1, 1.0f, 1.0f)}));
  EXPECT_TRUE(blocked.deadman_blocked);
  EXPECT_TRUE(blocked.motion_zero());
  DeviceState held = pad(1, 1.0f, 1.0f);
  held.buttons[static_cast<std::size_t>(gamepad_button_index("leftshoulder"))] = 1;
  const InputCommand moving = m.apply(frame(1, {held}));
  EXPECT_FALSE(moving.deadman_blocked);
  EXPECT_DOUBLE_EQ(moving.x[0], 1.0);
}

TEST(InputMapper, KeysDriveAxesAndActions) {
  InputMapper m(parse(
      "name: k\ndevice: keyboard\nx: [{positive: W, negative: S}, {positive: A, negative: D}, "
      "null]\nactions: {gripper_open: O}\n"));
  const InputCommand c = m.apply(frame(0, {keyboard({"W", "D", "O"})}));
  EXPECT_EQ(c.x, Eigen::Vector3d(1.0, -1.0, 0.0));
  EXPECT_TRUE(c.is_pressed(Action::kGripperOpen));
  const InputCommand both = m.apply(frame(1, {keyboard({"W", "S"})}));
  EXPECT_EQ(both.x[0], 0.0);  // opposite keys cancel
}

TEST(InputMapper, JoystickHatsAreButtonsAfterTheRawButtons) {
  InputMapper m(
      parse("name: j\ndevice: joystick\nx: [{axis: axis1}, {positive: hat0up, "
            "negative: hat0down}, {positive: button1}]\n"));
  DeviceState j;
  j.id = 2;
  j.kind = DeviceKind::kJoystick;
  j.axes = {0.f, -1.f};
  j.buttons = {0, 1, /*hat0 up,right,down,left*/ 1, 0, 0, 0};
  j.hats = 1;
  const InputCommand c = m.apply(frame(0, {j}));
  EXPECT_EQ(c.x, Eigen::Vector3d(-1.0, 1.0, 1.0));
}

TEST(InputMapper, ScanningStepsWithOneSwitchAndActsWithTheOther) {
  InputMapper m(
      parse("name: s\ndevice: keyboard\nc: [null]\nscan: {next: Space, act: Return, "
            "items: [+x, -z, gripper_close]}\n"));
  EXPECT_EQ(m.apply(frame(0, {keyboard({})})).scan_index, 0);
  const InputCommand act0 = m.apply(frame(1, {keyboard({"Return"})}));
  EXPECT_EQ(act0.x, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(act0.c[0], 1.0);
  EXPECT_EQ(m.apply(frame(2, {keyboard({"Space"})})).scan_index, 1);
  EXPECT_EQ(m.apply(frame(3, {keyboard({"Space"})})).scan_index, 1);  // held: one step
  const InputCommand act1 = m.apply(frame(4, {keyboard({"Return"})}));
  EXPECT_EQ(act1.x, Eigen::Vector3d(0.0, 0.0, -1.0));
  (void)m.apply(frame(5, {keyboard({"Space"})}));
  const InputCommand act2 = m.apply(frame(6, {keyboard({"Return"})}));
  EXPECT_TRUE(act2.motion_zero());
  EXPECT_TRUE(act2.is_pressed(Action::kGripperClose));
  (void)m.apply(frame(7, {keyboard({"Space"})}));
  EXPECT_EQ(m.apply(frame(8, {keyboard({})})).scan_index, 0);  // wraps around
}

TEST(InputMapper, MergedCommandsSumClampAndOrButtons) {
  InputCommand a, b;
  a.x = {0.8, 0.0, 0.0};
  a.c = Eigen::VectorXd::Constant(2, 0.5);
  a.held[static_cast<int>(Action::kPause)] = true;
  b.x = {0.8, -0.2, 0.0};
  b.c = Eigen::VectorXd::Constant(1, 0.25);
  b.pressed[static_cast<int>(Action::kAbort)] = true;
  b.notices = {{InputNotice::Kind::kLost, DeviceKind::kGamepad, 2, "w"}};
  const InputCommand m = merge_commands({a, b}, 7);
  EXPECT_EQ(m.tick, 7);
  EXPECT_EQ(m.x, Eigen::Vector3d(1.0, -0.2, 0.0));
  ASSERT_EQ(m.c.size(), 2);
  EXPECT_DOUBLE_EQ(m.c[0], 0.75);
  EXPECT_DOUBLE_EQ(m.c[1], 0.5);
  EXPECT_TRUE(m.is_held(Action::kPause));
  EXPECT_TRUE(m.is_pressed(Action::kAbort));
  ASSERT_EQ(m.notices.size(), 1u);
  EXPECT_EQ(m.notices[0].text, "w");
}

}  // namespace
}  // namespace scs
