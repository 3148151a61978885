// The scripted participant of the DoF study (core/study/dof_scripted_user.h): it drives a
// DoF that helps, presses "next mode" (after its reaction, never faster than its press
// interval) when none does, accepts a good suggestion in adaptive control, and its seed
// draws who it is.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "core/adaptive_dof/dof_modes.h"
#include "core/study/dof_scripted_user.h"
#include "core/study/dof_study.h"

namespace scs::study {
namespace {

using adof::DofCommand;
using adof::DofModeController;
using adof::DofScheme;
using adof::Motion;

const Motion kMetric = (Motion() << 1, 1, 1, 0.21, 0.21, 0.21, 1).finished();

Motion translation(double x, double y, double z) {
  Motion u = Motion::Zero();
  u << x, y, z, 0, 0, 0, 0;
  return u;
}

// The nominal participant with a fixed reaction: its presses come when the test says.
DofUserProfile prompt_user(double reaction_s = 0.0) {
  DofUserProfile p;
  p.press_interval_s = 0.3;
  p.press_extra_max_s = reaction_s;
  return p;
}

TEST(DofScriptedUser, DrivesTheClassicModeThatMovesTheHandTowardsTheGoal) {
  DofModeController modes(DofScheme::kClassic);  // starts in XY
  DofScriptedUser user(prompt_user(), kMetric, 1);
  const DofCommand c = user.act(0.0, modes, translation(0.5, 0, 0), translation(0.05, 0, 0));
  EXPECT_FALSE(c.next_mode);
  EXPECT_FALSE(c.accept);
  EXPECT_GT(c.c[0], 0.1) << "drives +x in XY";
  EXPECT_NEAR(c.c[1], 0.0, 1e-9);
}

TEST(DofScriptedUser, PressesNextModeUntilAModeHelpsNeverFasterThanItsInterval) {
  DofModeController modes(DofScheme::kClassic);
  DofScriptedUser user(prompt_user(), kMetric, 1);
  const Motion wanted = translation(0, 0, -0.5), left = translation(0, 0, -0.05);
  std::vector<double> presses;
  for (int tick = 0; tick < 200; ++tick) {
    const double t = tick * 0.01;
    const DofCommand c = user.act(t, modes, wanted, left);
    if (c.next_mode) presses.push_back(t);
    modes.step(c, {}, 0.01);
  }
  // XY cannot go down; Z+yaw, the next mode, can: one press, then the user drives Z.
  ASSERT_EQ(presses.size(), 1u);
  EXPECT_EQ(modes.cardinal_index(), 1);
  EXPECT_EQ(modes.counters().selection_gestures, 1);
  EXPECT_EQ(modes.counters().mode_switches, 1) << "driving in Z+yaw is a switch";

  // Wanting the gripper from XY takes three presses, each at least the interval apart.
  DofModeController again(DofScheme::kClassic);
  DofScriptedUser slow(prompt_user(), kMetric, 1);
  Motion grip = Motion::Zero();
  grip[adof::kGripper] = 1.0;
  Motion grip_left = Motion::Zero();
  grip_left[adof::kGripper] = 0.05;
  presses.clear();
  for (int tick = 0; tick < 300; ++tick) {
    const double t = tick * 0.01;
    const DofCommand c = slow.act(t, again, grip, grip_left);
    if (c.next_mode) presses.push_back(t);
    again.step(c, {}, 0.01);
  }
  ASSERT_EQ(presses.size(), 3u);
  EXPECT_EQ(again.cardinal_index(), 3);
  for (std::size_t i = 1; i < presses.size(); ++i) {
    EXPECT_GE(presses[i] - presses[i - 1], 0.3 - 1e-9);
  }
}

TEST(DofScriptedUser, APressComesAfterTheParticipantsReaction) {
  // With up to 0.3 s reaction, the press wanted at t = 0 comes within 0.3 s, and on some
  // seeds not at once.
  std::set<long> first_press_ms;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DofModeController modes(DofScheme::kClassic);
    DofScriptedUser user(prompt_user(0.3), kMetric, seed);
    for (int tick = 0; tick < 100; ++tick) {
      const DofCommand c =
          user.act(tick * 0.01, modes, translation(0, 0, -0.5), translation(0, 0, -0.05));
      if (c.next_mode) {
        first_press_ms.insert(tick * 10);
        break;
      }
    }
  }
  ASSERT_FALSE(first_press_ms.empty());
  EXPECT_LE(*first_press_ms.rbegin(), 300);
  EXPECT_GT(first_press_ms.size(), 3u) << "reactions differ from seed to seed";
}

TEST(DofScriptedUser, AcceptsAShownSuggestionThatDoesTheJobAndNotAPoorOne) {
  const Motion left = translation(0.03, 0.03, -0.03);
  const Motion wanted = translation(0.3, 0.3, -0.3);
  const auto accepts = [&](const Motion& suggested_axis) {
    DofModeController modes(DofScheme::kAdaptive);
    DofScriptedUser user(prompt_user(), kMetric, 1);
    // The first suggestion (pure x) is adopted; then the one under test is shown.
    const std::vector<Motion> first = {translation(1, 0, 0)};
    modes.step(DofCommand{}, first, 0.01);
    const std::vector<Motion> second = {suggested_axis};
    modes.step(DofCommand{}, second, 0.01);
    return user.act(0.0, modes, wanted, left).accept;
  };
  EXPECT_TRUE(accepts(translation(1, 1, -1).normalized())) << "straight at the goal";
  EXPECT_FALSE(accepts(translation(0, 1, 0))) << "one axis of three: no better than x";
}

TEST(DofScriptedUser, DoesNotTakeTheHandDownWhileItHasToGoUp) {
  // A tool-down hand: E's z points down, so up is -z. The DoF in control goes forward and
  // down; the user wants forward 5 cm and up 2 cm.
  const Eigen::Vector3d up_E(0, 0, -1);
  const Motion left = translation(0.05, 0, -0.02), wanted = translation(0.5, 0, -0.2);
  const auto command = [&](const Eigen::Vector3d& up) {
    DofModeController modes(DofScheme::kAdaptive);
    const std::vector<Motion> forward_and_down = {translation(1, 0, 0.5).normalized()};
    modes.step(DofCommand{}, forward_and_down, 0.01);  // adopted as the first suggestion
    DofScriptedUser user(prompt_user(), kMetric, 1);
    return user.act(0.0, modes, wanted, left, up);
  };
  const DofCommand careful = command(up_E);
  EXPECT_TRUE(careful.next_mode) << "falls back to a mode that does not lower the hand";
  EXPECT_EQ(careful.c, Eigen::Vector2d::Zero());
  const DofCommand blind = command(Eigen::Vector3d::Zero());  // no idea where up is
  EXPECT_FALSE(blind.next_mode);
  EXPECT_GT(blind.c[0], 0.0) << "without the rule the DoF helps: mostly forward";
}

TEST(DofScriptedUser, TheSeedDrawsTheParticipantWithinItsRanges) {
  std::set<double> intervals;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const DofUserProfile p = draw_dof_user(seed);
    EXPECT_GE(p.press_interval_s, 0.25);
    EXPECT_LE(p.press_interval_s, 0.4);
    EXPECT_GE(p.helps_cos, 0.2);
    EXPECT_LE(p.helps_cos, 0.4);
    EXPECT_GE(p.good_cos, 0.6);
    EXPECT_LE(p.good_cos, 0.8);
    EXPECT_GE(p.accept_ratio, 1.5);
    EXPECT_LE(p.accept_ratio, 2.5);
    intervals.insert(p.press_interval_s);
    const DofUserProfile same = draw_dof_user(seed);
    EXPECT_EQ(same.press_interval_s, p.press_interval_s) << "deterministic per seed";
    EXPECT_EQ(same.good_cos, p.good_cos);
  }
  EXPECT_EQ(intervals.size(), 20u) << "every seed another participant";
}

TEST(DofStudyCounters, SumAddsCountsAndTimesPerMode) {
  adof::DofModeCounters a, b;
  a.mode_switches = 3;
  a.selection_gestures = 5;
  a.accepts = 1;
  a.time_adaptive_s = 2.0;
  a.time_cardinal_s = {1.0, 2.0};
  b.mode_switches = 4;
  b.selection_gestures = 6;
  b.mode_changes = 7;
  b.time_cardinal_s = {0.5, 0.5, 3.0};
  const adof::DofModeCounters s = sum_counters(a, b);
  EXPECT_EQ(s.mode_switches, 7);
  EXPECT_EQ(s.selection_gestures, 11);
  EXPECT_EQ(s.mode_changes, 7);
  EXPECT_EQ(s.accepts, 1);
  EXPECT_DOUBLE_EQ(s.time_adaptive_s, 2.0);
  EXPECT_EQ(s.time_cardinal_s, (std::vector<double>{1.5, 2.5, 3.0}));
}

}  // namespace
}  // namespace scs::study
