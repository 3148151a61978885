// `scstudio trials` on the mobile robots: EDAN and Justin stand on the floor in front of
// the table (the scene's placement for them), and in the kitchen the far drawer is out of
// the arm's reach, so only whole-body control (the base driving) opens it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "integration/cli_process.h"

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

// Justin, trial 0 of seed 1: the hand is driven 1.1 m to the counter by the base, then
// opens the drawer; with --arm-only the hand stops where the arm is stretched towards the
// handle and the trial times out in the approach.
TEST(CliTrialsMobile, TheFarDrawerOpensWithWholeBodyControlAndNotWithTheArmAlone) {
  const std::vector<std::string> base = {"trials",   "--task", "far-drawer", "--robot", "justin",
                                         "--trials", "1",      "--seed",     "1",       "--json"};
  const nlohmann::json whole_body = trial_row(base);
  EXPECT_EQ(whole_body["success"], true) << whole_body.dump();
  EXPECT_LT(whole_body["max_contact_force_N"].get<double>(), 40.0) << whole_body.dump();

  // As long as the whole-body trial took, and a little more.
  std::vector<std::string> arm_only = base;
  arm_only.insert(arm_only.end(), {"--arm-only", "--timeout",
                                   std::to_string(whole_body.value("time_s", 60.0) + 5.0)});
  const nlohmann::json arm = trial_row(arm_only);
  EXPECT_EQ(arm["success"], false) << arm.dump();
  EXPECT_THAT(arm["failure"].get<std::string>(), HasSubstr("timeout in drawer-open/approach"));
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
