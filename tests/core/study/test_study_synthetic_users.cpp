// `--user beginner|expert` drives every kind of condition of the shipped protocols: for the
// same trial seed the two synthetic participants differ in what a study measures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/study/condition_trial.h"
#include "core/study/protocol.h"

namespace scs::study {
namespace {

// Keeps the trial's events; the ticks only count.
class EventSink final : public TrialSink {
 public:
  void tick(const SampleRecord&, const ControlLoop&, const std::vector<double>&) override {
    ++ticks;
  }
  void event(double t_s, const std::string& kind, const std::string& detail) override {
    events.push_back({t_s + t_offset_s, kind, detail});
  }
  struct Event {
    double t_s;
    std::string kind, detail;
  };
  std::vector<Event> events;
  long long ticks = 0;
  [[nodiscard]] double first(const std::string& kind) const {
    for (const Event& e : events) {
      if (e.kind == kind) return e.t_s;
    }
    return -1.0;
  }
};

struct UserRun {
  TrialOutcome outcome;
  EventSink sink;
};

UserRun run_trial(const std::string& protocol, const std::string& condition, SyntheticUser user,
                  TrialResources& resources) {
  const Expected<Protocol> p = resolve_protocol(protocol);
  EXPECT_TRUE(p) << p.error().str();
  const Condition* c = p->condition(condition);
  EXPECT_NE(c, nullptr) << condition;
  UserRun run;
  const Expected<TrialOutcome> outcome = run_condition_trial(*c, user, 4242, resources, run.sink);
  EXPECT_TRUE(outcome) << outcome.error().str();
  if (outcome) run.outcome = *outcome;
  return run;
}

// The Shelf task: the beginner presses more slowly and hesitates over the suggestions; this
// participant (seed) takes longer over the task in both conditions. Not every one does with
// the adaptive DoF (docs/study-sessions.md: the session of seed 1 is not slower there).
TEST(SyntheticUsers, TheShelfTasksBeginnerTakesLongerThanTheExpertInBothConditions) {
  TrialResources resources;
  for (const char* condition : {"classic", "adaptive"}) {
    const UserRun beginner =
        run_trial("dof-shelf-jaco", condition, SyntheticUser::kBeginner, resources);
    const UserRun expert =
        run_trial("dof-shelf-jaco", condition, SyntheticUser::kExpert, resources);
    EXPECT_GT(beginner.outcome.duration_s, expert.outcome.duration_s + 1.0)
        << condition << ": beginner " << beginner.outcome.duration_s << " s, expert "
        << expert.outcome.duration_s << " s";
  }
}

// Pouring: by hand, the beginner's slower looks and wrong pushes take longer; with the
// automaton, the participant's part is the button press, which the beginner makes later.
TEST(SyntheticUsers, ThePourBeginnerIsSlowerByHandAndPressesTheAutonomyButtonLater) {
  TrialResources resources;
  const UserRun hand_b =
      run_trial("sct-pour-automaton", "template", SyntheticUser::kBeginner, resources);
  const UserRun hand_e =
      run_trial("sct-pour-automaton", "template", SyntheticUser::kExpert, resources);
  EXPECT_GT(hand_b.outcome.duration_s, hand_e.outcome.duration_s + 1.0)
      << "beginner " << hand_b.outcome.duration_s << " s, expert " << hand_e.outcome.duration_s;
  const UserRun auto_b =
      run_trial("sct-pour-automaton", "template_automaton", SyntheticUser::kBeginner, resources);
  const UserRun auto_e =
      run_trial("sct-pour-automaton", "template_automaton", SyntheticUser::kExpert, resources);
  const double press_b = auto_b.sink.first("autonomy_on");
  const double press_e = auto_e.sink.first("autonomy_on");
  ASSERT_GE(press_e, 0.0);
  EXPECT_GT(press_b, press_e) << "beginner presses at " << press_b << " s, expert " << press_e;
  // Until the press the robot stands still: no command from anyone.
  EXPECT_GE(press_e, 0.12);
}

// Reach and grasp: the beginner's slow and wrong presses take longer to every goal.
TEST(SyntheticUsers, TheReachTasksBeginnerTakesLongerThanTheExpert) {
  TrialResources resources;
  const UserRun beginner =
      run_trial("arbitration-reach", "sa", SyntheticUser::kBeginner, resources);
  const UserRun expert = run_trial("arbitration-reach", "sa", SyntheticUser::kExpert, resources);
  EXPECT_GT(beginner.outcome.duration_s, expert.outcome.duration_s + 1.0)
      << "beginner " << beginner.outcome.duration_s << " s, expert " << expert.outcome.duration_s;
}

// The protocol's time limit is per trial: a reach trial with every goal in it ends at the
// limit, not after the limit per goal.
TEST(SyntheticUsers, TheReachTasksTimeLimitHoldsForTheWholeTrial) {
  Expected<Protocol> p = resolve_protocol("arbitration-reach");
  ASSERT_TRUE(p) << p.error().str();
  Condition c = *p->condition("direct");
  c.task.time_limit_s = 20.0;  // less than the expert needs for the four goals (about 35 s)
  TrialResources resources;
  EventSink sink;
  const Expected<TrialOutcome> out =
      run_condition_trial(c, SyntheticUser::kExpert, 4242, resources, sink);
  ASSERT_TRUE(out) << out.error().str();
  EXPECT_FALSE(out->success);
  EXPECT_NEAR(out->duration_s, 20.0, 0.01);
  EXPECT_EQ(out->failure.rfind("time limit of the run reached at '", 0), 0u) << out->failure;
}

}  // namespace
}  // namespace scs::study
