// The mixture and the DoF choice of adaptive-dof-heuristic-behaviors §3.2-3.4: eqs. (8)-(9),
// S = S_M + mu_M mu_M^T and D = eigen_{1:m}(S) (eq. (14)), u = D c; the metric that weighs
// rotations against translations; and the tracker that keeps the suggested axes' sign and
// identity continuous from tick to tick.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <memory>

#include "core/adaptive_dof/heuristic_behavior_mixture.h"
#include "support/upright_poses.h"

namespace scs::adof {
namespace {

using test::kPi;
using test::upright_pose;

Motion m(double x, double y, double z, double yaw, double pitch, double roll, double g = 0.0) {
  Motion u;
  u << x, y, z, yaw, pitch, roll, g;
  return u;
}

// A behavior whose sets the test writes; the mixture owns it, the test keeps a pointer.
class ScriptedBehavior final : public Behavior {
 public:
  struct Set {
    double weight = 1.0;
    std::vector<Motion> points;
  };
  std::vector<Set> sets;
  [[nodiscard]] BehaviorKind kind() const override { return BehaviorKind::kForward; }
  void evaluate(const DofSituation& /*situation*/, SigmaPointSets& out) const override {
    for (const Set& s : sets) out.add(kind(), SigmaPart::kWhole, -1, s.weight, s.points);
  }
};

struct Scripted {
  std::unique_ptr<HeuristicBehaviorMixture> mixture;
  ScriptedBehavior* behavior = nullptr;
};

Scripted scripted(int dofs, double rotation_length_m = 0.24) {
  AdaptiveDofSettings s;
  s.dof_count = dofs;
  s.metric.rotation_length_m = rotation_length_m;
  auto b = std::make_unique<ScriptedBehavior>();
  Scripted out;
  out.behavior = b.get();
  std::vector<std::unique_ptr<Behavior>> behaviors;
  behaviors.push_back(std::move(b));
  out.mixture = std::make_unique<HeuristicBehaviorMixture>(s, std::move(behaviors));
  return out;
}

double parallel(const Motion& a, const Motion& b) {
  return std::abs(a.normalized().dot(b.normalized()));
}

// A rich situation: two targets, a home, upright-ish E, something between the fingers.
DofSituation busy_situation() {
  DofSituation s;
  s.X_WE = upright_pose({0.35, 0.05, 0.32}, 0.2);
  s.X_WE.linear() = s.X_WE.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).matrix();
  s.X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  s.close_pixels = 40;
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.translation() = Eigen::Vector3d(0.1, 0.4, 0.3);
  s.X_WH = H;
  s.targets = {{1, {0.7, 0.15, 0.3}, 0.0}, {2, {0.7, -0.15, 0.25}, 3.0}};
  return s;
}

TEST(AdaptiveDofMixture, ZeroInputGivesZeroMotion) {
  HeuristicBehaviorMixture mixture{AdaptiveDofSettings{}};
  const DofSuggestion& g = mixture.update(busy_situation());
  ASSERT_EQ(g.m, 2);
  const std::array<double, 2> zero{0.0, 0.0};
  EXPECT_EQ(g.motion(zero), Motion::Zero());  // exactly: u_0 = 0 (eq. (14))
  const std::array<double, 2> c{0.5, -0.25};
  const Motion u = g.motion(c);
  EXPECT_LT((u - (0.5 * g.columns()[0] - 0.25 * g.columns()[1])).norm(), 1e-15);  // u = D c
  const std::array<double, 2> bad{std::nan(""), 1.0};
  EXPECT_EQ(g.motion(bad), Motion::Zero());
}

TEST(AdaptiveDofMixture, ASinglePointBehaviorsDirectionIsTheFirstDof) {
  Scripted t = scripted(2);
  const Motion q0 = m(0.1, -0.2, 0.3, 0.4, 0.0, -0.5);
  t.behavior->sets = {{2.0, {q0}}};
  const DofSuggestion& g = t.mixture->update({});
  const Motion W = t.mixture->scale();
  const Motion q0_metric = W.cwiseProduct(q0);
  // A point distribution: mu_b = q0, S_b = 0, so E_M = q0, Cov_M = 0, S = q0 q0^T.
  EXPECT_LT((g.moments.E_M - q0_metric).norm(), 1e-15);
  EXPECT_LT(g.moments.Cov_M.norm(), 1e-15);
  EXPECT_LT((g.moments.S - q0_metric * q0_metric.transpose()).norm(), 1e-15);
  EXPECT_NEAR(g.first().eigenvalue, q0_metric.squaredNorm(), 1e-14);
  // The first DoF is q0 itself, signed along it (the behavior's direction), in motion units.
  EXPECT_GT(g.first().axis_E.normalized().dot(q0.normalized()), 1.0 - 1e-12);
  EXPECT_GT(g.first().metric_axis.dot(q0_metric.normalized()), 1.0 - 1e-12);
  EXPECT_NEAR(g.first().metric_axis.norm(), 1.0, 1e-12);
}

TEST(AdaptiveDofMixture, TwoOppositePointsGiveAnUnsignedDof) {
  Scripted t = scripted(2);
  const Motion q0 = m(0.0, 0.3, -0.4, 0.0, 0.0, 0.0);
  t.behavior->sets = {{1.0, {q0, -q0}}};
  const DofSuggestion& g = t.mixture->update({});
  // mu_b = 0, S_b = q0 q0^T: no mean, all of S is spread along +-q0.
  EXPECT_LT(g.moments.E_M.norm(), 1e-15);
  EXPECT_LT((g.moments.S - q0 * q0.transpose()).norm(), 1e-15);
  EXPECT_LT((g.moments.Cov_M - g.moments.S).norm(), 1e-15);
  EXPECT_GT(parallel(g.first().axis_E, q0), 1.0 - 1e-12);
  // The second DoF is in S's null space: eigenvalue zero.
  EXPECT_NEAR(g.dofs[1 - g.leading].eigenvalue, 0.0, 1e-15);
}

TEST(AdaptiveDofMixture, MomentsFollowEquations8And9) {
  // Behavior A: {a1, a2}, omega 1; behavior B: {b1}, omega 3. By eqs. (2), (8), (9), (4):
  SigmaPointSets sets;
  const Motion a1 = m(1, 0, 0, 0, 0, 0), a2 = m(0, 1, 0, 0, 0, 0), b1 = m(0, 0, 1, 0.5, 0, 0);
  sets.add(BehaviorKind::kForward, SigmaPart::kWhole, -1, 1.0, {a1, a2});
  sets.add(BehaviorKind::kGrasp, SigmaPart::kWhole, -1, 3.0, {b1});
  const Motion W = metric_scale(MixtureMetricSettings{0.5, 0.1});
  const MixtureMoments mm = mixture_moments(sets, W);
  const Motion A1 = W.cwiseProduct(a1), A2 = W.cwiseProduct(a2), B1 = W.cwiseProduct(b1);
  const Motion E = (1.0 * (A1 + A2) / 2 + 3.0 * B1) / 4.0;              // eq. (8)
  auto S_of = [&](std::initializer_list<Motion> Q, const Motion& mu) {  // eq. (4)
    MotionCov S = MotionCov::Zero();
    for (const Motion& q : Q) S += (q - mu) * (q - mu).transpose();
    return MotionCov(S / static_cast<double>(Q.size()));
  };
  const MotionCov Cov = (1.0 * S_of({A1, A2}, E) + 3.0 * S_of({B1}, E)) / 4.0;  // eq. (9)
  EXPECT_DOUBLE_EQ(mm.total_weight, 4.0);
  EXPECT_LT((mm.E_M - E).norm(), 1e-15);
  EXPECT_LT((mm.Cov_M - Cov).norm(), 1e-15);
  EXPECT_LT((mm.S - (Cov + E * E.transpose())).norm(), 1e-15);  // eq. (14)
  // S is the weighted second moment about 0 (eq. (20): Cov(U) + E(U) E(U)^T = E(U U^T)).
  const MotionCov second =
      (0.5 * (A1 * A1.transpose() + A2 * A2.transpose()) + 3.0 * B1 * B1.transpose()) / 4.0;
  EXPECT_LT((mm.S - second).norm(), 1e-15);
  // The rotation entered scaled by L = 0.5 m.
  EXPECT_DOUBLE_EQ(B1[kYaw], 0.25);
}

TEST(AdaptiveDofMixture, NoWeightNoMoments) {
  SigmaPointSets sets;
  sets.add(BehaviorKind::kGrasp, SigmaPart::kWhole, -1, 0.0, {m(0, 0, 0, 0, 0, 0, 1)});
  sets.add(BehaviorKind::kLiftoff, SigmaPart::kWhole, -1, -2.0, {m(0, 0, 1, 0, 0, 0)});
  const MixtureMoments mm = mixture_moments(sets, Motion::Ones());
  EXPECT_EQ(mm.total_weight, 0.0);
  EXPECT_EQ(mm.S, MotionCov::Zero());
  EXPECT_EQ(sets.sets()[1].weight, 0.0);  // a negative weight counts as none
}

TEST(AdaptiveDofMixture, RotationsAreWeighedWithTheLengthScale) {
  // 0.1 m of translation against 0.5 rad of rotation, equally likely: which is first
  // depends only on how long a radian is taken to be.
  for (const double L : {0.1, 0.3}) {
    Scripted t = scripted(1, L);
    t.behavior->sets = {{1.0, {m(0.1, 0, 0, 0, 0, 0)}}, {1.0, {m(0, 0, 0, 0, 0.5, 0)}}};
    const DofSuggestion& g = t.mixture->update({});
    const bool rotation_first = L * 0.5 > 0.1;
    EXPECT_GT(std::abs(g.first().axis_E[rotation_first ? kPitch : kX]), 0.99) << L;
    // Unit input on a pure rotation turns at 1/L rad/s (a point L away moves at 1 m/s).
    if (rotation_first) {
      EXPECT_NEAR(g.first().axis_E.norm(), 1.0 / L, 1e-12);
    }
  }
}

TEST(AdaptiveDofMixture, AxesKeepIdentityWhenEigenvaluesCross) {
  // Two unsigned DoFs a(t) and b(t), turning slowly in the xy-plane; a is likelier first,
  // b later. Ranked by eigenvalue, the first DoF jumps from a to b at the crossing; the
  // slots must not: slot j follows the same physical axis, with a continuous sign.
  Scripted t = scripted(2);
  std::array<Motion, 2> previous{};
  int leading_changes = 0;
  int previous_leading = -1;
  for (int i = 0; i < 200; ++i) {
    const double s = (i + 0.5) / 200.0;
    const double phi = 0.5 * s;
    const Motion a = m(std::cos(phi), std::sin(phi), 0, 0, 0, 0);
    const Motion b = m(-std::sin(phi), std::cos(phi), 0, 0, 0, 0);
    t.behavior->sets = {{2.0 - s, {a, -a}}, {1.0 + s, {b, -b}}};
    const DofSuggestion& g = t.mixture->update({});
    if (i > 0) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_GT(previous[j].dot(g.dofs[j].metric_axis), 0.99) << "tick " << i << " slot " << j;
        EXPECT_FALSE(g.dofs[j].is_new);
      }
      if (g.leading != previous_leading) ++leading_changes;
    }
    previous_leading = g.leading;
    for (int j = 0; j < 2; ++j) previous[j] = g.dofs[j].metric_axis;
  }
  EXPECT_EQ(leading_changes, 1);  // the eigenvalues crossed once
}

TEST(AdaptiveDofMixture, AxesStayContinuousAcrossASweepOfTheSituation) {
  // All seven behaviors, two targets and a home; over 200 ticks E drives 0.45 m towards the
  // targets, weaving, while turning from 20 deg right to 20 deg left. E stays upright and
  // level with everything, so all sigma points lie in span{y, z, yaw} and with m = 3 the
  // suggested axes span that fixed space: every change of an axis from one tick to the
  // next is the axes turning, not the solver's order or sign, and must be small.
  AdaptiveDofSettings settings;
  settings.dof_count = 3;
  HeuristicBehaviorMixture mixture(settings);
  std::array<Motion, 3> previous{};
  int previous_leading = -1;
  int leading_changes = 0;
  double worst = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double s = i / 199.0;
    DofSituation situation = busy_situation();
    situation.close_pixels = 0;
    situation.targets = {{1, {0.7, 0.15, 0.3}, 0.0}, {2, {0.7, -0.15, 0.3}, 0.0}};
    situation.X_WE = upright_pose({0.2 + 0.45 * s, 0.05 * std::sin(6.0 * s), 0.3},
                                  (-20.0 + 40.0 * s) * kPi / 180);
    const DofSuggestion& g = mixture.update(situation);
    ASSERT_EQ(g.m, 3);
    for (int j = 0; j < 3; ++j) {
      const SuggestedDof& d = g.dofs[j];
      // Still eq. (14): each slot is an eigenvector of S with its eigenvalue.
      EXPECT_LT((g.moments.S * d.metric_axis - d.eigenvalue * d.metric_axis).norm(), 1e-12);
      if (i > 0) {
        const double dot = previous[j].dot(d.metric_axis);
        worst = std::min(worst, dot);
        EXPECT_GT(dot, 0.9) << "tick " << i << " slot " << j;
      }
      previous[j] = d.metric_axis;
    }
    if (i > 0 && g.leading != previous_leading) ++leading_changes;
    previous_leading = g.leading;
  }
  EXPECT_GT(worst, 0.99);
  EXPECT_GE(leading_changes, 1) << "the sweep should make the first DoF change identity";
}

TEST(AdaptiveDofMixture, AnAxisInTheNullSpaceKeepsItsDirection) {
  // One point behavior and m = 2: the second axis is any unit vector orthogonal to the
  // first. It must not wander as the first one turns.
  Scripted t = scripted(2);
  Motion previous_second = Motion::Zero();
  for (int i = 0; i < 50; ++i) {
    const double phi = 0.01 * i;
    t.behavior->sets = {{1.0, {m(std::cos(phi), 0, std::sin(phi), 0, 0, 0)}}};
    const DofSuggestion& g = t.mixture->update({});
    const Motion second = g.dofs[1 - g.leading].metric_axis;
    EXPECT_NEAR(second.dot(g.first().metric_axis), 0.0, 1e-12);
    if (i > 0) {
      EXPECT_GT(second.dot(previous_second), 0.999) << i;
    }
    previous_second = second;
  }
}

TEST(AdaptiveDofMixture, WithoutAnyWeightTheAxesStay) {
  Scripted t = scripted(2);
  t.behavior->sets = {{1.0, {m(0, 0, 1, 0, 0, 0)}}, {0.5, {m(0, 0, 0, 1, 0, 0)}}};
  const DofSuggestion before = t.mixture->update({});
  t.behavior->sets = {{0.0, {m(1, 0, 0, 0, 0, 0)}}};
  const DofSuggestion& after = t.mixture->update({});
  for (int j = 0; j < 2; ++j) {
    EXPECT_LT((after.dofs[j].metric_axis - before.dofs[j].metric_axis).norm(), 1e-15);
  }
  EXPECT_EQ(after.moments.total_weight, 0.0);
}

TEST(AdaptiveDofMixture, ANewAxisTakesTheSignOfTheMean) {
  // Forward's {+z, +z, -z} leans forwards: the DoF is offered pointing forwards.
  Scripted t = scripted(1);
  t.behavior->sets = {{1.0, {m(0, 0, 1, 0, 0, 0), m(0, 0, 1, 0, 0, 0), m(0, 0, -1, 0, 0, 0)}}};
  EXPECT_GT(t.mixture->update({}).first().axis_E[kZ], 0.99);
  // Later ticks continue the sign even when the lean reverses slightly...
  t.behavior->sets = {{1.0, {m(0, 0, 1, 0, 0, 0), m(0, 0, -1, 0, 0, 0), m(0, 0, -1, 0, 0, 0)}}};
  EXPECT_GT(t.mixture->update({}).first().axis_E[kZ], 0.99);
  // ... and a reset starts afresh.
  t.mixture->reset();
  EXPECT_LT(t.mixture->update({}).first().axis_E[kZ], -0.99);
}

TEST(AdaptiveDofMixture, ContributionsNameEveryBehaviorAndShareTheWeight) {
  HeuristicBehaviorMixture mixture{AdaptiveDofSettings{}};
  mixture.update(busy_situation());
  const std::vector<BehaviorContribution> c = mixture.contributions();
  // 5 basic sets, home's two, two per target.
  ASSERT_EQ(c.size(), 5u + 2u + 4u);
  double weights = 0.0, traces = 0.0;
  std::array<int, kBehaviorKindCount> seen{};
  for (const BehaviorContribution& b : c) {
    weights += b.weight_share;
    traces += b.trace_share;
    ++seen[static_cast<int>(b.behavior)];
    EXPECT_GE(b.weight, 0.0);
  }
  EXPECT_NEAR(weights, 1.0, 1e-12);
  EXPECT_NEAR(traces, 1.0, 1e-12);
  for (int k = 0; k < kBehaviorKindCount; ++k) EXPECT_GT(seen[k], 0) << k;
  EXPECT_EQ(c.back().target_id, 2);
  EXPECT_EQ(c.back().part, SigmaPart::kTranslation);
}

}  // namespace
}  // namespace scs::adof
