// The automaton's trials (sct-integrated-autonomy §V-B): judged from the world at the end
// of each trial, and safe from the first tick on.
#include <gtest/gtest.h>

#include <cmath>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/study/sct_trials.h"
#include "support/scenes.h"

namespace scs::study {
namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// A pick-and-place that went through every state and ended with the bottle put back,
// upright, released, after being lifted 4 cm.
SctTrialOutcome placed_bottle() {
  SctTrialOutcome o;
  o.task = TrialTask::kPickAndPlace;
  o.goal_reached = true;
  o.states_visited = {"approach", "close", "lift", "carry", "release", "away", "done"};
  o.X_WO_start = at(0.52, 0.20, 0.0);
  o.X_WO_final = at(0.525, 0.205, 0.0005);
  o.max_lift_m = 0.04;
  o.max_contact_force_N = 12.0;
  return o;
}

TEST(TrialJudge, APickAndPlaceIsJudgedFromWhereTheBottleEndsUp) {
  const SctTrialOptions options;
  EXPECT_EQ(judge_trial(placed_bottle(), options), "");

  SctTrialOutcome never_moved = placed_bottle();  // goal reached, but the bottle never rose
  never_moved.max_lift_m = 0.001;
  never_moved.X_WO_final = never_moved.X_WO_start;
  EXPECT_EQ(judge_trial(never_moved, options), "bottle never lifted");

  // Where it stands is the automaton's choice: 5 cm away, standing, is a success.
  SctTrialOutcome elsewhere = placed_bottle();
  elsewhere.X_WO_final = at(0.57, 0.20, 0.0);
  EXPECT_EQ(judge_trial(elsewhere, options), "");

  SctTrialOutcome tipped = placed_bottle();
  tipped.X_WO_final.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(judge_trial(tipped, options), "bottle not upright");

  SctTrialOutcome held = placed_bottle();
  held.grasped_object = "bottle";
  EXPECT_EQ(judge_trial(held, options), "bottle not released");

  SctTrialOutcome in_the_air = placed_bottle();
  in_the_air.X_WO_final = at(0.52, 0.20, 0.03);
  EXPECT_EQ(judge_trial(in_the_air, options), "bottle not on the table");

  SctTrialOutcome pressed = placed_bottle();
  pressed.max_contact_force_N = 45.2;
  EXPECT_EQ(judge_trial(pressed, options), "contact force 45.2 N over 40.0 N");

  SctTrialOutcome unfinished = placed_bottle();
  unfinished.goal_reached = false;
  EXPECT_EQ(judge_trial(unfinished, options), "goal not reached");
}

TEST(TrialJudge, PourAndDrawerAreJudgedFromTheirObjectsAtTheEnd) {
  const SctTrialOptions options;
  SctTrialOutcome pour;
  pour.task = TrialTask::kPour;
  pour.goal_reached = true;
  pour.states_visited = {"approach", "close",      "lift",    "lifted", "translate",
                         "tilt",     "rotate_tip", "retreat", "done"};
  pour.grasped_object = "bottle";
  pour.X_WO_start = pour.X_WO_final = at(0.5, -0.22, 0.0);
  EXPECT_EQ(judge_trial(pour, options), "");
  SctTrialOutcome pushed = pour;
  pushed.X_WO_final = at(0.5, -0.24, 0.0);
  EXPECT_EQ(judge_trial(pushed, options), "mug pushed");
  SctTrialOutcome dry = pour;
  dry.states_visited = {"approach", "close", "lift", "lifted", "translate", "tilt", "done"};
  EXPECT_EQ(judge_trial(dry, options), "never poured");

  SctTrialOutcome drawer;
  drawer.task = TrialTask::kDrawer;
  drawer.goal_reached = true;
  drawer.X_WO_start = at(0.61, 0.0, 0.3);
  drawer.X_WO_final = at(0.50, 0.0, 0.3);
  EXPECT_EQ(judge_trial(drawer, options), "");
  drawer.X_WO_final = at(0.56, 0.0, 0.3);
  EXPECT_EQ(judge_trial(drawer, options), "drawer opened only 0.050000 m");
}

// Pour trial 3 of seed 1 in the far, low start box (next to the shelf): the automaton's
// first motion, the hand turning towards the bottle while the null-space posture pull
// swung the shoulder at full joint speed, pressed the wrist into the shelf with 1.1 kN.
// Every tick's joint command stays within the joints' speed limits, and the force on the
// hand stays under 40 N.
TEST(TrialSafety, ThePourTrialThatPressedTheWristIntoTheShelfStaysWithinTheLimits) {
  const Expected<Robot> robot = load_robot(*RobotRegistry::builtin().find("panda"));
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  SctTrialOptions options;
  options.task = TrialTask::kPour;
  options.seed = 1;
  options.first_trial = 3;
  options.trials = 1;
  options.timeout_s = 2.0;
  options.start_box_W =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.40, 0.10, 0.22), Eigen::Vector3d(0.68, 0.40, 0.45));
  Eigen::VectorXd q_last;
  double max_speed_ratio = 0.0, max_actual_ratio = 0.0;
  const TrialTickObserver observe = [&](int, const ControlLoop& loop, const SampleRecord& r) {
    const Eigen::VectorXd& v = loop.joint_speed_limit();
    for (Eigen::Index k = 0; k < 7; ++k) {
      if (q_last.size() > 0) {
        max_speed_ratio = std::max(max_speed_ratio,
                                   std::abs(r.q_target[k] - q_last[k]) / loop.sim().dt_s() / v[k]);
      }
      max_actual_ratio = std::max(max_actual_ratio, std::abs(r.qd[k]) / v[k]);
    }
    q_last = r.q_target;
  };
  const Expected<SctTrialsReport> report =
      run_trials(*robot, test::table_scene(), options, {}, observe);
  ASSERT_TRUE(report.ok()) << report.error().str();
  ASSERT_EQ(report->rows.size(), 1u);
  const SctTrialResult& row = report->rows[0];
  // The start of the old report: the same draw, next to the shelf.
  EXPECT_NEAR(row.p_WT_start.x(), 0.565, 5e-4);
  EXPECT_NEAR(row.p_WT_start.y(), 0.334, 5e-4);
  EXPECT_NEAR(row.p_WT_start.z(), 0.271, 5e-4);
  EXPECT_LE(max_speed_ratio, 1.0 + 1e-12) << "the joint command within the speed limits";
  EXPECT_LT(max_actual_ratio, 1.2) << "nor flung faster by a contact";
  EXPECT_LT(row.max_contact_force_N, 40.0);
}

}  // namespace
}  // namespace scs::study
