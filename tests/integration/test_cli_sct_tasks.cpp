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

const nlohmann::json* object(const nlohmann::json& j, const std::string& name) {
  for (const auto& o : j["objects"]) {
    if (o["name"] == name) return &o;
  }
  return nullptr;
}

// Success as in §V-B: the bottle stands upright where it was put, the hand away from it.
void expect_placed_upright(const nlohmann::json& j) {
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"], nlohmann::json::array({"approach", "close", "lift", "carry",
                                                               "release", "away", "done"}));
  EXPECT_EQ(j["grasped_object"], "");
  const nlohmann::json* bottle = object(j, "bottle");
  ASSERT_NE(bottle, nullptr);
  const auto& p = (*bottle)["pose"]["xyz"];
  EXPECT_NEAR(p[1].get<double>(), 0.10, 0.03);  // moved 10 cm to the right
  EXPECT_NEAR(p[2].get<double>(), 0.0, 0.005);  // standing on the table
  EXPECT_LT((*bottle)["tilt_rad"].get<double>(), 0.1);
}

TEST(CliSctTasks, PandaPicksUpTheBottleAndPutsItDownUpright) {
  const auto j = run_task("panda", "pick-and-place", "pick-and-place-panda.keys", 15500);
  ASSERT_FALSE(j.is_null());
  expect_placed_upright(j);
}

TEST(CliSctTasks, JacoPicksUpTheBottleAndPutsItDownUpright) {
  const auto j = run_task("jaco", "pick-and-place", "pick-and-place-jaco.keys", 13000);
  ASSERT_FALSE(j.is_null());
  expect_placed_upright(j);
}

// Success for pouring: through every phase of Fig. 2 (the bottle tilted past 60 degrees
// over the mug), to the goal, the bottle still in hand, the mug untouched.
void expect_poured(const nlohmann::json& j) {
  EXPECT_EQ(j["sct"]["templates_completed"], nlohmann::json::array({"grasp"}));
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"],
            nlohmann::json::array({"approach", "close", "lift", "lifted", "translate", "tilt",
                                   "rotate_tip", "retreat", "done"}));
  EXPECT_EQ(j["grasped_object"], "bottle");
  const nlohmann::json* mug = object(j, "mug");
  ASSERT_NE(mug, nullptr);  // not knocked: where the scene put it, upright
  EXPECT_NEAR((*mug)["pose"]["xyz"][0].get<double>(), 0.50, 0.002);
  EXPECT_NEAR((*mug)["pose"]["xyz"][1].get<double>(), -0.22, 0.002);
  EXPECT_LT((*mug)["tilt_rad"].get<double>(), 0.01);
}

TEST(CliSctTasks, PandaGraspsThenPoursOverTheMugWithoutTouchingIt) {
  const auto j = run_task("panda", "grasp,pour", "grasp-pour-panda.keys", 30500);
  ASSERT_FALSE(j.is_null());
  expect_poured(j);
}

TEST(CliSctTasks, JacoGraspsThenPoursWithTheSameTemplates) {
  const auto j = run_task("jaco", "grasp,pour", "grasp-pour-jaco.keys", 35500);
  ASSERT_FALSE(j.is_null());
  expect_poured(j);
}

// The paper's drawer criterion (§V-B): opened, robot forces not exceeding a safety
// threshold. 40 N is the engine's push limit (EngineOptions::max_push_force_N); the peak
// is taken over 10 ms windows.
constexpr double kDrawerSafetyForceN = 40.0;

void expect_drawer_open(const nlohmann::json& j) {
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"],
            nlohmann::json::array({"approach", "reach", "close", "pull", "opened"}));
  const nlohmann::json* drawer = object(j, "drawer");
  ASSERT_NE(drawer, nullptr);
  // The scene puts it at x = 0.61; it opens towards the robot (-x).
  EXPECT_LE((*drawer)["pose"]["xyz"][0].get<double>(), 0.61 - 0.10);
  EXPECT_EQ(j["grasped_object"], "drawer");  // still holding the handle
  EXPECT_LT(j["max_hand_force_N"].get<double>(), kDrawerSafetyForceN);
  EXPECT_LT(j["max_contact_force_N"].get<double>(), kDrawerSafetyForceN);
}

TEST(CliSctTasks, PandaOpensTheDrawerByTenCentimetresWithoutExcessiveForce) {
  const auto j = run_task("panda", "drawer-open", "drawer-open-panda.keys", 18000);
  ASSERT_FALSE(j.is_null());
  expect_drawer_open(j);
}

TEST(CliSctTasks, JacoOpensTheDrawerWithItsOwnHandOrientation) {
  const auto j = run_task("jaco", "drawer-open", "drawer-open-jaco.keys", 18000);
  ASSERT_FALSE(j.is_null());
  expect_drawer_open(j);
}

// The template docs/template-authoring.md writes: the closed hand comes down behind the red
// cube and pushes it 12 cm forward along its line.
TEST(CliSctTasks, PandaPushesTheRedCubeWithTheWalkThroughTemplate) {
  const auto j = run_task("panda", "push-cube", "push-cube-panda.keys", 12000);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"], nlohmann::json::array({"approach", "push", "pushed"}));
  const nlohmann::json* cube = object(j, "red_cube");
  ASSERT_NE(cube, nullptr);
  const auto& p = (*cube)["pose"]["xyz"];
  // The goal fired at 12 cm (goal_reached above); the cube then settles back a little.
  EXPECT_GT(p[0].get<double>(), 0.35 + 0.11);
  EXPECT_NEAR(p[1].get<double>(), -0.15, 0.02);   // along its line
  EXPECT_NEAR(p[2].get<double>(), 0.025, 0.005);  // still on the table
  EXPECT_LT(j["max_contact_force_N"].get<double>(), 40.0);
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
