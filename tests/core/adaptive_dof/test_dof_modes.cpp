// DoF modes (adaptive-dof §4.3, §5): the classic cardinal modes cycled with a mode button,
// the adaptive UI logic (latched controlled DoF, suggestion on the side, accept, cardinal
// fallback), zero input -> zero motion, and the per-trial counters of Figs. 6-7.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <vector>

#include "core/adaptive_dof/dof_arrows.h"
#include "core/adaptive_dof/dof_modes.h"

namespace scs::adof {
namespace {

constexpr double kDt = 0.01;

DofCommand drive(double c0, double c1 = 0.0) {
  DofCommand cmd;
  cmd.c = Eigen::Vector2d(c0, c1);
  return cmd;
}
DofCommand mode_press() {
  DofCommand cmd;
  cmd.next_mode = true;
  return cmd;
}
DofCommand previous_press() {
  DofCommand cmd;
  cmd.previous_mode = true;
  return cmd;
}
DofCommand fallback_press() {
  DofCommand cmd;
  cmd.fallback = true;
  return cmd;
}
DofCommand accept_press() {
  DofCommand cmd;
  cmd.accept = true;
  return cmd;
}

Motion unit(const Motion& u) { return u.normalized(); }

// A diagonal forward-left translation and a mixed translation + roll: not cardinal.
const Motion kDiagonal = unit((Motion() << 1, 1, 0, 0, 0, 0, 0).finished());
const Motion kTurnAndGo = unit((Motion() << 0, 0, 1, 0, 0, 1, 0).finished());

std::vector<int> nonzero_axes(const Motion& u) {
  std::vector<int> axes;
  for (int i = 0; i < kMotionDim; ++i) {
    if (u[i] != 0.0) axes.push_back(i);
  }
  return axes;
}

TEST(DofModesClassic, TheDefaultTableReachesEveryMotionAxis) {
  std::set<int> reached;
  for (const CardinalMode& m : default_cardinal_modes()) {
    for (int a : m.axes) {
      if (a >= 0) reached.insert(a);
    }
  }
  EXPECT_EQ(reached.size(), std::size_t(kMotionDim));
  EXPECT_EQ(default_cardinal_modes().front().name, "XY");
  EXPECT_EQ(default_cardinal_modes().back().name, "gripper");
}

TEST(DofModesClassic, ModeButtonCyclesWrapsAndCountsGestures) {
  DofModeController ctl(DofScheme::kClassic);
  const int n = static_cast<int>(ctl.modes().size());
  ASSERT_EQ(n, 4);
  EXPECT_EQ(ctl.cardinal_index(), 0);
  for (int i = 1; i <= n + 1; ++i) {
    ctl.step(mode_press(), {}, kDt);
    EXPECT_EQ(ctl.cardinal_index(), i % n) << "press " << i;
  }
  EXPECT_EQ(ctl.counters().selection_gestures, n + 1);
  EXPECT_EQ(ctl.counters().mode_changes, n + 1);
  // Only skimmed, never driven: no mode switch (Fig. 6 vs Fig. 7).
  EXPECT_EQ(ctl.counters().mode_switches, 0);
}

TEST(DofModesClassic, EachModeDrivesExactlyItsCardinalAxes) {
  DofModeController ctl(DofScheme::kClassic);
  const std::vector<CardinalMode> modes = ctl.modes();
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Motion u = ctl.step(drive(0.5, -0.25), {}, kDt);
    std::vector<int> expected;
    for (int a : modes[i].axes) {
      if (a >= 0) expected.push_back(a);
    }
    std::vector<int> got = nonzero_axes(u);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(got, expected) << modes[i].name;
    EXPECT_DOUBLE_EQ(u[modes[i].axes[0]], 0.5) << "c_0 drives the first axis of " << modes[i].name;
    if (modes[i].axes[1] >= 0) {
      EXPECT_DOUBLE_EQ(u[modes[i].axes[1]], -0.25);
    }
    ctl.step(mode_press(), {}, kDt);
  }
}

TEST(DofModesClassic, ModeSwitchesCountModesDrivenInNotSkimmedPast) {
  DofModeController ctl(DofScheme::kClassic);
  ctl.step(drive(1.0), {}, kDt);  // the starting mode: no switch
  EXPECT_EQ(ctl.counters().mode_switches, 0);
  ctl.step(mode_press(), {}, kDt);
  ctl.step(mode_press(), {}, kDt);  // XY -> Z+yaw -> roll+pitch
  ctl.step(drive(0.3), {}, kDt);
  ctl.step(drive(0.3), {}, kDt);  // still the same mode
  EXPECT_EQ(ctl.counters().mode_switches, 1);
  EXPECT_EQ(ctl.counters().selection_gestures, 2);
  // Round the whole list back to roll+pitch: gestures, but the same mode as driven before.
  for (int i = 0; i < 4; ++i) ctl.step(mode_press(), {}, kDt);
  ctl.step(drive(0.3), {}, kDt);
  EXPECT_EQ(ctl.counters().mode_switches, 1);
  EXPECT_EQ(ctl.counters().selection_gestures, 6);
}

TEST(DofModesClassic, PreviousCyclesBackAndTheFallbackGestureCyclesForward) {
  DofModeController ctl(DofScheme::kClassic);
  ctl.step(previous_press(), {}, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 3) << "wraps backwards";
  ctl.step(previous_press(), {}, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 2);
  ctl.step(fallback_press(), {}, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 3) << "the nod is the same interface's next";
  EXPECT_EQ(ctl.counters().selection_gestures, 3);
}

TEST(DofModesAdaptive, NextAndPreviousEnterTheFallbackAtEitherEnd) {
  const std::vector<Motion> s{kDiagonal};
  DofModeController ctl(DofScheme::kAdaptive);
  ctl.step(drive(0.0), s, kDt);
  ctl.step(previous_press(), s, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 3) << "previous from the adaptive DoF: the last mode";
  ctl.step(accept_press(), s, kDt);
  EXPECT_TRUE(ctl.adaptive_active());
  ctl.step(mode_press(), s, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 0) << "next from the adaptive DoF: the first mode";
  EXPECT_EQ(ctl.counters().selection_gestures, 3);
}

TEST(DofModesClassic, AcceptIsNoGestureOfTheClassicScheme) {
  DofModeController ctl(DofScheme::kClassic);
  ctl.step(accept_press(), std::vector<Motion>{kDiagonal}, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 0);
  EXPECT_EQ(ctl.counters().selection_gestures, 0);
  EXPECT_TRUE(ctl.suggestion().empty()) << "classic ignores suggestions";
  EXPECT_FALSE(ctl.suggestion_shown());
}

TEST(DofModes, ZeroInputGivesZeroMotionInEveryMode) {
  const std::vector<Motion> suggestion{kDiagonal, kTurnAndGo};
  for (DofScheme scheme : {DofScheme::kClassic, DofScheme::kAdaptive}) {
    DofModeController ctl(scheme);
    // The adaptive DoF, then every fallback mode; classic: every mode.
    for (int i = 0; i < 6; ++i) {
      const Motion u = ctl.step(drive(0.0, 0.0), suggestion, kDt);
      EXPECT_TRUE(u.isZero(0.0)) << "mode " << ctl.cardinal_index();
      DofCommand press = mode_press();  // a press with no input moves nothing either
      EXPECT_TRUE(ctl.step(press, suggestion, kDt).isZero(0.0));
    }
    DofCommand nan = drive(std::nan(""), 0.0);
    EXPECT_TRUE(ctl.step(nan, suggestion, kDt).isZero(0.0)) << "a broken input is no input";
  }
}

TEST(DofModesAdaptive, TheFirstSuggestionIsAdoptedWithoutAGesture) {
  DofModeController ctl(DofScheme::kAdaptive);
  EXPECT_TRUE(ctl.adaptive_active());
  EXPECT_TRUE(ctl.step(drive(1.0), {}, kDt).isZero(0.0)) << "no DoF yet: nothing moves";
  const Motion u = ctl.step(drive(0.5), std::vector<Motion>{kDiagonal}, kDt);
  EXPECT_TRUE(u.isApprox(0.5 * kDiagonal));
  EXPECT_FALSE(ctl.suggestion_shown()) << "the suggestion is what is controlled";
  EXPECT_EQ(ctl.counters().selection_gestures, 0);
  EXPECT_EQ(ctl.counters().mode_switches, 0);
}

TEST(DofModesAdaptive, ControlledDofIsLatchedWhileTheSuggestionMoves) {
  DofModeController ctl(DofScheme::kAdaptive);
  ctl.step(drive(0.0), std::vector<Motion>{kDiagonal}, kDt);
  // The suggestion sweeps away over many ticks; the user keeps driving.
  for (int k = 0; k <= 50; ++k) {
    const double t = k / 50.0;
    const Motion s = unit((1.0 - t) * kDiagonal + t * kTurnAndGo);
    const Motion u = ctl.step(drive(1.0), std::vector<Motion>{s}, kDt);
    EXPECT_TRUE(u.isApprox(kDiagonal)) << "tick " << k;
  }
  EXPECT_TRUE(ctl.suggestion_shown()) << "differs by 90 degrees: shown on the side";
  EXPECT_EQ(ctl.counters().mode_switches, 0) << "suggestions changing are not user switches";
  EXPECT_EQ(ctl.counters().selection_gestures, 0);
  EXPECT_EQ(ctl.counters().mode_changes, 0);
}

TEST(DofModesAdaptive, ASuggestionCloseToTheControlledDofIsNotShown) {
  DofModeController ctl(DofScheme::kAdaptive);
  ctl.step(drive(0.0), std::vector<Motion>{kDiagonal}, kDt);
  const double small = 5.0 * std::numbers::pi / 180.0;  // below the 10 degree default
  const Motion near = unit(std::cos(small) * kDiagonal + std::sin(small) * kTurnAndGo);
  ctl.step(drive(0.0), std::vector<Motion>{near}, kDt);
  EXPECT_FALSE(ctl.suggestion_shown());
  ctl.step(drive(0.0), std::vector<Motion>{-kDiagonal}, kDt);
  EXPECT_FALSE(ctl.suggestion_shown()) << "a DoF is unsigned: the flipped arrow is the same";
  ctl.step(drive(0.0), std::vector<Motion>{kTurnAndGo}, kDt);
  EXPECT_TRUE(ctl.suggestion_shown());
}

TEST(DofModesAdaptive, AcceptAdoptsTheSuggestionAndCounts) {
  DofModeController ctl(DofScheme::kAdaptive);
  ctl.step(drive(1.0), std::vector<Motion>{kDiagonal}, kDt);
  ctl.step(drive(0.0), std::vector<Motion>{kTurnAndGo}, kDt);
  ASSERT_TRUE(ctl.suggestion_shown());
  ctl.step(accept_press(), std::vector<Motion>{kTurnAndGo}, kDt);
  EXPECT_TRUE(ctl.adaptive_active());
  EXPECT_FALSE(ctl.suggestion_shown()) << "the suggestion is now in the centre";
  const Motion u = ctl.step(drive(-0.5), std::vector<Motion>{kTurnAndGo}, kDt);
  EXPECT_TRUE(u.isApprox(-0.5 * kTurnAndGo));
  EXPECT_EQ(ctl.counters().selection_gestures, 1);
  EXPECT_EQ(ctl.counters().accepts, 1);
  EXPECT_EQ(ctl.counters().mode_changes, 1);
  EXPECT_EQ(ctl.counters().mode_switches, 1);
}

TEST(DofModesAdaptive, AcceptingTheSameDofIsAGestureButNoNewMode) {
  DofModeController ctl(DofScheme::kAdaptive);
  ctl.step(drive(1.0), std::vector<Motion>{kDiagonal}, kDt);
  ctl.step(accept_press(), std::vector<Motion>{kDiagonal}, kDt);
  ctl.step(drive(1.0), std::vector<Motion>{kDiagonal}, kDt);
  EXPECT_EQ(ctl.counters().selection_gestures, 1);
  EXPECT_EQ(ctl.counters().accepts, 0);
  EXPECT_EQ(ctl.counters().mode_switches, 0);
}

TEST(DofModesAdaptive, TwoColumnSuggestionsMapBothInputs) {
  DofModeController ctl(DofScheme::kAdaptive);
  const Motion u = ctl.step(drive(0.5, 0.25), std::vector<Motion>{kDiagonal, kTurnAndGo}, kDt);
  EXPECT_TRUE(u.isApprox(0.5 * kDiagonal + 0.25 * kTurnAndGo));
  EXPECT_EQ(ctl.controlled().m, 2);
}

TEST(DofModesAdaptive, FallbackReachesEveryCardinalDofAndAcceptReturns) {
  DofModeController ctl(DofScheme::kAdaptive);
  const std::vector<Motion> s{kDiagonal};
  ctl.step(drive(1.0), s, kDt);
  std::set<int> reached;
  const int n = static_cast<int>(ctl.modes().size());
  for (int i = 0; i < n; ++i) {
    ctl.step(fallback_press(), s, kDt);
    EXPECT_EQ(ctl.cardinal_index(), i) << "the fallback enters at the first cardinal mode";
    EXPECT_TRUE(ctl.suggestion_shown()) << "the suggestion stays on offer";
    for (int a : nonzero_axes(ctl.step(drive(1.0, 1.0), s, kDt))) reached.insert(a);
  }
  EXPECT_EQ(reached.size(), std::size_t(kMotionDim)) << "adaptive never restricts the user";
  ctl.step(fallback_press(), s, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 0) << "the fallback wraps within the cardinal modes";
  ctl.step(accept_press(), s, kDt);
  EXPECT_TRUE(ctl.adaptive_active());
  EXPECT_TRUE(ctl.step(drive(1.0), s, kDt).isApprox(kDiagonal));
  EXPECT_EQ(ctl.counters().selection_gestures, n + 2);
  EXPECT_EQ(ctl.counters().accepts, 1);
  // Drove in the adaptive DoF, each of the n fallback modes, then a new adaptive DoF.
  EXPECT_EQ(ctl.counters().mode_switches, n + 1);
}

TEST(DofModesAdaptive, NoFirstSuggestionAdoptedAfterTheUserChoseAFallback) {
  DofModeController ctl(DofScheme::kAdaptive);
  ctl.step(mode_press(), {}, kDt);
  ctl.step(drive(0.0), std::vector<Motion>{kDiagonal}, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 0);
  EXPECT_TRUE(ctl.suggestion_shown());
}

TEST(DofModesAdaptive, BrokenSuggestionColumnsAreDroppedAndOthersKeptAsGiven) {
  DofModeController ctl(DofScheme::kAdaptive);
  Motion nan = Motion::Zero();
  nan[0] = std::nan("");
  // The mixture's columns carry its gain (motion units): kept, not normalised.
  const std::vector<Motion> s{nan, 3.0 * kDiagonal, Motion::Zero()};
  const Motion u = ctl.step(drive(1.0, 1.0), s, kDt);
  EXPECT_EQ(ctl.controlled().m, 1);
  EXPECT_TRUE(u.isApprox(3.0 * kDiagonal)) << "one column, driven by c_0";
  EXPECT_TRUE(u.allFinite());
  ctl.step(drive(0.0), std::vector<Motion>{kDiagonal}, kDt);
  EXPECT_FALSE(ctl.suggestion_shown()) << "the same direction at another gain is the same DoF";
}

TEST(DofModes, CardinalScaleSetsTheGainPerAxis) {
  DofModeSettings settings;
  settings.cardinal_scale << 1, 1, 1, 5, 5, 5, 1;  // rotations at 1/L, L = 0.2 m
  DofModeController ctl(DofScheme::kClassic, default_cardinal_modes(), settings);
  ctl.step(mode_press(), {}, kDt);  // Z+yaw
  const Motion u = ctl.step(drive(0.5, 0.5), {}, kDt);
  EXPECT_DOUBLE_EQ(u[kZ], 0.5);
  EXPECT_DOUBLE_EQ(u[kYaw], 2.5);
}

TEST(DofModes, CountersTimeEachModeAndResetForANewTrial) {
  DofModeController ctl(DofScheme::kAdaptive);
  const std::vector<Motion> s{kDiagonal};
  for (int i = 0; i < 10; ++i) ctl.step(drive(1.0), s, kDt);
  ctl.step(mode_press(), s, kDt);
  for (int i = 0; i < 4; ++i) ctl.step(drive(1.0), s, kDt);
  ctl.step(mode_press(), s, kDt);
  const DofModeCounters& c = ctl.counters();
  EXPECT_NEAR(c.time_adaptive_s, 10 * kDt, 1e-12);
  ASSERT_EQ(c.time_cardinal_s.size(), ctl.modes().size());
  EXPECT_NEAR(c.time_cardinal_s[0], 5 * kDt, 1e-12) << "the press tick counts in the new mode";
  EXPECT_NEAR(c.time_cardinal_s[1], 1 * kDt, 1e-12);
  EXPECT_NEAR(c.time_s, 16 * kDt, 1e-12);
  EXPECT_EQ(c.mode_switches, 1);
  EXPECT_EQ(c.selection_gestures, 2);

  ctl.reset();
  DofModeCounters zero;
  zero.time_cardinal_s.assign(ctl.modes().size(), 0.0);
  EXPECT_EQ(ctl.counters(), zero);
  EXPECT_TRUE(ctl.adaptive_active());
  EXPECT_TRUE(ctl.controlled().empty()) << "a new trial waits for its first suggestion";
}

TEST(DofModes, ACustomModeTableIsUsedAsGiven) {
  DofModeController ctl(DofScheme::kClassic,
                        {{"X", {kX, -1}}, {"Y", {kY, -1}}, {"grip", {kGripper, -1}}});
  EXPECT_EQ(nonzero_axes(ctl.step(drive(1.0, 1.0), {}, kDt)), std::vector<int>{kX});
  ctl.step(mode_press(), {}, kDt);
  ctl.step(mode_press(), {}, kDt);
  EXPECT_EQ(nonzero_axes(ctl.step(drive(1.0, 1.0), {}, kDt)), std::vector<int>{kGripper});
  ctl.step(mode_press(), {}, kDt);
  EXPECT_EQ(ctl.cardinal_index(), 0);
  EXPECT_THROW(DofModeController(DofScheme::kClassic, {}), std::invalid_argument);
}

TEST(DofModes, DofDifferenceIsTheLargestUnsignedAngleBothWays) {
  const DofSet xy = DofSet::of_mode({"XY", {kX, kY}});
  const DofSet x = DofSet::of_mode({"X", {kX, -1}});
  const DofSet diag = DofSet::of_columns(std::vector<Motion>{kDiagonal});
  EXPECT_NEAR(dof_difference_rad(xy, xy), 0.0, 1e-12);
  EXPECT_NEAR(dof_difference_rad(xy, x), 0.5 * std::numbers::pi, 1e-12) << "X loses the Y";
  EXPECT_NEAR(dof_difference_rad(x, diag), 0.25 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(dof_difference_rad(diag, DofSet::of_columns(std::vector<Motion>{-kDiagonal})), 0.0,
              1e-12);
  EXPECT_NEAR(dof_difference_rad(x, DofSet{}), 0.5 * std::numbers::pi, 1e-12);
}

// --- the 3-D arrows at the end-effector --------------------------------------------------

TEST(DofModesArrows, ATranslationIsOneArrowAlongItInW) {
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  X_WE.linear() = Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).matrix();
  X_WE.translation() = Eigen::Vector3d(0.4, 0.1, 0.3);
  const std::vector<OverlayShape> s =
      dof_arrow_shapes(cardinal_motion(kX), X_WE, kControlledDofRgba);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].kind, OverlayShape::Kind::kArrow);
  EXPECT_TRUE(s[0].X_WS.translation().isApprox(X_WE.translation()));
  // E's x is W's y under the quarter turn about z.
  EXPECT_TRUE((s[0].X_WS.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(s[0].rgba, kControlledDofRgba);
}

TEST(DofModesArrows, ARotationIsARightHandedArcAboutItsAxis) {
  const Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  const std::vector<OverlayShape> s =
      dof_arrow_shapes(cardinal_motion(kRoll), X_WE, kSuggestedDofRgba);
  ASSERT_GE(s.size(), 3u);
  EXPECT_EQ(s.back().kind, OverlayShape::Kind::kCone) << "the arc ends in a head";
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    EXPECT_EQ(s[i].kind, OverlayShape::Kind::kCylinder);
    EXPECT_NEAR(s[i].X_WS.translation().z(), 0.0, 1e-12) << "in the plane normal to E's z";
  }
  // Consecutive segments turn counter-clockwise seen from +z (right-handed roll).
  const Eigen::Vector3d p0 = s[0].X_WS.translation(), p1 = s[1].X_WS.translation();
  EXPECT_GT(p0.cross(p1).z(), 0.0);
}

TEST(DofModesArrows, ControlledAndSuggestedGetTheirColoursAndSmallPartsAreLeftOut) {
  const Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  const Motion nearly_x = unit((Motion() << 1, 0, 0, 0.1, 0, 0, 0).finished());
  const std::vector<OverlayShape> s = dof_arrows(
      std::vector<Motion>{nearly_x}, std::vector<Motion>{cardinal_motion(kGripper)}, X_WE);
  ASSERT_EQ(s.size(), 3u) << "the x arrow (no stub arc) and the two gripper arrows";
  EXPECT_EQ(s[0].rgba, kControlledDofRgba);
  EXPECT_EQ(s[1].rgba, kSuggestedDofRgba);
  EXPECT_EQ(s[2].rgba, kSuggestedDofRgba);
  EXPECT_TRUE(dof_arrow_shapes(Motion::Zero(), X_WE, kControlledDofRgba).empty());
}

}  // namespace
}  // namespace scs::adof
