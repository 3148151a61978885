// The adaptive-DoF settings file: the shipped one loads and equals the defaults in code; a
// mistake names file, line, column and key, like every loader of user files.
#include <gtest/gtest.h>

#include "core/adaptive_dof/adaptive_dof_settings.h"
#include "support/test_paths.h"

namespace scs::adof {
namespace {

TEST(AdaptiveDofSettings, ShippedFileLoadsAndEqualsTheDefaults) {
  EXPECT_EQ(shipped_adaptive_dof_settings_path(),
            test::assets_dir() + "/settings/adaptive_dof.yaml");
  const Expected<AdaptiveDofSettings> s = load_shipped_adaptive_dof_settings();
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_TRUE(*s == AdaptiveDofSettings{})
      << "assets/settings/adaptive_dof.yaml and adaptive_dof_settings.h disagree";
}

TEST(AdaptiveDofSettings, EveryKeyIsReadFromTheFile) {
  const Expected<AdaptiveDofSettings> s = load_adaptive_dof_settings_string(
      "dofs: 1\n"
      "metric: {rotation_length_m: 0.5, gripper_length_m: 0.2}\n"
      "continuity: {min_overlap: 0.7}\n"
      "look_around: {weight: 1}\n"
      "forward: {weight: 2}\n"
      "grasp: {close_weight_per_pixel: 3, open_weight_per_s_m: 4}\n"
      "rotate_upright: {weight_per_rad: 5, x_E_along_vertical: -1}\n"
      "liftoff: {weight: 6, decay_time_s: 7, decay_distance_m: 8, base_gain: 9}\n"
      "approach_object: {reach_m: 1.1, rho_deg: 90, f_rho: 0.5, forget_time_s: 12,\n"
      "                  weight_scale: 13}\n"
      "approach_home: {weight_scale: 14}\n",
      "all.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->dof_count, 1);
  EXPECT_EQ(s->metric.rotation_length_m, 0.5);
  EXPECT_EQ(s->metric.gripper_length_m, 0.2);
  EXPECT_EQ(s->continuity.min_overlap, 0.7);
  EXPECT_EQ(s->look_around.weight, 1.0);
  EXPECT_EQ(s->forward.weight, 2.0);
  EXPECT_EQ(s->grasp.close_weight_per_pixel, 3.0);
  EXPECT_EQ(s->grasp.open_weight_per_s_m, 4.0);
  EXPECT_EQ(s->rotate_upright.weight_per_rad, 5.0);
  EXPECT_EQ(s->rotate_upright.x_E_along_vertical, -1);
  EXPECT_EQ(s->liftoff.weight, 6.0);
  EXPECT_EQ(s->liftoff.decay_time_s, 7.0);
  EXPECT_EQ(s->liftoff.decay_distance_m, 8.0);
  EXPECT_EQ(s->liftoff.base_gain, 9.0);
  EXPECT_EQ(s->approach_object.reach_m, 1.1);
  EXPECT_EQ(s->approach_object.rho_rad, 90.0 * kRadPerDeg);
  EXPECT_EQ(s->approach_object.f_rho, 0.5);
  EXPECT_EQ(s->approach_object.forget_time_s, 12.0);
  EXPECT_EQ(s->approach_object.weight_scale, 13.0);
  EXPECT_EQ(s->approach_home.weight_scale, 14.0);
  // An empty file is all defaults.
  const Expected<AdaptiveDofSettings> empty = load_adaptive_dof_settings_string("", "empty.yaml");
  ASSERT_TRUE(empty.ok()) << empty.error().str();
  EXPECT_TRUE(*empty == AdaptiveDofSettings{});
}

TEST(AdaptiveDofSettings, AMisspeltKeyNamesFileLineColumnAndSuggestsTheKey) {
  const Expected<AdaptiveDofSettings> s = load_adaptive_dof_settings_string(
      "dofs: 2\n"
      "approach_object:\n"
      "  reach_m: 0.9\n"
      "  rho_degs: 40\n",
      "bad.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().str(),
            "bad.yaml:4:3: unknown key 'rho_degs'; did you mean 'rho_deg'? "
            "(approach_object.rho_degs)");
}

TEST(AdaptiveDofSettings, BadValuesAreErrorsWithTheirPlace) {
  struct Case {
    const char* yaml;
    const char* message;
  };
  const Case cases[] = {
      {"approach_object:\n  f_rho: 1.5\n",
       "bad.yaml:2:10: f_rho must lie in [0, 1], got 1.5 (approach_object.f_rho)"},
      {"metric:\n  rotation_length_m: 0\n",
       "bad.yaml:2:22: rotation_length_m must be > 0, got 0 (metric.rotation_length_m)"},
      {"dofs: 5\n", "bad.yaml:1:7: dofs must be a whole number from 1 to 4 (dofs)"},
      {"forward:\n  weight: \"0.1\"\n",
       "bad.yaml:2:11: expected a number, got the string \"0.1\" (forward.weight)"},
      {"grasp: 3\n", "bad.yaml:1:8: expected a map, got a scalar (grasp)"},
      {"rotate_upright: {x_E_along_vertical: 0}\n",
       "bad.yaml:1:38: x_E_along_vertical must be 1 or -1 (rotate_upright.x_E_along_vertical)"},
  };
  for (const Case& c : cases) {
    const Expected<AdaptiveDofSettings> s = load_adaptive_dof_settings_string(c.yaml, "bad.yaml");
    ASSERT_FALSE(s.ok()) << c.yaml;
    EXPECT_EQ(s.error().str(), c.message) << c.yaml;
  }
  const Expected<AdaptiveDofSettings> missing =
      load_adaptive_dof_settings_file("/nonexistent/adaptive_dof.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "/nonexistent/adaptive_dof.yaml");
}

}  // namespace
}  // namespace scs::adof
