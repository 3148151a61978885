// Algorithms 1-2 and eqs. 1-2 of adaptive-arbitration-expertise, and the baselines: the
// expertise table, the annealer finding the alpha of least cost, the printed variant of
// Algorithm 2 (alpha never decreases, beta clipped), beta in [0, 1] for every method and
// variant, the discretized baseline's two rules (beta = 0 exactly when a_H is not the
// optimal of the six; or exactly when it does not reduce the distance).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "core/arbitration/adaptive_arbitration.h"
#include "core/arbitration/reach_agent.h"

namespace scs::arb {
namespace {

using Eigen::Vector3d;

TEST(ExpertiseFactor, FourCasesOfCorrectnessAndResponseTime) {
  const ExpertiseSettings s;
  EXPECT_EQ(expertise_factor(true, 0.05, s), 1.0);    // correct, fast: high
  EXPECT_EQ(expertise_factor(true, 0.40, s), 0.75);   // correct, slow: medium
  EXPECT_EQ(expertise_factor(false, 0.05, s), 0.5);   // wrong, fast: low
  EXPECT_EQ(expertise_factor(false, 0.40, s), 0.25);  // wrong, slow: very low
  // tau exactly at the threshold is slow (Algorithm 1 covers only < and >); just below is fast.
  EXPECT_EQ(expertise_factor(true, 0.1, s), 0.75);
  EXPECT_EQ(expertise_factor(false, 0.1, s), 0.25);
  EXPECT_EQ(expertise_factor(true, std::nextafter(0.1, 0.0), s), 1.0);
  ExpertiseSettings quick;
  quick.response_threshold_s = 0.02;
  EXPECT_EQ(expertise_factor(true, 0.05, quick), 0.75);  // the threshold is the setting's
}

TEST(ExpertiseFactor, CorrectnessIsWhetherTheStepBringsTheHandCloser) {
  ArbitrationSettings settings;
  Arbitrator arbitrator(settings, ArbitrationMethod::kAdaptive);
  ArbitrationInput in;
  in.p_WS = Vector3d(0.3, 0.0, 0.3);
  in.p_WG = Vector3d(0.5, 0.0, 0.3);  // straight ahead in +x
  in.a_R = DiscreteAction::kPlusX;
  in.tau_s = 0.02;
  in.a_H = DiscreteAction::kPlusX;
  EXPECT_EQ(arbitrator.step(in).e_x, 1.0);
  in.a_H = DiscreteAction::kPlusY;  // sideways: the distance grows
  EXPECT_EQ(arbitrator.step(in).e_x, 0.5);
  in.tau_s = 0.5;
  EXPECT_EQ(arbitrator.step(in).e_x, 0.25);
  in.a_H = DiscreteAction::kPlusX;
  EXPECT_EQ(arbitrator.step(in).e_x, 0.75);
}

// The least cost over a fine grid of alpha, for comparison.
template <typename Cost>
std::pair<double, double> grid_minimum(Cost cost) {
  double best_alpha = 0.0, best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 10000; ++i) {
    const double a = i / 10000.0;
    if (cost(a) < best) {
      best = cost(a);
      best_alpha = a;
    }
  }
  return {best_alpha, best};
}

TEST(SimulatedAnnealing, FindsTheAlphaOfLeastCostOnConstructedCosts) {
  const AnnealingSettings s;
  for (const double target : {0.0, 0.13, 0.37, 0.5, 0.81, 1.0}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      std::mt19937_64 rng(seed);
      const auto cost = [target](double a) { return std::abs(a - target) * 0.02; };  // m
      const AnnealingResult r = anneal_alpha(s, rng, cost);
      EXPECT_NEAR(r.alpha, target, 0.03) << "target " << target << " seed " << seed;
    }
  }
}

TEST(SimulatedAnnealing, EscapesALocalMinimumMoreOftenThanADescent) {
  // Two basins: a shallow one at 0.2 (cost 3 mm) and the global one at 0.8 (cost 0), with
  // a ridge between that one proposal (step 0.3) cannot cross. The Metropolis acceptance
  // of uphill moves is what lets the search over it; a cold search (pure descent) from
  // the same starts finds the global one only when it starts there.
  const auto cost = [](double a) {
    return std::min(0.003 + 0.02 * std::abs(a - 0.2), 0.02 * std::abs(a - 0.8));
  };
  const auto count_found = [&](const AnnealingSettings& s) {
    int found = 0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      std::mt19937_64 rng(seed);
      if (std::abs(anneal_alpha(s, rng, cost).alpha - 0.8) < 0.05) ++found;
    }
    return found;
  };
  const AnnealingSettings annealing;
  AnnealingSettings descent = annealing;
  descent.initial_temperature_m = 1e-9;
  const int found_annealing = count_found(annealing), found_descent = count_found(descent);
  EXPECT_GE(found_annealing, 75) << "of 100 seeds";
  EXPECT_GE(found_annealing, found_descent + 10) << "descent: " << found_descent;
}

TEST(SimulatedAnnealing, BlendCostOfAStepIsMinimisedByTheSearch) {
  // A user pressing +x, the agent +y, the goal diagonally ahead: the blend that points at
  // the goal (beta = 1/2 under SA only) is the best step; the annealer must find it.
  ArbitrationSettings settings;
  const ReachTask task(settings.task);
  ArbitrationInput in;
  in.p_WS = Vector3d(0.3, 0.0, 0.3);
  in.p_WG = Vector3d(0.45, 0.15, 0.3);
  in.a_H = DiscreteAction::kPlusX;
  in.a_R = DiscreteAction::kPlusY;
  in.tau_s = 0.02;
  const auto cost = [&](double beta) {
    return (task.step(in.p_WS, blend(beta, action_vector(in.a_H), action_vector(in.a_R))) - in.p_WG)
        .norm();
  };
  const auto [grid_alpha, grid_cost] = grid_minimum(cost);
  EXPECT_NEAR(grid_alpha, 0.5, 1e-3);
  Arbitrator sa(settings, ArbitrationMethod::kAnnealing);
  for (int k = 0; k < 20; ++k) {
    const ArbitrationStep r = sa.step(in);
    EXPECT_NEAR(r.alpha, 0.5, 0.03);
    EXPECT_LT(cost(r.beta) - grid_cost, 1e-5) << "m worse than the best blend";
  }
  // Adaptive: the same cost of beta = (alpha + e_x) / 2; with e_x = 1 the best reachable
  // beta is 1/2 at alpha = 0.
  Arbitrator adaptive(settings, ArbitrationMethod::kAdaptive);
  const ArbitrationStep r = adaptive.step(in);
  EXPECT_EQ(r.e_x, 1.0);
  EXPECT_LT(r.alpha, 0.03);
  EXPECT_DOUBLE_EQ(r.beta, 0.5 * (r.alpha + r.e_x));
}

TEST(SimulatedAnnealing, AnAgreeingUserKeepsFullControl) {
  // a_H = a_R: every alpha gives the same step; the tie goes to the user (alpha = 1).
  ArbitrationSettings settings;
  Arbitrator sa(settings, ArbitrationMethod::kAnnealing);
  ArbitrationInput in;
  in.p_WS = Vector3d(0.3, 0.0, 0.3);
  in.p_WG = Vector3d(0.5, 0.0, 0.3);
  in.a_H = in.a_R = DiscreteAction::kPlusX;
  in.tau_s = 0.02;
  const ArbitrationStep r = sa.step(in);
  EXPECT_EQ(r.alpha, 1.0);
  EXPECT_EQ(r.beta, 1.0);
  EXPECT_FALSE(r.intervened());
  // A wrong user action: the agent's step is best. Every beta < 1/2 gives it (the blend
  // is normalised), and the tie goes to the most user authority among them.
  in.a_H = DiscreteAction::kMinusX;
  const ArbitrationStep wrong = sa.step(in);
  EXPECT_LT(wrong.beta, 0.5);
  EXPECT_GT(wrong.beta, 0.4);
  EXPECT_TRUE(wrong.intervened());
  EXPECT_TRUE(wrong.p_WS_next.isApprox(Vector3d(0.32, 0.0, 0.3)));
}

TEST(Arbitration, BetaStaysInTheUnitIntervalForEveryMethodAndVariant) {
  for (const AnnealingVariant variant :
       {AnnealingVariant::kSymmetric, AnnealingVariant::kPrinted}) {
    SCOPED_TRACE(annealing_variant_name(variant));
    ArbitrationSettings settings;
    settings.annealing.variant = variant;
    const ReachTask task(settings.task);
    const GreedyReachAgent greedy(task);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto random_point = [&] {
      const Vector3d lo = settings.task.workspace_min_W, hi = settings.task.workspace_max_W;
      return Vector3d(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                      lo.z() + u(rng) * (hi.z() - lo.z()));
    };
    bool alpha_above_one = false;
    for (int m = 0; m < kArbitrationMethodCount; ++m) {
      Arbitrator arbitrator(settings, static_cast<ArbitrationMethod>(m));
      for (int k = 0; k < 2000; ++k) {
        ArbitrationInput in;
        in.p_WS = random_point();
        in.p_WG = random_point();
        in.a_H = static_cast<DiscreteAction>(rng() % kDiscreteActionCount);
        in.a_R = k % 2 == 0 ? greedy.act(in.p_WS, in.p_WG)
                            : static_cast<DiscreteAction>(rng() % kDiscreteActionCount);
        in.tau_s = 0.3 * u(rng);
        const ArbitrationStep r = arbitrator.step(in);
        ASSERT_GE(r.beta, 0.0) << arbitration_method_name(arbitrator.method());
        ASSERT_LE(r.beta, 1.0) << arbitration_method_name(arbitrator.method());
        ASSERT_GE(r.alpha, 0.0);
        if (variant == AnnealingVariant::kSymmetric) {
          ASSERT_LE(r.alpha, 1.0);
        }
        alpha_above_one = alpha_above_one || r.alpha > 1.0;
        ASSERT_TRUE(r.a_E.isApprox(blend(r.beta, action_vector(in.a_H), action_vector(in.a_R))));
        ASSERT_DOUBLE_EQ(r.robot_authority(), 1.0 - r.beta);
        // One step at most, never out of the workspace.
        ASSERT_LE((r.p_WS_next - in.p_WS).norm(), settings.task.step_m + 1e-12);
        ASSERT_TRUE(task.clip(r.p_WS_next).isApprox(r.p_WS_next));
        if (arbitrator.method() == ArbitrationMethod::kDirect) {
          ASSERT_EQ(r.beta, 1.0);
        }
        if (arbitrator.method() == ArbitrationMethod::kAnnealing) {
          ASSERT_EQ(r.beta, std::min(1.0, r.alpha));
        }
        if (arbitrator.method() == ArbitrationMethod::kAdaptive) {
          // eq. (2); the printed variant's alpha can pass 1 and beta is clipped.
          ASSERT_DOUBLE_EQ(r.beta, std::min(1.0, 0.5 * (r.alpha + r.e_x)));
        }
      }
    }
    // The printed proposal only grows alpha: it does pass 1 (and is clipped in beta).
    EXPECT_EQ(alpha_above_one, variant == AnnealingVariant::kPrinted);
  }
}

// The least distance to the goal after one axis step, computed here independently of
// ReachTask::is_optimal.
double best_axis_cost(const ReachTask& task, const Vector3d& p_WS, const Vector3d& p_WG) {
  double best = std::numeric_limits<double>::infinity();
  for (DiscreteAction a : kAllDiscreteActions) {
    best = std::min(best, (task.step(p_WS, a) - p_WG).norm());
  }
  return best;
}

TEST(Arbitration, DiscretizedBaselineTakesOverExactlyWhenTheUserActionIsNotTheOptimalOfTheSix) {
  ArbitrationSettings settings;  // the default rule: optimal_action (§V-C)
  ASSERT_EQ(settings.discretized.rule, DiscretizedRule::kOptimalAction);
  const ReachTask task(settings.task);
  const GreedyReachAgent greedy(task);
  Arbitrator discretized(settings, ArbitrationMethod::kDiscretized);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  int optimal = 0, not_optimal = 0, correct_but_not_optimal = 0;
  for (int k = 0; k < 500; ++k) {
    ArbitrationInput in;
    in.p_WS = Vector3d(0.4, 0.0, 0.3);
    in.p_WG = in.p_WS + Vector3d(u(rng), u(rng), u(rng));
    // Some agents disagree with the optimum: beta = 0 must still give the agent's step.
    in.a_R = k % 3 == 0 ? static_cast<DiscreteAction>(rng() % kDiscreteActionCount)
                        : greedy.act(in.p_WS, in.p_WG);
    const double best = best_axis_cost(task, in.p_WS, in.p_WG);
    for (DiscreteAction a : kAllDiscreteActions) {
      in.a_H = a;
      in.tau_s = u(rng) + 0.1;
      const double cost = (task.step(in.p_WS, a) - in.p_WG).norm();
      const bool is_best = cost <= best;
      const ArbitrationStep r = discretized.step(in);
      ASSERT_EQ(r.beta, is_best ? 1.0 : 0.0) << k;
      ASSERT_EQ(r.optimal, is_best);
      (is_best ? optimal : not_optimal)++;
      if (r.correct && !is_best) ++correct_but_not_optimal;
      ASSERT_TRUE(r.p_WS_next.isApprox(task.step(in.p_WS, is_best ? a : in.a_R)));
    }
  }
  EXPECT_GT(optimal, 450);
  EXPECT_GT(not_optimal, 2000);
  // The difference from the reduces-distance rule: a helpful but not the best axis.
  EXPECT_GT(correct_but_not_optimal, 400);
}

TEST(Arbitration, DiscretizedBaselineLeavesEveryTiedOptimalActionToTheUser) {
  // A goal on the x-y diagonal: +x and +y end equally close (both optimal); +z helps
  // nothing; -x goes away. In exact ties the user keeps control.
  ArbitrationSettings settings;
  Arbitrator discretized(settings, ArbitrationMethod::kDiscretized);
  ArbitrationInput in;
  in.p_WS = Vector3d(0.4, 0.0, 0.3);
  in.p_WG = Vector3d(0.5, 0.1, 0.3);
  in.a_R = DiscreteAction::kPlusY;
  in.tau_s = 0.3;
  for (const auto& [a, beta] :
       {std::pair{DiscreteAction::kPlusX, 1.0}, std::pair{DiscreteAction::kPlusY, 1.0},
        std::pair{DiscreteAction::kPlusZ, 0.0}, std::pair{DiscreteAction::kMinusX, 0.0}}) {
    in.a_H = a;
    EXPECT_EQ(discretized.step(in).beta, beta) << discrete_action_name(a);
  }
  // Off the diagonal by a millimetre, only +x is optimal; +y still reduces the distance.
  in.p_WG = Vector3d(0.5, 0.099, 0.3);
  in.a_R = DiscreteAction::kPlusX;
  in.a_H = DiscreteAction::kPlusY;
  const ArbitrationStep r = discretized.step(in);
  EXPECT_TRUE(r.correct);
  EXPECT_FALSE(r.optimal);
  EXPECT_EQ(r.beta, 0.0);
}

TEST(Arbitration, DiscretizedReducesDistanceRuleGivesFullControlExactlyForCorrectActions) {
  ArbitrationSettings settings;
  settings.discretized.rule = DiscretizedRule::kReducesDistance;
  const ReachTask task(settings.task);
  Arbitrator discretized(settings, ArbitrationMethod::kDiscretized);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  int correct = 0, wrong = 0;
  for (int k = 0; k < 500; ++k) {
    ArbitrationInput in;
    in.p_WS = Vector3d(0.4, 0.0, 0.3);
    in.p_WG = in.p_WS + Vector3d(u(rng), u(rng), u(rng));
    in.a_R = GreedyReachAgent(task).act(in.p_WS, in.p_WG);
    for (DiscreteAction a : kAllDiscreteActions) {
      in.a_H = a;
      in.tau_s = u(rng) + 0.1;
      const bool closer = (task.step(in.p_WS, a) - in.p_WG).norm() < (in.p_WS - in.p_WG).norm();
      const ArbitrationStep r = discretized.step(in);
      ASSERT_EQ(r.beta, closer ? 1.0 : 0.0);
      ASSERT_EQ(r.correct, closer);
      (closer ? correct : wrong)++;
      // beta = 0: the agent's step; beta = 1: the user's.
      ASSERT_TRUE(r.p_WS_next.isApprox(task.step(in.p_WS, closer ? a : in.a_R)));
    }
  }
  EXPECT_GT(correct, 200);
  EXPECT_GT(wrong, 200);
}

TEST(SimulatedAnnealing, PrintedVariantNeverDecreasesAlphaAlongTheChain) {
  // Algorithm 2 line 8 as printed, alpha' = alpha + rand(0, 1) step: every proposal is at
  // least the current alpha and at most one step above it, so the chain never goes down
  // whatever the cost; the result is the chain's last alpha (line 15), not the best seen.
  AnnealingSettings s;
  s.variant = AnnealingVariant::kPrinted;
  const std::vector<std::function<double(double)>> costs = {
      [](double a) { return 0.02 * std::abs(a - 0.3); },          // optimum inside [0, 1]
      [](double a) { return 0.02 * a; },                          // optimum at 0: below any start
      [](double a) { return 0.01 * std::abs(std::sin(9 * a)); },  // many basins
      [](double) { return 0.01; },                                // flat
  };
  for (std::size_t k = 0; k < costs.size(); ++k) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      SCOPED_TRACE(testing::Message() << "cost " << k << " seed " << seed);
      std::mt19937_64 rng(seed);
      std::vector<double> chain;
      const AnnealingResult r = anneal_alpha(s, rng, costs[k], &chain);
      ASSERT_EQ(chain.size(), static_cast<std::size_t>(s.iterations) + 1);
      ASSERT_GE(chain.front(), 0.0);  // line 5: a random start in [0, 1)
      ASSERT_LT(chain.front(), 1.0);
      for (std::size_t i = 1; i < chain.size(); ++i) {
        ASSERT_GE(chain[i], chain[i - 1]) << "iteration " << i;
        ASSERT_LE(chain[i], chain[i - 1] + s.step_size) << "iteration " << i;
      }
      EXPECT_EQ(r.alpha, chain.back());
      EXPECT_EQ(r.cost, costs[k](r.alpha));
    }
  }
}

TEST(SimulatedAnnealing, PrintedVariantAcceptsEveryProposalOnAFlatCostAndCannotGoBelowItsStart) {
  AnnealingSettings printed;
  printed.variant = AnnealingVariant::kPrinted;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    // A flat cost: dc = 0, exp(0) = 1 > rand(0, 1): every proposal is accepted and alpha
    // climbs far past 1 (100 steps of 0.15 on average).
    std::mt19937_64 rng(seed);
    const AnnealingResult flat = anneal_alpha(printed, rng, [](double) { return 0.01; });
    EXPECT_EQ(flat.accepted, printed.iterations);
    EXPECT_GT(flat.alpha, 5.0);
    // A cost least at alpha = 0: the printed search ends at its random start or above; the
    // symmetric one (ours) finds 0.
    const auto rising = [](double a) { return 0.02 * a; };
    std::mt19937_64 rng_printed(seed), rng_symmetric(seed);
    std::vector<double> chain;
    const AnnealingResult up = anneal_alpha(printed, rng_printed, rising, &chain);
    EXPECT_GE(up.alpha, chain.front());
    const AnnealingResult down = anneal_alpha(AnnealingSettings{}, rng_symmetric, rising);
    EXPECT_LT(down.alpha, 0.03);
  }
}

TEST(Arbitration, PrintedVariantClipsBetaAndLeavesAnAgreeingUserInFullControl) {
  // a_H = a_R: every alpha gives the same step, so (flat cost) alpha climbs past 1 and
  // the clipped beta is 1 for both SA methods, whatever e_x.
  ArbitrationSettings settings;
  settings.annealing.variant = AnnealingVariant::kPrinted;
  ArbitrationInput in;
  in.p_WS = Vector3d(0.3, 0.0, 0.3);
  in.p_WG = Vector3d(0.5, 0.0, 0.3);
  in.a_H = in.a_R = DiscreteAction::kPlusX;
  for (const ArbitrationMethod m : {ArbitrationMethod::kAnnealing, ArbitrationMethod::kAdaptive}) {
    Arbitrator arbitrator(settings, m);
    for (const double tau_s : {0.02, 0.5}) {
      in.tau_s = tau_s;
      const ArbitrationStep r = arbitrator.step(in);
      EXPECT_GT(r.alpha, 2.0) << arbitration_method_name(m);
      EXPECT_EQ(r.beta, 1.0) << arbitration_method_name(m) << " e_x " << r.e_x;
      EXPECT_EQ(r.robot_authority(), 0.0);
    }
  }
  // A fast wrong press (sideways, +y) that the agent corrects (+x, the goal straight
  // ahead): the less beta the better. The symmetric search (ours) reaches alpha = 0, the
  // least beta eq. (2) allows, e_x / 2; the printed one cannot lower alpha below its random
  // start, so its beta stays above that. (With the shipped temperatures it climbs on to the
  // clip, where the cost is flat and every proposal is accepted: docs/arbitration.md.)
  in.a_H = DiscreteAction::kPlusY;
  in.a_R = DiscreteAction::kPlusX;
  in.tau_s = 0.02;
  Arbitrator symmetric(ArbitrationSettings{}, ArbitrationMethod::kAdaptive);
  const ArbitrationStep ours = symmetric.step(in);
  EXPECT_EQ(ours.e_x, 0.5);
  EXPECT_EQ(ours.alpha, 0.0);
  EXPECT_EQ(ours.beta, 0.25);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    settings.seed = seed;
    Arbitrator printed(settings, ArbitrationMethod::kAdaptive);
    const ArbitrationStep r = printed.step(in);
    EXPECT_GT(r.beta, ours.beta) << "seed " << seed;
    EXPECT_DOUBLE_EQ(r.beta, std::min(1.0, 0.5 * (r.alpha + r.e_x)));
  }
}

TEST(Arbitration, SameSeedSameBetas) {
  ArbitrationSettings settings;
  settings.seed = 42;
  Arbitrator a(settings, ArbitrationMethod::kAdaptive), b(settings, ArbitrationMethod::kAdaptive);
  settings.seed = 43;
  Arbitrator c(settings, ArbitrationMethod::kAdaptive);
  ArbitrationInput in;
  in.p_WS = Vector3d(0.3, 0.0, 0.3);
  in.p_WG = Vector3d(0.45, 0.2, 0.1);
  in.a_H = DiscreteAction::kPlusY;
  in.a_R = DiscreteAction::kMinusZ;
  bool any_different = false;
  for (int k = 0; k < 50; ++k) {
    in.tau_s = 0.01 * k;
    const ArbitrationStep ra = a.step(in), rb = b.step(in), rc = c.step(in);
    ASSERT_EQ(ra.alpha, rb.alpha);
    ASSERT_EQ(ra.beta, rb.beta);
    any_different = any_different || ra.alpha != rc.alpha;
  }
  EXPECT_TRUE(any_different) << "the seed does not reach the annealer";
}

TEST(Arbitration, MethodNamesRoundTrip) {
  for (int m = 0; m < kArbitrationMethodCount; ++m) {
    const auto method = static_cast<ArbitrationMethod>(m);
    EXPECT_EQ(arbitration_method_from_name(arbitration_method_name(method)), method);
  }
  EXPECT_FALSE(arbitration_method_from_name("annealing").has_value());
}

TEST(ReachTask, StepsAreOneStepLongAlongTheBlendAndStayInTheWorkspace) {
  const ReachTask task;
  const Vector3d s(0.4, 0.0, 0.3);
  EXPECT_TRUE(task.step(s, DiscreteAction::kMinusZ).isApprox(Vector3d(0.4, 0.0, 0.28)));
  const Vector3d diagonal = task.step(s, Vector3d(0.5, 0.5, 0.0));
  EXPECT_NEAR((diagonal - s).norm(), 0.02, 1e-12);
  EXPECT_NEAR(diagonal.x() - s.x(), diagonal.y() - s.y(), 1e-12);
  EXPECT_EQ(task.step(s, Vector3d::Zero()), s);  // a_H = -a_R at beta 1/2: no motion
  const Vector3d low(0.4, 0.0, 0.025);
  EXPECT_EQ(task.step(low, DiscreteAction::kMinusZ).z(), 0.02);  // the table-side wall
}

TEST(ReachTask, GreedyAgentReachesEveryGoalInTheLeastSteps) {
  const ReachTask task;
  const GreedyReachAgent greedy(task);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const ReachTaskSettings& s = task.settings();
  for (int k = 0; k < 200; ++k) {
    Vector3d p, g;
    for (int i = 0; i < 3; ++i) {
      p[i] = s.workspace_min_W[i] + u(rng) * (s.workspace_max_W[i] - s.workspace_min_W[i]);
      g[i] = s.workspace_min_W[i] + u(rng) * (s.workspace_max_W[i] - s.workspace_min_W[i]);
    }
    // Axis steps need at least the L1 distance over the step, less what the tolerance
    // forgives; greedy needs no more than one step per half step of each axis' error.
    const double l1 = (g - p).lpNorm<1>();
    int steps = 0;
    while (!task.reached(p, g) && steps < 500) {
      p = task.step(p, greedy.act(p, g));
      ++steps;
    }
    ASSERT_TRUE(task.reached(p, g)) << k;
    EXPECT_LE(steps, std::ceil(l1 / s.step_m) + 1) << k;
  }
}

}  // namespace
}  // namespace scs::arb
