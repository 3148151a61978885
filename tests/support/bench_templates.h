#pragma once
// The pour-like state the SCT and automaton benchmarks time: the bottle's tip is
// controlled, x1 x2 rotate it about its tip, x3 lifts it; a max tilt, a cone above the
// mug and a workspace box hold; it leaves to `next` once the bottle is tilted past 100 deg.
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "core/sct/sct_engine.h"
#include "core/sct/sct_template.h"

namespace scs::sct::bench {

constexpr double kPi = 3.14159265358979323846;

inline Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// One state "rotate tip" (next = itself: no goal beyond it) or two with a goal "poured".
inline Template pour_like(bool with_goal_state) {
  Template t;
  t.name = "bench";
  t.objects = {"mug", "bottle"};
  t.frames = {{"tip", "bottle", at(0, 0, 0.24), 0}, {"rim", "mug", at(0, 0, 0.1), 0}};
  State s;
  s.name = "rotate tip";
  s.mapping.controlled = "tip";
  AxisMapping a;
  a.input = 0;
  a.kind = MotionKind::kRotate;
  a.axis = Eigen::Vector3d::UnitX();
  a.gain = 0.5;
  s.mapping.axes.push_back(a);
  a.input = 1;
  a.axis = Eigen::Vector3d::UnitY();
  s.mapping.axes.push_back(a);
  a.input = 2;
  a.kind = MotionKind::kTranslate;
  a.axis = Eigen::Vector3d::UnitZ();
  a.gain = 0.05;
  s.mapping.axes.push_back(a);
  s.constraints.push_back(
      {"max tilt", MaxTilt{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), 120 * kPi / 180}});
  s.constraints.push_back({"above mug", Cone{"rim", Eigen::Vector3d::UnitZ(), 40 * kPi / 180}});
  s.constraints.push_back(
      {"workspace", Box{"world", Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(1, 0.5, 1)}});
  Transition tr;
  tr.to = with_goal_state ? "poured" : s.name;
  tr.metric.kind = MetricKind::kAngle;
  tr.metric.a = "bottle";
  tr.metric.b = "world";
  tr.when = Comparison::kAbove;
  tr.threshold = 100 * kPi / 180;
  s.transitions = {tr};
  t.states = {s};
  t.initial = t.goal = s.name;
  if (with_goal_state) {
    State done;
    done.name = "poured";
    t.states.push_back(done);
    t.goal = done.name;
  }
  return t;
}

// An engine on `t` with the mug at (0.6, 0, 0) and the bottle 0.2 m above it in the hand,
// after the step that fixes the grasp offset: where every pour benchmark starts.
struct HeldBottle {
  std::unique_ptr<SctEngine> engine;
  WorldState world;
};
inline HeldBottle holding_the_bottle(const Template& t, const EngineOptions& options = {}) {
  HeldBottle h{SctEngine::create(t, {"mug", "bottle"}, options).value(), {}};
  h.world.X_WO = {at(0.6, 0, 0), at(0.6, 0, 0.2)};
  h.world.X_WT = at(0.6, 0, 0.3);
  h.world.grasped_object = "bottle";
  h.engine->reset(h.world);
  (void)h.engine->step(Eigen::Vector3d::Zero(), h.world);  // the grasp offset
  return h;
}

}  // namespace scs::sct::bench
