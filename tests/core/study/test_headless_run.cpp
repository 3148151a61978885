// A headless session run in process (core/study/headless_run.h, what `scstudio run`
// drives): without input the robot holds still and nothing counts as motion; a key held
// moves the hand within the joints' speed limits; a template run records where it starts.
#include <gtest/gtest.h>

#include <memory>

#include "core/input/bindings.h"
#include "core/input/input_source.h"
#include "core/sct/sct_yaml.h"
#include "core/study/headless_run.h"

namespace scs::study {
namespace {

struct PandaOnTheTable {
  PandaOnTheTable() : session(pipeline, options()) {
    EXPECT_TRUE(session.load_scene("table").ok());
    const Expected<void> robot = session.load_robot("panda");
    EXPECT_TRUE(robot.ok()) << robot.error().str();
  }
  static SessionOptions options() {
    SessionOptions o;
    o.driving = SessionOptions::Driving::kHeadless;
    return o;
  }
  std::shared_ptr<InputPipeline> pipeline = std::make_shared<InputPipeline>();
  Session session;
};

TEST(HeadlessRun, WithoutInputTheRobotHoldsStill) {
  PandaOnTheTable w;
  const Expected<HeadlessRunStats> s = run_headless(w.session, *w.pipeline, 500, 0);
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_DOUBLE_EQ(w.session.loop()->sim().time_s(), 0.5);
  EXPECT_EQ(s->motion_ticks, 0);
  EXPECT_LT(s->max_tcp_drift_m, 1e-3);
  EXPECT_EQ(s->states_restored, 0u);
  EXPECT_TRUE(s->states_visited.empty());
  EXPECT_LT(s->max_contact_force_N, 40.0);
}

TEST(HeadlessRun, AKeyHeldMovesTheHandWithinTheSpeedLimits) {
  PandaOnTheTable w;
  Expected<KeyScript> keys = KeyScript::parse("0.0 press W\n0.3 release W\n", "keys");
  ASSERT_TRUE(keys.ok()) << keys.error().str();
  w.pipeline->add_source(std::make_shared<KeyScript>(std::move(keys.value())));
  w.pipeline->set_bindings({resolve_bindings("keyboard").value()});
  const Expected<HeadlessRunStats> s = run_headless(w.session, *w.pipeline, 600, 0);
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_GT(s->motion_ticks, 100);  // W held for 300 of the 600 ticks
  EXPECT_LT(s->motion_ticks, 600);
  EXPECT_GT(s->max_tcp_drift_m, 5e-3);
  EXPECT_GT(s->max_joint_command_speed_ratio, 0.0);
  EXPECT_LE(s->max_joint_command_speed_ratio, 1.0 + 1e-9);
}

TEST(HeadlessRun, ATemplateRunWithoutInputStaysInItsFirstState) {
  PandaOnTheTable w;
  SchemeSettings settings;
  settings.templates = {sct::resolve_template("grasp").value()};
  settings.from_input = true;
  ASSERT_TRUE(w.session.start_trial({SchemeKind::kTemplate, "", {}}, settings).ok());
  const Expected<HeadlessRunStats> s = run_headless(w.session, *w.pipeline, 300, 1);
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->states_visited, std::vector<std::string>{"approach"});
  EXPECT_TRUE(s->templates_completed.empty());
  EXPECT_EQ(s->motion_ticks, 0);  // the template's start pose is not a motion
  EXPECT_LT(s->max_tcp_drift_m, 1e-3);
}

}  // namespace
}  // namespace scs::study
