// `scstudio dof-study`: the Shelf task of adaptive-dof-heuristic-behaviors §5 with a
// scripted user, in the study's two conditions, as an experimenter runs it for Figs. 5-7:
// both objects from the shelf into the basket one after the other, counted per object.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_process.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

nlohmann::json study(const std::string& control, const std::string& robot,
                     const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"dof-study", "--control", control, "--robot", robot, "--json"};
  args.insert(args.end(), more.begin(), more.end());
  const auto r = test::run_scstudio(args, 900);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return nlohmann::json::parse(r.out);
}

// The paper's task on the paper's robot: the default is both shelf objects, can then box.
TEST(CliDofStudy, TheJacoRetrievesBothShelfObjectsInBothConditionsCountedPerObject) {
  const nlohmann::json classic = study("classic", "jaco");
  const nlohmann::json adaptive = study("adaptive", "jaco");
  for (const nlohmann::json* j : {&classic, &adaptive}) {
    ASSERT_EQ((*j)["success"], true) << j->dump(2);
    EXPECT_EQ((*j)["placed"], 2);
    const nlohmann::json& objects = (*j)["objects"];
    ASSERT_EQ(objects.size(), 2u);
    EXPECT_EQ(objects[0]["object"], "shelf_can");
    EXPECT_EQ(objects[1]["object"], "shelf_box");
    int switches = 0, gestures = 0;
    double time_s = 0.0;
    for (const nlohmann::json& o : objects) {
      EXPECT_EQ(o["placed"], true) << o.dump(2);
      EXPECT_EQ(o["retrieved"], true);
      EXPECT_GT(o["time_s"].get<double>(), 5.0) << "first motion to release takes a while";
      EXPECT_GT(o["mode_switches"].get<int>(), 0);
      switches += o["mode_switches"].get<int>();
      gestures += o["selection_gestures"].get<int>();
      time_s += o["time_s"].get<double>();
    }
    // The session's figures are the objects' summed.
    EXPECT_EQ((*j)["mode_switches"], switches);
    EXPECT_EQ((*j)["selection_gestures"], gestures);
    EXPECT_NEAR((*j)["time_s"].get<double>(), time_s, 1e-9);
    // Eight subgoals per object: above, at, resting on, grasp, lift, above the basket,
    // into the basket, release.
    EXPECT_EQ((*j)["log"].size(), 16u) << j->dump(2);
  }
  // Classic has no suggestion to accept; the adaptive user accepts suggestions for both.
  // In classic every switch takes at least one press of the mode button.
  for (const nlohmann::json& o : classic["objects"]) {
    EXPECT_EQ(o["accepts"], 0);
    EXPECT_GE(o["selection_gestures"].get<int>(), o["mode_switches"].get<int>());
  }
  for (const nlohmann::json& o : adaptive["objects"]) {
    EXPECT_GT(o["accepts"].get<int>(), 0);
    EXPECT_GT(o["time_adaptive_s"].get<double>(), 1.0);
  }
}

// Fig. 7's claim over several participants (user seeds): the adaptive control needs fewer
// UI selection gestures than the cardinal modes. Measured on the Panda, where it holds for
// both objects and every seed tried (docs/adaptive-dof.md); the test runs the first object
// only (Fig. 7's first bars), one seed per test, to keep its time down. The mode-switch
// claim of Fig. 6 does not hold for the scripted user and is not asserted (see the doc).
class CliDofStudySeeds : public ::testing::TestWithParam<int> {};

TEST_P(CliDofStudySeeds, AdaptiveControlNeedsFewerSelectionGesturesForTheFirstObject) {
  const std::vector<std::string> first = {"--objects", "shelf_can", "--user-seed",
                                          std::to_string(GetParam())};
  const nlohmann::json classic = study("classic", "panda", first);
  const nlohmann::json adaptive = study("adaptive", "panda", first);
  ASSERT_EQ(classic["success"], true) << classic.dump(2);
  ASSERT_EQ(adaptive["success"], true) << adaptive.dump(2);
  EXPECT_EQ(classic["user_seed"], GetParam());
  EXPECT_LT(adaptive["objects"][0]["selection_gestures"].get<int>(),
            classic["objects"][0]["selection_gestures"].get<int>())
      << "classic " << classic["objects"][0].dump(2) << "\nadaptive "
      << adaptive["objects"][0].dump(2);
}

INSTANTIATE_TEST_SUITE_P(UserSeeds, CliDofStudySeeds, ::testing::Values(2, 3, 4, 5));

TEST(CliDofStudy, BadArgumentsAreExitCode2WithAMessage) {
  auto r = test::run_scstudio({"dof-study", "--control", "telepathy"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--control must be classic or adaptive (got 'telepathy')"));
  r = test::run_scstudio({"dof-study", "--control", "classic", "--objects", "unicorn"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scene 'shelf' has no object 'unicorn'"));
  r = test::run_scstudio({"dof-study", "--control", "classic", "--user-seed", "-3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--user-seed must be >= 0"));
  r = test::run_scstudio({"dof-study", "--control", "classic", "--user-seed", "one"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--user-seed expects an integer, got 'one'"));
}

}  // namespace
}  // namespace scs
