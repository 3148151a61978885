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
  // Our reading of Algorithm 2 and the paper's text for the discretized baseline (§V-C).
  EXPECT_EQ(s->annealing.variant, AnnealingVariant::kSymmetric);
  EXPECT_EQ(s->discretized.rule, DiscretizedRule::kOptimalAction);
}

TEST(ArbitrationSettings, VariantAndRuleNamesRoundTrip) {
  for (const AnnealingVariant v : {AnnealingVariant::kSymmetric, AnnealingVariant::kPrinted}) {
    EXPECT_EQ(annealing_variant_from_name(annealing_variant_name(v)), v);
  }
  for (const DiscretizedRule r :
       {DiscretizedRule::kOptimalAction, DiscretizedRule::kReducesDistance}) {
    EXPECT_EQ(discretized_rule_from_name(discretized_rule_name(r)), r);
  }
  EXPECT_STREQ(annealing_variant_name(AnnealingVariant::kPrinted), "printed");
  EXPECT_STREQ(discretized_rule_name(DiscretizedRule::kReducesDistance), "reduces_distance");
  EXPECT_FALSE(annealing_variant_from_name("Printed").has_value());
  EXPECT_FALSE(discretized_rule_from_name("optimal").has_value());
}

TEST(ArbitrationSettings, EveryKeyIsReadFromTheFile) {
  const Expected<ArbitrationSettings> s = load_arbitration_settings_string(
      "seed: 9\n"
      "expertise: {response_threshold_s: 0.2, high: 0.9, medium: 0.7, low: 0.4, very_low: 0.1}\n"
      "annealing: {variant: printed, iterations: 10, initial_temperature_m: 0.01,\n"
      "            cooling: 0.5, step_size: 0.1}\n"
      "discretized: {rule: reduces_distance}\n"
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
  EXPECT_EQ(s->annealing.variant, AnnealingVariant::kPrinted);
  EXPECT_EQ(s->discretized.rule, DiscretizedRule::kReducesDistance);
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
    const char* expected;  // the whole message
  };
  const Case cases[] = {
      {"annealing:\n  cooling: 1.5\n",
       "bad.yaml:2:12: cooling must lie in (0, 1], got 1.5 (annealing.cooling)"},
      {"annealing:\n  iterations: 2.5\n",
       "bad.yaml:2:15: iterations must be a whole number from 1 to 100000 "
       "(annealing.iterations)"},
      {"annealing:\n  variant: descending\n",
       "bad.yaml:2:12: variant must be symmetric or printed, got 'descending' "
       "(annealing.variant)"},
      {"annealing:\n  variant: [printed]\n",
       "bad.yaml:2:12: expected a string, got a list (annealing.variant)"},
      {"discretized:\n  rule: best\n",
       "bad.yaml:2:9: rule must be optimal_action or reduces_distance, got 'best' "
       "(discretized.rule)"},
      {"discretized:\n  rules: optimal_action\n",
       "bad.yaml:2:3: unknown key 'rules'; did you mean 'rule'? (discretized.rules)"},
      {"discretized: optimal_action\n",
       "bad.yaml:1:14: expected a map, got a scalar (discretized)"},
      {"expertise:\n  high: 2\n", "bad.yaml:2:9: high must lie in [0, 1], got 2 (expertise.high)"},
      {"expertise:\n  response_treshold_s: 0.1\n",
       "bad.yaml:2:3: unknown key 'response_treshold_s'; did you mean 'response_threshold_s'? "
       "(expertise.response_treshold_s)"},
      {"task:\n  step_m: 0.05\n",
       "bad.yaml:2:3: goal_tolerance_m must be at least sqrt(3)/2 step_m (0.043301 m), or axis "
       "steps may never reach the goal (task.goal_tolerance_m)"},
      {"task:\n  workspace_min: [0, 0, 1]\n  workspace_max: [1, 1, 0.5]\n",
       "bad.yaml:2:3: workspace_min must be below workspace_max in x, y and z (task)"},
      {"seed: -3\n", "bad.yaml:1:7: seed must be a whole number >= 0 (seed)"},
      {"annealing: [1, 2]\n", "bad.yaml:1:12: expected a map, got a list (annealing)"},
  };
  for (const Case& c : cases) {
    const Expected<ArbitrationSettings> s = load_arbitration_settings_string(c.yaml, "bad.yaml");
    ASSERT_FALSE(s.ok()) << c.yaml;
    EXPECT_EQ(s.error().str(), c.expected) << c.yaml;
  }
  const Expected<ArbitrationSettings> missing =
      load_arbitration_settings_file("/nonexistent/a.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().str().find("/nonexistent/a.yaml"), std::string::npos);
}

}  // namespace
}  // namespace scs::arb
