// Shared Control Templates completed in simulation by fixed key scripts that a person
// could have typed (no access to internals): `scstudio run --template T --keys S`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "integration/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

std::string script(const std::string& name) {
  return std::string(SCS_SOURCE_DIR) + "/tests/integration/scripts/" + name;
}

nlohmann::json run_task(const std::string& robot, const std::string& templ, const std::string& keys,
                        int steps) {
  const auto r = test::run_scstudio({"run", "--robot", robot, "--template", templ, "--keys",
                                     script(keys), "--steps", std::to_string(steps), "--json"},
                                    300);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return nlohmann::json::parse(r.out);
}

TEST(CliSctTasks, PandaGraspsTheBottleAndLiftsIt) {
  const auto j = run_task("panda", "grasp", "grasp-panda.keys", 11000);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"],
            nlohmann::json::array({"approach", "close", "lift", "lifted"}));
  EXPECT_EQ(j["grasped_object"], "bottle");
  // The hand (and the bottle in it) is above where the bottle stood.
  const auto& p = j["end_effector"]["pose"]["xyz"];
  EXPECT_NEAR(p[0].get<double>(), 0.52, 0.03);
  EXPECT_NEAR(p[1].get<double>(), 0.20, 0.03);
  EXPECT_GT(p[2].get<double>(), 0.25);
}

TEST(CliSctTasks, JacoGraspsTheBottleAndLiftsItWithTheSameTemplate) {
  const auto j = run_task("jaco", "grasp", "grasp-jaco.keys", 13500);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["grasped_object"], "bottle");
  const auto& p = j["end_effector"]["pose"]["xyz"];
  EXPECT_NEAR(p[0].get<double>(), 0.52, 0.03);
  EXPECT_NEAR(p[1].get<double>(), 0.20, 0.03);
  EXPECT_GT(p[2].get<double>(), 0.25);
}

TEST(CliSctTasks, WithoutInputTheTemplateDoesNotMoveTheRobot) {
  const auto r = test::run_scstudio(
      {"run", "--robot", "panda", "--template", "grasp", "--steps", "2000", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["motion_ticks"], 0);
  EXPECT_LT(j["max_tcp_drift_m"].get<double>(), 1e-3);
  EXPECT_EQ(j["sct"]["state"], "approach");  // the alignment waits for a command
}

TEST(CliSctTasks, AnUnknownTemplateIsBadInput) {
  const auto r = test::run_scstudio({"run", "--template", "juggle", "--steps", "10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("juggle"));
}

}  // namespace
}  // namespace scs
