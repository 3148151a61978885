// The SCIA automaton (sct-integrated-autonomy §IV-A, Algorithm 1) on toy templates whose
// phi_s is a free translation: a perfectly tracking robot (transitions on the target H).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/sct/scia_automaton.h"
#include "core/sct/sct_engine.h"

namespace scs::sct {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

State free_state(const std::string& name, double gain) {
  State s;
  s.name = name;
  for (int i = 0; i < 3; ++i) {
    AxisMapping a;
    a.input = i;
    a.kind = MotionKind::kTranslate;
    a.axis = Eigen::Vector3d::Unit(i);
    a.gain = gain;
    s.mapping.axes.push_back(a);
  }
  return s;
}

Transition distance_below(const std::string& to, const std::string& frame, double d) {
  Transition tr;
  tr.to = to;
  tr.metric.kind = MetricKind::kDistance;
  tr.metric.a = kTcpFrame;
  tr.metric.b = frame;
  tr.when = Comparison::kBelow;
  tr.threshold = d;
  return tr;
}

// free --(|tcp - target| < 1 cm)--> there (goal).
Template one_point(const Eigen::Vector3d& p_W, double gain = 0.5) {
  Template t;
  t.name = "toy";
  t.frames = {{"target", kWorldFrame, at(p_W.x(), p_W.y(), p_W.z()), 0}};
  State free = free_state("free", gain);
  free.transitions = {distance_below("there", "target", 0.01)};
  State there;
  there.name = "there";
  t.states = {free, there};
  t.initial = "free";
  t.goal = "there";
  return t;
}

EngineOptions perfect_tracking() {
  EngineOptions o;
  o.transitions_on_actual_pose = false;
  o.max_lead_m = o.max_lead_rad = kInf;
  return o;
}

struct Toy {
  std::unique_ptr<SctEngine> engine;
  WorldState world;
  explicit Toy(const Template& t, const Eigen::Isometry3d& X_WT = at(0, 0, 0.3)) {
    engine = SctEngine::create(t, {}, perfect_tracking()).value();
    world.X_WT = X_WT;
    engine->reset(world);
  }
  StepResult step(const Eigen::Vector3d& x) {
    StepResult r = engine->step(x, world);
    world.X_WT = engine->pose();  // the robot tracks perfectly
    return r;
  }
};

const Eigen::Vector3d kTarget(0.3, -0.2, 0.5);

TEST(SciaAutomaton, AloneDrivesHToTheTransitionAlmostInAStraightLine) {
  Toy toy(one_point(kTarget));
  SciaAutomaton automaton;
  automaton.start(*toy.engine);
  const double d0 = (kTarget - toy.engine->pose().translation()).norm();
  // gamma * gain * dt per tick: the straight line takes this many ticks.
  const double per_tick = automaton.options().gamma * 0.5 * 0.001;
  const int straight = static_cast<int>(std::ceil((d0 - 0.01) / per_tick));
  int ticks = 0;
  while (toy.engine->state() != toy.engine->goal() && ticks < 3 * straight) {
    const SciaStep s = automaton.step(*toy.engine);
    ASSERT_EQ(s.status, SciaStatus::kActive) << "tick " << ticks;
    ASSERT_EQ(s.transition, 0);
    EXPECT_NEAR(s.x.norm(), automaton.options().gamma, 1e-12) << "gamma x*, |x*| = 1";
    toy.step(s.x);
    ++ticks;
  }
  ASSERT_EQ(toy.engine->state(), toy.engine->goal()) << "not there after " << ticks << " ticks";
  EXPECT_LE(ticks, static_cast<int>(1.05 * straight)) << "straight line: " << straight;
  // Task complete: nothing more to do, no motion.
  const SciaStep done = automaton.step(*toy.engine);
  EXPECT_EQ(done.status, SciaStatus::kGoalReached);
  EXPECT_TRUE(done.x.isZero(0.0));
}

TEST(SciaAutomaton, InitialMeanPointsFromTheHandToTheTarget) {
  Toy toy(one_point(kTarget));
  SciaAutomaton automaton;
  automaton.start(*toy.engine);
  const Eigen::Vector3d dir = (kTarget - toy.engine->pose().translation()).normalized();
  EXPECT_GT(automaton.mu().dot(dir), 1.0 - 1e-6) << automaton.mu().transpose();
  EXPECT_EQ(automaton.kappa(), 3.0);
  ASSERT_EQ(automaton.plan().size(), 1u);
  EXPECT_EQ(automaton.plan()[0], std::make_pair(0, 0));
}

TEST(SciaAutomaton, KappaRisesWhenTheMeanIsGoodAndFallsWhenItIsBad) {
  const Eigen::Vector3d p0(0, 0, 0.3);
  const Eigen::Vector3d dir = (kTarget - p0).normalized();
  const Eigen::Vector3d side = dir.cross(Eigen::Vector3d::UnitZ()).normalized();
  // Good: at the target. Bad: 90 deg off, or straight away from it.
  // One tick's 20 elite are a small sample: the mean over 50 ticks from the same pose.
  for (const auto& [mu0, good] :
       {std::pair{dir, true}, std::pair{side, false}, std::pair{Eigen::Vector3d(-dir), false}}) {
    Toy toy(one_point(kTarget));
    SciaAutomaton automaton;
    automaton.start(*toy.engine);
    double kappa_sum = 0.0, turn_sum = 0.0;
    for (int rep = 0; rep < 50; ++rep) {
      automaton.set_distribution(mu0, 3.0);
      const SciaStep s = automaton.step(*toy.engine);
      ASSERT_EQ(s.status, SciaStatus::kActive);
      EXPECT_EQ(s.kappa_sampled, 3.0);
      // Line 10: kappa from the elite about the mean that generated them, clipped (12).
      std::vector<Eigen::Vector3d> elite;
      for (const int i : automaton.elite()) elite.push_back(automaton.samples()[i]);
      ASSERT_EQ(s.kappa, clamp_kappa(estimate_kappa_given_mean(elite, mu0)));
      ASSERT_EQ(s.mu, estimate_mean(elite, mu0));  // line 11
      kappa_sum += s.kappa;
      turn_sum += s.mu.dot(dir) - mu0.dot(dir);
    }
    const double kappa = kappa_sum / 50, turn = turn_sum / 50;
    if (good) {
      EXPECT_GT(kappa, 6.0) << "the elite cluster about a good mean";
    } else {
      EXPECT_LT(kappa, 2.5) << "the elite spread away from a bad mean: " << mu0.transpose();
    }
    if (mu0 == side) {
      EXPECT_GT(turn, 0.5) << "the mean turns towards the target";
    }
    RecordProperty(good ? "kappa_good" : (mu0 == side ? "kappa_side" : "kappa_away"),
                   std::to_string(kappa));
  }
}

TEST(SciaAutomaton, KappaSaturatesAtTheClipWhileTheDirectionStaysGood) {
  Toy toy(one_point(kTarget));
  SciaAutomaton automaton;
  automaton.start(*toy.engine);
  for (int i = 0; i < 30; ++i) toy.step(automaton.step(*toy.engine).x);
  EXPECT_EQ(automaton.kappa(), 100.0) << "Fig. 5 BC: kappa rises to the maximum";
}

TEST(SciaAutomaton, TheEliteIsTheBestFractionAndTheCommandItsBest) {
  for (const auto& [n, p, expected] : {std::tuple{100, 0.2, 20}, std::tuple{50, 0.1, 5},
                                       std::tuple{7, 0.01, 1}, std::tuple{10, 1.0, 10}}) {
    Toy toy(one_point(kTarget));
    SciaOptions o;
    o.n_samples = n;
    o.p_elite = p;
    SciaAutomaton automaton(o);
    const SciaStep s = automaton.step(*toy.engine);
    ASSERT_EQ(s.status, SciaStatus::kActive);
    EXPECT_EQ(s.elite_count, expected) << "n " << n << " p " << p;
    ASSERT_EQ(automaton.elite().size(), static_cast<std::size_t>(expected));
    ASSERT_EQ(automaton.samples().size(), static_cast<std::size_t>(n));
    double worst_elite = -kInf;
    for (const int i : automaton.elite())
      worst_elite = std::max(worst_elite, automaton.losses()[i]);
    for (int i = 0; i < n; ++i) {
      const bool in = std::find(automaton.elite().begin(), automaton.elite().end(), i) !=
                      automaton.elite().end();
      if (!in) {
        EXPECT_LE(worst_elite, automaton.losses()[i]) << "sample " << i;
      }
    }
    const int best = automaton.elite()[0];
    EXPECT_EQ(s.best_loss, *std::min_element(automaton.losses().begin(), automaton.losses().end()));
    EXPECT_EQ(s.best_loss, automaton.losses()[best]);
    EXPECT_EQ(s.x, o.gamma * automaton.samples()[best]) << "line 13: gamma x*, the best sample";
  }
}

std::vector<Eigen::Vector3d> run(std::uint64_t seed, int ticks) {
  Toy toy(one_point(kTarget));
  SciaOptions o;
  o.seed = seed;
  SciaAutomaton automaton(o);
  automaton.start(*toy.engine);
  std::vector<Eigen::Vector3d> xs;
  for (int i = 0; i < ticks; ++i) {
    xs.push_back(automaton.step(*toy.engine).x);
    toy.step(xs.back());
  }
  return xs;
}

TEST(SciaAutomaton, SameSeedSameCommandsBitForBitOtherSeedOtherCommands) {
  const auto a = run(7, 300), b = run(7, 300), c = run(8, 300);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i], b[i]) << "tick " << i;
    differ += a[i] != c[i];
  }
  EXPECT_EQ(differ, 300);
}

// A -> B -> C (goal); B starts with an automatic motion.
Template chain() {
  Template t;
  t.name = "chain";
  t.frames = {{"p1", kWorldFrame, at(0.1, 0, 0.3), 0}, {"p2", kWorldFrame, at(0.1, 0.1, 0.3), 0}};
  State a = free_state("A", 0.5);
  a.transitions = {distance_below("B", "p1", 0.01)};
  State b = free_state("B", 0.5);
  AutoMotion m;
  m.target = "p1";
  m.orientation = false;
  m.speed_m_s = 0.5;
  b.auto_motion = m;  // to p1 itself
  b.transitions = {distance_below("C", "p2", 0.01)};
  State c;
  c.name = "C";
  t.states = {a, b, c};
  t.initial = "A";
  t.goal = "C";
  return t;
}

TEST(SciaAutomaton, ResetsOnSwitchOnSilencedInputNewStateAndCompletion) {
  Toy toy(chain());
  SciaAutomaton automaton;
  automaton.start(*toy.engine);
  ASSERT_EQ(automaton.plan().size(), 2u);
  EXPECT_GT(automaton.mu().dot(Eigen::Vector3d::UnitX()), 1.0 - 1e-6) << "towards p1";
  for (int i = 0; i < 20; ++i) toy.step(automaton.step(*toy.engine).x);
  ASSERT_NE(automaton.kappa(), 3.0);
  automaton.start(*toy.engine);  // switched on again
  EXPECT_EQ(automaton.kappa(), 3.0);
  const Eigen::Vector3d to_p1 =
      (Eigen::Vector3d(0.1, 0, 0.3) - toy.engine->pose().translation()).normalized();
  EXPECT_GT(automaton.mu().dot(to_p1), 1.0 - 1e-6) << "towards p1 from where H is now";

  int silenced = 0, active_in_b = 0, ticks = 0;
  while (toy.engine->state() != toy.engine->goal() && ticks++ < 5000) {
    const int before = toy.engine->state();
    const SciaStep s = automaton.step(*toy.engine);
    if (s.status == SciaStatus::kSilenced) {
      ++silenced;
      EXPECT_EQ(before, 1);
      EXPECT_TRUE(s.reset);
      EXPECT_EQ(s.kappa, 3.0);
      EXPECT_FALSE(s.x.isZero()) << "the automatic motion needs a command to advance";
    } else {
      ASSERT_EQ(s.status, SciaStatus::kActive);
      EXPECT_FALSE(s.reset) << "tick " << ticks << ": A is not re-entered, B silenced first";
      if (before == 1 && active_in_b++ == 0) {
        // The first Alg. 1 tick of B: (mu, kappa) fresh from the silenced ticks, for B's
        // transition: towards p2 (+y from p1).
        EXPECT_EQ(s.kappa_sampled, 3.0);
        EXPECT_EQ(s.transition, 0);
        EXPECT_GT(s.x.normalized().y(), 0.8) << s.x.transpose();
      }
    }
    toy.step(s.x);
  }
  ASSERT_EQ(toy.engine->state(), toy.engine->goal());
  EXPECT_GT(silenced, 0);
  EXPECT_GT(active_in_b, 0);
  const SciaStep done = automaton.step(*toy.engine);
  EXPECT_EQ(done.status, SciaStatus::kGoalReached);
  EXPECT_TRUE(done.reset);
  EXPECT_EQ(automaton.kappa(), 3.0) << "reset on task completion";
  EXPECT_TRUE(done.x.isZero(0.0));
}

TEST(SciaAutomaton, NoPathToTheGoalGivesNoPlanAndNoMotion) {
  Template t = one_point(kTarget);
  t.states[0].transitions[0].to = "dead end";
  State dead;
  dead.name = "dead end";
  t.states.push_back(dead);
  Toy toy(t);
  SciaAutomaton automaton;
  automaton.start(*toy.engine);
  EXPECT_TRUE(automaton.plan().empty());
  const Eigen::Isometry3d H0 = toy.engine->pose();
  for (int i = 0; i < 10; ++i) {
    const SciaStep s = automaton.step(*toy.engine);
    EXPECT_EQ(s.status, SciaStatus::kNoPlan);
    EXPECT_EQ(s.transition, -1);
    EXPECT_TRUE(s.x.isZero(0.0));
    toy.step(s.x);
  }
  EXPECT_TRUE(toy.engine->pose().isApprox(H0, 0.0));
}

TEST(SciaAutomaton, ALossThatIgnoresThePoseGivesNoDirectionAndWaits) {
  Template t = one_point(kTarget);
  t.states[0].transitions[0].metric.kind = MetricKind::kTime;
  t.states[0].transitions[0].when = Comparison::kAbove;
  t.states[0].transitions[0].threshold = 0.05;
  Toy toy(t);
  SciaAutomaton automaton;
  const Eigen::Isometry3d H0 = toy.engine->pose();
  for (int i = 0; i < 60 && toy.engine->state() == 0; ++i) {
    const SciaStep s = automaton.step(*toy.engine);
    EXPECT_EQ(s.status, SciaStatus::kNoDirection);
    EXPECT_TRUE(s.x.isZero(0.0));
    EXPECT_EQ(s.kappa, 3.0);
    toy.step(s.x);
  }
  EXPECT_EQ(toy.engine->state(), toy.engine->goal()) << "the time transition fired";
  EXPECT_TRUE(toy.engine->pose().isApprox(H0, 0.0));
}

TEST(SciaAutomaton, AWrenchTransitionGetsCommandsAlongTheExpectedMotion) {
  Template t = one_point(kTarget);
  Transition& tr = t.states[0].transitions[0];
  tr.metric.kind = MetricKind::kForce;
  tr.metric.axis = Eigen::Vector3d::UnitZ();  // the table pushes up
  tr.when = Comparison::kAbove;
  tr.threshold = 5.0;
  for (const auto& expected : {std::optional<Eigen::Vector3d>{},  // default: -axis
                               std::optional<Eigen::Vector3d>{Eigen::Vector3d(1, 1, 0)}}) {
    tr.expected_motion = expected;
    const Eigen::Vector3d e =
        expected ? expected->normalized() : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    Toy toy(t);
    SciaAutomaton automaton;
    automaton.start(*toy.engine);
    EXPECT_GT(automaton.mu().dot(e), 1.0 - 1e-9) << "initial mu along the expected motion";
    double worst = 1.0;
    for (int i = 0; i < 50; ++i) {
      const SciaStep s = automaton.step(*toy.engine);
      ASSERT_EQ(s.status, SciaStatus::kActive);
      worst = std::min(worst, s.x.normalized().dot(e));
      toy.step(s.x);
    }
    EXPECT_GT(worst, std::cos(0.15)) << "every command within 8.6 deg of the expected motion";
    EXPECT_GT(automaton.mu().dot(e), std::cos(0.05));
  }
}

TEST(SciaAutomaton, TheExtraLossHookIsOffByDefaultAndShapesTheCommandWhenOn) {
  // Target straight along +x: with a term that penalises height, commands dip below.
  const Eigen::Vector3d target(0.5, 0, 0.3);
  const auto mean_z = [&](double weight) {
    Toy toy(one_point(target));
    SciaOptions o;
    o.extra_loss = [](const Eigen::Isometry3d& X_WT) { return X_WT.translation().z(); };
    o.extra_loss_weight = weight;
    SciaAutomaton automaton(o);
    double z = 0.0;
    for (int i = 0; i < 20; ++i) {
      const SciaStep s = automaton.step(*toy.engine);
      z += s.x.z();
      toy.step(s.x);
    }
    return z / 20;
  };
  const double off = mean_z(0.0), on = mean_z(3.0);
  EXPECT_LT(std::abs(off), 0.05);
  EXPECT_LT(on, -0.2) << "off " << off;
}

// Beyond the paper: a direction the engine refused is avoided for blocked_memory_ticks,
// then forgotten; with blocked_penalty = 0 (the default) it changes nothing.
TEST(SciaAutomaton, ABlockedDirectionIsAvoidedUntilItIsForgotten) {
  const Eigen::Vector3d target(0.5, 0, 0.3);  // straight along +x from the start
  const auto commands = [&](double penalty) {
    Toy toy(one_point(target));
    SciaOptions o;
    o.blocked_penalty = penalty;
    o.blocked_memory_ticks = 200;
    SciaAutomaton automaton(o);
    std::vector<double> x_along;  // the command's +x component, per tick
    for (int i = 0; i < 320; ++i) {
      if (i == 20) automaton.block_direction(Eigen::Vector3d::UnitX());
      const SciaStep s = automaton.step(*toy.engine);
      x_along.push_back(s.x.x());
      toy.step(s.x);
    }
    return x_along;
  };
  const std::vector<double> off = commands(0.0), on = commands(1.0);
  const double gamma = SciaOptions{}.gamma;
  for (int i = 0; i < 320; ++i) {
    EXPECT_GT(off[static_cast<std::size_t>(i)], 0.4 * gamma) << "penalty 0, tick " << i;
  }
  for (int i = 10; i < 20; ++i) EXPECT_GT(on[static_cast<std::size_t>(i)], 0.4 * gamma) << i;
  // A few ticks to turn away (kappa restarts at 3), then never towards +x while remembered.
  for (int i = 40; i < 219; ++i) {
    EXPECT_LT(on[static_cast<std::size_t>(i)], 0.05 * gamma) << "blocked, tick " << i;
  }
  // Forgotten after 200 ticks: back towards the target.
  double late = 0.0;
  for (int i = 280; i < 320; ++i) late += on[static_cast<std::size_t>(i)] / 40.0;
  EXPECT_GT(late, 0.4 * gamma);
}

TEST(SciaAutomaton, RejectsBadOptionsNamingTheValue) {
  SciaOptions o;
  o.gamma = 1.5;
  try {
    SciaAutomaton a(o);
    FAIL() << "gamma 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma must be in (0, 1], got 1.5"), std::string::npos)
        << e.what();
  }
  o = {};
  o.n_samples = 0;
  EXPECT_THROW(SciaAutomaton{o}, std::invalid_argument);
}

}  // namespace
}  // namespace scs::sct
