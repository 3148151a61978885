// `scstudio run` with input: a key script drives the robot, the run's input stream is
// recorded, and `--input` replays it to the same final state bit for bit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

nlohmann::json run_json(std::vector<std::string> args) {
  args.insert(args.begin(), "run");
  args.push_back("--json");
  const auto r = test::run_scstudio(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return nlohmann::json::parse(r.out);
}

TEST(CliRunInput, AKeyScriptDrivesTheRobotAndItsRecordingReplaysBitForBit) {
  const std::string dir = test::make_temp_dir("cli-input");
  test::write_file(dir + "/drive.keys",
                   "# forward, then up while closing the gripper\n"
                   "0.1 press W\n0.6 press R\n0.9 release W\n1.0 press C\n1.2 release R\n"
                   "1.3 release C\n");
  const auto original = run_json({"--robot", "jaco", "--keys", dir + "/drive.keys", "--steps",
                                  "1800", "--seed", "5", "--record", dir + "/drive.jsonl"});
  ASSERT_FALSE(original.is_null());
  EXPECT_EQ(original["input"]["source"], "keys");
  EXPECT_EQ(original["input"]["bindings"], nlohmann::json::array({"Default keyboard"}));
  EXPECT_GT(original["input"]["motion_ticks"].get<int>(), 1000);
  EXPECT_GT(original["max_tcp_drift_m"].get<double>(), 0.08);  // it really moved

  // Robot, scene, seed, bindings and length all come from the recording.
  const auto replay = run_json({"--input", dir + "/drive.jsonl"});
  ASSERT_FALSE(replay.is_null());
  EXPECT_EQ(replay["robot"], "jaco");
  EXPECT_EQ(replay["steps"], 1800);
  EXPECT_EQ(replay["seed"], 5);
  EXPECT_EQ(replay["input"]["source"], "recording");
  // JSON doubles are written with round-trip precision: equal text is equal bits.
  EXPECT_EQ(replay["joints"].dump(), original["joints"].dump());
  EXPECT_EQ(replay["end_effector"].dump(), original["end_effector"].dump());
  EXPECT_EQ(replay["input"]["motion_ticks"], original["input"]["motion_ticks"]);
}

TEST(CliRunInput, ATemplateRunRecordsItsTemplateAndReplaysWithoutIt) {
  const std::string dir = test::make_temp_dir("cli-input-sct");
  const std::string keys =
      std::string(SCS_SOURCE_DIR) + "/tests/integration/scripts/grasp-panda.keys";
  const auto original = run_json({"--robot", "panda", "--template", "grasp", "--keys", keys,
                                  "--steps", "11000", "--record", dir + "/grasp.jsonl"});
  ASSERT_FALSE(original.is_null());
  ASSERT_EQ(original["sct"]["goal_reached"], true);

  const auto replay = run_json({"--input", dir + "/grasp.jsonl"});
  ASSERT_FALSE(replay.is_null());
  EXPECT_EQ(replay["sct"]["template"], "grasp");
  EXPECT_EQ(replay["sct"]["states_visited"], original["sct"]["states_visited"]);
  EXPECT_EQ(replay["end_effector"].dump(), original["end_effector"].dump());
  EXPECT_EQ(replay["grasped_object"], "bottle");

  // A recorded template that no longer loads is bad input naming the recording.
  std::string text = test::read_file(dir + "/grasp.jsonl");
  const std::size_t at = text.find("initial: approach");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "initial: nowhere_");
  test::write_file(dir + "/broken.jsonl", text);
  const auto r = test::run_scstudio({"run", "--input", dir + "/broken.jsonl", "--json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(dir + "/broken.jsonl (recorded template 1)"));
  EXPECT_THAT(r.err, HasSubstr("nowhere_"));
}

TEST(CliRunInput, BadInputFilesAreExitCode2WithFileAndLine) {
  const std::string dir = test::make_temp_dir("cli-input-bad");
  test::write_file(dir + "/bad.keys", "0.1 press W\n0.2 squeeze W\n");
  auto r = test::run_scstudio({"run", "--keys", dir + "/bad.keys", "--steps", "10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(dir + "/bad.keys:2: expected 'press' or 'release'"));
  EXPECT_TRUE(r.out.empty());

  test::write_file(dir + "/cut.jsonl",
                   R"({"format":"scstudio-input","version":1,"dt_s":0.001,"robot":"panda"})"
                   "\n{\"tick\":0,\"devices\":[]}\n");
  r = test::run_scstudio({"run", "--input", dir + "/cut.jsonl"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cut.jsonl:2: no end line"));

  test::write_file(dir + "/pad.yaml", "name: p\ndevice: gamepad\nactions: {pause: strat}\n");
  r = test::run_scstudio({"run", "--bindings", dir + "/pad.yaml", "--steps", "10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("pad.yaml:3:"));
  EXPECT_THAT(r.err, HasSubstr("'strat' is not a button of a gamepad"));

  r = test::run_scstudio({"run", "--keys", dir + "/bad.keys", "--input", dir + "/cut.jsonl"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace scs
