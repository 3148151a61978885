// The SCT engine: eq. (1) mappings, eq. (2) projections (a pose on M(s) stays on it),
// transitions with hysteresis, automatic motions, planning over the state machine.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/sct/sct_engine.h"

namespace scs::sct {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

AxisMapping translate(int input, Eigen::Vector3d axis, double gain = 0.1) {
  AxisMapping a;
  a.input = input;
  a.kind = MotionKind::kTranslate;
  a.axis = axis;
  a.gain = gain;
  return a;
}

AxisMapping rotate(int input, Eigen::Vector3d axis, std::string pivot, double gain = 0.5) {
  AxisMapping a = translate(input, axis, gain);
  a.kind = MotionKind::kRotate;
  a.pivot = std::move(pivot);
  return a;
}

State state(std::string name, std::vector<AxisMapping> axes) {
  State s;
  s.name = std::move(name);
  s.mapping.axes = std::move(axes);
  return s;
}

Template one_state(State s) {
  Template t;
  t.name = "test";
  t.objects = {"mug", "bottle"};
  t.initial = t.goal = s.name;
  t.states = {std::move(s)};
  return t;
}

struct Fixture {
  std::unique_ptr<SctEngine> engine;
  WorldState world;
};

// These tests check the mapping, the projections and the state machine: the robot is
// taken to track perfectly, so transitions are read at the target pose.
Fixture make(Template t, EngineOptions options = {}) {
  options.transitions_on_actual_pose = false;
  options.max_lead_m = options.max_lead_rad = options.max_push_force_N =
      std::numeric_limits<double>::infinity();
  Fixture f;
  auto e = SctEngine::create(std::move(t), {"mug", "bottle"}, options);
  if (!e.ok()) throw std::runtime_error(e.error().str());
  f.engine = std::move(e.value());
  f.world.X_WO = {at(0.6, 0.0, 0.0), at(0.5, 0.3, 0.0)};
  f.world.X_WT = at(0.4, 0.0, 0.3);
  f.engine->reset(f.world);
  return f;
}

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(),
                      kZ = Eigen::Vector3d::UnitZ();

TEST(SctEngine, ATranslationMappingMovesTheTcpAlongItsAxisAtTheGain) {
  Fixture f = make(one_state(state("s", {translate(0, kX, 0.2), translate(2, kZ, 0.1)})));
  const Eigen::Isometry3d H0 = f.engine->pose();
  const Eigen::Isometry3d H1 = f.engine->phi(0, Eigen::Vector3d(1.0, 0.7, -0.5), H0);
  EXPECT_NEAR(H1.translation().x() - H0.translation().x(), 0.2 * 0.001, 1e-15);
  EXPECT_EQ(H1.translation().y(), H0.translation().y());  // x2 is not mapped
  EXPECT_NEAR(H1.translation().z() - H0.translation().z(), -0.5 * 0.1 * 0.001, 1e-15);
  EXPECT_TRUE(H1.linear().isApprox(H0.linear(), 1e-12));
}

TEST(SctEngine, ZeroCommandKeepsThePoseExactly) {
  State s = state("s", {translate(0, kX), rotate(1, kZ, "mug")});
  s.mapping.orient = OrientTowards{"bottle", kZ, kZ};
  Fixture f = make(one_state(s));
  for (int i = 0; i < 20000 && f.engine->silenced(); ++i) {
    f.engine->step(Eigen::Vector3d(1, 0, 0), f.world);  // the alignment on entering
  }
  ASSERT_FALSE(f.engine->silenced());
  f.engine->step(Eigen::Vector3d(0.5, 0.5, 0), f.world);
  const Eigen::Isometry3d H0 = f.engine->pose();
  for (int i = 0; i < 1000; ++i) f.engine->step(Eigen::Vector3d::Zero(), f.world);
  EXPECT_EQ(f.engine->pose().matrix(), H0.matrix());  // bit for bit
}

TEST(SctEngine, WithoutACommandAnAutomaticMotionWaits) {
  State s = state("s", {translate(0, kX)});
  s.mapping.orient = OrientTowards{"bottle", kZ, kZ};
  Fixture f = make(one_state(s));
  ASSERT_TRUE(f.engine->silenced());  // the hand must turn towards the bottle first
  const Eigen::Isometry3d H0 = f.engine->pose();
  for (int i = 0; i < 500; ++i) f.engine->step(Eigen::Vector3d::Zero(), f.world);
  EXPECT_EQ(f.engine->pose().matrix(), H0.matrix());
  EXPECT_TRUE(f.engine->silenced());
  f.engine->step(Eigen::Vector3d(0, 0, 1), f.world);  // any command lets it proceed
  EXPECT_FALSE(f.engine->pose().isApprox(H0, 1e-12));
}

TEST(SctEngine, RotationAboutAnObjectOrbitsAtConstantDistance) {
  Fixture f = make(one_state(state("s", {rotate(0, kZ, "mug", 0.5)})));
  const Eigen::Vector3d mug(0.6, 0.0, 0.0);
  const double r0 = (f.engine->pose().translation() - mug).norm();
  for (int i = 0; i < 2000; ++i) f.engine->step(Eigen::Vector3d(1, 0, 0), f.world);
  EXPECT_NEAR((f.engine->pose().translation() - mug).norm(), r0, 1e-9);
  // 2 s at 0.5 rad/s: turned 1 rad about the mug's vertical.
  const Eigen::Vector3d d = f.engine->pose().translation() - mug;
  EXPECT_NEAR(std::atan2(d.y(), d.x()), -kPi + 1.0, 1e-6);
}

TEST(SctEngine, MaxTiltIsNeverExceeded) {
  State s = state("tilt", {rotate(0, kY, "", 1.0)});
  s.constraints.push_back({"max tilt", MaxTilt{kZ, kZ, 30.0 * kPi / 180.0}});
  Fixture f = make(one_state(s));
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    f.engine->step(Eigen::Vector3d(1, 0, 0), f.world);
    const Eigen::Vector3d z = f.engine->pose().linear() * kZ;
    worst = std::max(worst, std::atan2(z.cross(kZ).norm(), z.dot(kZ)));
  }
  EXPECT_LE(worst, 30.0 * kPi / 180.0 + 1e-9);
  EXPECT_GT(worst, 29.9 * kPi / 180.0);  // it got there, and stopped there
}

TEST(SctEngine, PositionConstraintsProjectOntoTheirShapes) {
  State s = state("s", {translate(0, kX, 1.0), translate(1, kY, 1.0), translate(2, kZ, 1.0)});
  s.constraints.push_back({"floor", Plane{"world", kZ, 0.2}});
  s.constraints.push_back(
      {"box", Box{"world", Eigen::Vector3d(0.2, -0.3, 0.0), Eigen::Vector3d(0.7, 0.3, 0.6)}});
  s.constraints.push_back({"near mug", DistanceBounds{"mug", 0.1, 0.5}});
  Fixture f = make(one_state(s));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    const auto r = f.engine->step(x, f.world);
    ASSERT_TRUE(f.engine->on_manifold(0, r.X_WT_target)) << i;
    const Eigen::Vector3d p = r.X_WT_target.translation();
    ASSERT_GE(p.z(), 0.2 - 1e-9);
    ASSERT_LE(p.x(), 0.7 + 1e-9);
    ASSERT_LE((p - Eigen::Vector3d(0.6, 0, 0)).norm(), 0.5 + 1e-9);
  }
}

// Checked against the shapes' own geometry, not the engine's projection: a wrong
// projection that is idempotent would pass a violation() check.
TEST(SctEngine, ConeAndCylinderHoldUnderRandomCommands) {
  constexpr double kHalfAngle = 20.0 * kPi / 180.0;
  State cone = state("cone", {translate(0, kX, 1.0), translate(1, kY, 1.0), translate(2, kZ, 1.0)});
  cone.constraints.push_back({"funnel", Cone{"mug", kZ, kHalfAngle}});
  State cyl = cone;
  cyl.name = "cyl";
  cyl.constraints = {{"can", Cylinder{"mug", 0.15, 0.05, 0.4}}};
  const Eigen::Vector3d p_WM(0.6, 0.0, 0.0);  // the mug: apex of the cone, base of the can
  for (const State& s : {cone, cyl}) {
    Fixture f = make(one_state(s));
    f.world.X_WT = at(0.6, 0.0, 0.3);  // start on both shapes' axis
    f.engine->reset(f.world);
    ASSERT_TRUE(f.engine->on_manifold(0, f.engine->pose())) << s.name;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double widest = 0.0;  // largest angle to the axis (cone) or radius (can) reached
    for (int i = 0; i < 11000; ++i) {
      // A random walk, then a push sideways: the hand must end against the wall.
      const Eigen::Vector3d x =
          i < 10000 ? Eigen::Vector3d(u(rng), u(rng), u(rng)) : Eigen::Vector3d(1.0, 0.3, 0.0);
      const auto r = f.engine->step(x, f.world);
      const Eigen::Vector3d d = r.X_WT_target.translation() - p_WM;
      if (s.name == "cone") {
        const double angle = std::atan2(d.cross(kZ).norm(), d.dot(kZ));
        ASSERT_LE(angle, kHalfAngle + 1e-9) << "step " << i;
        widest = std::max(widest, angle);
      } else {
        ASSERT_LE(d.head<2>().norm(), 0.15 + 1e-9) << "step " << i;
        ASSERT_GE(d.z(), 0.05 - 1e-9) << "step " << i;
        ASSERT_LE(d.z(), 0.4 + 1e-9) << "step " << i;
        widest = std::max(widest, d.head<2>().norm());
      }
    }
    // Pushed sideways, the hand reaches the wall and stays on it (not stuck on the axis).
    EXPECT_GT(widest, s.name == "cone" ? kHalfAngle - 1e-6 : 0.15 - 1e-6) << s.name;
  }
}

TEST(SctEngine, OrientTowardsKeepsTheHandPointingAtTheObject) {
  State s =
      state("approach", {translate(0, kX, 0.2), translate(1, kY, 0.2), translate(2, kZ, 0.2)});
  s.mapping.orient = OrientTowards{"bottle", kZ, kZ};
  Fixture f = make(one_state(s));
  // Entering the state off the manifold: the robot aligns itself first, input silenced.
  EXPECT_TRUE(f.engine->silenced());
  int ticks = 0;
  while (f.engine->silenced() && ticks < 10000) {
    const auto r = f.engine->step(Eigen::Vector3d(1, 1, 1), f.world);
    EXPECT_TRUE(r.user_silenced);
    ++ticks;
  }
  ASSERT_FALSE(f.engine->silenced());
  const Eigen::Vector3d p_before = f.engine->pose().translation();
  EXPECT_NEAR((p_before - Eigen::Vector3d(0.4, 0, 0.3)).norm(), 0.0, 1e-12);  // only turned
  for (int i = 0; i < 500; ++i) {
    const auto r = f.engine->step(Eigen::Vector3d(0.3, -1.0, 0.2), f.world);
    const Eigen::Vector3d z = r.X_WT_target.linear() * kZ;
    const Eigen::Vector3d to =
        (Eigen::Vector3d(0.5, 0.3, 0) - r.X_WT_target.translation()).normalized();
    ASSERT_GT(z.dot(to), 1.0 - 1e-9) << i;
  }
}

TEST(SctEngine, ConflictingConstraintsRefuseTheStepInsteadOfLeavingTheManifold) {
  State s = state("s", {translate(2, kZ, 1.0)});
  // Above 0.35 and inside a box whose top is 0.4: moving up 0.01 per tick past the top
  // is projected back; a step that cannot satisfy both is refused.
  s.constraints.push_back({"floor", Plane{"world", kZ, 0.35}});
  s.constraints.push_back(
      {"ceiling", Box{"world", Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 0.3)}});
  Fixture f = make(one_state(s));
  const Eigen::Isometry3d H0 = f.engine->pose();  // z = 0.3: off the plane's side
  ASSERT_FALSE(f.engine->on_manifold(0, H0));
  const Eigen::Isometry3d H1 = f.engine->phi(0, Eigen::Vector3d(0, 0, 1), H0);
  EXPECT_TRUE(H1.isApprox(H0));  // no pose satisfies both: nothing moves
}

Template two_states() {
  State a = state("far", {translate(0, kX, 0.2)});
  Transition to_near;
  to_near.to = "near";
  to_near.metric.kind = MetricKind::kDistance;
  to_near.metric.a = "tcp";
  to_near.metric.b = "mug";
  to_near.threshold = 0.1;
  to_near.hysteresis = 0.02;
  a.transitions = {to_near};
  State b = state("near", {translate(0, kX, 0.2)});
  Transition back = to_near;
  back.to = "far";
  back.when = Comparison::kAbove;
  b.transitions = {back};
  State c = state("done", {});
  Transition finish;
  finish.to = "done";
  finish.metric.kind = MetricKind::kTime;
  finish.when = Comparison::kAbove;
  finish.threshold = 0.5;
  b.transitions.push_back(finish);
  Template t;
  t.name = "two";
  t.objects = {"mug"};
  t.states = {a, b, c};
  t.initial = "far";
  t.goal = "done";
  return t;
}

// The TCP level with the mug's origin, 0.2 m away along x.
Fixture make_level(Template t) {
  Fixture f = make(std::move(t));
  f.world.X_WT = at(0.4, 0.0, 0.0);
  f.engine->reset(f.world);
  return f;
}

TEST(SctEngine, DistanceTransitionFiresAtTheThresholdAndGoingBackNeedsTheHysteresis) {
  Fixture f = make_level(two_states());
  EXPECT_EQ(f.engine->state(), 0);
  int entered_at = -1;
  for (int i = 0; i < 2000 && entered_at < 0; ++i) {
    const auto r = f.engine->step(Eigen::Vector3d(1, 0, 0), f.world);
    ASSERT_EQ(r.transitions.size(), r.state == 0 ? 1u : 2u);
    if (r.entered) entered_at = i;
  }
  ASSERT_EQ(f.engine->state(), 1);
  const double d = (f.engine->pose().translation() - Eigen::Vector3d(0.6, 0, 0)).norm();
  EXPECT_LT(d, 0.1);
  EXPECT_GT(d, 0.1 - 0.2 * 0.001 - 1e-12);  // fired on the first tick past 0.1
  // Back out: "far" again only past 0.1 + 0.02.
  int back_at = -1;
  for (int i = 0; i < 2000 && back_at < 0; ++i) {
    const auto r = f.engine->step(Eigen::Vector3d(-1, 0, 0), f.world);
    if (r.entered) back_at = i;
    if (f.engine->state() == 1) {
      ASSERT_LE((r.X_WT_target.translation() - Eigen::Vector3d(0.6, 0, 0)).norm(), 0.12 + 1e-9);
    }
  }
  EXPECT_EQ(f.engine->state(), 0);
}

TEST(SctEngine, TimeTransitionCountsSecondsInTheState) {
  Fixture f = make_level(two_states());
  for (int i = 0; i < 5000 && f.engine->state() == 0; ++i) {
    f.engine->step(Eigen::Vector3d(1, 0, 0), f.world);
  }
  ASSERT_EQ(f.engine->state(), 1);
  int ticks = 0;
  while (f.engine->state() == 1 && ticks < 5000) {
    f.engine->step(Eigen::Vector3d::Zero(), f.world);
    ++ticks;
  }
  EXPECT_EQ(f.engine->state(), 2);
  EXPECT_NEAR(ticks, 500, 2);
}

TEST(SctEngine, AHoldTimeIgnoresAJoltShorterThanIt) {
  State s = state("carry", {translate(2, kZ, 0.1)});
  Transition touch;
  touch.to = "placed";
  touch.metric.kind = MetricKind::kForce;
  touch.metric.axis = kZ;
  touch.when = Comparison::kAbove;
  touch.threshold = -1.0;
  touch.hold_s = 0.1;
  s.transitions = {touch};
  Template t;
  t.name = "h";
  t.objects = {"bottle"};
  t.states = {s, state("placed", {})};
  t.initial = "carry";
  t.goal = "placed";
  Fixture f = make(t);
  f.world.wrench_W << 0, 0, -4.9, 0, 0, 0;  // the bottle's weight
  for (int i = 0; i < 50; ++i) f.engine->step(Eigen::Vector3d::Zero(), f.world);
  f.world.wrench_W[2] = -1.5 + 3.0;  // a 30 ms jolt above the threshold
  for (int i = 0; i < 30; ++i) ASSERT_EQ(f.engine->step(Eigen::Vector3d::Zero(), f.world).state, 0);
  f.world.wrench_W[2] = -4.9;
  ASSERT_EQ(f.engine->step(Eigen::Vector3d::Zero(), f.world).state, 0);
  f.world.wrench_W[2] = -0.2;  // the table carries the bottle
  int ticks = 0;
  while (f.engine->state() == 0 && ticks < 1000) {
    f.engine->step(Eigen::Vector3d::Zero(), f.world);
    ++ticks;
  }
  EXPECT_EQ(ticks, 101);  // held for 0.1 s, then fired on the next tick
}

TEST(SctEngine, GripperAndForceMetricsReadTheWorld) {
  State s = state("hold", {translate(2, kZ, 0.1)});
  Transition grasped;
  grasped.to = "placed";
  grasped.metric.kind = MetricKind::kForce;
  grasped.metric.axis = kZ;
  grasped.when = Comparison::kAbove;
  grasped.threshold = 3.0;
  s.transitions = {grasped};
  State placed = state("placed", {});
  Transition released;
  released.to = "hold";
  released.metric.kind = MetricKind::kGripper;
  released.metric.object = "bottle";
  released.when = Comparison::kAbove;
  released.threshold = 0.5;
  placed.transitions = {released};
  Template t;
  t.name = "g";
  t.objects = {"bottle"};
  t.states = {s, placed};
  t.initial = "hold";
  t.goal = "placed";
  Fixture f = make(t);
  f.world.wrench_W << 0, 0, 2.0, 0, 0, 0;
  EXPECT_EQ(f.engine->step(Eigen::Vector3d::Zero(), f.world).state, 0);
  f.world.wrench_W << 0, 0, 4.0, 0, 0, 0;  // the table pushes the bottle up
  EXPECT_EQ(f.engine->step(Eigen::Vector3d::Zero(), f.world).state, 1);
  // The automaton's loss for a force transition: the angle between the motion and the
  // expected one (down, against the force axis).
  const Eigen::Isometry3d H = f.engine->pose();
  EXPECT_NEAR(f.engine->loss(0, 0, at(0.4, 0, 0.29), H), 0.0, 1e-9);
  EXPECT_NEAR(f.engine->loss(0, 0, at(0.4, 0, 0.31), H), kPi, 1e-9);
  EXPECT_EQ(f.engine->step(Eigen::Vector3d::Zero(), f.world).state, 1);
  f.world.grasped_object = "bottle";
  EXPECT_EQ(f.engine->step(Eigen::Vector3d::Zero(), f.world).state, 0);
}

TEST(SctEngine, AGraspedObjectFrameIsControlledAndTheTcpFollowsRigidly) {
  Template t;
  t.name = "carry";
  t.objects = {"bottle"};
  t.frames = {{"tip", "bottle", at(0, 0, 0.2), 0}};
  State s = state("turn", {rotate(0, kY, "", 1.0)});
  s.mapping.controlled = "tip";
  t.states = {s};
  t.initial = t.goal = "turn";
  auto e = SctEngine::create(t, {"bottle"}).value();
  WorldState w;
  w.X_WT = at(0.5, 0, 0.3);
  w.X_WO = {at(0.5, 0, 0.25)};  // the bottle hangs 5 cm below the TCP
  w.grasped_object = "bottle";
  e->reset(w);
  for (int i = 0; i < 300; ++i) {
    const auto r = e->step(Eigen::Vector3d(1, 0, 0), w);
    w.X_WT = r.X_WT_target;
    w.X_WO[0] = r.X_WT_target * at(0, 0, -0.05);  // the simulation carries the bottle
  }
  // The tip (0.45 m above the world origin) stayed where it was; the TCP swung about it.
  EXPECT_NEAR(
      (e->frame_pose("tip", e->pose())->translation() - Eigen::Vector3d(0.5, 0, 0.45)).norm(), 0.0,
      1e-9);
  EXPECT_NEAR((e->pose().translation() - Eigen::Vector3d(0.5, 0, 0.45)).norm(), 0.15, 1e-9);
  EXPECT_GT(std::abs(e->pose().translation().x() - 0.5), 0.03);
}

struct BlockedHand {
  std::unique_ptr<SctEngine> engine;
  WorldState world;
};

// A one-state template driven with the real controller's options, the hand stuck at
// x = 0.4 m: it never moves, whatever the target does.
BlockedHand blocked_hand() {
  BlockedHand b;
  b.engine = SctEngine::create(one_state(state("free", {translate(0, kX, 0.1)})), {"mug", "bottle"},
                               EngineOptions{})
                 .value();
  b.world.X_WO = {at(0.6, 0.0, 0.0), at(0.5, 0.3, 0.0)};
  b.world.X_WT = at(0.4, 0.0, 0.3);
  b.engine->reset(b.world);
  return b;
}

TEST(SctEngine, ABlockedHandIsNotPushedFurtherThanTheLeadLimit) {
  BlockedHand b = blocked_hand();
  bool held_back = false;
  for (int i = 0; i < 3000; ++i) {  // 3 s at 0.1 m/s would be 30 cm
    held_back = b.engine->step(Eigen::Vector3d(1, 0, 0), b.world).held_back;
  }
  EXPECT_TRUE(held_back);
  EXPECT_NEAR(b.engine->pose().translation().x(), 0.4 + EngineOptions{}.max_lead_m, 1e-4);
  // Backing off is never refused, and once the hand catches up the target moves again.
  EXPECT_FALSE(b.engine->step(Eigen::Vector3d(-1, 0, 0), b.world).held_back);
  b.world.X_WT = b.engine->pose();
  const double x_before = b.engine->pose().translation().x();
  EXPECT_FALSE(b.engine->step(Eigen::Vector3d(1, 0, 0), b.world).held_back);
  EXPECT_GT(b.engine->pose().translation().x(), x_before);
}

TEST(SctEngine, AHandPushingHardOnSomethingIsNotPushedFurther) {
  BlockedHand b = blocked_hand();
  for (int i = 0; i < 50; ++i) (void)b.engine->step(Eigen::Vector3d(1, 0, 0), b.world);
  const double x_contact = b.engine->pose().translation().x();  // 5 mm ahead, under 40 N
  EXPECT_NEAR(x_contact, 0.405, 1e-9);
  b.world.contact_force_W = Eigen::Vector3d(-45.0, 0, 0);  // the obstacle pushes back
  EXPECT_TRUE(b.engine->step(Eigen::Vector3d(1, 0, 0), b.world).held_back);
  EXPECT_EQ(b.engine->pose().translation().x(), x_contact);
  EXPECT_FALSE(b.engine->step(Eigen::Vector3d(-1, 0, 0), b.world).held_back);
  EXPECT_LT(b.engine->pose().translation().x(), x_contact);
}

TEST(SctEngine, AutoMotionSilencesTheUserUntilTheGoalPose) {
  State a = state("approach", {translate(0, kX, 0.2)});
  Transition go;
  go.to = "lift";
  go.metric.kind = MetricKind::kTime;
  go.when = Comparison::kAbove;
  go.threshold = 0.0;
  a.transitions = {go};
  State lift = state("lift", {translate(0, kX, 0.2)});
  AutoMotion m;
  m.target = "tcp";  // relative to where the hand is when the state starts...
  m.target = "mug";
  m.X_target_goal = at(0, 0, 0.2);
  m.orientation = false;
  m.speed_m_s = 0.1;
  lift.auto_motion = m;
  lift.on_enter_gripper = GripperAction::kClose;
  Template t;
  t.name = "auto";
  t.objects = {"mug"};
  t.states = {a, lift};
  t.initial = "approach";
  t.goal = "lift";
  Fixture f = make(t);
  const auto first = f.engine->step(Eigen::Vector3d::Zero(), f.world);
  ASSERT_TRUE(first.entered);
  EXPECT_EQ(first.gripper, GripperAction::kClose);
  int ticks = 0;
  while (f.engine->silenced() && ticks < 20000) {
    const auto r = f.engine->step(Eigen::Vector3d(1, 0, 0), f.world);  // ignored
    ASSERT_LE((r.X_WT_target.translation() - f.engine->pose().translation()).norm(), 1e-12);
    ++ticks;
  }
  EXPECT_NEAR((f.engine->pose().translation() - Eigen::Vector3d(0.6, 0, 0.2)).norm(), 0.0, 1e-12);
  // 0.224 m at 0.1 m/s
  EXPECT_NEAR(ticks, std::sqrt(0.2 * 0.2 + 0.1 * 0.1) / 0.1 / 0.001, 2.0);
}

TEST(SctEngine, PlanIsTheShortestTransitionSequenceToTheGoal) {
  Fixture f = make(two_states());
  const auto plan = f.engine->plan(0);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0], (std::pair<int, int>{0, 0}));
  EXPECT_EQ(plan[1], (std::pair<int, int>{1, 1}));
  EXPECT_TRUE(f.engine->plan(2).empty());     // at the goal already
  EXPECT_TRUE(f.engine->plan(2, 0).empty());  // "done" has no way out
}

TEST(SctEngine, ATemplateObjectMissingFromTheSceneIsNamed) {
  Template t = two_states();
  t.objects = {"teapot"};
  auto e = SctEngine::create(t, {"mug", "bottle"});
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(e.error().message,
              ::testing::HasSubstr("the scene has no object 'teapot' (it has: mug, bottle)"));
}

}  // namespace
}  // namespace scs::sct
