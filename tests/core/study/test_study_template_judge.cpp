// The template task's judge in a study trial: an object the hand never held that was pushed
// or tipped fails the trial, whatever the template's state says.
#include <gtest/gtest.h>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/study/condition_trial.h"

namespace scs::study {
namespace {

TEST(StudyTemplateJudge, AnObjectTheHandDidNotHoldMustStayPutAndUpright) {
  const Expected<Robot> robot = resolve_robot("panda");
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  const Expected<Scene> scene = load_scene_by_name("table");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  auto loop = ControlLoop::create(robot->model, robot->spec, *scene);
  ASSERT_TRUE(loop.ok()) << loop.error().str();
  Simulation& sim = loop.value()->sim();
  std::vector<bool> held(static_cast<std::size_t>(sim.object_count()), false);
  EXPECT_EQ(disturbed_object(sim, held), "");

  const int mug = sim.object_index("mug");
  ASSERT_GE(mug, 0);
  const Eigen::Isometry3d X_WM = sim.object_pose(mug);
  Eigen::Isometry3d pushed = X_WM;
  pushed.translation().x() += 0.02;
  sim.set_object_pose(mug, pushed);
  EXPECT_EQ(disturbed_object(sim, held), "mug pushed");
  held[static_cast<std::size_t>(mug)] = true;  // carried: it may move
  EXPECT_EQ(disturbed_object(sim, held), "");

  held[static_cast<std::size_t>(mug)] = false;
  Eigen::Isometry3d tipped = X_WM;
  tipped.linear() =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix() * X_WM.linear();
  sim.set_object_pose(mug, tipped);
  EXPECT_EQ(disturbed_object(sim, held), "mug tipped");
  Eigen::Isometry3d nudged = X_WM;
  nudged.translation().y() += 0.005;  // within 1 cm: not significant
  sim.set_object_pose(mug, nudged);
  EXPECT_EQ(disturbed_object(sim, held), "");
}

}  // namespace
}  // namespace scs::study
