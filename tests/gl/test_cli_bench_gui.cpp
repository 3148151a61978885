// `scstudio bench gui` as a user runs it (under xvfb-run): it opens the real window,
// measures, and reports the keys the issue asks for. No frame-rate threshold here: speed
// targets live in the benchmark, not in tests.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_process.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

TEST(CliBenchGui, ReportsPresentedFramesRealTimeFactorAndBusiestFrameAsJson) {
  const auto r = test::run_scstudio({"bench", "gui", "--seconds", "2", "--warmup", "1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"fps", "fps_p10", "real_time_factor", "busiest_frame_ms"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].is_number()) << key;
  }
  EXPECT_GT(j["frames"].get<int>(), 0) << "the viewport presented no frame";
  EXPECT_LE(j["fps_p10"].get<double>(), j["fps"].get<double>());
  EXPECT_EQ(j["frames_per_second"].size(), 2u) << "one count per measured second";
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0) << "the simulation ran";
  EXPECT_GT(j["busiest_frame_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["control"], "grasp + automaton") << "the default drive";
  EXPECT_EQ(j["window"]["width"], 1280);
  EXPECT_EQ(j["window"]["height"], 720);
  EXPECT_EQ(j["docks_shown"].size(), 9u) << "every dock open";
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
}

TEST(CliBenchGui, RefusesAnUnknownControlBeforeOpeningTheWindow) {
  const auto r = test::run_scstudio({"bench", "gui", "--control", "warp"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scstudio bench gui: unknown --control 'warp' (expected direct, "
                               "classic, adaptive-dof or arbitration)"));
  const auto both =
      test::run_scstudio({"bench", "gui", "--control", "direct", "--template", "pour"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("--control runs instead of a template"));
}

}  // namespace
}  // namespace scs
