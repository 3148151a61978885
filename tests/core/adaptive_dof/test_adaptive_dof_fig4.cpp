// Fig. 4 of adaptive-dof-heuristic-behaviors (§4.3), with all seven behaviors and the shipped
// settings: two targets; far away the first DoF drives towards their centre; once close,
// turning towards one of them outranks driving on; a slight turn towards the left target
// makes the first DoF the direct translation to it.
//
// The scene: the targets 0.3 m apart on a shelf 0.7 m in front of the base, E upright and
// level with them (the figure is planar), no home pose, nothing held. What remains active
// besides Approach Object are the constant Look Around and Forward behaviors.
#include <gtest/gtest.h>

#include "core/adaptive_dof/heuristic_behavior_mixture.h"
#include "support/upright_poses.h"

namespace scs::adof {
namespace {

using test::in_E;
using test::kPi;
using test::upright_pose;

const Eigen::Vector3d kLeft_W(0.7, 0.15, 0.3);
const Eigen::Vector3d kRight_W(0.7, -0.15, 0.3);
const Eigen::Vector3d kCentre_W = 0.5 * (kLeft_W + kRight_W);

AdaptiveDofSettings shipped() {
  Expected<AdaptiveDofSettings> s = load_shipped_adaptive_dof_settings();
  EXPECT_TRUE(s.ok()) << s.error().str();
  return s.ok() ? *s : AdaptiveDofSettings{};
}

DofSituation fig4(const Eigen::Vector3d& p_WE, double heading_rad) {
  DofSituation s;
  s.X_WE = upright_pose(p_WE, heading_rad);
  s.targets = {{1, kLeft_W, 0.0}, {2, kRight_W, 0.0}};
  return s;
}

// The share of the first DoF (unit in the mixture's metric) that is rotation.
double rotation_share(const SuggestedDof& d) { return d.metric_axis.segment<3>(3).squaredNorm(); }

// |cos| between the first DoF's translation and the direction from E to p_W.
double translation_towards(const SuggestedDof& d, const DofSituation& s,
                           const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d t_E = d.axis_E.head<3>();
  const Eigen::Vector3d to_E = in_E(s, p_W - s.X_WE.translation());
  return std::abs(t_E.normalized().dot(to_E.normalized()));
}

TEST(AdaptiveDofFig4, FarAwayTheFirstDofDrivesTowardsTheCentreOfTheTargets) {
  HeuristicBehaviorMixture mixture(shipped());
  const DofSituation t0 = fig4({0.1, 0.0, 0.3}, 0.0);
  const DofSuggestion& g = mixture.update(t0);
  EXPECT_LT(rotation_share(g.first()), 0.01);
  EXPECT_GT(translation_towards(g.first(), t0, kCentre_W), 0.999);
  // The rotations towards the two targets balance out: no net turn in E_M.
  EXPECT_NEAR(g.moments.E_M.segment<3>(3).norm(), 0.0, 1e-12);
  // And the translations add up: E_M points at the centre.
  EXPECT_GT(g.moments.E_M.head<3>().normalized().dot(
                in_E(t0, kCentre_W - t0.X_WE.translation()).normalized()),
            0.999);
}

TEST(AdaptiveDofFig4, FollowingTheSuggestionTheTurnTakesOverBeforeTheTargets) {
  // The user drives along the first DoF (c = 1 on its slot), 5 mm a tick, until it stops
  // being a translation: that is t1 of the figure.
  HeuristicBehaviorMixture mixture(shipped());
  DofSituation s = fig4({0.1, 0.0, 0.3}, 0.0);
  double x_t1 = -1.0;
  for (int tick = 0; tick < 200; ++tick) {
    const DofSuggestion& g = mixture.update(s);
    if (rotation_share(g.first()) > 0.9) {
      x_t1 = s.X_WE.translation().x();
      // An unsigned turn about the vertical (E's x, yaw), with no net direction in E_M.
      EXPECT_GT(std::abs(g.first().metric_axis[kYaw]), 0.99);
      EXPECT_NEAR(g.moments.E_M.segment<3>(3).norm(), 0.0, 1e-12);
      break;
    }
    std::array<double, kMaxSuggestedDofs> c{};
    c[g.leading] = 1.0;
    const Motion u = g.motion(c);
    EXPECT_NEAR(u.segment<3>(3).norm(), 0.0, 1e-9);  // a pure translation until then
    s.X_WE.translation() += s.X_WE.rotation() * (0.005 * u.head<3>().normalized());
    EXPECT_NEAR(s.X_WE.translation().y(), 0.0, 1e-9);  // straight at the centre
  }
  ASSERT_GT(x_t1, 0.0) << "the turn never took over";
  // It takes over on the approach, well before passing between the targets (x = 0.7).
  EXPECT_GT(x_t1, 0.4);
  EXPECT_LT(x_t1, 0.65);
}

TEST(AdaptiveDofFig4, ASlightTurnTowardsOneTargetGivesTheDirectTranslationToIt) {
  const AdaptiveDofSettings settings = shipped();
  // t2: the user drove on past t1 (x ~ 0.55) and then turned 10-15 deg to the left.
  const Eigen::Vector3d p_t2_W(0.57, 0.0, 0.3);
  {
    HeuristicBehaviorMixture mixture(settings);
    const DofSituation straight = fig4(p_t2_W, 0.0);
    EXPECT_GT(rotation_share(mixture.update(straight).first()), 0.9)  // without the turn
        << "the turn should still be the first DoF when not turned";
  }
  // Left, and mirrored to the right; a turn of 10 or of 15 deg.
  for (const double turn : {10.0, 15.0, -10.0, -15.0}) {
    const double sign = turn > 0 ? 1.0 : -1.0;
    SCOPED_TRACE(turn);
    HeuristicBehaviorMixture mixture(settings);
    const DofSituation t2 = fig4(p_t2_W, turn * kPi / 180.0);
    const DofSuggestion& g = mixture.update(t2);
    const Eigen::Vector3d& chosen = sign > 0 ? kLeft_W : kRight_W;
    const Eigen::Vector3d& other = sign > 0 ? kRight_W : kLeft_W;
    EXPECT_LT(rotation_share(g.first()), 0.01);
    EXPECT_GT(translation_towards(g.first(), t2, chosen), 0.99);
    EXPECT_LT(translation_towards(g.first(), t2, other), 0.5);
    // ... and it drives towards the target, not away: the sign follows E_M.
    const Eigen::Vector3d to_E = in_E(t2, chosen - t2.X_WE.translation());
    EXPECT_GT(g.first().axis_E.head<3>().dot(to_E), 0.0);
  }
}

}  // namespace
}  // namespace scs::adof
