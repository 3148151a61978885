// Shared Control Templates completed in simulation by fixed key scripts that a person
// could have typed (no access to internals): `scstudio run --template T --keys S`. A
// person does not type to the millisecond: every script also passes with each key time
// shifted by up to +-0.1 s, for several seeds. Every run keeps what the surroundings push
// on the hand and the held object under the studio's 40 N, and the joint command within
// the joints' speed limits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

// The safety rule: the surroundings' force on the hand and the held object, peak over
// 10 ms windows (also the drawer's criterion, sct-integrated-autonomy §V-B).
constexpr double kSafetyForceN = 40.0;
// A person's key timing: each key time off by up to this much (uniform), either way.
constexpr double kJitterS = 0.1;

std::string script(const std::string& name) {
  return std::string(SCS_SOURCE_DIR) + "/tests/integration/scripts/" + name;
}

// The script with every key time shifted by U(-jitter, jitter) (seeded), as a temp file.
// The keys keep their order (a shifted time is never before the one before it): two keys
// pressed together may come in either order by a few milliseconds, not a release before
// its press.
std::string jittered_script(const std::string& name, std::uint64_t seed) {
  std::ifstream in(script(name));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> shift(-kJitterS, kJitterS);
  std::ostringstream out;
  std::string line;
  double t_last_s = 0.0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double t_s = 0.0;
    std::string rest;
    if (line.empty() || line[0] == '#' || !(fields >> t_s)) {
      out << line << "\n";
      continue;
    }
    std::getline(fields, rest);
    t_last_s = std::max(t_last_s, t_s + shift(rng));
    out << t_last_s << rest << "\n";
  }
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("scs-jitter-" + std::to_string(getpid()) + "-" + std::to_string(seed) + "-" + name);
  std::ofstream(path) << out.str();
  return path.string();
}

nlohmann::json run_task(const std::string& robot, const std::string& templ,
                        const std::string& keys_path, int steps) {
  const auto r = test::run_scstudio({"run", "--robot", robot, "--template", templ, "--keys",
                                     keys_path, "--steps", std::to_string(steps), "--json"},
                                    300);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return nlohmann::json::parse(r.out);
}

const nlohmann::json* object(const nlohmann::json& j, const std::string& name) {
  for (const auto& o : j["objects"]) {
    if (o["name"] == name) return &o;
  }
  return nullptr;
}

// Every scripted task: no collision a user would call one, no joint faster than allowed.
void expect_safe(const nlohmann::json& j) {
  EXPECT_LT(j["max_contact_force_N"].get<double>(), kSafetyForceN)
      << "grip " << j["max_grip_force_N"];
  EXPECT_LE(j["max_joint_command_speed_ratio"].get<double>(), 1.0 + 1e-9);
}

void expect_lifted(const nlohmann::json& j) {
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"],
            nlohmann::json::array({"approach", "close", "lift", "lifted"}));
  EXPECT_EQ(j["grasped_object"], "bottle");
  // The hand (and the bottle in it) is above where the bottle stood.
  const auto& p = j["end_effector"]["pose"]["xyz"];
  EXPECT_NEAR(p[0].get<double>(), 0.52, 0.03);
  EXPECT_NEAR(p[1].get<double>(), 0.20, 0.03);
  EXPECT_GT(p[2].get<double>(), 0.25);
  // Held, and squeezed: the grip is reported apart from the contact force.
  EXPECT_GT(j["max_grip_force_N"].get<double>(), 1.0);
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

// The paper's drawer criterion (§V-B): opened, robot forces not exceeding a safety
// threshold; the wrist sensor (grip included) is held to it too.
void expect_drawer_open(const nlohmann::json& j) {
  EXPECT_EQ(j["sct"]["goal_reached"], true) << j["sct"].dump();
  EXPECT_EQ(j["sct"]["states_visited"],
            nlohmann::json::array({"approach", "reach", "close", "pull", "opened"}));
  const nlohmann::json* drawer = object(j, "drawer");
  ASSERT_NE(drawer, nullptr);
  // The scene puts it at x = 0.61; it opens towards the robot (-x).
  EXPECT_LE((*drawer)["pose"]["xyz"][0].get<double>(), 0.61 - 0.10);
  EXPECT_EQ(j["grasped_object"], "drawer");  // still holding the handle
  EXPECT_LT(j["max_hand_force_N"].get<double>(), kSafetyForceN);
}

struct ScriptedTask {
  const char* name;  // test name part
  const char* robot;
  const char* templates;
  const char* keys;
  int steps;
  std::function<void(const nlohmann::json&)> expect;
};

const std::vector<ScriptedTask>& scripted_tasks() {
  static const std::vector<ScriptedTask> tasks = {
      {"PandaGrasp", "panda", "grasp", "grasp-panda.keys", 11000, expect_lifted},
      {"JacoGrasp", "jaco", "grasp", "grasp-jaco.keys", 13500, expect_lifted},
      {"PandaPickAndPlace", "panda", "pick-and-place", "pick-and-place-panda.keys", 15500,
       expect_placed_upright},
      {"JacoPickAndPlace", "jaco", "pick-and-place", "pick-and-place-jaco.keys", 13000,
       expect_placed_upright},
      {"PandaGraspPour", "panda", "grasp,pour", "grasp-pour-panda.keys", 30500, expect_poured},
      {"JacoGraspPour", "jaco", "grasp,pour", "grasp-pour-jaco.keys", 35500, expect_poured},
      {"PandaDrawer", "panda", "drawer-open", "drawer-open-panda.keys", 18000, expect_drawer_open},
      {"JacoDrawer", "jaco", "drawer-open", "drawer-open-jaco.keys", 18000, expect_drawer_open},
  };
  return tasks;
}

const ScriptedTask& task(const std::string& name) {
  for (const ScriptedTask& t : scripted_tasks()) {
    if (t.name == name) return t;
  }
  throw std::invalid_argument("no scripted task " + name);
}

void run_and_check(const ScriptedTask& t, const std::string& keys_path) {
  const auto j = run_task(t.robot, t.templates, keys_path, t.steps);
  ASSERT_FALSE(j.is_null());
  t.expect(j);
  expect_safe(j);
}

TEST(CliSctTasks, PandaGraspsTheBottleAndLiftsIt) {
  const ScriptedTask& t = task("PandaGrasp");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, JacoGraspsTheBottleAndLiftsItWithTheSameTemplate) {
  const ScriptedTask& t = task("JacoGrasp");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, PandaPicksUpTheBottleAndPutsItDownUpright) {
  const ScriptedTask& t = task("PandaPickAndPlace");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, JacoPicksUpTheBottleAndPutsItDownUpright) {
  const ScriptedTask& t = task("JacoPickAndPlace");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, PandaGraspsThenPoursOverTheMugWithoutTouchingIt) {
  const ScriptedTask& t = task("PandaGraspPour");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, JacoGraspsThenPoursWithTheSameTemplates) {
  const ScriptedTask& t = task("JacoGraspPour");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, PandaOpensTheDrawerByTenCentimetresWithoutExcessiveForce) {
  const ScriptedTask& t = task("PandaDrawer");
  run_and_check(t, script(t.keys));
}

TEST(CliSctTasks, JacoOpensTheDrawerWithItsOwnHandOrientation) {
  const ScriptedTask& t = task("JacoDrawer");
  run_and_check(t, script(t.keys));
}

// The template docs/template-authoring.md writes: the closed hand comes down behind the red
// cube and pushes it 12 cm forward along its line.
TEST(CliSctTasks, PandaPushesTheRedCubeWithTheWalkThroughTemplate) {
  const auto j = run_task("panda", "push-cube", script("push-cube-panda.keys"), 12000);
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
  expect_safe(j);
}

// Each scripted task again with its key times off by up to +-0.1 s, three seeds each.
class CliSctTasksJitter : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(CliSctTasksJitter, StillCompletesSafelyWithKeyTimesOffByATenthOfASecond) {
  const auto& [name, seed] = GetParam();
  const ScriptedTask& t = task(name);
  const std::string keys = jittered_script(t.keys, static_cast<std::uint64_t>(seed));
  SCOPED_TRACE(keys);
  run_and_check(t, keys);
  if (!HasFailure()) std::filesystem::remove(keys);  // kept to replay a failure
}

INSTANTIATE_TEST_SUITE_P(
    EveryScript, CliSctTasksJitter,
    ::testing::Combine(::testing::Values("PandaGrasp", "JacoGrasp", "PandaPickAndPlace",
                                         "JacoPickAndPlace", "PandaGraspPour", "JacoGraspPour",
                                         "PandaDrawer", "JacoDrawer"),
                       ::testing::Values(1, 2, 3)),
    [](const ::testing::TestParamInfo<CliSctTasksJitter::ParamType>& param_info) {
      return std::get<0>(param_info.param) + "Seed" + std::to_string(std::get<1>(param_info.param));
    });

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
