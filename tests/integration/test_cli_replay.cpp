// `scstudio replay` on a trial of each control scheme: a session with one short trial per
// scheme (the trials end at their time limit; what counts is that they run again to the
// same bits), each replayed to exit 0.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "integration/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

constexpr const char* kEveryScheme = R"(id: every-scheme
title: One short trial of each control scheme
order: fixed
conditions:
  - id: classic
    robot: jaco
    scene: shelf
    control: {scheme: classic_modes}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 3}
  - id: adaptive_dof
    robot: jaco
    scene: shelf
    control: {scheme: adaptive_dof}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 3}
  - id: template
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: false}
    task: {kind: template_goal, time_limit_s: 3}
  - id: template_automaton
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: true}
    task: {kind: template_goal, time_limit_s: 3}
  - id: arbitration
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 3}
)";

TEST(CliReplay, ATrialOfEachControlSchemeReplaysBitForBit) {
  const std::string dir = test::make_temp_dir("cli-replay");
  test::write_file(dir + "/every.yaml", kEveryScheme);
  const std::string db = dir + "/study.db";
  const auto run = test::run_scstudio({"study", "run", dir + "/every.yaml", "--participant", "P7",
                                       "--db", db, "--user", "beginner", "--seed", "5"},
                                      600);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const char* conditions[] = {"classic", "adaptive_dof", "template", "template_automaton",
                              "arbitration"};
  for (int n = 1; n <= 5; ++n) {
    const auto r = test::run_scstudio(
        {"replay", db, "--participant", "P7", "--trial", std::to_string(n), "--json"}, 600);
    EXPECT_EQ(r.exit_code, 0) << n << "\n" << r.out << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["condition_id"], conditions[n - 1]);
    EXPECT_EQ(j["match"], true);
    EXPECT_EQ(j["user"], "beginner");
    // The state compared is the robot's and the objects' at the trial's end.
    EXPECT_GT(j["logged_final_state"]["t_s"].get<double>(), 0.0);
    EXPECT_FALSE(j["logged_final_state"]["q_rad"].empty());
    EXPECT_FALSE(j["logged_final_state"]["objects_xyz_wxyz"].empty());
  }
  const auto out_of_range =
      test::run_scstudio({"replay", db, "--participant", "P7", "--trial", "6"});
  EXPECT_EQ(out_of_range.exit_code, 2);
  EXPECT_THAT(out_of_range.err,
              HasSubstr("participant 'P7' has 5 completed trials; --trial must be 1..5"));
  const auto nobody = test::run_scstudio({"replay", db, "--participant", "P8", "--trial", "1"});
  EXPECT_EQ(nobody.exit_code, 2);
  EXPECT_THAT(nobody.err, HasSubstr("participant 'P8' has no session in this study"));
}

}  // namespace
}  // namespace scs
