// Switching between the user and the SCIA automaton inside one template (sct-integrated-
// autonomy §IV, §IV-B): a real control loop (Panda, table scene, templates/grasp.yaml), the
// SctController fed by keyboard bindings from a key script.
#include <gtest/gtest.h>

#include <memory>

#include "core/control/control_loop.h"
#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_controller.h"
#include "core/sct/sct_yaml.h"
#include "core/sim/scene.h"
#include "support/scenes.h"

namespace scs {
namespace {

struct Rig {
  std::unique_ptr<ControlLoop> loop;
  std::shared_ptr<InputPipeline> pipeline = std::make_shared<InputPipeline>();
  std::unique_ptr<SctController> sct;
  std::int64_t tick = 0;
  Eigen::Isometry3d last_target = Eigen::Isometry3d::Identity();

  explicit Rig(const std::string& keys, const std::string& templ = "grasp") {
    const RobotSpec* spec = RobotRegistry::builtin().find("panda");
    if (spec == nullptr) throw std::runtime_error("no panda");
    loop = ControlLoop::create(*spec, test::table_scene()).value();
    Expected<KeyScript> script = KeyScript::parse(keys, "test.keys");
    if (!script.ok()) throw std::runtime_error(script.error().str());
    pipeline->add_source(std::make_shared<KeyScript>(std::move(script.value())));
    pipeline->set_bindings({resolve_bindings("keyboard").value()});
    sct = SctController::create(sct::resolve_template(templ).value(), *loop, pipeline).value();
    last_target = sct->engine().pose();
  }
  // One tick; true if the TCP target moved.
  bool step() {
    const Command c = sct->next_command(tick++, loop->sim().time_s(), *loop);
    loop->tick(c);
    const bool moved = !(c.X_WT && c.X_WT->matrix() == last_target.matrix());
    if (c.X_WT) last_target = *c.X_WT;
    return moved;
  }
  [[nodiscard]] bool toggled() const {
    return sct->last_input().is_pressed(Action::kAutonomyToggle);
  }
};

TEST(SciaSwitching, TogglingOnMidTaskIssuesAnAutomatonCommandOnThatTick) {
  // The user drives left-forward for 2.5 s (through the alignment into the approach), lets
  // go, presses T at 3 s. Times are a half tick early: an event applies from the first
  // tick starting at or after it.
  Rig rig(
      "0.0 press W\n0.0 press A\n2.4995 release W\n2.4995 release A\n2.9995 press T\n"
      "3.0495 release T\n");
  int toggle_tick = -1;
  bool moved_before = false;
  for (int i = 0; i < 3100; ++i) {
    const bool moved = rig.step();
    if (rig.toggled()) {
      toggle_tick = i;
      EXPECT_TRUE(rig.sct->autonomy_on());
      EXPECT_FALSE(rig.sct->last_x().isZero()) << "the automaton's command goes into the engine";
      EXPECT_EQ(rig.sct->last_x(), rig.sct->ghost_x());
      EXPECT_TRUE(moved) << "the TCP target changes on the tick of the press";
      EXPECT_EQ(rig.sct->automaton_step().status, sct::SciaStatus::kActive);
      EXPECT_EQ(rig.sct->automaton_step().state, 0);
      EXPECT_EQ(rig.sct->automaton_step().transition, 0) << "approach -> close";
      break;
    }
    if (i >= 100 && i < 2500) moved_before = moved_before || moved;  // the user drove
    if (i >= 2800) {
      ASSERT_FALSE(rig.sct->engine().silenced()) << "mid-task: the user drives on M(s)";
      EXPECT_FALSE(moved) << "tick " << i << ": no input, autonomy off";
      EXPECT_FALSE(rig.sct->autonomy_on());
      EXPECT_TRUE(rig.sct->last_x().isZero(0.0));
    }
  }
  EXPECT_TRUE(moved_before);
  ASSERT_EQ(toggle_tick, 3000);
  for (int i = 0; i < 200; ++i) {
    EXPECT_TRUE(rig.step()) << "autonomous tick " << i;
    EXPECT_TRUE(rig.sct->autonomy_on());
  }
}

TEST(SciaSwitching, TogglingOffSilencesItOnThatTick) {
  Rig rig("0.1995 press T\n0.2495 release T\n0.9995 press T\n1.0495 release T\n");
  int presses = 0;
  for (int i = 0; i < 2000; ++i) {
    const bool moved = rig.step();
    if (rig.toggled()) ++presses;
    if (i >= 200 && i < 1000) {
      EXPECT_TRUE(rig.sct->autonomy_on()) << i;
      EXPECT_TRUE(moved) << "tick " << i << ": the automaton drives";
    }
    if (i >= 1000) {
      EXPECT_FALSE(rig.sct->autonomy_on()) << i;
      EXPECT_TRUE(rig.sct->last_x().isZero(0.0));
      EXPECT_FALSE(moved) << "tick " << i << ": off, and no user input";
    }
  }
  EXPECT_EQ(presses, 2);
  // The ghost still runs in the background, and never moves the robot.
  EXPECT_FALSE(rig.sct->ghost_x().isZero());
}

TEST(SciaSwitching, WithTheAutomatonOffAndNoInputTheRobotDoesNotMove) {
  Rig rig("");
  for (int i = 0; i < 300; ++i) rig.step();  // settle
  const Eigen::Isometry3d X_target_0 = rig.loop->target_pose();
  const Eigen::VectorXd q_0 = rig.loop->sim().q();
  int ghost_ticks = 0;
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(rig.step()) << "tick " << i;
    ghost_ticks += !rig.sct->ghost_x().isZero(0.0);
    EXPECT_TRUE(rig.sct->last_x().isZero(0.0));
    EXPECT_FALSE(rig.sct->autonomy_on());
  }
  EXPECT_EQ(ghost_ticks, 1000) << "the ghost ran every tick, and did not feed the engine";
  EXPECT_EQ(rig.loop->target_pose().matrix(), X_target_0.matrix());
  EXPECT_LT((rig.loop->sim().q() - q_0).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SciaSwitching, PandaGraspsTheBottleAutonomouslyAndHandsControlBack) {
  Rig rig("0.0 press T\n0.05 release T\n");
  const int goal = rig.sct->engine().goal();
  int ticks = 0, state_changes = 0, last_state = rig.sct->engine().state();
  // The user's script (tests/integration/scripts/grasp-panda.keys) takes ~10 s.
  while (rig.sct->engine().state() != goal && ticks < 16000) {
    rig.step();
    ++ticks;
    if (rig.sct->engine().state() != last_state) ++state_changes;
    last_state = rig.sct->engine().state();
    if (rig.sct->engine().state() != goal) {
      ASSERT_TRUE(rig.sct->autonomy_on()) << "tick " << ticks;
    }
  }
  ASSERT_EQ(rig.sct->engine().state(), goal) << "after " << ticks << " ticks";
  EXPECT_EQ(state_changes, 3) << "approach, close, lift, lifted: no detour";
  EXPECT_FALSE(rig.sct->autonomy_on()) << "the goal hands control back";
  EXPECT_EQ(rig.loop->sim().grasped_object_name(), "bottle");
  EXPECT_EQ(rig.sct->automaton().replans(), 0);
  RecordProperty("ticks_to_goal", ticks);
  // Back with the user, who gives no input: the robot holds still.
  for (int i = 0; i < 200; ++i) EXPECT_FALSE(rig.step()) << "tick " << i << " after the goal";
}

}  // namespace
}  // namespace scs

namespace scs {
namespace {

TEST(SciaSwitching, ATemplatesAutomatonBlockSetsTheAutomatonsParameters) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  ASSERT_NE(spec, nullptr);
  auto loop = ControlLoop::create(*spec, test::table_scene()).value();
  sct::Template t = sct::resolve_template("grasp").value();
  const auto defaults = SctController::create(t, *loop, nullptr).value();
  EXPECT_EQ(defaults->automaton().options().n_samples, sct::SciaOptions{}.n_samples);
  t.automaton.n_samples = 40;
  t.automaton.gamma = 0.25;
  const auto tuned = SctController::create(t, *loop, nullptr).value();
  EXPECT_EQ(tuned->automaton().options().n_samples, 40);
  EXPECT_EQ(tuned->automaton().options().gamma, 0.25);
  EXPECT_EQ(tuned->automaton().options().p_elite, sct::SciaOptions{}.p_elite);  // unset
}

}  // namespace
}  // namespace scs
