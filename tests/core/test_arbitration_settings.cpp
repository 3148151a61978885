// The arbitration settings file: the shipped one loads and equals the defaults in code (the
// paper's 0.1 s threshold among them); mistakes name file, line and key.
#include <gtest/gtest.h>

#include "core/arbitration/arbitration_settings.h"
#include "support/test_paths.h"

namespace scs::arb {
namespace {

TEST(ArbitrationSettings, ShippedFileLoadsAndEqualsTheDefaults) {
  EXPECT_EQ(shipped_arbitration_settings_path(), test::assets_dir() + "/settings/arbitration.yaml");
  const Expected<ArbitrationSettings> s = load_shipped_arbitration_settings();
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_TRUE(*s == ArbitrationSettings{})
      << "assets/settings/arbitration.yaml and arbitration_settings.h disagree";
  EXPECT_EQ(s->expertise.response_threshold_s, 0.1);  // §IV-C 1
}

TEST(ArbitrationSettings, EveryKeyIsReadFromTheFile) {
  const Expected<ArbitrationSettings> s = load_arbitration_settings_string(
      "seed: 9\n"
      "expertise: {response_threshold_s: 0.2, high: 0.9, medium: 0.7, low: 0.4, very_low: 0.1}\n"
      "annealing: {iterations: 10, initial_temperature_m: 0.01, cooling: 0.5, step_size: 0.1}\n"
      "task: {step_m: 0.01, goal_tolerance_m: 0.01, workspace_min: [0, -1, 0],\n"
      "       workspace_max: [1, 1, 1], step_speed_m_s: 0.2, step_timeout_s: 2}\n",
      "all.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->seed, 9u);
  EXPECT_EQ(s->expertise.response_threshold_s, 0.2);
  EXPECT_EQ(s->expertise.high, 0.9);
  EXPECT_EQ(s->expertise.medium, 0.7);
  EXPECT_EQ(s->expertise.low, 0.4);
  EXPECT_EQ(s->expertise.very_low, 0.1);
  EXPECT_EQ(s->annealing.iterations, 10);
  EXPECT_EQ(s->annealing.initial_temperature_m, 0.01);
  EXPECT_EQ(s->annealing.cooling, 0.5);
  EXPECT_EQ(s->annealing.step_size, 0.1);
  EXPECT_EQ(s->task.step_m, 0.01);
  EXPECT_EQ(s->task.goal_tolerance_m, 0.01);
  EXPECT_EQ(s->task.workspace_min_W, Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(s->task.workspace_max_W, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(s->task.step_speed_m_s, 0.2);
  EXPECT_EQ(s->task.step_timeout_s, 2.0);
  const Expected<ArbitrationSettings> empty = load_arbitration_settings_string("", "e.yaml");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(*empty == ArbitrationSettings{});
}

TEST(ArbitrationSettings, MistakesNameFileLineAndKey) {
  struct Case {
    const char* yaml;
    const char* expected;
  };
  const Case cases[] = {
      {"annealing:\n  cooling: 1.5\n", "bad.yaml:2:12: cooling must lie in (0, 1]"},
      {"annealing:\n  iterations: 2.5\n", "bad.yaml:2:15: iterations must be a whole number"},
      {"expertise:\n  high: 2\n", "bad.yaml:2:9: high must lie in [0, 1]"},
      {"expertise:\n  response_treshold_s: 0.1\n", "did you mean 'response_threshold_s'"},
      {"task:\n  step_m: 0.05\n", "goal_tolerance_m must be at least sqrt(3)/2 step_m"},
      {"task:\n  workspace_min: [0, 0, 1]\n  workspace_max: [1, 1, 0.5]\n",
       "workspace_min must be below workspace_max"},
      {"seed: -3\n", "bad.yaml:1:7: seed must be a whole number"},
      {"annealing: [1, 2]\n", "bad.yaml:1:12:"},
  };
  for (const Case& c : cases) {
    const Expected<ArbitrationSettings> s = load_arbitration_settings_string(c.yaml, "bad.yaml");
    ASSERT_FALSE(s.ok()) << c.yaml;
    EXPECT_NE(s.error().str().find(c.expected), std::string::npos)
        << "got: " << s.error().str() << "\nwanted: " << c.expected;
  }
  const Expected<ArbitrationSettings> missing =
      load_arbitration_settings_file("/nonexistent/a.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().str().find("/nonexistent/a.yaml"), std::string::npos);
}

}  // namespace
}  // namespace scs::arb
