// Participant models (docs/synthetic-participants.md): the shipped presets are today's
// built-in numbers and run the same trials bit for bit; every mistake in a model file is
// reported with its exact text, line, column and key; and a parameter changes what the
// scripted user does in a way a study would notice.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/arbitration/agent_factory.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/study/arbitration_study.h"
#include "core/study/condition_trial.h"
#include "core/study/dof_scripted_user.h"
#include "core/study/participant_model.h"
#include "core/study/protocol.h"
#include "support/test_paths.h"

namespace scs::study {

// Readable failures: the model's numbers, not its bytes.
void PrintTo(const ParticipantModel& m, std::ostream* os) {
  const auto r = [](const UniformRange& x) {
    return "[" + std::to_string(x.min) + ", " + std::to_string(x.max) + "]";
  };
  const ShelfParticipant& s = m.shelf;
  *os << m.name << ": fast " << m.reaction_time_s.fast_probability << " "
      << r(m.reaction_time_s.fast_s) << ", slow " << r(m.reaction_time_s.slow_s) << ", error "
      << m.error_rate << ", axis " << axis_preference_name(m.axis_preference) << ", autonomy "
      << r(m.autonomy_press_delay_s) << ", misjudge " << m.direct_misjudge_max_rad
      << ", shelf interval " << r(s.press_interval_s) << " reaction " << s.press_reaction_max_s
      << " jitter " << s.approach_height_jitter_m << " helps " << r(s.helps_cos) << " "
      << s.helps_min_m << " accept " << r(s.accept_cos) << " " << r(s.accept_ratio);
}

namespace {

// A valid model; each case below changes one line of it.
const std::string kModel =
    "name: slow\n"                              // 1
    "reaction_time_s:\n"                        // 2
    "  fast_probability: 0.3\n"                 // 3
    "  fast: [0.04, 0.09]\n"                    // 4
    "  slow: [0.2, 0.9]\n"                      // 5
    "error_rate: 0.35\n"                        // 6
    "axis_preference: any_helpful\n"            // 7
    "autonomy_button: {delay_s: [0.2, 0.9]}\n"  // 8
    "direct: {misjudge_max_rad: 0.8}\n"         // 9
    "shelf:\n"                                  // 10
    "  press_interval_s: [0.35, 0.6]\n"         // 11
    "  press_reaction_max_s: 0.6\n"             // 12
    "  approach_height_jitter_m: 0.03\n"        // 13
    "  mode_switching:\n"                       // 14
    "    helps_cos: [0.2, 0.4]\n"               // 15
    "    helps_min_m: 0.004\n"                  // 16
    "    accept_cos: [0.75, 0.9]\n"             // 17
    "    accept_ratio: [2.5, 3.5]\n";           // 18

std::string with(const std::string& from, const std::string& to) {
  std::string s = kModel;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string error_of(const std::string& yaml) {
  const Expected<ParticipantModel> m = load_participant_string(yaml, "p.yaml");
  return m.ok() ? "loaded" : m.error().str();
}

TEST(ParticipantModel, AValidFileLoadsEveryParameter) {
  const Expected<ParticipantModel> m = load_participant_string(kModel, "p.yaml");
  ASSERT_TRUE(m.ok()) << m.error().str();
  ParticipantModel want = builtin_participant(true);
  want.name = "slow";  // the file is the beginner's numbers under another name
  EXPECT_EQ(*m, want);
}

TEST(ParticipantModel, EveryMistakeNamesItsLineColumnAndKey) {
  const struct {
    std::string yaml, error;
  } cases[] = {
      // a misspelt top-level key
      {with("error_rate:", "eror_rate:"),
       "p.yaml:6:1: unknown key 'eror_rate'; did you mean 'error_rate'? (eror_rate)"},
      // a misspelt key in a section
      {with("accept_ratio:", "accept_rato:"),
       "p.yaml:18:5: unknown key 'accept_rato'; did you mean 'accept_ratio'? "
       "(shelf.mode_switching.accept_rato)"},
      // a required key missing
      {with("error_rate: 0.35\n", ""),
       "p.yaml:1:1: missing required key 'error_rate' (error_rate)"},
      // a probability above 1
      {with("error_rate: 0.35", "error_rate: 1.5"),
       "p.yaml:6:13: expected a number in [0, 1], got 1.5 (error_rate)"},
      // a number in quotes
      {with("fast_probability: 0.3", "fast_probability: \"0.3\""),
       "p.yaml:3:21: expected a number, got the string \"0.3\" (reaction_time_s.fast_probability)"},
      // an axis preference that does not exist
      {with("any_helpful", "any_helpfull"),
       "p.yaml:7:18: 'any_helpfull' is not one of best, any_helpful; did you mean 'any_helpful'? "
       "(axis_preference)"},
      // a range of one number
      {with("fast: [0.04, 0.09]", "fast: [0.04]"),
       "p.yaml:4:9: expected a range [min, max], got 1 entries (reaction_time_s.fast)"},
      // a range upside down
      {with("slow: [0.2, 0.9]", "slow: [0.9, 0.2]"),
       "p.yaml:5:9: the range's max 0.2 is below its min 0.9 (reaction_time_s.slow)"},
      // a negative delay
      {with("delay_s: [0.2, 0.9]", "delay_s: [-0.1, 0.9]"),
       "p.yaml:8:29: the range's min must be >= 0, got -0.1 (autonomy_button.delay_s[0])"},
      // a cosine above 1
      {with("accept_cos: [0.75, 0.9]", "accept_cos: [0.75, 1.2]"),
       "p.yaml:17:24: the range's max must be <= 1, got 1.2 (shelf.mode_switching.accept_cos[1])"},
      // a negative reaction bound
      {with("press_reaction_max_s: 0.6", "press_reaction_max_s: -1"),
       "p.yaml:12:25: expected a number >= 0, got -1 (shelf.press_reaction_max_s)"},
      // a section that is not a map
      {with("direct: {misjudge_max_rad: 0.8}", "direct: 0.8"),
       "p.yaml:9:9: expected a map, got a scalar (direct)"},
      // a name that cannot be a group or part of a run's key
      {with("name: slow", "name: slow user"),
       "p.yaml:1:7: 'slow user' is not a name (letters, digits, '_' and '-') (name)"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.yaml), c.error);
  EXPECT_EQ(load_participant_file("/nonexistent/p.yaml").error().str(),
            "/nonexistent/p.yaml: cannot read the participant file");
  EXPECT_EQ(resolve_participant("novice").error().str(),
            "<input>: 'novice' is not one of beginner, expert");
  EXPECT_EQ(resolve_participant("expret").error().message,
            "'expret' is not one of beginner, expert; did you mean 'expert'?");
}

// The presets ship as YAML with exactly the numbers the scripted users had built in.
TEST(ParticipantModel, TheShippedPresetsAreTheBuiltInOnes) {
  EXPECT_EQ(participant_preset_names(), (std::vector<std::string>{"beginner", "expert"}));
  for (const bool beginner : {true, false}) {
    const std::string name = beginner ? "beginner" : "expert";
    const Expected<ParticipantModel> shipped =
        load_participant_file(test::assets_dir() + "/participants/" + name + ".yaml");
    ASSERT_TRUE(shipped.ok()) << shipped.error().str();
    ParticipantModel builtin = builtin_participant(beginner);
    builtin.description = shipped->description;  // prose, not a parameter
    EXPECT_EQ(*shipped, builtin) << name;
    const Expected<ParticipantModel> resolved = resolve_participant(name);
    ASSERT_TRUE(resolved.ok()) << resolved.error().str();
    EXPECT_EQ(resolved->name, name);
    EXPECT_EQ(*resolved, *shipped);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const DofUserProfile a = draw_dof_user(seed, shipped->shelf);
      const DofUserProfile b = draw_dof_user(seed, beginner);
      EXPECT_EQ(a.press_interval_s, b.press_interval_s);
      EXPECT_EQ(a.good_cos, b.good_cos);
      EXPECT_EQ(a.accept_ratio, b.accept_ratio);
      EXPECT_EQ(a.helps_cos, b.helps_cos);
    }
  }
  // The two differ where the papers' groups do.
  EXPECT_GT(builtin_participant(true).error_rate, builtin_participant(false).error_rate);
}

// A trial with the preset read from its file is the built-in preset's trial, bit for bit:
// the same input recording and the same final state.
TEST(ParticipantModel, ATrialWithTheShippedPresetEqualsTheBuiltInOneBitForBit) {
  const Expected<study::Protocol> p = study::resolve_protocol("arbitration-reach");
  ASSERT_TRUE(p) << p.error().str();
  const study::Condition c = *p->condition("sa");  // every goal: some hundred presses
  struct Sink final : study::TrialSink {
    void tick(const SampleRecord&, const ControlLoop&, const std::vector<double>&) override {}
    void event(double, const std::string&, const std::string&) override {}
  };
  const Expected<ParticipantModel> shipped = resolve_participant("beginner");
  ASSERT_TRUE(shipped.ok()) << shipped.error().str();
  study::TrialResources resources;
  Sink a, b;
  const Expected<study::TrialOutcome> from_file =
      study::run_condition_trial(c, *shipped, 7, resources, a);
  const Expected<study::TrialOutcome> builtin =
      study::run_condition_trial(c, study::SyntheticUser::kBeginner, 7, resources, b);
  ASSERT_TRUE(from_file.ok()) << from_file.error().str();
  ASSERT_TRUE(builtin.ok()) << builtin.error().str();
  EXPECT_FALSE(from_file->input_recording.empty());
  EXPECT_EQ(from_file->input_recording, builtin->input_recording);
  EXPECT_EQ(from_file->final_state_json, builtin->final_state_json);
  EXPECT_EQ(from_file->metrics_json, builtin->metrics_json);
}

// The reach task without assistance (direct), kinematic: the same participant, seeds and
// goals, with the preset's error rate and with ten times it.
TEST(ParticipantModel, AHigherErrorRateNeedsMoreStepsToTheGoals) {
  Expected<arb::ArbitrationSettings> settings = arb::load_shipped_arbitration_settings();
  ASSERT_TRUE(settings.ok()) << settings.error().str();
  Expected<std::shared_ptr<const arb::ReachAgent>> agent =
      arb::make_reach_agent("greedy", settings->task);
  ASSERT_TRUE(agent.ok()) << agent.error().str();
  const Expected<Robot> robot = resolve_robot("panda");
  ASSERT_TRUE(robot.ok()) << robot.error().str();
  const Expected<Scene> scene = load_scene_by_name("table");
  ASSERT_TRUE(scene.ok()) << scene.error().str();
  ArbitrationStudyOptions options;
  options.method = arb::ArbitrationMethod::kDirect;
  options.max_steps_per_trial = 5000;  // a sloppy participant gets there too, eventually
  options.settings = *settings;
  const Expected<KinematicReachSetup> setup = kinematic_reach_setup(*robot, *scene, options);
  ASSERT_TRUE(setup.ok()) << setup.error().str();
  const auto steps = [&](double error_rate) {
    options.user = builtin_participant(true);
    options.user.error_rate = error_rate;
    int total = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      options.user_seed = seed;
      const ArbitrationStudyResult r =
          run_kinematic_arbitration_study(setup->goals_W, setup->p_WS0, options, **agent);
      total += r.total_steps();
    }
    return total;
  };
  const int careful = steps(0.05);
  const int sloppy = steps(0.5);
  // A wrong press undoes a right one: half of them wrong takes several times the steps.
  EXPECT_GT(sloppy, 2 * careful) << "error rate 0.05: " << careful << " steps, 0.5: " << sloppy;
}

// The Shelf task's classic modes: a participant who presses "next mode" at most every
// 1.2 s instead of the expert's 0.25-0.4 s takes longer to retrieve the can, the same
// number of mode switches or so each waiting longer.
TEST(ParticipantModel, ASlowerPressIntervalTakesLongerOnTheShelf) {
  const Expected<study::Protocol> p = study::resolve_protocol("dof-shelf-jaco");
  ASSERT_TRUE(p) << p.error().str();
  study::Condition c = *p->condition("classic");
  c.task.objects = {"shelf_can"};
  struct Sink final : study::TrialSink {
    void tick(const SampleRecord&, const ControlLoop&, const std::vector<double>&) override {}
    void event(double, const std::string& kind, const std::string&) override {
      if (kind == "mode_switch") ++switches;
    }
    int switches = 0;
  };
  study::TrialResources resources;
  struct Run {
    double duration_s = 0.0;
    int switches = 0;
  };
  const auto run = [&](const ParticipantModel& m) {
    Sink sink;
    const Expected<study::TrialOutcome> out =
        study::run_condition_trial(c, m, 4242, resources, sink);
    EXPECT_TRUE(out.ok()) << out.error().str();
    EXPECT_TRUE(out.ok() && out->success) << (out.ok() ? out->failure : "");
    return Run{out.ok() ? out->duration_s : 0.0, sink.switches};
  };
  ParticipantModel slow = builtin_participant(false);
  slow.shelf.press_interval_s = {1.2, 1.2};
  const Run quick = run(builtin_participant(false));
  const Run slower = run(slow);
  EXPECT_GT(slower.duration_s, quick.duration_s + 3.0)
      << "expert " << quick.duration_s << " s (" << quick.switches << " mode switches), slow "
      << slower.duration_s << " s (" << slower.switches << ")";
}

// With the automaton, the participant's part is the autonomy button: the model says when.
TEST(ParticipantModel, TheAutonomyButtonIsPressedAfterTheModelsDelay) {
  const Expected<study::Protocol> p = study::resolve_protocol("sct-pour-automaton");
  ASSERT_TRUE(p) << p.error().str();
  study::Condition c = *p->condition("template_automaton");
  c.task.time_limit_s = 3.0;
  struct Sink final : study::TrialSink {
    void tick(const SampleRecord& s, const ControlLoop&, const std::vector<double>&) override {
      if (ticks++ == 0) p_WT0 = s.X_WT.translation();
      if (press_s < 0.0) moved_m = std::max(moved_m, (s.X_WT.translation() - p_WT0).norm());
    }
    void event(double t_s, const std::string& kind, const std::string&) override {
      if (kind == "autonomy_on" && press_s < 0.0) press_s = t_s;
    }
    double press_s = -1.0;
    long long ticks = 0;
    Eigen::Vector3d p_WT0 = Eigen::Vector3d::Zero();
    double moved_m = 0.0;  // the hand's largest distance from its start before the press
  };
  ParticipantModel late = builtin_participant(false);
  late.autonomy_press_delay_s = {2.0, 2.0};
  study::TrialResources resources;
  Sink sink;
  const Expected<study::TrialOutcome> out = study::run_condition_trial(c, late, 5, resources, sink);
  ASSERT_TRUE(out.ok()) << out.error().str();
  EXPECT_NEAR(sink.press_s, 2.0, 0.002);  // the first tick at or after the delay
  EXPECT_LT(sink.moved_m, 1e-3) << "nobody commands the robot before the press";
}

}  // namespace
}  // namespace scs::study
