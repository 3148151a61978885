// A study trial driven by a person (core/study/live_trial.h) and the engine's seam for it
// (core/study/trial_driver.h): a live trial ticked as the GUI's runner ticks it, fed by
// the keyboard through the bindings, judged by the template's goal and the time limit; and
// a session whose trials and answers come from a TrialDriver instead of the scripted user.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <functional>

#include "core/control/realtime_runner.h"
#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "core/study/live_trial.h"
#include "core/study/session_engine.h"
#include "core/study/study_log.h"
#include "support/db_rows.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

using test::db_rows;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct CountingSink final : TrialSink {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;
  std::vector<double> twist;  // |twist| commanded
  std::vector<std::vector<double>> channels;
  std::vector<std::string> events;
  bool stop = false;
  void tick(const SampleRecord& s, const ControlLoop&, const std::vector<double>& c) override {
    t_s.push_back(s.t_s);
    q.push_back(s.q);
    twist.push_back(s.command.twist_W.norm());
    channels.push_back(c);
  }
  void event(double, const std::string& kind, const std::string& detail) override {
    events.push_back(kind + " " + detail);
  }
  bool stop_requested() override { return stop; }
};

Condition grasp_condition(bool automaton, double time_limit_s) {
  Condition c;
  c.id = automaton ? "automaton" : "by_hand";
  c.robot = "panda";
  c.scene = "table";
  c.control.scheme = ControlScheme::kTemplate;
  c.control.template_name = "grasp";
  c.control.automaton = automaton;
  c.task.kind = TaskKind::kTemplateGoal;
  c.task.time_limit_s = time_limit_s;
  return c;
}

// The GUI's runner, without its thread: command, tick, show the tick, until the trial ends.
struct Bench {
  std::shared_ptr<KeyboardState> keyboard = std::make_shared<KeyboardState>();
  std::shared_ptr<InputPipeline> pipeline = std::make_shared<InputPipeline>();
  std::unique_ptr<ControlLoop> loop;
  Bench() {
    pipeline->add_source(keyboard);
    pipeline->set_bindings({resolve_bindings("keyboard").value()});
    const Expected<Robot> robot = resolve_robot("panda");
    const Expected<Scene> scene = load_scene_by_name("table");
    loop = std::move(ControlLoop::create(robot->model, robot->spec, *scene).value());
  }
  // Ticks until the trial ends; `before(tick)` may press keys.
  std::int64_t run(LiveTrial& trial, std::int64_t max_ticks,
                   const std::function<void(std::int64_t)>& before = nullptr) {
    std::int64_t tick = 0;
    for (; tick < max_ticks && !trial.status().ended; ++tick) {
      if (before) before(tick);
      const Command c = trial.next_command(tick, loop->sim().time_s(), *loop);
      trial.ticked(loop->tick(c), *loop);
    }
    return tick;
  }
};

TEST(LiveTrial, WithoutInputTheRobotHoldsStillAndTheTrialEndsAtItsTimeLimit) {
  Bench b;
  CountingSink sink;
  const Condition c = grasp_condition(false, 1.5);
  Expected<std::shared_ptr<LiveTrial>> trial = make_live_trial(c, 7, sink, b.pipeline);
  ASSERT_TRUE(trial) << trial.error().str();
  // The autonomy button does nothing in a condition without the automaton.
  const std::int64_t ticks = b.run(**trial, 5000, [&](std::int64_t t) {
    if (t == 100) b.keyboard->set_key("T", true);
    if (t == 150) b.keyboard->set_key("T", false);
  });
  EXPECT_EQ(ticks, 1500);
  ASSERT_EQ(sink.t_s.size(), 1500u);
  EXPECT_NEAR(sink.t_s.back(), 1.5, 1e-9);
  const Expected<TrialOutcome> out = (*trial)->wait();
  ASSERT_TRUE(out) << out.error().str();
  EXPECT_FALSE(out->success);
  EXPECT_THAT(out->failure, HasSubstr("time limit in grasp/"));
  EXPECT_NEAR(out->duration_s, 1.5, 1e-9);
  // Nobody commanded, so nothing moved once the arm settled at its home posture (the
  // physics' first 0.2 s, 3e-4 rad, as with no source at all; then under 2e-9 rad).
  for (const double t : sink.twist) ASSERT_EQ(t, 0.0);
  EXPECT_LT((sink.q.back() - sink.q[300]).cwiseAbs().maxCoeff(), 1e-7);  // rad
  for (const auto& ch : sink.channels) ASSERT_EQ(ch[1], 0.0) << "the automaton stayed off";
  // After the end it commands nothing.
  EXPECT_TRUE((*trial)->next_command(0, 1.5, *b.loop).is_zero());
  // The person's input in the template format, without the press the condition ignores.
  EXPECT_THAT(out->input_recording, HasSubstr("\"command\":\"template\""));
  EXPECT_THAT(out->input_recording, testing::Not(HasSubstr("autonomy_on")));
}

TEST(LiveTrial, ThePersonHandsOverToTheAutomatonAndTheGraspSucceedsBeforeTheLimit) {
  Bench b;
  CountingSink sink;
  const Condition c = grasp_condition(true, 60.0);
  Expected<std::shared_ptr<LiveTrial>> trial = make_live_trial(c, 7, sink, b.pipeline);
  ASSERT_TRUE(trial) << trial.error().str();
  b.run(**trial, 60000, [&](std::int64_t t) {
    if (t == 200) b.keyboard->set_key("T", true);
    if (t == 260) b.keyboard->set_key("T", false);
  });
  const Expected<TrialOutcome> out = (*trial)->wait();
  ASSERT_TRUE(out) << out.error().str();
  EXPECT_TRUE(out->success) << out->failure;
  EXPECT_LT(out->duration_s, 60.0);
  EXPECT_EQ(sink.t_s.size(), static_cast<std::size_t>(std::llround(out->duration_s / 0.001)));
  EXPECT_THAT(sink.events, testing::Contains(HasSubstr("autonomy_on grasp")));
  EXPECT_THAT(sink.events, testing::Contains(HasSubstr("state_transition grasp/")));
  EXPECT_THAT(out->metrics_json, HasSubstr("\"automaton_share\""));
}

TEST(LiveTrial, AStopFromTheExperimenterEndsItAtThatTick) {
  Bench b;
  CountingSink sink;
  Expected<std::shared_ptr<LiveTrial>> trial =
      make_live_trial(grasp_condition(false, 30.0), 7, sink, b.pipeline);
  ASSERT_TRUE(trial);
  b.run(**trial, 30000, [&](std::int64_t t) { sink.stop = t == 700; });
  const Expected<TrialOutcome> out = (*trial)->wait();
  ASSERT_TRUE(out);
  EXPECT_NEAR(out->duration_s, 0.701, 1e-9);
  EXPECT_THAT(out->failure, HasSubstr("stopped in grasp/"));
}

// As the GUI runs it: on a RealtimeRunner's thread, installed before the runner's reset for
// the trial; the ticks of the loop before the reset (a fresh runner's, at t = 0 as well) do
// not count, the trial's clock starts at the reset loop's first tick and ends at its limit.
TEST(LiveTrial, OnTheRealtimeRunnerItStartsAtTheResetAndSeesEveryTickOnce) {
  Bench b;
  CountingSink sink;
  const Expected<Robot> robot = resolve_robot("panda");
  const Expected<Scene> scene = load_scene_by_name("table");
  auto clock = std::make_shared<ManualClock>();
  Expected<std::unique_ptr<RealtimeRunner>> made =
      RealtimeRunner::create(*robot, *scene, {}, clock);
  ASSERT_TRUE(made) << made.error().str();
  RealtimeRunner& runner = **made;
  runner.start();
  const std::uint64_t generation = runner.snapshot()->loop_generation;
  LiveTrialHooks hooks;
  hooks.ready = [&runner, generation] { return runner.snapshot()->loop_generation > generation; };
  Expected<std::shared_ptr<LiveTrial>> trial =
      make_live_trial(grasp_condition(false, 0.5), 7, sink, b.pipeline, hooks);
  ASSERT_TRUE(trial);
  runner.set_command_source(*trial);
  // The runner's loop before the trial's reset, at t = 0 too: its ticks do not count.
  ASSERT_TRUE(clock->advance_and_wait(1'000'000, 20));
  EXPECT_TRUE(sink.t_s.empty());
  EXPECT_FALSE((*trial)->status().started);
  runner.reset();
  for (int i = 0; i < 100 && !(*trial)->status().ended; ++i) {
    ASSERT_TRUE(clock->advance_and_wait(10'000'000));
  }
  ASSERT_TRUE((*trial)->status().ended) << "the runner showed the trial its ticks";
  const Expected<TrialOutcome> out = (*trial)->wait();
  ASSERT_TRUE(out) << out.error().str();
  ASSERT_EQ(sink.t_s.size(), 500u);
  EXPECT_NEAR(sink.t_s.front(), 0.001, 1e-12);
  EXPECT_NEAR(out->duration_s, 0.5, 1e-9);
  runner.stop();
}

TEST(LiveTrial, CancelEndsTheWaitWithItsReason) {
  Bench b;
  CountingSink sink;
  Expected<std::shared_ptr<LiveTrial>> trial =
      make_live_trial(grasp_condition(false, 30.0), 7, sink, b.pipeline);
  ASSERT_TRUE(trial);
  (*trial)->cancel("the window was closed");
  const Expected<TrialOutcome> out = (*trial)->wait();
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().message, "the window was closed");
}

// The console runs every shipped protocol: each of their conditions has a live task.
TEST(LiveTrial, EveryConditionOfEveryShippedProtocolRunsLive) {
  Bench b;
  const std::vector<std::string> names = shipped_protocol_names();
  EXPECT_THAT(names, ::testing::IsSupersetOf(
                         {"arbitration-reach", "dof-shelf-jaco", "sct-pour-automaton"}));
  for (const std::string& name : names) {
    const Expected<Protocol> p = resolve_protocol(name);
    ASSERT_TRUE(p) << p.error().str();
    for (const Condition& c : p->conditions) {
      const Expected<std::unique_ptr<LiveTask>> task =
          make_live_task(c, 1, LiveInput{b.pipeline, nullptr}, nullptr, name);
      EXPECT_TRUE(task) << name << " " << c.id << ": " << task.error().str();
    }
  }
}

TEST(LiveTrial, ASchemeThatIsNotRunLiveIsRefusedWithItsCondition) {
  Bench b;
  CountingSink sink;
  Condition c;
  c.id = "direct";
  c.line = 12;
  c.control.scheme = ControlScheme::kDirect;
  c.task.kind = TaskKind::kReachGrasp;
  const Expected<std::shared_ptr<LiveTrial>> trial =
      make_live_trial(c, 1, sink, b.pipeline, {}, "study.db (its protocol)");
  ASSERT_FALSE(trial);
  EXPECT_EQ(trial.error().str(),
            "study.db (its protocol):12: condition 'direct': the direct scheme on the "
            "reach_grasp task is run by the scripted user's runner only; a live trial runs "
            "template, shelf and reach-and-grasp tasks with their own schemes (conditions)");
}

// A driver that stands in for a person: every trial succeeds after 2 s, with one sample,
// and every questionnaire gets the same NASA-TLX answers.
class FakePerson final : public TrialDriver {
 public:
  std::vector<std::string> calls;
  void condition_starts(const Condition& c, const TrialKey& first) override {
    calls.push_back("instructions " + c.id + " " + std::to_string(first.trial_index));
  }
  Expected<TrialOutcome> run_trial(const Condition& c, const TrialKey& key, std::uint64_t,
                                   TrialSink& sink) override {
    calls.push_back("trial " + c.id + " " + std::to_string(key.trial_index));
    sink.event(1.0, "grasp", "cube");
    TrialOutcome out;
    out.success = true;
    out.duration_s = 2.0;
    out.metrics_json = R"({"state_transitions":3})";
    return out;
  }
  std::optional<std::map<std::string, std::string>> answers(const std::string& where,
                                                            const Questionnaire& q) override {
    calls.push_back("answers " + where + " " + q.id);
    return std::map<std::string, std::string>{{"mental_demand", "40"},   {"physical_demand", "20"},
                                              {"temporal_demand", "35"}, {"performance", "25"},
                                              {"effort", "45"},          {"frustration", "30"}};
  }
  std::string who() const override { return "person"; }
};

TEST(LiveSession, TheDriversTrialsAndAnswersGoIntoTheLogInThePlannedOrder) {
  const std::string db = test::make_temp_dir("live-session") + "/study.db";
  const Expected<Protocol> p = load_protocol_string(R"(id: live
title: Live
design: within
order: fixed
trials_per_condition: 2
conditions:
  - id: a
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: true}
    task: {kind: template_goal, time_limit_s: 5}
    questionnaires: [nasa_tlx]
  - id: b
    robot: panda
    scene: table
    control: {scheme: template, template: grasp, automaton: false}
    task: {kind: template_goal, time_limit_s: 5}
    questionnaires: [nasa_tlx]
)",
                                                    "live.yaml");
  ASSERT_TRUE(p) << p.error().str();
  Expected<std::unique_ptr<StudyLog>> log = StudyLog::open(db, p->id, p->text);
  ASSERT_TRUE(log);
  FakePerson person;
  SessionOptions o;
  o.participant_id = "P07";
  o.group = "left-handed";
  o.driver = &person;
  const Expected<SessionReport> r = run_session(*p, **log, o);
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_THAT(person.calls,
              ElementsAre("instructions a 1", "trial a 1", "trial a 2", "answers a nasa_tlx",
                          "instructions b 1", "trial b 1", "trial b 2", "answers b nasa_tlx"));
  log->reset();
  EXPECT_THAT(db_rows(db,
                      "SELECT condition_id, trial_index, status, success, duration_s FROM "
                      "trials ORDER BY trial_id"),
              ElementsAre("a|1|completed|1|2.0", "a|2|completed|1|2.0", "b|1|completed|1|2.0",
                          "b|2|completed|1|2.0"));
  EXPECT_THAT(db_rows(db,
                      "SELECT COUNT(*) FROM events WHERE kind = 'participant' AND detail LIKE "
                      "'person seed %'"),
              ElementsAre("4"));
  EXPECT_THAT(db_rows(db, "SELECT COUNT(*) FROM events WHERE kind = 'synthetic_user'"),
              ElementsAre("0"));
  EXPECT_THAT(
      db_rows(db, "SELECT condition_id, COUNT(*) FROM questionnaire_items GROUP BY condition_id"),
      ElementsAre("a|6", "b|6"));
  EXPECT_THAT(db_rows(db, "SELECT COUNT(*) FROM questionnaire_scores"), ElementsAre("2"));
  EXPECT_THAT(db_rows(db, "SELECT participant_id, group_name FROM participants"),
              ElementsAre("P07|left-handed"));
}

}  // namespace
}  // namespace scs::study
