// A task's live trial (core/study/live_trial.h) is judged by the same judge as its headless
// trial (core/study/task_judge.h): the scripted user's input of a headless trial, given
// to a live trial tick by tick as a person's would be, gives the same verdict, the same
// metrics, the same final state and the same input recording (so `scstudio replay`
// replays a live trial as it replays a headless one).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/input/command_recording.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "core/study/condition_trial.h"
#include "core/study/live_trial.h"
#include "core/study/trial_recording.h"

namespace scs::study {
namespace {

struct NullSink final : TrialSink {
  void tick(const SampleRecord&, const ControlLoop&, const std::vector<double>&) override {}
  void event(double, const std::string&, const std::string&) override {}
};

// The person at the device gives what the recording holds, one tick per call.
class RecordedPerson {
 public:
  explicit RecordedPerson(CommandRecording recording)
      : recording_(std::move(recording)), play_(recording_) {}
  [[nodiscard]] InputCommand dof(std::int64_t) {
    const CommandSample* s = next();
    InputCommand input;
    input.c = Eigen::VectorXd::Zero(2);
    if (s == nullptr) return input;
    const adof::DofCommand d = dof_command(*s);
    input.c << d.c.x(), d.c.y();
    input.pressed.set(static_cast<std::size_t>(Action::kNextMode), d.next_mode);
    input.pressed.set(static_cast<std::size_t>(Action::kPreviousMode), d.previous_mode);
    input.pressed.set(static_cast<std::size_t>(Action::kCardinalFallback), d.fallback);
    input.pressed.set(static_cast<std::size_t>(Action::kAcceptDof), d.accept);
    return input;
  }
  // A template's: the held stick x and gripper buttons, the autonomy button pressed on the
  // tick of an autonomy event.
  [[nodiscard]] InputCommand template_input(std::int64_t) {
    const CommandSample* s = next();
    InputCommand input;
    if (s != nullptr) {
      input.x = template_x(*s);
      if (s->buttons.size() == 2) {
        input.held.set(static_cast<std::size_t>(Action::kGripperClose), s->buttons[0] != 0);
        input.held.set(static_cast<std::size_t>(Action::kGripperOpen), s->buttons[1] != 0);
      }
    }
    for (const std::string& e : events_) {
      if (e == "autonomy_on" || e == "autonomy_off") {
        input.pressed.set(static_cast<std::size_t>(Action::kAutonomyToggle));
      }
    }
    return input;
  }
  [[nodiscard]] InputCommand arbitration(std::int64_t) {
    const CommandSample* s = next();
    return s == nullptr ? InputCommand{} : arbitration_input(*s, 0);
  }

 private:
  const CommandSample* next() { return play_.at(tick_++, events_); }
  CommandRecording recording_;
  CommandPlayback play_;
  std::vector<std::string> events_;
  std::int64_t tick_ = 0;
};

// The GUI's runner without its thread: a fresh loop for the trial and for every reach
// goal that asks for one (the runner's reset).
struct LiveBench {
  Robot robot;
  Scene scene;
  ControlLoopOptions options;  // the GUI's runner is reset with the trial's
  std::unique_ptr<ControlLoop> loop;
  bool reset_asked = false;
  LiveBench(const std::string& robot_id, const std::string& scene_name,
            ControlLoopOptions loop_options = {})
      : robot(resolve_robot(robot_id).value()),
        scene(load_scene_by_name(scene_name).value()),
        options(loop_options) {
    fresh();
  }
  void fresh() {
    loop = std::move(ControlLoop::create(robot.model, robot.spec, scene, options).value());
  }
  void run(LiveTrial& trial, std::int64_t max_ticks) {
    for (std::int64_t tick = 0; tick < max_ticks && !trial.status().ended; ++tick) {
      if (reset_asked) {
        fresh();
        reset_asked = false;
      }
      const Command c = trial.next_command(tick, loop->sim().time_s(), *loop);
      trial.ticked(loop->tick(c), *loop);
    }
  }
};

void expect_same_trial(const TrialOutcome& headless, const TrialOutcome& live) {
  EXPECT_EQ(live.success, headless.success);
  EXPECT_EQ(live.failure, headless.failure);
  EXPECT_EQ(live.duration_s, headless.duration_s);
  EXPECT_EQ(live.metrics_json, headless.metrics_json);
  EXPECT_EQ(live.final_state_json, headless.final_state_json);
  EXPECT_EQ(live.input_recording, headless.input_recording);
}

TEST(LiveJudge, AShelfTrialDrivenLiveIsJudgedAsItsHeadlessTrial) {
  Condition c;
  c.id = "classic";
  c.robot = "jaco";
  c.scene = "shelf";
  c.control.scheme = ControlScheme::kClassicModes;
  c.task.kind = TaskKind::kShelf;
  c.task.objects = {"shelf_can"};
  c.task.time_limit_s = 240.0;
  TrialResources resources;
  NullSink sink;
  const Expected<TrialOutcome> headless =
      run_condition_trial(c, SyntheticUser::kExpert, 3, resources, sink);
  ASSERT_TRUE(headless) << headless.error().str();
  ASSERT_TRUE(headless->success) << headless->failure;  // a judged success, not a time-out

  Expected<CommandRecording> recording = parse_command_recording(headless->input_recording, "");
  ASSERT_TRUE(recording) << recording.error().str();
  RecordedPerson person(std::move(recording.value()));
  LiveInput input{nullptr, [&](std::int64_t t, double) { return person.dof(t); }};
  Expected<std::unique_ptr<LiveTask>> task = make_live_task(c, 3, input, nullptr);
  ASSERT_TRUE(task) << task.error().str();
  NullSink live_sink;
  LiveTrial trial(live_sink, std::move(task.value()));
  LiveBench bench("jaco", "shelf");
  bench.run(trial, 300'000);
  const Expected<TrialOutcome> live = trial.wait();
  ASSERT_TRUE(live) << live.error().str();
  expect_same_trial(*headless, *live);
  EXPECT_THAT(live->metrics_json, ::testing::HasSubstr("\"objects_placed\":1"));
}

TEST(LiveJudge, AReachTrialDrivenLiveIsJudgedAsItsHeadlessTrial) {
  Condition c;
  c.id = "adaptive";
  c.robot = "panda";
  c.scene = "table";
  c.control.scheme = ControlScheme::kArbitration;
  c.control.arbitration_method = "adaptive";
  c.task.kind = TaskKind::kReachGrasp;
  c.task.time_limit_s = 900.0;
  TrialResources resources;
  NullSink sink;
  const Expected<TrialOutcome> headless =
      run_condition_trial(c, SyntheticUser::kExpert, 2, resources, sink);
  ASSERT_TRUE(headless) << headless.error().str();
  ASSERT_TRUE(headless->success) << headless->failure;

  Expected<CommandRecording> recording = parse_command_recording(headless->input_recording, "");
  ASSERT_TRUE(recording) << recording.error().str();
  RecordedPerson person(std::move(recording.value()));
  LiveInput input{nullptr, [&](std::int64_t t, double) { return person.arbitration(t); }};
  Expected<std::unique_ptr<LiveTask>> task =
      make_live_task(c, 2, input, resources.reach_agent().value());
  ASSERT_TRUE(task) << task.error().str();
  LiveBench bench("panda", "table");
  LiveTrialHooks hooks;
  hooks.fresh_scene = [&bench] { bench.reset_asked = true; };
  NullSink live_sink;
  LiveTrial trial(live_sink, std::move(task.value()), hooks);
  bench.run(trial, 2'000'000);
  const Expected<TrialOutcome> live = trial.wait();
  ASSERT_TRUE(live) << live.error().str();
  expect_same_trial(*headless, *live);
  EXPECT_THAT(live->metrics_json, ::testing::HasSubstr("\"goals_grasped\":4"));
}

TEST(LiveJudge, ATemplateTrialDrivenLiveEndsAndRecordsAsItsHeadlessTrial) {
  // With the automaton (the stick at rest, then the press) and by hand (the stick every
  // tick): the live trial, its controllers seeded as the headless trial's and its loop
  // built with the trial's options, ends where the headless trial ended, with the same
  // recording.
  for (const bool automaton : {true, false}) {
    SCOPED_TRACE(automaton ? "automaton" : "by hand");
    Condition c;
    c.id = "grasp";
    c.robot = "panda";
    c.scene = "table";
    c.control.scheme = ControlScheme::kTemplate;
    c.control.template_name = "grasp";
    c.control.automaton = automaton;
    c.task.kind = TaskKind::kTemplateGoal;
    c.task.time_limit_s = 20.0;
    TrialResources resources;
    NullSink sink;
    const Expected<TrialOutcome> headless =
        run_condition_trial(c, SyntheticUser::kExpert, 3, resources, sink);
    ASSERT_TRUE(headless) << headless.error().str();

    Expected<CommandRecording> recording = parse_command_recording(headless->input_recording, "");
    ASSERT_TRUE(recording) << recording.error().str();
    RecordedPerson person(std::move(recording.value()));
    LiveInput input{nullptr, [&](std::int64_t t, double) { return person.template_input(t); }};
    Expected<std::unique_ptr<LiveTask>> task = make_live_task(c, 3, input, nullptr);
    ASSERT_TRUE(task) << task.error().str();
    NullSink live_sink;
    LiveTrial trial(live_sink, std::move(task.value()));
    LiveBench bench("panda", "table", trial_loop_options(c, 3));
    bench.run(trial, 100'000);
    const Expected<TrialOutcome> live = trial.wait();
    ASSERT_TRUE(live) << live.error().str();
    EXPECT_EQ(live->success, headless->success);
    EXPECT_EQ(live->failure, headless->failure);
    EXPECT_EQ(live->duration_s, headless->duration_s);
    EXPECT_EQ(live->final_state_json, headless->final_state_json);
    EXPECT_EQ(live->input_recording, headless->input_recording);
  }
}

}  // namespace
}  // namespace scs::study
