// A template author's state jump (the Task dock's graph): TemplateCommandSource::
// request_jump -> SctController::jump at the next tick's sync point. A real control loop
// (Panda, table scene), ticked by the test as the runner would; keys from a script.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>
#include <sstream>
#include <string>

#include "core/sct/sct_yaml.h"
#include "core/sct/template_command_source.h"
#include "support/template_rig.h"

namespace scs::test {
namespace {

std::string state_of(const TaskStatus& s) {
  return s.current < 0 ? std::string() : s.states[static_cast<std::size_t>(s.current)];
}

// "wide" tilts within 40 deg, "narrow" within 20 deg; nothing leads from one to the other
// before 1000 s, so only a jump gets there.
std::string wide_and_narrow() {
  std::string t = tilt_template(40);
  t.replace(t.find("name: tilt"), 10, "name: wide-narrow");
  t.replace(t.find("initial: tilt"), 13, "initial: wide");
  t.replace(t.find("  tilt:"), 7, "  wide:");
  t.replace(t.find("to: done"), 8, "to: narrow");
  t += "  narrow:\n"
       "    mapping:\n"
       "      axes:\n"
       "        - {input: x1, rotate: [0, 1, 0], frame: world, gain_deg: 30}\n"
       "    constraints:\n"
       "      - {max_tilt: {axis: [0, 0, 1], reference: [0, 0, -1], max_deg: 20}, name: limit}\n"
       "    transitions:\n"
       "      - to: done\n"
       "        when: {time: {}, above: 1000.0}\n";
  return t;
}

TEST(SctStateJump, TheEngineEntersTheStateFromTheActualHandPoseAndHoldsStill) {
  TemplateRig rig("", sct::resolve_template("grasp").value());
  rig.step(500);  // the arm settles on its first target
  ASSERT_EQ(state_of(rig.source->status()), "approach");
  const double t_s = rig.loop->sim().time_s();

  EXPECT_EQ(rig.source->request_jump("lift"), 1);
  rig.step();
  TaskStatus s = rig.source->status();
  EXPECT_EQ(s.jump_requests_done, 1);
  EXPECT_EQ(s.jump_error, "");
  EXPECT_EQ(state_of(s), "lift");
  ASSERT_EQ(s.transitions.size(), 1u) << "lift's own transitions";
  EXPECT_EQ(s.transitions[0].to, "lifted");
  EXPECT_NEAR(rig.loop->sim().time_s(), t_s + rig.loop->sim().dt_s(), 1e-9) << "no restart";
  EXPECT_EQ(s.automaton.target, "lifted") << "the automaton plans from the new state";

  // Safety rule: no command, automaton off: the target holds bit for bit, the hand stays.
  const Eigen::Isometry3d held = *rig.last.X_WT;
  const Eigen::Vector3d p_WT = rig.loop->tcp_pose().translation();
  EXPECT_LT((held.translation() - p_WT).norm(), 1e-3) << "from the actual hand pose";
  rig.step(1000);
  EXPECT_TRUE(rig.last.X_WT->isApprox(held, 0.0)) << "bit for bit";
  EXPECT_LT((rig.loop->tcp_pose().translation() - p_WT).norm(), 1e-3);
  EXPECT_EQ(state_of(rig.source->status()), "lift");
}

TEST(SctStateJump, OffTheNewStatesManifoldTheHandAlignsOnlyWhileACommandIsGiven) {
  // Tilted to 40 deg in "wide" and released; the jump into "narrow" (20 deg) leaves the
  // pose off its manifold: nothing moves until W is pressed again, then it aligns.
  TemplateRig rig("0.0 press W\n2.0 release W\n3.5 press W\n",
                  template_from_text(wide_and_narrow()));
  rig.step(2500);
  ASSERT_NEAR(rig.target_tilt_deg(), 40.0, 0.5);
  (void)rig.source->request_jump("narrow");
  rig.step();
  ASSERT_EQ(state_of(rig.source->status()), "narrow");
  EXPECT_TRUE(rig.source->status().user_silenced) << "an alignment waits";
  const Eigen::Isometry3d held = *rig.last.X_WT;
  rig.step(900);  // to 3.4 s: no command yet
  EXPECT_TRUE(rig.last.X_WT->isApprox(held, 0.0)) << "bit for bit";
  rig.step(2000);  // W held from 3.5 s: the alignment, then the user drives on M(narrow)
  EXPECT_LE(rig.target_tilt_deg(), 20.0 + 0.5);
  EXPECT_GE(rig.target_tilt_deg(), 20.0 - 0.5) << "pressed against the new limit";
}

TEST(SctStateJump, AStateTheTemplateLacksIsRefusedAndNothingChanges) {
  TemplateRig rig("", sct::resolve_template("grasp").value());
  rig.step(10);
  EXPECT_EQ(rig.source->request_jump("pour"), 1);
  rig.step();
  const TaskStatus s = rig.source->status();
  EXPECT_EQ(s.jump_requests_done, 1);
  EXPECT_EQ(s.jump_error, "template 'grasp' has no state 'pour'");
  EXPECT_EQ(state_of(s), "approach");
}

// "Run the automaton from here": from the initial state the automaton has nothing to do
// (no axes, and its transition waits 1000 s); jumped into "reach" with the automaton on,
// it drives the hand to the mark 5 cm ahead and reaches the goal.
TEST(SctStateJump, RunTheAutomatonFromHereDrivesFromTheJumpedState) {
  TemplateRig rig("", template_from_text(tilt_template(40)));
  rig.step(300);
  const Eigen::Vector3d p = rig.loop->tcp_pose().translation();
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "name: reach\n"
          "objects: [table]\n"
          "initial: wait\n"
          "goal: there\n"
          "frames:\n"
          "  mark: {parent: world, xyz: ["
       << p.x() + 0.05 << ", " << p.y() << ", " << p.z()
       << "]}\n"
          "states:\n"
          "  wait:\n"
          "    mapping:\n"
          "      axes: []\n"
          "    transitions:\n"
          "      - to: reach\n"
          "        when: {time: {}, above: 1000.0}\n"
          "  reach:\n"
          "    mapping:\n"
          "      axes:\n"
          "        - {input: x1, translate: [1, 0, 0], frame: world, gain: 0.10}\n"
          "        - {input: x2, translate: [0, 1, 0], frame: world, gain: 0.10}\n"
          "        - {input: x3, translate: [0, 0, 1], frame: world, gain: 0.10}\n"
          "    constraints:\n"
          "      - {orientation_lock: {frame: world}, name: level}\n"
          "    transitions:\n"
          "      - to: there\n"
          "        when: {distance: {a: tcp, b: mark}, below: 0.01}\n"
          "  there:\n"
          "    mapping:\n"
          "      axes: []\n";
  rig.source =
      std::make_unique<TemplateCommandSource>(template_from_text(yaml.str()), rig.pipeline);
  rig.step(100);
  ASSERT_EQ(state_of(rig.source->status()), "wait");

  (void)rig.source->request_jump("reach", /*run_automaton=*/true);
  rig.step();
  TaskStatus s = rig.source->status();
  EXPECT_EQ(state_of(s), "reach");
  EXPECT_TRUE(s.autonomy_on);
  for (int i = 0; i < 20 && !rig.source->status().goal_reached; ++i) rig.step(250);
  s = rig.source->status();
  EXPECT_TRUE(s.goal_reached) << "the automaton did not reach the mark in 5 s";
  EXPECT_FALSE(s.autonomy_on) << "the goal hands control back";
  EXPECT_GT(rig.loop->tcp_pose().translation().x() - p.x(), 0.035);
}

// A state's on_enter gripper action, entered without a transition (the start, a jump):
// it waits for a command, then runs once.
TEST(SctStateJump, AJumpedToStatesGripperActionRunsOnTheFirstCommand) {
  TemplateRig rig("1.0 press W\n1.1 release W\n", sct::resolve_template("grasp").value());
  rig.step(10);
  (void)rig.source->request_jump("close");
  bool closed_early = false, closed = false;
  while (rig.loop->sim().time_s() < 1.2) {
    rig.step();
    if (rig.last.gripper == GripperCommand::kClose) {
      (rig.loop->sim().time_s() < 1.0 ? closed_early : closed) = true;
    }
  }
  EXPECT_FALSE(closed_early) << "no finger moves without a command";
  EXPECT_TRUE(closed) << "the close state's on_enter action ran on W";
}

TEST(SctStateJump, TheInitialStatesGripperActionRunsOnTheFirstCommand) {
  std::string yaml = tilt_template(40);
  yaml.replace(yaml.find("  tilt:\n"), 8, "  tilt:\n    on_enter: {gripper: close}\n");
  TemplateRig rig("0.5 press W\n0.6 release W\n", template_from_text(yaml));
  bool closed_early = false, closed = false;
  while (rig.loop->sim().time_s() < 0.7) {
    rig.step();
    if (rig.last.gripper == GripperCommand::kClose) {
      (rig.loop->sim().time_s() < 0.5 ? closed_early : closed) = true;
    }
  }
  EXPECT_FALSE(closed_early) << "no finger moves without a command";
  EXPECT_TRUE(closed) << "the initial state's on_enter action ran on W";
}

}  // namespace
}  // namespace scs::test
