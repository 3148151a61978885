// The reach-and-grasp task as the GUI's command source (core/control/arbitration_command_
// source.h): a real control loop (Panda, table scene), the keyboard bindings, keys pressed
// as a participant would. What the participant notices: nothing moves without a key, a key
// moves the hand one step, the method switch applies to the next step, a wrong scene says
// what is missing, a grasped goal ends its trial.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <thread>

#include "core/arbitration/arbitration_command_source.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/arbitration/reach_agent.h"
#include "core/control/control_loop.h"
#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/keyboard_keys.h"
#include "support/scenes.h"

namespace scs {
namespace {

using arb::ArbitrationMethod;

std::string key_of(DiscreteAction a) { return test::keyboard_key_of(a); }

struct Rig {
  std::unique_ptr<ControlLoop> loop;
  std::shared_ptr<KeyboardState> keyboard = std::make_shared<KeyboardState>();
  std::shared_ptr<InputPipeline> pipeline = std::make_shared<InputPipeline>();
  arb::ArbitrationSettings settings = arb::load_shipped_arbitration_settings().value();
  std::unique_ptr<ArbitrationCommandSource> source;
  std::int64_t tick = 0;
  Command last;

  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  const Scene* scene = nullptr;

  explicit Rig(ArbitrationMethod method, const Scene& s = test::table_scene()) : scene(&s) {
    if (spec == nullptr) throw std::runtime_error("no panda");
    loop = ControlLoop::create(*spec, s).value();
    pipeline->add_source(keyboard);
    pipeline->set_bindings({resolve_bindings("keyboard").value()});
    source = std::make_unique<ArbitrationCommandSource>(pipeline, settings, method);
  }
  // What the runner's reset does: a fresh scene, t = 0.
  void reset() { loop = ControlLoop::create(*spec, *scene).value(); }
  void step() {
    last = source->next_command(tick++, loop->sim().time_s(), *loop);
    loop->tick(last);
  }
  void run(double seconds) {
    const auto n = static_cast<int>(seconds / loop->sim().dt_s() + 0.5);
    for (int i = 0; i < n; ++i) step();
  }
  // A key down for one tick, then up: one press.
  void tap(const std::string& key) {
    keyboard->set_key(key, true);
    step();
    keyboard->set_key(key, false);
    step();
  }
  // Ticks until the hand waits for the next key (the step is over), at most `seconds`.
  bool run_until_waiting(double seconds = 3.0) {
    const auto n = static_cast<int>(seconds / loop->sim().dt_s());
    for (int i = 0; i < n; ++i) {
      step();
      if (source->status().phase == ArbitrationController::Phase::kWaiting) return true;
    }
    return false;
  }
  [[nodiscard]] Eigen::Vector3d p_WT() const { return loop->tcp_pose().translation(); }
  [[nodiscard]] Eigen::Vector3d goal_W(const std::string& name) const {
    return loop->sim().object_pose(loop->sim().object_index(name)).translation();
  }
};

TEST(ArbitrationCommandSource, WithoutAKeyTheCommandIsZeroAndTheHandStaysStill) {
  Rig rig(ArbitrationMethod::kAdaptive);
  rig.step();
  const Eigen::Vector3d p_0 = rig.p_WT();
  double max_drift = 0.0;
  for (int i = 0; i < 3000; ++i) {
    rig.step();
    ASSERT_TRUE(rig.last.is_zero()) << "tick " << i << ": no key, no motion (safety rule)";
    ASSERT_EQ(rig.last.gripper, GripperCommand::kNone) << "tick " << i;
    max_drift = std::max(max_drift, (rig.p_WT() - p_0).norm());
  }
  EXPECT_LT(max_drift, 1e-3) << "3 s without a key";

  const ArbitrationStatus s = rig.source->status();
  ASSERT_TRUE(s.running) << s.error;
  EXPECT_TRUE(s.error.empty());
  EXPECT_EQ(s.phase, ArbitrationController::Phase::kWaiting);
  EXPECT_EQ(s.method, ArbitrationMethod::kAdaptive);
  ASSERT_EQ(s.goal_order.size(), 4u) << "the four coloured cubes";
  EXPECT_EQ(s.trial, 0);
  EXPECT_EQ(s.goal, s.goal_order[0]);
  EXPECT_EQ(s.seed, rig.settings.seed) << "the goal order's seed is recorded";
  EXPECT_EQ(s.agent, "greedy");
  EXPECT_FALSE(s.last_step.has_value());
  EXPECT_TRUE(s.series.empty());
  EXPECT_TRUE(s.finished.empty());
  EXPECT_GT(s.goal_rgba.head<3>().maxCoeff() - s.goal_rgba.head<3>().minCoeff(), 0.4)
      << "the goal's colour comes from the scene (a coloured cube, not the default grey)";
}

TEST(ArbitrationCommandSource, APlusXPressMovesTheHandOneStepUnderDirectTeleoperation) {
  Rig rig(ArbitrationMethod::kDirect);
  rig.run(0.2);
  const Eigen::Vector3d p_0 = rig.p_WT();
  rig.tap("W");  // +x
  ASSERT_TRUE(rig.run_until_waiting());
  rig.run(0.2);
  const Eigen::Vector3d d = rig.p_WT() - p_0;
  const double step_m = rig.settings.task.step_m;
  ASSERT_EQ(step_m, 0.02);
  EXPECT_NEAR(d.x(), step_m, 0.003) << "one step along +x: " << d.transpose();
  EXPECT_NEAR(d.y(), 0.0, 0.003);
  EXPECT_NEAR(d.z(), 0.0, 0.003);

  const ArbitrationStatus s = rig.source->status();
  ASSERT_TRUE(s.last_step.has_value());
  EXPECT_EQ(s.last_step->a_H, DiscreteAction::kPlusX);
  EXPECT_EQ(s.last_step->beta, 1.0) << "direct teleoperation: the user's action alone";
  EXPECT_EQ(s.last_step->method, ArbitrationMethod::kDirect);
  ASSERT_EQ(s.series.size(), 1u);
  EXPECT_EQ(s.series[0].step, 1);
  EXPECT_EQ(s.series[0].beta, 1.0);

  rig.run(1.0);  // and then it stays there
  EXPECT_LT((rig.p_WT() - p_0 - d).norm(), 1e-3);
}

TEST(ArbitrationCommandSource, TheMethodSetFromAnotherThreadAppliesToTheNextStep) {
  Rig rig(ArbitrationMethod::kDirect);
  rig.run(0.1);
  // Up is wrong for every goal (the cubes lie on the table, below the hand).
  rig.tap("R");
  ASSERT_TRUE(rig.run_until_waiting());
  ArbitrationStatus s = rig.source->status();
  ASSERT_TRUE(s.last_step.has_value());
  EXPECT_FALSE(s.last_step->correct);
  EXPECT_EQ(s.last_step->beta, 1.0) << "direct: even a wrong action is the user's";

  std::thread gui([&] { rig.source->set_method(ArbitrationMethod::kDiscretized); });
  gui.join();
  EXPECT_EQ(rig.source->status().method, ArbitrationMethod::kDiscretized)
      << "the status shows the method of the next step at once";
  rig.run(0.2);
  EXPECT_EQ(rig.source->status().last_step->step, 1) << "no step without a key";
  rig.tap("R");
  ASSERT_TRUE(rig.run_until_waiting());
  s = rig.source->status();
  ASSERT_TRUE(s.last_step.has_value());
  EXPECT_EQ(s.last_step->step, 2);
  EXPECT_EQ(s.last_step->method, ArbitrationMethod::kDiscretized);
  EXPECT_EQ(s.last_step->beta, 0.0) << "discretized: a wrong action hands over to the agent";
  ASSERT_EQ(s.series.size(), 2u);
  EXPECT_EQ(s.series[0].method, ArbitrationMethod::kDirect) << "the first step keeps its method";
  EXPECT_EQ(s.series[1].method, ArbitrationMethod::kDiscretized);
}

TEST(ArbitrationCommandSource, ASceneWithoutTheCubesSaysWhichGoalIsMissingAndHoldsStill) {
  const Scene shelf = load_scene_by_name("shelf").value();
  ASSERT_EQ(shelf.find("red_cube"), nullptr) << "the test needs a scene without the cubes";
  Rig rig(ArbitrationMethod::kAdaptive, shelf);
  rig.keyboard->set_key("W", true);
  for (int i = 0; i < 200; ++i) {
    rig.step();
    ASSERT_TRUE(rig.last.is_zero()) << "no controller, no motion";
  }
  const ArbitrationStatus s = rig.source->status();
  EXPECT_FALSE(s.running);
  EXPECT_NE(s.error.find("is not in"), std::string::npos) << s.error;
  const ArbitrationControllerOptions defaults;
  EXPECT_TRUE(std::any_of(
      defaults.goals.begin(), defaults.goals.end(),
      [&](const std::string& g) { return s.error.find("'" + g + "'") != std::string::npos; }))
      << "names the missing goal: " << s.error;
}

TEST(ArbitrationCommandSource, GraspingTheGoalFinishesTheTrialAndOpeningStartsTheNext) {
  Rig rig(ArbitrationMethod::kAdaptive);
  rig.run(0.1);
  const ArbitrationStatus first = rig.source->status();
  ASSERT_TRUE(first.running) << first.error;
  const std::string goal = first.goal;
  const arb::GreedyReachAgent user(arb::ReachTask(rig.settings.task));
  // An expert: the right key at once, until the hand is at the goal.
  int presses = 0;
  while (!rig.source->status().goal_reached) {
    ASSERT_LT(presses, 80) << "the goal should be reached within 80 steps";
    rig.tap(key_of(user.act(rig.p_WT(), rig.goal_W(goal))));
    ++presses;
    ASSERT_TRUE(rig.run_until_waiting());
  }
  rig.keyboard->set_key("C", true);  // close the gripper
  for (int i = 0; i < 3000 && rig.source->status().finished.empty(); ++i) rig.step();
  rig.keyboard->set_key("C", false);
  ArbitrationStatus s = rig.source->status();
  ASSERT_EQ(s.finished.size(), 1u) << "the goal in the hand ends the trial";
  EXPECT_EQ(s.finished[0].goal, goal);
  EXPECT_TRUE(s.finished[0].done);
  EXPECT_EQ(s.finished[0].steps, presses);
  EXPECT_GT(s.finished[0].completion_time_s, 0.0);
  EXPECT_EQ(s.series_trial, 0) << "the finished trial's steps stay on the plot";
  ASSERT_EQ(static_cast<int>(s.series.size()), presses);
  // Intervention two ways (Fig. 7): the share of the plotted steps with beta != 1, and the
  // robot's authority, the mean of 1 - beta; an expert who is right and fast keeps most of
  // the control.
  const auto intervened =
      std::count_if(s.series.begin(), s.series.end(),
                    [](const ArbitrationSeriesPoint& p) { return p.beta != 1.0; });
  double authority = 0.0;
  for (const ArbitrationSeriesPoint& p : s.series) authority += 1.0 - p.beta;
  EXPECT_DOUBLE_EQ(s.finished[0].intervention_share,
                   static_cast<double>(intervened) / static_cast<double>(presses));
  EXPECT_NEAR(s.finished[0].robot_authority, authority / presses, 1e-12);
  EXPECT_LT(s.finished[0].intervention_share, 0.25);
  EXPECT_LE(s.finished[0].robot_authority, s.finished[0].intervention_share)
      << "1 - beta is at most 1 on each intervened step";
  // Algorithm 1: the first press came 0.1 s after the trial began, slow (tau >= 0.1 s):
  // medium; every later one right on arrival: high.
  EXPECT_EQ(s.series[0].e_x, rig.settings.expertise.medium);
  for (std::size_t i = 1; i < s.series.size(); ++i) {
    EXPECT_EQ(s.series[i].e_x, rig.settings.expertise.high) << "step " << s.series[i].step;
  }
  EXPECT_EQ(s.phase, ArbitrationController::Phase::kTrialDone);
  EXPECT_TRUE(s.trial_done);
  EXPECT_EQ(s.trial, 0);
  EXPECT_FALSE(rig.source->take_next_trial_request()) << "not before the user lets go";

  // Opening the gripper asks for the next trial's fresh scene, once.
  rig.tap("O");
  EXPECT_TRUE(rig.source->take_next_trial_request());
  EXPECT_FALSE(rig.source->take_next_trial_request());
  rig.reset();
  rig.step();
  s = rig.source->status();
  ASSERT_TRUE(s.running) << s.error;
  EXPECT_EQ(s.phase, ArbitrationController::Phase::kWaiting);
  EXPECT_EQ(s.trial, 1);
  EXPECT_EQ(s.goal, s.goal_order[1]);
  EXPECT_FALSE(s.trial_done);
  ASSERT_EQ(s.finished.size(), 1u) << "the finished trial is kept across the reset";
  EXPECT_EQ(s.finished[0].goal, goal);
  EXPECT_FALSE(s.last_step.has_value());
  EXPECT_EQ(s.series_trial, 0) << "trial 1's steps stay plotted until trial 2's first step";
  EXPECT_EQ(static_cast<int>(s.series.size()), presses);

  rig.run(0.05);
  rig.tap("R");
  ASSERT_TRUE(rig.run_until_waiting());
  s = rig.source->status();
  EXPECT_EQ(s.series_trial, 1);
  ASSERT_EQ(s.series.size(), 1u);
  // A reset in the middle of a trial starts that trial again, its steps dropped.
  rig.reset();
  rig.step();
  s = rig.source->status();
  EXPECT_EQ(s.trial, 1);
  EXPECT_FALSE(s.last_step.has_value());
  EXPECT_EQ(s.finished.size(), 1u);
}

}  // namespace
}  // namespace scs
