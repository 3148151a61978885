// `scstudio dof-study`: the Shelf task of adaptive-dof-heuristic-behaviors §5 with a
// scripted user, in the study's two conditions, as an experimenter runs it for Figs. 6-7.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "integration/cli_process.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

nlohmann::json study(const std::string& control, const std::string& robot = "panda") {
  const auto r =
      test::run_scstudio({"dof-study", "--control", control, "--robot", robot, "--json"}, 900);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return nlohmann::json::parse(r.out);
}

TEST(CliDofStudy, BothConditionsPutTheCanIntoTheBasketAndCountTheirGestures) {
  const nlohmann::json classic = study("classic");
  const nlohmann::json adaptive = study("adaptive");
  for (const nlohmann::json* j : {&classic, &adaptive}) {
    EXPECT_EQ((*j)["success"], true) << j->dump(2);
    EXPECT_EQ((*j)["placed"], 1);
    ASSERT_EQ((*j)["log"].size(), 6u) << "six subgoals: above, at, grasp, lift, basket, release";
    EXPECT_GT((*j)["selection_gestures"].get<int>(), 0);
    EXPECT_GT((*j)["mode_switches"].get<int>(), 0);
  }
  // Classic has no suggestion to accept and never drives an adaptive DoF; the adaptive user
  // accepts suggestions and drives them for part of the task.
  EXPECT_EQ(classic["accepts"], 0);
  EXPECT_EQ(classic["time_adaptive_s"], 0.0);
  EXPECT_GT(adaptive["accepts"].get<int>(), 0);
  EXPECT_GT(adaptive["time_adaptive_s"].get<double>(), 1.0);
}

// On the paper's robot the adaptive condition needs fewer mode switches and fewer UI
// selection gestures than the cardinal modes, and less time (Figs. 6-7).
TEST(CliDofStudy, OnTheJacoAdaptiveControlNeedsFewerSwitchesAndGesturesThanClassic) {
  const nlohmann::json classic = study("classic", "jaco");
  const nlohmann::json adaptive = study("adaptive", "jaco");
  ASSERT_EQ(classic["success"], true) << classic.dump(2);
  ASSERT_EQ(adaptive["success"], true) << adaptive.dump(2);
  EXPECT_LT(adaptive["mode_switches"].get<int>(), classic["mode_switches"].get<int>());
  EXPECT_LT(adaptive["selection_gestures"].get<int>(), classic["selection_gestures"].get<int>());
  EXPECT_LT(adaptive["time_s"].get<double>(), classic["time_s"].get<double>());
}

TEST(CliDofStudy, BadArgumentsAreExitCode2WithAMessage) {
  auto r = test::run_scstudio({"dof-study", "--control", "telepathy"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--control must be classic or adaptive (got 'telepathy')"));
  r = test::run_scstudio({"dof-study", "--control", "classic", "--objects", "unicorn"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scene 'shelf' has no object 'unicorn'"));
}

}  // namespace
}  // namespace scs
