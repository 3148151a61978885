// Hot reload of a running template (the Template Editor's Apply): TemplateCommandSource::
// request_reload -> SctController::reload on the sim thread. A real control loop (Panda,
// table scene), ticked by the test as the runner would; keys from a script.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/sct/sct_yaml.h"
#include "core/sct/template_command_source.h"
#include "support/template_rig.h"

namespace scs::test {
namespace {

TEST(SctHotReload, ATighterTiltLimitBoundsTheEngineOutputOnTheNextTicks) {
  TemplateRig rig("0.0 press W\n", template_from_text(tilt_template(40)));
  rig.step(3000);  // 3 s at 30 deg/s: against the 40 deg limit
  ASSERT_TRUE(rig.last.X_WT.has_value());
  ASSERT_NEAR(rig.target_tilt_deg(), 40.0, 0.5) << "the old limit holds the hand";
  const double t_before_s = rig.loop->sim().time_s();

  EXPECT_EQ(rig.source->request_reload(template_from_text(tilt_template(20))), 1);
  rig.step();
  const TaskStatus s = rig.source->status();
  EXPECT_EQ(s.revision, 1);
  EXPECT_EQ(s.reload_requests_done, 1);
  EXPECT_EQ(s.reload_error, "");
  EXPECT_EQ(s.states[static_cast<std::size_t>(s.current)], "tilt") << "the state goes on";
  EXPECT_GT(rig.loop->sim().time_s(), t_before_s) << "no restart";
  // The held command aligns the hand onto the new manifold: 20 deg at 0.5 rad/s.
  rig.step(1500);
  EXPECT_LE(rig.target_tilt_deg(), 20.0 + 0.5);
  EXPECT_GE(rig.target_tilt_deg(), 20.0 - 0.5) << "still pressed against the limit";
}

TEST(SctHotReload, WithoutACommandTheTargetDoesNotMoveAcrossAReload) {
  // Tilted to 40 deg, released; a reload to 20 deg puts the pose off the new manifold,
  // but the alignment advances only while a command is given: the target stays put.
  TemplateRig rig("0.0 press W\n2.0 release W\n", template_from_text(tilt_template(40)));
  rig.step(2500);
  const Eigen::Isometry3d held = *rig.last.X_WT;
  (void)rig.source->request_reload(template_from_text(tilt_template(20)));
  rig.step(1000);
  EXPECT_EQ(rig.source->status().revision, 1);
  EXPECT_TRUE(rig.last.X_WT->isApprox(held, 0.0)) << "bit for bit";
}

TEST(SctHotReload, ATemplateTheSceneCannotRunLeavesTheRunningOneAndSaysWhy) {
  TemplateRig rig("0.0 press W\n", template_from_text(tilt_template(40)));
  rig.step(100);
  std::string yaml = tilt_template(20);
  yaml.replace(yaml.find("[table]"), 7, "[table, kettle]");
  (void)rig.source->request_reload(template_from_text(yaml));
  rig.step();
  const TaskStatus s = rig.source->status();
  EXPECT_EQ(s.revision, 0);
  EXPECT_EQ(s.reload_requests_done, 1);
  EXPECT_NE(s.reload_error.find("kettle"), std::string::npos) << s.reload_error;
  rig.step(3000);
  EXPECT_NEAR(rig.target_tilt_deg(), 40.0, 0.5) << "the old limit still runs";
}

// The automaton drives pour (the bottle grasped by grasp first, as the §V-B trials do); a
// reload with a tighter spill limit in mid-run keeps the simulation running, the bottle in
// the hand and the automaton driving; switched off afterwards with no user command, the
// commanded pose does not move.
TEST(SctHotReload, AReloadWhileTheAutomatonDrivesPourKeepsTheSimulationRunning) {
  TemplateRig rig("", sct::resolve_template("grasp").value());
  rig.source->request_autonomy_toggle();
  for (int i = 0; i < 60 && !rig.source->status().goal_reached; ++i) rig.step(500);
  ASSERT_TRUE(rig.source->status().goal_reached) << "grasp did not finish in 30 s";
  ASSERT_EQ(rig.loop->sim().grasped_object_name(), "bottle");

  // pour, driven by the automaton, on the same loop: the hand keeps the bottle.
  rig.source =
      std::make_unique<TemplateCommandSource>(sct::resolve_template("pour").value(), rig.pipeline);
  rig.source->request_autonomy_toggle();
  // Into the tilt: a state the reload must keep (the initial one would hide a reset).
  const auto state = [&rig] {
    const TaskStatus s = rig.source->status();
    return s.current < 0 ? std::string() : s.states[static_cast<std::size_t>(s.current)];
  };
  for (int i = 0; i < 60 && state() != "tilt"; ++i) rig.step(500);
  ASSERT_EQ(state(), "tilt") << "the automaton did not reach the tilt in 30 s";
  TaskStatus before = rig.source->status();
  ASSERT_TRUE(before.autonomy_on);
  ASSERT_FALSE(before.goal_reached);
  const std::string state_before = before.states[static_cast<std::size_t>(before.current)];
  const Eigen::Isometry3d X_W_mug = rig.object_pose("mug");
  const double t_s = rig.loop->sim().time_s();

  Expected<sct::Template> tighter = sct::resolve_template("pour");
  ASSERT_TRUE(tighter.ok());
  for (sct::State& st : tighter->states) {
    if (st.name == "tilt") std::get<sct::MaxTilt>(st.constraints[0].shape).max_angle_rad *= 0.9;
  }
  (void)rig.source->request_reload(std::move(tighter.value()));
  rig.step();
  const TaskStatus after = rig.source->status();
  EXPECT_EQ(after.revision, 1);
  EXPECT_TRUE(after.autonomy_on) << "the automaton drives on";
  EXPECT_EQ(after.states[static_cast<std::size_t>(after.current)], state_before);
  EXPECT_NEAR(rig.loop->sim().time_s(), t_s + rig.loop->sim().dt_s(), 1e-9) << "no restart";
  EXPECT_EQ(rig.loop->sim().grasped_object_name(), "bottle");
  EXPECT_LT((rig.object_pose("mug").translation() - X_W_mug.translation()).norm(), 1e-3)
      << "the mug was not put back";
  rig.step(3000);
  const TaskStatus later = rig.source->status();
  EXPECT_TRUE(later.autonomy_on || later.goal_reached);
  EXPECT_EQ(rig.loop->sim().grasped_object_name(), "bottle");

  // Safety rule after the reload: automaton off, no user command => the target holds.
  if (later.autonomy_on) rig.source->request_autonomy_toggle();
  rig.step();
  ASSERT_FALSE(rig.source->status().autonomy_on);
  const Eigen::Isometry3d held = *rig.last.X_WT;
  rig.step(1000);
  EXPECT_TRUE(rig.last.X_WT->isApprox(held, 0.0)) << "bit for bit";
}

}  // namespace
}  // namespace scs::test
