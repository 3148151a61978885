#include "core/study/dof_study.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "core/adaptive_dof/adaptive_dof_controller.h"
#include "core/control/control_loop.h"
#include "core/study/dof_scripted_user.h"
#include "core/study/task_judge.h"

namespace scs::study {

namespace {

using adof::Motion;

constexpr double kAboveObject_m = 0.12;      // the user's approach height over an object
constexpr double kLift_m = 0.15;             // and how high it lifts it
constexpr double kRimClearance_m = 0.04;     // the held object's bottom over the basket's rim
constexpr double kFloorClearance_m = 0.015;  // ... and over its floor, where it lets go
constexpr double kHandClearance_m = 0.06;    // a spot this far from the basket's walls
constexpr double kGripHold_s = 0.5;          // a grasp (release) counts after this long
// Over an object the user lines the hand up this closely before going down to it, and on
// the way down it stops to line up again once it is off by more: the Jaco's open fingers
// clear a 5 cm box by a few millimetres only. (The user stops at 1.5 times this, lines up to
// within it, and goes on; it nudges the hand by a few millimetres at least, helps_min.)
constexpr double kLineUp_m = 0.005;
// Going down onto an object the user stops where the hand comes to sit on it (it sees the
// hand touch: the Jaco's palm meets a 10 cm can's top 1.5 cm before its tool frame gets
// to the can's centre).
constexpr double kTouch_N = 3.0;
// ... and eases off until it rests on it lightly: the arm's target is a little inside the
// object by then, and the servos would press it onto the shelf with a hundred newtons.
constexpr double kResting_N = 1.0;
constexpr double kEaseOff_m = 0.01;

struct Subgoal {
  enum class Kind { kMove, kClose, kOpen } kind = Kind::kMove;
  // Where a move goes: fixed when planned, or decided on arrival at it (over the basket the
  // user looks for a free spot then, with the object in hand).
  enum class Where { kFixed, kEaseOff, kAboveSpot, kIntoSpot } where = Where::kFixed;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
  std::string what;
  double xy_tolerance_m = 0.0;  // a move is reached within this horizontally (0: reached_m)
  bool stay_lined_up = false;   // going down onto an object: see kLineUp_m
};

class ShelfSession {
 public:
  ShelfSession(Session& session, AdaptiveDofController& controller, DofScriptedUser& user,
               const DofStudyOptions& options, study::ShelfJudge& judge)
      : session_(session),
        loop_(*session.loop()),
        sim_(loop_.sim()),
        controller_(controller),
        user_(user),
        options_(options),
        judge_(judge),
        basket_index_(judge.basket_index()),
        basket_(judge.basket()),
        R_W0_(loop_.tcp_pose().linear()) {
    const double L = controller.mixture().settings().metric.rotation_length_m;
    metric_ << 1, 1, 1, L, L, L, controller.mixture().settings().metric.gripper_length_m;
  }

  // One retrieval; false when the judge ended the trial (time, physics, the experimenter).
  bool retrieve(const std::string& object);
  // Nobody touches anything for a moment (the judge's settling); then it judges.
  void settle();

  std::vector<std::string> log;

 private:
  std::vector<Subgoal> plan_for(const std::string& object);
  void resolve(Subgoal& g);
  // One tick towards g; true once g is done.
  bool step(const Subgoal& g);
  [[nodiscard]] Eigen::Vector2d free_spot_O() const;

  Session& session_;
  ControlLoop& loop_;  // the session's, never rebuilt during the task
  Simulation& sim_;
  AdaptiveDofController& controller_;
  DofScriptedUser& user_;
  const DofStudyOptions& options_;
  study::ShelfJudge& judge_;
  int basket_index_;
  study::ShelfJudge::Basket basket_;
  long long tick_ = 0;
  Eigen::Matrix3d R_W0_;  // the user keeps the hand as it was held at the start
  Motion metric_;
  double grip_since_s_ = -1.0;
  bool lining_up_ = false;
  Eigen::Vector2d spot_O_ = Eigen::Vector2d::Zero();
};

std::vector<Subgoal> ShelfSession::plan_for(const std::string& object) {
  const Eigen::Vector3d p_WO = sim_.object_pose(sim_.object_index(object)).translation();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  return {
      {Subgoal::Kind::kMove, Subgoal::Where::kFixed,
       p_WO + (kAboveObject_m + user_.height_jitter_m()) * up, "above " + object, kLineUp_m},
      {Subgoal::Kind::kMove, Subgoal::Where::kFixed, p_WO, "at " + object, 0.0, true},
      {Subgoal::Kind::kMove, Subgoal::Where::kEaseOff, {}, "resting on " + object},
      {Subgoal::Kind::kClose, Subgoal::Where::kFixed, {}, "grasp " + object},
      {Subgoal::Kind::kMove, Subgoal::Where::kFixed, p_WO + kLift_m * up, "lift " + object},
      {Subgoal::Kind::kMove, Subgoal::Where::kAboveSpot, {}, "above the basket"},
      {Subgoal::Kind::kMove, Subgoal::Where::kIntoSpot, {}, "into the basket"},
      {Subgoal::Kind::kOpen, Subgoal::Where::kFixed, {}, "release " + object},
  };
}

Eigen::Vector2d ShelfSession::free_spot_O() const {
  // Spots on a 1 cm grid the hand can reach between the walls; the one farthest from what is
  // in the basket already (ties: nearer the middle).
  std::vector<Eigen::Vector2d> others;
  const Eigen::Isometry3d X_BW = sim_.object_pose(basket_index_).inverse();
  for (int i = 0; i < sim_.object_count(); ++i) {
    if (i == basket_index_ || i == sim_.grasped_object() || sim_.scene().objects[i].is_static())
      continue;
    if (judge_.in_basket(sim_, i))
      others.push_back((X_BW * sim_.object_pose(i).translation()).head<2>());
  }
  const Eigen::Vector2d mid = 0.5 * (basket_.lo_O + basket_.hi_O);
  const Eigen::Vector2d lo = (basket_.lo_O.array() + kHandClearance_m).cwiseMin(mid.array());
  const Eigen::Vector2d hi = (basket_.hi_O.array() - kHandClearance_m).cwiseMax(mid.array());
  Eigen::Vector2d best = mid;
  double best_free = -1.0, best_mid = 0.0;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += 0.01) {
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += 0.01) {
      const Eigen::Vector2d p(x, y);
      double free = 1.0;  // metres: an empty basket is free everywhere
      for (const Eigen::Vector2d& o : others) free = std::min(free, (p - o).norm());
      const double to_mid = (p - mid).norm();
      if (free > best_free + 1e-3 || (std::abs(free - best_free) <= 1e-3 && to_mid < best_mid)) {
        best = p;
        best_free = free;
        best_mid = to_mid;
      }
    }
  }
  return best;
}

void ShelfSession::resolve(Subgoal& g) {
  if (g.where == Subgoal::Where::kFixed) return;
  if (g.where == Subgoal::Where::kEaseOff) {
    g.p_WT = loop_.tcp_pose().translation() + Eigen::Vector3d(0, 0, kEaseOff_m);
    return;
  }
  const Eigen::Isometry3d X_WB = sim_.object_pose(basket_index_);
  if (g.where == Subgoal::Where::kAboveSpot) spot_O_ = free_spot_O();
  // How far the held object hangs below the hand (the hand alone if it slipped).
  const int held = sim_.grasped_object();
  const double tcp_z = loop_.tcp_pose().translation().z();
  const double hang_m = held < 0 ? 0.0
                                 : tcp_z - study::lowest_point_z_W(sim_.scene().objects[held],
                                                                   sim_.object_pose(held));
  const double z_O = g.where == Subgoal::Where::kAboveSpot
                         ? basket_.rim_z_O + kRimClearance_m + hang_m
                         : basket_.floor_z_O + kFloorClearance_m + hang_m;
  g.p_WT = X_WB * Eigen::Vector3d(spot_O_.x(), spot_O_.y(), z_O);
  if (g.where == Subgoal::Where::kAboveSpot) g.p_WT.z() += user_.height_jitter_m();
}

bool ShelfSession::step(const Subgoal& g) {
  const double t = sim_.time_s();
  const Eigen::Isometry3d X_WT = loop_.tcp_pose();
  const Eigen::Matrix3d R_EW = X_WT.linear().transpose();
  const double speed = controller_.options().speed_m_s;
  // The wanted motion, in E and in the controller's units (u = twist / speed), and what is
  // left to do (the error, same units: metres, radians, gripper travel).
  Motion u_wanted = Motion::Zero(), left = Motion::Zero();
  if (g.kind == Subgoal::Kind::kMove) {
    Eigen::Vector3d e_W = g.p_WT - X_WT.translation();
    const double xy_m = g.xy_tolerance_m > 0.0 ? g.xy_tolerance_m : options_.reached_m;
    if (e_W.head<2>().norm() < xy_m && e_W.norm() < options_.reached_m) return true;
    if (g.stay_lined_up && sim_.contact_force_W().norm() > kTouch_N) return true;
    if (g.where == Subgoal::Where::kEaseOff && sim_.contact_force_W().norm() < kResting_N) {
      return true;
    }
    if (g.stay_lined_up) {
      const double off_m = e_W.head<2>().norm();
      lining_up_ = off_m > (lining_up_ ? 1.0 : 1.5) * kLineUp_m;
      if (lining_up_) e_W.z() = 0.0;  // first back over it, then on down
    }
    Eigen::Vector3d v_W = 2.0 * e_W;
    if (v_W.norm() > speed) v_W *= speed / v_W.norm();
    const Eigen::AngleAxisd tilt(R_W0_ * X_WT.linear().transpose());
    const Eigen::Vector3d r_W = tilt.angle() * tilt.axis();
    u_wanted.head<3>() = R_EW * v_W / speed;
    u_wanted.segment<3>(3) = R_EW * (0.5 * r_W) / speed;
    left.head<3>() = R_EW * e_W;
    left.segment<3>(3) = R_EW * r_W;
  } else {
    const bool closing = g.kind == Subgoal::Kind::kClose;
    const bool there = closing ? sim_.grasped_object() >= 0 : sim_.grasped_object() < 0;
    if (there && grip_since_s_ < 0.0) grip_since_s_ = t;
    if (!there) grip_since_s_ = -1.0;
    if (there && t - grip_since_s_ > kGripHold_s) return true;
    u_wanted[adof::kGripper] = closing ? 1.0 : -1.0;
    left[adof::kGripper] = there ? 0.0 : (closing ? 0.05 : -0.05);
  }
  const adof::DofCommand user_cmd =
      user_.act(t, controller_.modes(), u_wanted, left, R_EW * Eigen::Vector3d::UnitZ());
  controller_.set_command_override(user_cmd);
  if (options_.on_user_command) options_.on_user_command(&user_cmd);
  const Command cmd = controller_.next_command(tick_, t, loop_);
  const SampleRecord sample = session_.tick_with(cmd);
  ++tick_;
  if (options_.on_tick) options_.on_tick(sample, loop_, controller_);
  const bool stop = options_.stop && options_.stop();
  judge_.observe({sample, loop_, cmd, t, stop}, {controller_.counters(), g.what});
  return false;
}

bool ShelfSession::retrieve(const std::string& object) {
  std::vector<Subgoal> plan = plan_for(object);
  for (Subgoal& g : plan) {
    resolve(g);
    grip_since_s_ = -1.0;
    lining_up_ = false;
    while (!step(g)) {
      if (judge_.verdict()) return false;
    }
    std::ostringstream line;
    line << sim_.time_s() << " s: " << g.what;
    log.push_back(line.str());
  }
  return true;
}

void ShelfSession::settle() {
  while (!judge_.verdict()) {
    if (options_.on_user_command) options_.on_user_command(nullptr);
    const Command none;
    const double t = sim_.time_s();
    const SampleRecord sample = session_.tick_with(none);
    if (options_.on_tick) options_.on_tick(sample, loop_, controller_);
    const bool stop = options_.stop && options_.stop();
    judge_.observe({sample, loop_, none, t, stop}, {controller_.counters(), "settling"});
  }
}

}  // namespace

adof::DofModeCounters sum_counters(const adof::DofModeCounters& a, const adof::DofModeCounters& b) {
  adof::DofModeCounters s = a;
  s.mode_switches += b.mode_switches;
  s.selection_gestures += b.selection_gestures;
  s.mode_changes += b.mode_changes;
  s.accepts += b.accepts;
  s.time_s += b.time_s;
  s.time_adaptive_s += b.time_adaptive_s;
  s.time_cardinal_s.resize(std::max(a.time_cardinal_s.size(), b.time_cardinal_s.size()), 0.0);
  for (std::size_t i = 0; i < b.time_cardinal_s.size(); ++i) {
    s.time_cardinal_s[i] += b.time_cardinal_s[i];
  }
  return s;
}

Expected<DofStudyResult> run_dof_study(const Robot& robot, const Scene& scene,
                                       const DofStudyOptions& options) {
  SessionOptions headless;
  headless.driving = SessionOptions::Driving::kHeadless;
  Session session(std::make_shared<InputPipeline>(), headless);
  if (Expected<void> ok = session.set_scene(scene, scene.name); !ok) return ok.error();
  if (Expected<void> ok = session.set_robot(robot, robot.spec.id); !ok) return ok.error();
  const SchemeKind kind = options.scheme == adof::DofScheme::kAdaptive ? SchemeKind::kAdaptiveDof
                                                                       : SchemeKind::kClassicModes;
  if (Expected<void> ok = session.start_trial({kind, "", {}}); !ok) return ok.error();
  return run_dof_study(session, options);
}

Expected<DofStudyResult> run_dof_study(Session& session, const DofStudyOptions& options) {
  const Scene& scene = *session.scene();
  for (const std::string& name : options.objects) {
    if (scene.find(name) == nullptr) {
      return Diagnostic{"", 0, 0, "scene '" + scene.name + "' has no object '" + name + "'", ""};
    }
  }
  if (scene.find(options.basket) == nullptr) {
    return Diagnostic{"", 0, 0, "scene '" + scene.name + "' has no '" + options.basket + "'", ""};
  }
  if (!session.trial().dof) {
    return Diagnostic{"", 0, 0, "the session runs no classic or adaptive DoF trial", ""};
  }
  ControlLoop& loop = *session.loop();
  AdaptiveDofController& controller = *session.trial().dof;
  const adof::AdaptiveDofSettings& settings = controller.mixture().settings();
  Motion metric;
  metric << 1, 1, 1, settings.metric.rotation_length_m, settings.metric.rotation_length_m,
      settings.metric.rotation_length_m, settings.metric.gripper_length_m;
  DofScriptedUser user(draw_dof_user(options.user_seed, options.participant), metric,
                       options.user_seed);
  study::ShelfJudge judge(loop.sim(), options.objects, options.basket, options.timeout_s);
  ShelfSession shelf(session, controller, user, options, judge);
  for (std::size_t k = 0; k < options.objects.size(); ++k) {
    if (k > 0) {
      // The experimenter puts the robot back at its start pose (the hand is open).
      session.put_arm_home();
      if (options.on_arm_reset) options.on_arm_reset();
    }
    if (!shelf.retrieve(options.objects[k])) break;
    judge.retrieved();
  }
  shelf.settle();
  DofStudyResult result = judge.result();
  result.log = shelf.log;
  return result;
}

}  // namespace scs::study
