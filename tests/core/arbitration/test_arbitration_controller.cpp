// The reach-and-grasp task on the control loop (ArbitrationController): one press moves the
// hand one step, a press during a step is queued and answers fast, no press means no
// motion, grasping the goal ends the trial, and the goal order follows the seed.
#include <gtest/gtest.h>

#include <memory>

#include "core/arbitration/arbitration_controller.h"
#include "core/robot/robot_registry.h"
#include "support/scenes.h"

namespace scs {
namespace {

std::unique_ptr<ControlLoop> make_loop() {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, test::table_scene());
  if (!loop.ok()) throw std::runtime_error(loop.error().str());
  return std::move(loop.value());
}

std::unique_ptr<ArbitrationController> make_controller(const ControlLoop& loop,
                                                       arb::ArbitrationMethod method,
                                                       int first_trial = 0) {
  ArbitrationControllerOptions options;
  options.method = method;
  options.first_trial = first_trial;
  auto made = ArbitrationController::create(loop, arb::ArbitrationSettings{}, options, nullptr);
  if (!made.ok()) throw std::runtime_error(made.error().str());
  return std::move(made.value());
}

InputCommand press(DiscreteAction a) {
  InputCommand in;
  in.discrete_pressed = a;
  in.discrete_held.set(static_cast<std::size_t>(a));
  return in;
}

// Ticks with no input until the controller waits again (or `max_s` passes).
void run_until_waiting(ArbitrationController& c, ControlLoop& loop, double max_s = 3.0) {
  const double t_end = loop.sim().time_s() + max_s;
  do {
    loop.tick(c.next_command(InputCommand{}, loop));
  } while (c.phase() != ArbitrationController::Phase::kWaiting && loop.sim().time_s() < t_end);
}

TEST(ArbitrationController, WithoutAPressTheRobotDoesNotMove) {
  auto loop = make_loop();
  auto c = make_controller(*loop, arb::ArbitrationMethod::kAdaptive);
  const Eigen::Vector3d p_0 = loop->tcp_pose().translation();
  for (int i = 0; i < 2000; ++i) {
    const Command cmd = c->next_command(InputCommand{}, *loop);
    ASSERT_TRUE(cmd.is_zero()) << "tick " << i;
    ASSERT_EQ(cmd.gripper, GripperCommand::kNone);
    loop->tick(cmd);
  }
  EXPECT_LT((loop->tcp_pose().translation() - p_0).norm(), 1e-4);
  EXPECT_TRUE(c->steps().empty());
}

TEST(ArbitrationController, APressMovesTheHandOneStepAndTheRobotGetsThere) {
  auto loop = make_loop();
  auto c = make_controller(*loop, arb::ArbitrationMethod::kDirect);
  for (int i = 0; i < 300; ++i) loop->tick(c->next_command(InputCommand{}, *loop));
  const Eigen::Vector3d s_0 = c->state_W();
  loop->tick(c->next_command(press(DiscreteAction::kMinusZ), *loop));
  ASSERT_EQ(c->phase(), ArbitrationController::Phase::kMoving);
  ASSERT_EQ(c->steps().size(), 1u);
  EXPECT_NEAR(c->steps()[0].tau_s, 0.3, 0.002) << "tau runs from the arrival at s_t";
  EXPECT_EQ(c->steps()[0].result.e_x, 0.75) << "0.3 s is slow; down towards the cubes is right";
  run_until_waiting(*c, *loop);
  ASSERT_EQ(c->phase(), ArbitrationController::Phase::kWaiting);
  EXPECT_TRUE(c->state_W().isApprox(s_0 + Eigen::Vector3d(0, 0, -0.02)));
  EXPECT_LT((loop->tcp_pose().translation() - c->state_W()).norm(), 0.003);
  EXPECT_EQ(c->trial().steps, 1);
  EXPECT_EQ(c->trial().trajectory_W.size(), 2u);
}

TEST(ArbitrationController, APressDuringAStepIsQueuedAndAnswersFast) {
  auto loop = make_loop();
  auto c = make_controller(*loop, arb::ArbitrationMethod::kAdaptive);
  loop->tick(c->next_command(press(DiscreteAction::kMinusZ), *loop));
  for (int i = 0; i < 50; ++i) loop->tick(c->next_command(InputCommand{}, *loop));
  ASSERT_EQ(c->phase(), ArbitrationController::Phase::kMoving);
  loop->tick(c->next_command(press(DiscreteAction::kMinusZ), *loop));  // while moving
  EXPECT_EQ(c->steps().size(), 1u);
  run_until_waiting(*c, *loop);  // arrives, then takes the queued press at once
  for (int i = 0; i < 5 && c->steps().size() < 2; ++i) {
    loop->tick(c->next_command(InputCommand{}, *loop));
  }
  ASSERT_EQ(c->steps().size(), 2u);
  EXPECT_EQ(c->steps()[1].tau_s, 0.0);
  // Down towards the cubes is correct; fast and correct is e_x = 1.
  EXPECT_EQ(c->steps()[1].result.e_x, 1.0);
}

// Puts the controller's goal cube between the open fingers and holds "close" until the
// controller stops waiting.
// The goal cube held between the open fingers (put back at the TCP every tick until the
// grasp registers: the fingers close at their URDF speed, 0.05 m/s on the Panda, so they
// need 0.3 s to reach a 5 cm cube, in which a cube let go in the air would fall 44 cm).
void grasp_goal(ArbitrationController& c, ControlLoop& loop) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = loop.tcp_pose().translation();
  const int goal = loop.sim().object_index(c.current_goal());
  InputCommand close;
  close.held.set(static_cast<std::size_t>(Action::kGripperClose));
  for (int i = 0; i < 1500 && c.phase() == ArbitrationController::Phase::kWaiting; ++i) {
    if (loop.sim().grasped_object() != goal) loop.sim().set_object_pose(goal, X_WO);
    const Command cmd = c.next_command(close, loop);
    ASSERT_EQ(cmd.gripper, GripperCommand::kClose);
    ASSERT_FALSE(cmd.X_WT.has_value()) << "closing the hand does not move it";
    loop.tick(cmd);
  }
}

TEST(ArbitrationController, GraspingTheGoalEndsTheTrialAndTheLastEndsTheRun) {
  auto loop = make_loop();
  auto c = make_controller(*loop, arb::ArbitrationMethod::kDirect, 1);
  EXPECT_EQ(c->current_trial(), 1);
  EXPECT_EQ(c->current_goal(), c->goal_order()[1]);
  grasp_goal(*c, *loop);
  EXPECT_EQ(loop->sim().grasped_object_name(), c->current_goal());
  EXPECT_EQ(c->phase(), ArbitrationController::Phase::kTrialDone);
  EXPECT_TRUE(c->trial().done());
  EXPECT_GT(c->trial().completion_time_s(), 0.0);
  EXPECT_EQ(c->trial().steps, 0);
  // Presses after the grasp do nothing: the next trial needs a fresh scene.
  EXPECT_TRUE(c->next_command(press(DiscreteAction::kPlusX), *loop).is_zero());
  EXPECT_TRUE(c->steps().empty());

  auto loop_2 = make_loop();
  auto last = make_controller(*loop_2, arb::ArbitrationMethod::kDirect, 3);
  grasp_goal(*last, *loop_2);
  EXPECT_EQ(last->phase(), ArbitrationController::Phase::kFinished);
}

TEST(ArbitrationController, TheGoalOrderIsAShuffleOfTheFourCubesFromTheSeed) {
  auto loop = make_loop();
  ArbitrationControllerOptions options;
  arb::ArbitrationSettings settings;
  std::vector<std::vector<std::string>> orders;
  for (std::uint64_t seed : {1u, 1u, 2u, 3u}) {
    settings.seed = seed;
    auto c = ArbitrationController::create(*loop, settings, options, nullptr).value();
    std::vector<std::string> order = c->goal_order();
    std::vector<std::string> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted,
              (std::vector<std::string>{"blue_cube", "green_cube", "red_cube", "yellow_cube"}));
    orders.push_back(order);
  }
  EXPECT_EQ(orders[0], orders[1]);
  EXPECT_TRUE(orders[0] != orders[2] || orders[0] != orders[3]);
}

TEST(ArbitrationController, AGoalMissingFromTheSceneIsAClearError) {
  auto loop = make_loop();
  ArbitrationControllerOptions options;
  options.goals = {"red_cube", "purple_cube"};
  const auto made = ArbitrationController::create(*loop, {}, options, nullptr);
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.error().str().find("goal 'purple_cube' is not in scene 'table'"),
            std::string::npos)
      << made.error().str();
  options.goals = {"red_cube"};
  options.first_trial = 1;
  const auto beyond = ArbitrationController::create(*loop, {}, options, nullptr);
  ASSERT_FALSE(beyond.ok());
  EXPECT_NE(beyond.error().str().find("trial 2 of a run of 1 goals does not exist"),
            std::string::npos);
}

}  // namespace
}  // namespace scs
