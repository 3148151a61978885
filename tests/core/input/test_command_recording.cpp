// Command-level input recordings (version 2): what a study trial's participant commanded,
// read back to the same bits, only changed ticks written; broken lines name their line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "core/input/command_recording.h"

namespace scs {
namespace {

CommandRecordingHeader two_axes() {
  CommandRecordingHeader h;
  h.robot = "jaco";
  h.scene = "shelf";
  h.seed = 42;
  h.command = "dof";
  h.axes = {"c_1", "c_2"};
  h.buttons = {"next_mode", "accept"};
  return h;
}

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(CommandRecording, ReadsBackEveryCommandBitForBitAndWritesOnlyTicksThatChanged) {
  CommandRecorder rec(two_axes());
  const double third = 1.0 / 3.0, tiny = 4.9406564584124654e-324, near_one = 0.99999999999999989;
  for (int tick = 0; tick < 1000; ++tick) {
    if (tick == 500) rec.event(tick, "reset_arm");
    const double a = tick < 300 ? third : (tick < 700 ? -tiny : near_one);
    rec.command(tick, {{a, -third}, {static_cast<std::uint8_t>(tick == 600), 0}});
  }
  const std::string text = rec.finish(1000);
  // Header, 5 commands (0, 300, 600, 601, 700), one event, the end.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8) << text;
  const Expected<CommandRecording> back = parse_command_recording(text, "rec");
  ASSERT_TRUE(back.ok()) << back.error().str();
  EXPECT_EQ(back->header.seed, 42);
  EXPECT_EQ(back->header.axes, two_axes().axes);
  EXPECT_EQ(back->end_tick, 1000);
  CommandPlayback play(*back);
  std::vector<std::string> events;
  for (int tick = 0; tick < 1000; ++tick) {
    const CommandSample* s = play.at(tick, events);
    ASSERT_NE(s, nullptr);
    const double a = tick < 300 ? third : (tick < 700 ? -tiny : near_one);
    EXPECT_EQ(bits(s->axes[0]), bits(a)) << tick;
    EXPECT_EQ(bits(s->axes[1]), bits(-third)) << tick;
    EXPECT_EQ(s->buttons[0], tick == 600 ? 1 : 0) << tick;
    EXPECT_EQ(events,
              tick == 500 ? std::vector<std::string>{"reset_arm"} : std::vector<std::string>{})
        << tick;
  }
}

TEST(CommandRecording, BrokenRecordingsNameTheLineAndKey) {
  CommandRecorder rec(two_axes());
  rec.command(0, {{0.5, 0.0}, {0, 1}});
  rec.command(3, {{0.25, 0.0}, {0, 1}});
  const std::string good = rec.finish(10);
  const std::string header = good.substr(0, good.find('\n') + 1);
  struct Case {
    std::string text, error;
  };
  const Case cases[] = {
      {header + "{\"tick\":0,\"axes\":[0.5],\"buttons\":\"01\"}\n{\"end_tick\":1}\n",
       "rec:2: expected 2 axis values (axes)"},
      {header + "{\"tick\":0,\"axes\":[0.5,\"x\"],\"buttons\":\"01\"}\n{\"end_tick\":1}\n",
       "rec:2: bad axis value (axes[1])"},
      {header + "{\"tick\":0,\"axes\":[0.5,0],\"buttons\":\"2\"}\n{\"end_tick\":1}\n",
       "rec:2: expected 2 buttons of 0 and 1 (buttons)"},
      {header + "{\"tick\":4,\"axes\":[0.5,0],\"buttons\":\"01\"}\n{\"tick\":4,\"event\":\"x\"}\n"
                "{\"end_tick\":5}\n",
       "rec:3: ticks must increase (tick)"},
      {header + "{\"tick\":0,\"axes\":[0.5,0],\"buttons\":\"01\"}\n",
       "rec:2: no end line: the recording was cut short (the trial did not finish)"},
      {"{\"format\":\"scstudio-input\",\"version\":1,\"dt_s\":0.001}\n{\"end_tick\":1}\n",
       "rec:1: not a command-level recording (version 2, \"level\": \"command\") (version)"},
      {"", "rec: empty, not an input recording"},
  };
  for (const Case& c : cases) {
    const Expected<CommandRecording> r = parse_command_recording(c.text, "rec");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().str(), c.error);
  }
  EXPECT_TRUE(parse_command_recording(good, "rec").ok());
}

}  // namespace
}  // namespace scs
