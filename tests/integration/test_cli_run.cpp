// `scstudio run` headless: summary with joint state, end-effector pose and the
// real-time factor; with no input the robot holds still; bad input is exit code 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

nlohmann::json run_json(const std::vector<std::string>& args) {
  std::vector<std::string> full = {"run"};
  full.insert(full.end(), args.begin(), args.end());
  full.push_back("--json");
  const auto r = test::run_scstudio(full);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return nlohmann::json::parse(r.out);
}

TEST(CliRun, PandaInTheDefaultTableSceneHoldsStillWithoutInput) {
  const auto j = run_json({"--robot", "panda", "--steps", "2000", "--seed", "3"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["scene"], "table");
  EXPECT_EQ(j["steps"], 2000);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 2.0);
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_EQ(j["joints"].size(), 9u);
  EXPECT_LT(j["max_tcp_drift_m"].get<double>(), 1e-3);
  EXPECT_EQ(j["states_restored"], 0);
  EXPECT_EQ(j["end_effector"]["pose"]["xyz"].size(), 3u);
}

TEST(CliRun, JacoRuns) {
  const auto j = run_json({"--robot", "jaco", "--steps", "500", "--seed", "1"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["robot"], "jaco");
  EXPECT_EQ(j["joints"].size(), 10u);
  EXPECT_LT(j["max_tcp_drift_m"].get<double>(), 1e-3);
}

TEST(CliRun, ExternalUrdfRunsAsAUserGivesIt) {
  SCS_NEEDS_EXTERNAL_DATA();
  const auto j = run_json(
      {"--robot", test::external_robots_dir() + "/panda_description/urdf/panda.urdf",
       "--package-path", "example-robot-data=" + test::example_robot_data_dir(), "--steps", "500"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["joints"].size(), 9u);
}

// With input and something random in the run (the automaton's samples after the autonomy
// button): the same seed is the same run, bit for bit, and another seed is another run, so
// a run that ignored its seed would fail here.
TEST(CliRun, SameSeedGivesIdenticalFinalStateAndAnotherSeedDoesNot) {
  const auto dir = test::make_temp_dir("cli-run-seed");
  const std::string keys = dir + "/drive-then-autonomy.keys";
  test::write_file(keys, "0.1 press W\n0.6 release W\n0.8 press T\n0.9 release T\n");
  auto run = [&](const char* seed) {
    return run_json({"--robot", "panda", "--template", "grasp", "--keys", keys, "--steps", "3000",
                     "--seed", seed});
  };
  const auto a = run("7"), b = run("7"), c = run("8");
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(c.is_null());
  EXPECT_EQ(a["joints"], b["joints"]);
  EXPECT_EQ(a["end_effector"], b["end_effector"]);
  EXPECT_NE(a["joints"], c["joints"]);
  EXPECT_NE(a["end_effector"], c["end_effector"]);
}

TEST(CliRun, BadInputIsExitCode2WithAMessage) {
  auto r = test::run_scstudio({"run", "--robot", "robby"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(
      r.err, HasSubstr("neither a URDF file nor a known robot (known: edan, jaco, justin, panda)"));
  r = test::run_scstudio({"run", "--scene", "moon"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no scene named 'moon'"));
  r = test::run_scstudio({"run", "--steps", "many"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--steps expects an integer"));
  const auto dir = test::make_temp_dir("cli-run");
  test::write_file(dir + "/broken.yaml", "name: broken\nobjects:\n  - name: box\n    mass: -1\n");
  r = test::run_scstudio({"run", "--scene", dir + "/broken.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(dir + "/broken.yaml:"));
}

}  // namespace
}  // namespace scs
