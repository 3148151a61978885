// `scstudio trials` on the mobile robots: in the kitchen the far drawer is out of the
// arm's reach from the start, so only whole-body control (the base driving) gets the hand
// to it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_process.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

nlohmann::json trial_row(const std::vector<std::string>& args) {
  const auto r = test::run_scstudio(args, 300);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"].size(), 1u);
  return j["rows"].empty() ? nlohmann::json{} : j["rows"][0];
}

// Justin, trial 0 of seed 1, 50 simulated seconds: whole-body control drives the base
// ~1 m towards the counter until the hand is lined up in front of the far handle (the
// template's approach state is left for reach); with --arm-only the hand stops where the
// arm is stretched towards it and the trial never leaves the approach. Neither pushes on
// anything with 40 N. (The whole-body trial does not open the drawer yet: the DLR hand's
// open fingers meet the drawer front before its grasp point reaches the handle, see
// docs/whole-body.md.)
TEST(CliTrialsMobile, OnlyWholeBodyControlBringsTheHandToTheFarDrawersHandle) {
  const std::vector<std::string> base = {"trials", "--task",    "far-drawer", "--robot",
                                         "justin", "--trials",  "1",          "--seed",
                                         "1",      "--timeout", "50",         "--json"};
  const nlohmann::json whole_body = trial_row(base);
  EXPECT_EQ(whole_body["final_state"], "drawer-open/reach") << whole_body.dump();
  EXPECT_LT(whole_body["max_contact_force_N"].get<double>(), 40.0) << whole_body.dump();

  std::vector<std::string> arm_only = base;
  arm_only.push_back("--arm-only");
  const nlohmann::json arm = trial_row(arm_only);
  EXPECT_EQ(arm["success"], false) << arm.dump();
  EXPECT_EQ(arm["final_state"], "drawer-open/approach") << arm.dump();
  EXPECT_LT(arm["max_contact_force_N"].get<double>(), 40.0) << arm.dump();
}

TEST(CliTrialsMobile, TheUsageListsTheShippedRobotsAndTheFarDrawer) {
  for (const char* cmd : {"trials", "run", "bench"}) {
    const auto r = test::run_scstudio({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_THAT(r.out, HasSubstr("edan|jaco|justin|panda|FILE.urdf")) << cmd;
  }
  EXPECT_THAT(test::run_scstudio({"trials", "--help"}).out, HasSubstr("far-drawer"));
}

}  // namespace
}  // namespace scs
