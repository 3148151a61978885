// What the GUI reads of the SCIA automaton through TemplateCommandSource (sct-integrated-
// autonomy §IV, Fig. 5 centre): the autonomy toggle without a device, the status, the plot
// samples and the command arrows. A real control loop (Panda, table scene, grasp.yaml),
// ticked by the test as the runner would; keys from a script.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/control/control_loop.h"
#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_yaml.h"
#include "core/sct/template_command_source.h"
#include "core/sim/scene.h"
#include "support/scenes.h"

namespace scs::test {
namespace {

struct Rig {
  std::unique_ptr<ControlLoop> loop;
  std::shared_ptr<InputPipeline> pipeline = std::make_shared<InputPipeline>();
  std::unique_ptr<TemplateCommandSource> source;
  std::int64_t tick = 0;

  explicit Rig(const std::string& keys,
               std::size_t capacity = TemplateCommandSource::kSampleCapacity) {
    const RobotSpec* spec = RobotRegistry::builtin().find("panda");
    if (spec == nullptr) throw std::runtime_error("no panda");
    loop = ControlLoop::create(*spec, table_scene()).value();
    Expected<KeyScript> script = KeyScript::parse(keys, "test.keys");
    if (!script.ok()) throw std::runtime_error(script.error().str());
    pipeline->add_source(std::make_shared<KeyScript>(std::move(script.value())));
    pipeline->set_bindings({resolve_bindings("keyboard").value()});
    source = std::make_unique<TemplateCommandSource>(sct::resolve_template("grasp").value(),
                                                     pipeline, capacity);
  }
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      const Command c = source->next_command(tick++, loop->sim().time_s(), *loop);
      loop->tick(c);
    }
  }
  [[nodiscard]] Eigen::Vector3d p_W_neck() const {
    const auto& objects = loop->sim().scene().objects;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].name == "bottle") {
        // grasp.yaml: neck = bottle * (0, 0, 0.20).
        return loop->sim().object_pose(static_cast<int>(i)) * Eigen::Vector3d(0, 0, 0.20);
      }
    }
    throw std::runtime_error("no bottle in the table scene");
  }
};

// The user drives left-forward through the alignment into the approach, then lets go: the
// state of tests/core/sct/test_scia_switching.cpp, where the ghost has a direction.
const char* const kIntoApproach = "0.0 press W\n0.0 press A\n2.4995 release W\n2.4995 release A\n";

Eigen::Vector4f rgba(const float (&c)[4]) { return {c[0], c[1], c[2], c[3]}; }

TEST(TemplateSourceAutomaton, ARequestedToggleSwitchesAutonomyOnAtTheNextTick) {
  Rig rig("");
  rig.step(5);
  EXPECT_FALSE(rig.source->status().autonomy_on);
  EXPECT_FALSE(rig.source->autonomy_toggle_pending());

  rig.source->request_autonomy_toggle();
  EXPECT_TRUE(rig.source->autonomy_toggle_pending());
  EXPECT_FALSE(rig.source->status().autonomy_on) << "not before the sim thread ticks";
  rig.step();
  TaskStatus s = rig.source->status();
  EXPECT_FALSE(rig.source->autonomy_toggle_pending());
  ASSERT_TRUE(s.autonomy_on);
  // The automaton's command went into the engine on that very tick; the user gave none.
  EXPECT_FALSE(s.automaton.engine_x.isZero(0.0));
  EXPECT_EQ(s.automaton.engine_x, s.automaton.automaton_x);
  EXPECT_TRUE(s.automaton.user_x.isZero(0.0));
  EXPECT_FALSE(s.automaton.status_text.empty());
  EXPECT_EQ(s.automaton.status_text, sct::to_string(s.automaton.status));

  // Two requests before a tick cancel out.
  rig.source->request_autonomy_toggle();
  rig.source->request_autonomy_toggle();
  rig.step();
  EXPECT_TRUE(rig.source->status().autonomy_on);

  rig.source->request_autonomy_toggle();
  rig.step();
  s = rig.source->status();
  EXPECT_FALSE(s.autonomy_on) << "off at the next tick";
  EXPECT_TRUE(s.automaton.engine_x.isZero(0.0)) << "the user's (zero) command drives again";
}

TEST(TemplateSourceAutomaton, SamplesArriveAt100HzInOrderAndOnlyTheNewOnesAreCopied) {
  Rig rig("");
  rig.step(95);  // ticks 0, 10, ..., 90
  std::vector<AutomatonSample> all = rig.source->samples_since(0);
  ASSERT_EQ(all.size(), 10u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].seq, i + 1);
    if (i > 0) {
      EXPECT_NEAR(all[i].t_s - all[i - 1].t_s, 0.01, 1e-9) << "100 Hz of sim time";
    }
    EXPECT_GE(all[i].kappa, 0.1);
    EXPECT_LE(all[i].kappa, 100.0);
    EXPECT_FALSE(all[i].autonomy_on);
  }
  EXPECT_EQ(rig.source->status().last_sample_seq, 10u);
  const std::vector<AutomatonSample> newer = rig.source->samples_since(7);
  ASSERT_EQ(newer.size(), 3u);
  EXPECT_EQ(newer.front().seq, 8u);
  EXPECT_EQ(newer.back().seq, 10u);
  EXPECT_TRUE(rig.source->samples_since(10).empty());
  EXPECT_TRUE(rig.source->samples_since(11).empty());

  rig.source->request_autonomy_toggle();
  rig.step(20);
  all = rig.source->samples_since(10);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all.back().autonomy_on);
  EXPECT_FALSE(all.back().automaton_x.isZero(0.0));
}

TEST(TemplateSourceAutomaton, TheSampleBufferIsBounded) {
  static_assert(TemplateCommandSource::kSampleCapacity ==
                    60 * 1000 / TemplateCommandSource::kSampleEveryTicks,
                "a minute of samples at the 1 kHz control rate");
  Rig rig("", 30);
  rig.step(1000);  // 100 samples
  const std::vector<AutomatonSample> held = rig.source->samples_since(0);
  ASSERT_EQ(held.size(), 30u) << "the oldest were dropped";
  EXPECT_EQ(held.front().seq, 71u);
  EXPECT_EQ(held.back().seq, 100u);
  for (std::size_t i = 1; i < held.size(); ++i) {
    EXPECT_EQ(held[i].seq, held[i - 1].seq + 1);
  }
  EXPECT_EQ(rig.source->samples_since(5).size(), 30u) << "a reader that fell behind";
  EXPECT_EQ(rig.source->samples_since(95).size(), 5u);
}

TEST(TemplateSourceAutomaton, TheGhostArrowPointsFromTheHandTowardsTheNeckThenTurnsBlue) {
  Rig rig(kIntoApproach);
  rig.step(200);
  TaskStatus s = rig.source->status();
  ASSERT_TRUE(s.user_silenced) << "aligning at first";
  EXPECT_TRUE(s.arrows.empty()) << "an automatic motion ignores every command: no arrow";

  rig.step(2800);  // t = 3 s: in the approach, the user has let go
  s = rig.source->status();
  ASSERT_FALSE(s.user_silenced);
  ASSERT_FALSE(s.autonomy_on);
  ASSERT_EQ(s.automaton.status, sct::SciaStatus::kActive);
  EXPECT_EQ(s.automaton.target, "close") << "approach -> close";
  EXPECT_TRUE(s.automaton.engine_x.isZero(0.0)) << "the ghost never feeds the engine";
  ASSERT_EQ(s.arrows.size(), 1u);
  const OverlayShape ghost = s.arrows.front();  // a copy: s is assigned again below
  EXPECT_EQ(ghost.kind, OverlayShape::Kind::kArrow);
  EXPECT_EQ(ghost.rgba, rgba(TemplateCommandSource::kGhostRgba));
  EXPECT_DOUBLE_EQ(ghost.size.z(), TemplateCommandSource::kArrowLengthM);
  const Eigen::Vector3d p_WT = rig.loop->tcp_pose().translation();
  EXPECT_LT((ghost.X_WS.translation() - p_WT).norm(), 1e-3) << "at the TCP (it holds still)";
  const Eigen::Vector3d to_neck = (rig.p_W_neck() - p_WT).normalized();
  const Eigen::Vector3d along = ghost.X_WS.linear().col(2);
  EXPECT_GT(along.dot(to_neck), std::cos(std::numbers::pi / 4.0))
      << "along " << along.transpose() << ", to the neck " << to_neck.transpose();
  // The cues stay what they were: the arrows are a list of their own.
  EXPECT_EQ(s.cues.size(), 2u);

  rig.source->request_autonomy_toggle();
  rig.step();
  s = rig.source->status();
  ASSERT_TRUE(s.autonomy_on);
  ASSERT_EQ(s.arrows.size(), 1u);
  EXPECT_EQ(s.arrows.front().rgba, rgba(TemplateCommandSource::kDrivingRgba));
  EXPECT_NE(s.arrows.front().rgba, ghost.rgba);
  EXPECT_GT(s.arrows.front().X_WS.linear().col(2).dot(to_neck), std::cos(std::numbers::pi / 4.0));
  const double d0 = (rig.p_W_neck() - rig.loop->tcp_pose().translation()).norm();
  rig.step(500);
  EXPECT_LT((rig.p_W_neck() - rig.loop->tcp_pose().translation()).norm(), d0 - 0.01)
      << "the automaton drives the hand towards the neck";
}

}  // namespace
}  // namespace scs::test
