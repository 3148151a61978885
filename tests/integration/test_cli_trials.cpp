// `scstudio trials`: the automaton's experiments run headless with random starts, as a
// user runs them for a table of success rates.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_process.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

TEST(CliTrials, TwoRunsWithTheSameSeedGiveTheSameRowsAndTheAutomatonFinishesTheTask) {
  const std::vector<std::string> cmd = {"trials", "--task", "pick-and-place", "--trials", "2",
                                        "--seed", "3",      "--json"};
  const auto a = test::run_scstudio(cmd, 600);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["task"], "pick-and-place");
  EXPECT_EQ(j["trials"], 2);
  ASSERT_EQ(j["rows"].size(), 2u);
  for (const auto& row : j["rows"]) {
    EXPECT_EQ(row["success"], true) << row.dump();
    EXPECT_GT(row["time_s"].get<double>(), 0.5);
    // The safety rule: what the surroundings push on the hand and the bottle stays under
    // 40 N; the grip on the bottle is reported apart.
    EXPECT_LT(row["max_contact_force_N"].get<double>(), 40.0) << row.dump();
    EXPECT_GT(row["max_grip_force_N"].get<double>(), 1.0) << row.dump();
    // The bottle's final pose: standing on the table again, within reach of where it was
    // picked up.
    const auto& start = row["object_xyz"];
    const auto& end = row["object_final_xyz"];
    EXPECT_NEAR(end[0].get<double>(), start[0].get<double>(), 0.15) << row.dump();
    EXPECT_NEAR(end[1].get<double>(), start[1].get<double>(), 0.15) << row.dump();
    EXPECT_NEAR(end[2].get<double>(), start[2].get<double>(), 0.01) << row.dump();
    EXPECT_LT(row["object_final_tilt_rad"].get<double>(), 0.1) << row.dump();
  }
  EXPECT_EQ(j["successes"], 2);
  // Different random starts for the two trials.
  EXPECT_NE(j["rows"][0]["start_xyz"], j["rows"][1]["start_xyz"]);
  EXPECT_THAT(a.err, HasSubstr("trial 2/2"));  // progress, on stderr

  const auto b = test::run_scstudio(cmd, 600);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(b.out)["rows"], j["rows"]);

  // --first 1: trial 1 alone reproduces row 1.
  const auto c = test::run_scstudio({"trials", "--task", "pick-and-place", "--trials", "1",
                                     "--first", "1", "--seed", "3", "--json"},
                                    600);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["rows"][0], j["rows"][1]);
}

// The Jaco pouring under the automaton from random starts (seed 1, trials 0-2): the held
// bottle is tilted over the mug without pressing on it. The force-limited approach and the
// grasp it leads to decide this: with the tick's speed clamp moved before the contact guard
// (c79e600) or the exact GJK clearance (d8ca6ba), trial 0 pushed the mug with 205-215 N.
TEST(CliTrials, TheJacoPoursOverTheMugWithoutPressingOnIt) {
  const auto r = test::run_scstudio(
      {"trials", "--task", "pour", "--robot", "jaco", "--trials", "3", "--seed", "1", "--json"},
      600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 3u);
  for (const auto& row : j["rows"]) {
    EXPECT_LT(row["max_contact_force_N"].get<double>(), 40.0) << row.dump();
    EXPECT_NE(row["failure"], "mug pushed") << row.dump();
  }
  EXPECT_EQ(j["successes"], 3);
}

TEST(CliTrials, BadArgumentsAreExitCode2WithAMessage) {
  auto r = test::run_scstudio({"trials", "--task", "juggle"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--task must be pour, grasp-release, drawer, pick-and-place or "
                               "far-drawer (got 'juggle')"));
  r = test::run_scstudio({"trials", "--task", "pour", "--start-box", "0.1,0.2,0.3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--start-box wants X0,Y0,Z0,X1,Y1,Z1"));
  r = test::run_scstudio({"trials", "--task", "pour", "--trials", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--trials must be >= 1"));
  r = test::run_scstudio({"trials", "--task", "pour", "--first", "-1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--first must be >= 0"));
  r = test::run_scstudio({"trials", "--task", "pour", "--scene", "empty-no-such-scene"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("empty-no-such-scene"));
}

}  // namespace
}  // namespace scs
