// Bindings files: every shipped one loads and round-trips; a mistake names file, line,
// column and key, and all mistakes of a file are counted, not just the first.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/input/bindings.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

TEST(InputBindings, EveryShippedBindingsFileLoadsAndRoundTrips) {
  const std::vector<std::string> names = shipped_bindings_names();
  EXPECT_THAT(names, ::testing::IsSupersetOf({"gamepad", "keyboard", "one-handed", "switch"}));
  for (const std::string& name : names) {
    Expected<Bindings> b = load_shipped_bindings(name);
    ASSERT_TRUE(b.ok()) << b.error().str();
    EXPECT_FALSE(b->name.empty()) << name;
    Expected<Bindings> again = load_bindings_string(bindings_to_yaml(*b), "again.yaml");
    ASSERT_TRUE(again.ok()) << name << ": " << again.error().str() << "\n" << bindings_to_yaml(*b);
    again->source = b->source;
    EXPECT_EQ(*again, *b) << name << "\n" << bindings_to_yaml(*b);
  }
}

TEST(InputBindings, ShippedLayoutsBindWhatTheirUsersNeed) {
  const Bindings pad = load_shipped_bindings("gamepad").value();
  EXPECT_EQ(pad.device, DeviceKind::kGamepad);
  EXPECT_EQ(pad.x.size(), 3u);
  EXPECT_EQ(pad.c.size(), 2u);
  for (const auto& d : pad.discrete) EXPECT_TRUE(d.has_value());
  for (const auto& a : pad.actions) EXPECT_TRUE(a.has_value());
  const Bindings keys = load_shipped_bindings("keyboard").value();
  EXPECT_EQ(keys.device, DeviceKind::kKeyboard);
  for (const auto& a : keys.actions) EXPECT_TRUE(a.has_value());
  const Bindings sw = load_shipped_bindings("switch").value();
  ASSERT_TRUE(sw.scan.has_value());
  EXPECT_EQ(sw.scan->next.control, "Space");
  EXPECT_EQ(sw.scan->act.control, "Return");
}

TEST(InputBindings, KeyNamesAreCanonicalisedAsSdlSpellsThem) {
  auto b = load_bindings_string(
      "name: k\ndevice: keyboard\nx: [{positive: left shift, negative: w}, null, null]\n",
      "k.yaml");
  ASSERT_TRUE(b.ok()) << b.error().str();
  EXPECT_EQ(b->x[0].positive->control, "Left Shift");
  EXPECT_EQ(b->x[0].negative->control, "W");
}

struct BadCase {
  const char* yaml;
  int line;
  const char* message;
  const char* key;
};

TEST(InputBindings, EachMistakeNamesFileLineAndKey) {
  const BadCase cases[] = {
      {"name: p\ndevice: gamepad\nx: [{axis: leftx}, {axis: lefty}, {axis: rihgty}]\n", 3,
       "'rihgty' is not an axis of a gamepad", "x[2].axis"},
      {"name: p\ndevice: gamepad\ndeadzoen: 0.1\n", 3, "did you mean 'deadzone'", "deadzoen"},
      {"name: p\ndevice: wheel\n", 2, "unknown device 'wheel'", "device"},
      {"name: p\ndevice: gamepad\nactions: {gripper_close: leftx}\n", 3,
       "an axis, not a button (add + or -)", "actions.gripper_close"},
      {"name: p\ndevice: gamepad\nactions: {grip: a}\n", 3, "unknown key 'grip'", "actions.grip"},
      {"name: p\ndevice: keyboard\nx: [{axis: W}, null, null]\n", 3,
       "a keyboard has no analog axes", "x[0].axis"},
      {"name: p\ndevice: keyboard\nactions: {pause: Hyper Space}\n", 3, "unknown key 'Hyper Space'",
       "actions.pause"},
      {"name: p\ndevice: gamepad\nx: [{axis: leftx}]\n", 3, "expected 3 entries, got 1", "x"},
      {"name: p\ndevice: gamepad\ndeadzone: 1.5\n", 3, "dead-zone must lie in [0, 0.95]",
       "deadzone"},
      {"name: p\ndevice: gamepad\ncurve: {type: power, exponent: \"2\"}\n", 3, "",
       "curve.exponent"},
      {"name: p\ndevice: gamepad\ncurve: {type: cubic}\n", 3, "unknown curve type 'cubic'",
       "curve.type"},
      {"device: gamepad\n", 1, "missing required key 'name'", "name"},
      {"name: p\ndevice: gamepad\nscan: {next: a, act: b, items: [+w]}\n", 3,
       "unknown scan item '+w'", "scan.items[0]"},
      {"name: p\ndevice: gamepad\nx: [{axis: leftx, positive: a}, null, null]\n", 3,
       "give either 'axis' or 'positive'/'negative'", "x[0]"},
      {"name: [p\n", 2, "YAML syntax error", ""},
  };
  for (const BadCase& c : cases) {
    Expected<Bindings> b = load_bindings_string(c.yaml, "bad.yaml");
    ASSERT_FALSE(b.ok()) << c.yaml;
    EXPECT_EQ(b.error().file, "bad.yaml");
    EXPECT_EQ(b.error().line, c.line) << c.yaml << b.error().str();
    EXPECT_GT(b.error().column, 0) << c.yaml << b.error().str();
    EXPECT_THAT(b.error().message, HasSubstr(c.message)) << c.yaml;
    EXPECT_EQ(b.error().element, c.key) << c.yaml << b.error().str();
  }
}

TEST(InputBindings, AllMistakesOfAFileAreCounted) {
  auto b = load_bindings_string(
      "name: p\ndevice: gamepad\ngian: 2\nx: [{axis: nope}, {axis: lefty}, {axis: leftx}]\n"
      "actions: {pause: zz}\n",
      "three.yaml");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().line, 3);  // the first, in file order
  EXPECT_THAT(b.error().message, HasSubstr("(and 2 more errors)"));
}

TEST(InputBindings, MissingFileAndUnknownShippedNameAreClear) {
  auto f = load_bindings_file("/nonexistent/pad.yaml");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().file, "/nonexistent/pad.yaml");
  auto s = resolve_bindings("no-such-layout");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("shipped: gamepad"));
}

TEST(InputBindings, ResolveTakesAFileBeforeAShippedName) {
  const std::string dir = test::make_temp_dir("bindings");
  test::write_file(dir + "/mine.yaml", "name: Mine\ndevice: keyboard\nactions: {pause: K}\n");
  auto b = resolve_bindings(dir + "/mine.yaml");
  ASSERT_TRUE(b.ok()) << b.error().str();
  EXPECT_EQ(b->name, "Mine");
  EXPECT_EQ(b->source, dir + "/mine.yaml");
}

}  // namespace
}  // namespace scs
