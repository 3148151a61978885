// The binding editor's logic (ui/binding_edit.h): capturing the next control a user moves,
// and what binding it to a row does to the Bindings.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/input/bindings.h"
#include "ui/binding_edit.h"

namespace scs::test {
namespace {

using ui::BindingRow;
using ui::CapturedControl;
using ui::ControlCapture;

DeviceState gamepad(int id) {
  DeviceState d;
  d.id = id;
  d.kind = DeviceKind::kGamepad;
  d.name = "Pad";
  d.axes.assign(kGamepadAxisCount, 0.0f);
  d.buttons.assign(kGamepadButtonCount, 0);
  return d;
}

DeviceState keyboard(std::vector<std::string> keys = {}) {
  DeviceState d;
  d.id = kKeyboardDeviceId;
  d.kind = DeviceKind::kKeyboard;
  d.name = "Keyboard";
  std::sort(keys.begin(), keys.end());
  d.keys = std::move(keys);
  return d;
}

InputFrame frame_of(std::vector<DeviceState> devices) {
  InputFrame f;
  f.devices = std::move(devices);
  return f;
}

const BindingRow& row(const std::vector<BindingRow>& rows, const std::string& label) {
  const auto it =
      std::find_if(rows.begin(), rows.end(), [&](const BindingRow& r) { return r.label == label; });
  if (it == rows.end()) throw std::runtime_error("no row " + label);
  return *it;
}

TEST(InputBindingEdit, CaptureTakesTheNextButtonThatGoesDown) {
  DeviceState pad = gamepad(3);
  pad.buttons[0] = 1;  // "a" held when the capture starts: not the answer
  ControlCapture capture;
  capture.start(DeviceKind::kGamepad, frame_of({pad, keyboard()}));
  EXPECT_TRUE(capture.active());
  EXPECT_FALSE(capture.update(frame_of({pad, keyboard({"W"})}))) << "another kind's key";
  pad.axes[0] = 0.3f;  // a small wobble
  EXPECT_FALSE(capture.update(frame_of({pad})));
  pad.buttons[1] = 1;  // "b"
  const auto got = capture.update(frame_of({pad}));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->control, "b");
  EXPECT_FALSE(got->analog);
  EXPECT_EQ(got->device_id, 3);
  EXPECT_FALSE(capture.active()) << "one capture, one control";
}

TEST(InputBindingEdit, AHeldButtonCountsAfterItIsReleasedAndPressedAgain) {
  DeviceState pad = gamepad(3);
  pad.buttons[0] = 1;
  ControlCapture capture;
  capture.start(DeviceKind::kGamepad, frame_of({pad}));
  EXPECT_FALSE(capture.update(frame_of({pad})));
  pad.buttons[0] = 0;
  EXPECT_FALSE(capture.update(frame_of({pad})));
  pad.buttons[0] = 1;
  const auto got = capture.update(frame_of({pad}));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->control, "a");
}

TEST(InputBindingEdit, AnAxisCountsWhenMovedPastHalfWayFromWhereItWas) {
  DeviceState pad = gamepad(3);
  pad.axes[1] = 0.2f;  // lefty resting a little off centre
  ControlCapture capture;
  capture.start(DeviceKind::kGamepad, frame_of({pad}));
  pad.axes[1] = 0.6f;  // 0.4 from its start: not yet
  EXPECT_FALSE(capture.update(frame_of({pad})));
  pad.axes[1] = -0.4f;  // 0.6 the other way
  const auto got = capture.update(frame_of({pad}));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->control, "lefty");
  EXPECT_TRUE(got->analog);
  EXPECT_EQ(got->direction, -1);
}

TEST(InputBindingEdit, ADevicePluggedInDuringTheCaptureStartsAtRest) {
  ControlCapture capture;
  capture.start(DeviceKind::kGamepad, frame_of({keyboard()}));
  DeviceState pad = gamepad(5);
  pad.axes[5] = 1.0f;  // a trigger that reads fully pressed when it appears
  EXPECT_FALSE(capture.update(frame_of({pad})));
  pad.axes[5] = 0.0f;
  const auto got = capture.update(frame_of({pad}));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->control, "righttrigger");
  EXPECT_EQ(got->direction, -1);
}

TEST(InputBindingEdit, KeysAndJoystickHatsAreNamed) {
  ControlCapture capture;
  capture.start(DeviceKind::kKeyboard, frame_of({keyboard({"Left Shift"})}));
  const auto key = capture.update(frame_of({keyboard({"Left Shift", "P"})}));
  ASSERT_TRUE(key);
  EXPECT_EQ(key->control, "P");

  DeviceState stick;
  stick.id = 9;
  stick.kind = DeviceKind::kJoystick;
  stick.axes.assign(2, 0.0f);
  stick.buttons.assign(3 + 4, 0);  // 3 buttons, one hat
  stick.hats = 1;
  EXPECT_EQ(ui::button_name(stick, 2), "button2");
  EXPECT_EQ(ui::button_name(stick, 3), "hat0up");
  EXPECT_EQ(ui::button_name(stick, 6), "hat0left");
  EXPECT_EQ(ui::axis_name(stick, 1), "axis1");
  capture.start(DeviceKind::kJoystick, frame_of({stick}));
  stick.buttons[4] = 1;
  const auto hat = capture.update(frame_of({stick}));
  ASSERT_TRUE(hat);
  EXPECT_EQ(hat->control, "hat0right");
  EXPECT_TRUE(is_valid_control(DeviceKind::kJoystick, hat->control));
}

TEST(InputBindingEdit, RowsCoverEveryChannel) {
  Bindings b;
  b.device = DeviceKind::kKeyboard;
  const std::vector<BindingRow> rows = ui::binding_rows(b);
  // x1..x3, c1..c2, rotation1..3 with + and -, six discrete, nine actions, the dead-man.
  EXPECT_EQ(rows.size(), 2u * 8u + 6u + 9u + 1u);
  EXPECT_NO_THROW(row(rows, "x1 +"));
  EXPECT_NO_THROW(row(rows, "c2 -"));
  EXPECT_NO_THROW(row(rows, "rotation3 +"));
  EXPECT_NO_THROW(row(rows, "discrete -z"));
  EXPECT_NO_THROW(row(rows, "pause"));
  EXPECT_NO_THROW(row(rows, "deadman"));
  b.scan = ScanBinding{{"Space"}, {"Return"}, {"+x"}};
  EXPECT_EQ(ui::row_control(b, row(ui::binding_rows(b), "scan next")), "Space");
}

TEST(InputBindingEdit, AssigningKeysToAxisRowsMakesAPair) {
  Bindings b;
  b.device = DeviceKind::kKeyboard;
  const std::vector<BindingRow> rows = ui::binding_rows(b);
  EXPECT_EQ(ui::assign_control(b, row(rows, "x2 +"), {kKeyboardDeviceId, "Keyboard", "A"}), "");
  EXPECT_EQ(ui::assign_control(b, row(rows, "x2 -"), {kKeyboardDeviceId, "Keyboard", "D"}), "");
  ASSERT_EQ(b.x.size(), 3u) << "x comes in threes";
  ASSERT_TRUE(b.x[1].positive && b.x[1].negative);
  EXPECT_EQ(b.x[1].positive->control, "A");
  EXPECT_EQ(b.x[1].negative->control, "D");
  EXPECT_EQ(ui::row_control(b, row(rows, "x2 +")), "A");
  EXPECT_EQ(ui::row_control(b, row(rows, "x1 +")), "");

  // An inverted pair: its negative control gives +1, and remapping keeps that meaning.
  b.x[1].invert = true;
  EXPECT_EQ(ui::row_control(b, row(rows, "x2 +")), "D");
  EXPECT_EQ(ui::assign_control(b, row(rows, "x2 +"), {kKeyboardDeviceId, "Keyboard", "J"}), "");
  EXPECT_FALSE(b.x[1].invert);
  EXPECT_EQ(b.x[1].positive->control, "J");
  EXPECT_EQ(b.x[1].negative->control, "A");

  EXPECT_EQ(ui::rows_using(b, "J", row(rows, "pause")), std::vector<std::string>{"x2 +"});
  ui::clear_control(b, row(rows, "x2 +"));
  EXPECT_FALSE(b.x[1].positive);
  EXPECT_TRUE(b.x[1].negative) << "the other side stays";

  // A key that SDL does not know is refused.
  EXPECT_NE(ui::assign_control(b, row(rows, "pause"), {kKeyboardDeviceId, "Keyboard", "Nope"}), "");
  EXPECT_FALSE(b.actions[static_cast<int>(Action::kPause)]);
}

TEST(InputBindingEdit, AssigningAnAxisFollowsTheWayItMoved) {
  Bindings b;
  b.device = DeviceKind::kGamepad;
  const std::vector<BindingRow> rows = ui::binding_rows(b);
  // Stick pushed up (lefty -1 in SDL) for "x1 +": lefty, inverted.
  EXPECT_EQ(ui::assign_control(b, row(rows, "x1 +"), {3, "Pad", "lefty", true, -1}), "");
  ASSERT_TRUE(b.x[0].axis);
  EXPECT_EQ(b.x[0].axis->control, "lefty");
  EXPECT_TRUE(b.x[0].invert);
  EXPECT_EQ(ui::row_control(b, row(rows, "x1 -")), "lefty (axis, inverted)");
  // Pushed right (+) for "c1 -": inverted too; c grows to hold c1 only.
  EXPECT_EQ(ui::assign_control(b, row(rows, "c1 -"), {3, "Pad", "leftx", true, +1}), "");
  ASSERT_EQ(b.c.size(), 1u);
  EXPECT_TRUE(b.c[0].invert);
  // A button replaces the axis by one side of a pair.
  EXPECT_EQ(ui::assign_control(b, row(rows, "x1 -"), {3, "Pad", "dpdown"}), "");
  EXPECT_FALSE(b.x[0].axis);
  EXPECT_FALSE(b.x[0].invert);
  EXPECT_EQ(b.x[0].negative->control, "dpdown");
  // An axis for an action: "past half way" the way it moved.
  EXPECT_EQ(ui::assign_control(b, row(rows, "gripper_close"), {3, "Pad", "righttrigger", true, 1}),
            "");
  EXPECT_EQ(b.actions[static_cast<int>(Action::kGripperClose)]->control, "righttrigger+");
  EXPECT_EQ(ui::assign_control(b, row(rows, "deadman"), {3, "Pad", "leftshoulder"}), "");
  EXPECT_EQ(b.deadman->control, "leftshoulder");
  ui::clear_control(b, row(rows, "deadman"));
  EXPECT_FALSE(b.deadman);
  // The result is a valid bindings file.
  b.name = "edited";
  const Expected<Bindings> back = load_bindings_string(bindings_to_yaml(b), "edited.yaml");
  ASSERT_TRUE(back.ok()) << back.error().str();
  Bindings expected = b;
  expected.source = back->source;
  EXPECT_EQ(*back, expected);
}

}  // namespace
}  // namespace scs::test
