// Batch sweep specs: the axes expand into one run per combination (robot x task x control
// x user x seed, a task only with the schemes that run it), and every mistake a user can
// make in a spec is reported with its exact text, line, column and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/batch/batch_spec.h"
#include "core/study/protocol.h"
#include "core/study/study_log.h"
#include "support/test_paths.h"

namespace scs::batch {
namespace {

using ::testing::ElementsAre;

// A valid spec; each case below changes one line of it.
const std::string kSpec =
    "id: sweep\n"                                                                    // 1
    "robots: [panda]\n"                                                              // 2
    "tasks:\n"                                                                       // 3
    "  reach: {scene: table, kind: reach_grasp, time_limit_s: 1}\n"                  // 4
    "  shelf: {scene: shelf, kind: shelf, objects: [shelf_can], time_limit_s: 1}\n"  // 5
    "controls:\n"                                                                    // 6
    "  direct: {scheme: direct}\n"                                                   // 7
    "  arb: {scheme: arbitration, method: [adaptive, sa]}\n"                         // 8
    "users: [expert]\n"                                                              // 9
    "seeds: [1, 2]\n";                                                               // 10

std::string with(const std::string& from, const std::string& to) {
  std::string s = kSpec;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string error_of(const std::string& yaml) {
  const Expected<BatchSpec> s = load_batch_spec_string(yaml, "s.yaml");
  return s.ok() ? "loaded" : s.error().str();
}

TEST(BatchSpec, TheAxesExpandIntoOneRunPerCombinationThatARunnerRuns) {
  const Expected<BatchSpec> s = load_batch_spec_string(kSpec, "s.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  std::vector<std::string> ids;
  for (const study::Condition& c : s->conditions) ids.push_back(c.id);
  // The shelf task has no arbitration runner: those two combinations are not runs.
  EXPECT_THAT(ids, ElementsAre("panda.reach.direct", "panda.reach.arb-adaptive",
                               "panda.reach.arb-sa", "panda.shelf.direct"));
  EXPECT_EQ(s->unfit_combinations, 2);
  ASSERT_EQ(s->runs.size(), 8u);  // 4 conditions x 1 user x 2 seeds
  EXPECT_EQ(s->runs[3].participant_id, "panda.reach.arb-adaptive/expert/seed-2");
  EXPECT_EQ(s->runs[3].seed, 2u);
  EXPECT_EQ(s->runs[3].index, 3);
  EXPECT_EQ(s->conditions[1].control.arbitration_method, "adaptive");
  EXPECT_EQ(s->conditions[3].task.objects, std::vector<std::string>{"shelf_can"});
  EXPECT_EQ(s->sha256.size(), 64u);
}

TEST(BatchSpec, ItsStudyProtocolHasOneConditionPerRobotTaskAndControl) {
  const Expected<BatchSpec> s =
      load_batch_spec_string(with("users: [expert]", "users: [beginner, expert]") +
                                 "record: {samples_hz: 10, events: false}\n",
                             "s.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->runs.size(), 16u);
  EXPECT_EQ(s->record.samples_hz, 10.0);
  EXPECT_FALSE(s->record.events);
  const Expected<study::Protocol> p = study::load_protocol_string(s->protocol_yaml, "p");
  ASSERT_TRUE(p.ok()) << p.error().str();
  ASSERT_EQ(p->conditions.size(), 4u);
  EXPECT_EQ(p->conditions[2].id, "panda.reach.arb-sa");
  EXPECT_EQ(p->conditions[2].control.arbitration_method, "sa");
  EXPECT_EQ(p->conditions[3].task.objects, std::vector<std::string>{"shelf_can"});
  EXPECT_EQ(p->sample_rate_hz, 10.0);
  // Two specs never share a protocol (its first line carries the spec's hash).
  const Expected<BatchSpec> other = load_batch_spec_string(kSpec + "# another\n", "s.yaml");
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->sha256, s->sha256);
}

TEST(BatchSpec, SettingListsAndSeedRangesAreAxesToo) {
  const Expected<BatchSpec> s = load_batch_spec_string(
      "id: pour\n"
      "robots: [panda, jaco]\n"
      "tasks:\n"
      "  pour: {scene: table, kind: template_goal, time_limit_s: 60}\n"
      "controls:\n"
      "  sct: {scheme: template, template: pour, automaton: [true, false]}\n"
      "users: [expert]\n"
      "seeds: {first: 7, count: 3}\n",
      "s.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  std::vector<std::string> ids;
  for (const study::Condition& c : s->conditions) ids.push_back(c.id);
  EXPECT_THAT(ids, ElementsAre("panda.pour.sct-auto", "panda.pour.sct-hand", "jaco.pour.sct-auto",
                               "jaco.pour.sct-hand"));
  EXPECT_TRUE(s->conditions[0].control.automaton);
  EXPECT_FALSE(s->conditions[1].control.automaton);
  ASSERT_EQ(s->runs.size(), 12u);
  EXPECT_EQ(s->runs[2].seed, 9u);
  EXPECT_EQ(s->runs[2].participant_id, "panda.pour.sct-auto/expert/seed-9");
}

TEST(BatchSpec, EveryMistakeNamesItsLineColumnAndKey) {
  // 1. a misspelt top-level key
  EXPECT_EQ(error_of(with("robots: [panda]", "robot: [panda]")),
            "s.yaml:2:1: unknown key 'robot'; did you mean 'robots'? (robot)");
  // 2. a robot that does not exist
  EXPECT_EQ(error_of(with("[panda]", "[pand]")),
            "s.yaml:2:10: no robot 'pand' (known: edan, jaco, justin, panda); did you mean "
            "'panda'? (robots[0])");
  // 3. a scene that does not exist
  EXPECT_EQ(error_of(with("scene: table", "scene: tabel")),
            "s.yaml:4:18: no scene 'tabel' (known: kitchen, shelf, table); did you mean 'table'? "
            "(tasks.reach.scene)");
  // 4. a task kind that does not exist
  EXPECT_EQ(error_of(with("reach_grasp", "reach_grab")),
            "s.yaml:4:31: 'reach_grab' is not one of template_goal, shelf, reach_grasp, "
            "sct_trial; did you "
            "mean 'reach_grasp'? (tasks.reach.kind)");
  // 5. a shelf task without its objects
  EXPECT_EQ(error_of(with("objects: [shelf_can], ", "")),
            "s.yaml:5:10: the shelf task needs the objects to retrieve (objects: [...]) "
            "(tasks.shelf)");
  // 6. an object the scene does not have
  EXPECT_EQ(error_of(with("[shelf_can]", "[shelf_cann]")),
            "s.yaml:5:48: scene 'shelf' has no object 'shelf_cann'; did you mean 'shelf_can'? "
            "(tasks.shelf.objects[0])");
  // 7. a setting of another scheme
  EXPECT_EQ(error_of(with("{scheme: direct}", "{scheme: direct, method: sa}")),
            "s.yaml:7:36: method belongs to the arbitration scheme, not 'direct' "
            "(controls.direct.method)");
  // 8. an arbitration method that does not exist, in a setting list
  EXPECT_EQ(error_of(with("[adaptive, sa]", "[adaptive, blend]")),
            "s.yaml:8:49: 'blend' is not one of adaptive, sa, discretized, direct "
            "(controls.arb.method[1])");
  // 9. a control that runs none of the tasks
  EXPECT_EQ(error_of(with("  direct: {scheme: direct}\n",
                          "  direct: {scheme: direct}\n"
                          "  auto: {scheme: template, template: pour, automaton: true}\n")),
            "s.yaml:8:18: control 'auto' (template) runs none of the tasks (template_goal: "
            "template; shelf: direct, classic_modes, adaptive_dof; reach_grasp: arbitration, "
            "direct; sct_trial: template) (controls.auto.scheme)");
  // 10. a user preset that does not exist
  EXPECT_EQ(error_of(with("[expert]", "[novice]")),
            "s.yaml:9:9: 'novice' is not one of beginner, expert (users[0])");
  // 11. a seed listed twice
  EXPECT_EQ(error_of(with("[1, 2]", "[1, 1]")), "s.yaml:10:12: seed 1 is listed twice (seeds[1])");
  // 12. an empty seed range
  EXPECT_EQ(error_of(with("[1, 2]", "{first: 1, count: 0}")),
            "s.yaml:10:26: expected a whole number >= 1 (seeds.count)");
  // 13. a sample rate above the control loop's
  EXPECT_EQ(error_of(kSpec + "record: {samples_hz: 2000}\n"),
            "s.yaml:11:22: samples_hz must lie in [0, 1000] (0: none; the control loop runs at "
            "1 kHz) (record.samples_hz)");
  // 14. an id that cannot be part of a run's key
  EXPECT_EQ(error_of(with("id: sweep", "id: my sweep")),
            "s.yaml:1:5: 'my sweep' is not an id (letters, digits, '_' and '-') (id)");
  // 15. a task named twice
  EXPECT_EQ(error_of(with("  shelf: {", "  reach: {")),
            "s.yaml:5:3: duplicate key 'reach' (tasks.reach)");
  // 16. a time limit that is not positive
  EXPECT_EQ(error_of(with("time_limit_s: 1}\n  shelf", "time_limit_s: 0}\n  shelf")),
            "s.yaml:4:58: time_limit_s must be > 0, got 0 (tasks.reach.time_limit_s)");
}

// users: takes participant model files beside the presets, relative to the spec's folder;
// the model's name is the run's user, and the file is part of the spec's hash.
TEST(BatchSpec, UsersArePresetsOrParticipantFilesBesideTheSpec) {
  const std::string dir = test::make_temp_dir("batch-users");
  const std::string preset = test::read_file(test::assets_dir() + "/participants/beginner.yaml");
  const std::string sloppy = [&] {
    std::string t = preset;
    t.replace(t.find("name: beginner"), 14, "name: sloppy");
    t.replace(t.find("error_rate: 0.35"), 16, "error_rate: 0.5");
    return t;
  }();
  test::write_file(dir + "/people/sloppy.yaml", sloppy);
  const std::string spec = dir + "/spec.yaml";
  test::write_file(spec, with("users: [expert]", "users: [expert, people/sloppy.yaml]"));
  const Expected<BatchSpec> s = load_batch_spec_file(spec);
  ASSERT_TRUE(s.ok()) << s.error().str();
  ASSERT_EQ(s->users.size(), 2u);
  EXPECT_EQ(s->users[0].name, "expert");
  EXPECT_EQ(s->users[1].name, "sloppy");
  EXPECT_EQ(s->users[1].error_rate, 0.5);
  ASSERT_EQ(s->runs.size(), 16u);  // 4 conditions x 2 users x 2 seeds
  EXPECT_EQ(s->runs[2].participant_id, "panda.reach.direct/sloppy/seed-1");
  EXPECT_EQ(s->runs[2].user, 1);

  // Another participant file is another spec, though the spec's text is the same.
  test::write_file(dir + "/people/sloppy.yaml", sloppy + "# edited\n");
  const Expected<BatchSpec> edited = load_batch_spec_file(spec);
  ASSERT_TRUE(edited.ok()) << edited.error().str();
  EXPECT_EQ(edited->text, s->text);
  EXPECT_NE(edited->sha256, s->sha256);
  // Without participant files the hash is the file's, as before.
  EXPECT_EQ(load_batch_spec_string(kSpec, "s.yaml")->sha256, study::sha256_hex(kSpec));

  const auto error = [&](const std::string& users) {
    test::write_file(spec, with("users: [expert]", users));
    const Expected<BatchSpec> b = load_batch_spec_file(spec);
    return b.ok() ? "loaded" : b.error().str();
  };
  EXPECT_EQ(error("users: [expert, people/nobody.yaml]"),
            spec + ":9:17: participant file 'people/nobody.yaml' does not load: " + dir +
                "/people/nobody.yaml: cannot read the participant file (users[1])");
  test::write_file(dir + "/bad.yaml", "name: bad\nerror_rat: 0.1\n");
  EXPECT_EQ(error("users: [bad.yaml]"),
            spec + ":9:9: participant file 'bad.yaml' does not load: " + dir +
                "/bad.yaml:2:1: unknown key 'error_rat'; did you mean 'error_rate'? (error_rat) "
                "(users[0])");
  test::write_file(dir + "/expert2.yaml",
                   test::read_file(test::assets_dir() + "/participants/expert.yaml"));
  EXPECT_EQ(error("users: [expert, expert2.yaml]"),
            spec +
                ":9:17: 'expert2.yaml' is participant 'expert', as users[0] is: each user "
                "needs its own name (users[1])");
}

TEST(BatchSpec, AShardIsIOfNAndABadOneSaysWhatItShouldBe) {
  const Expected<Shard> s = parse_shard("1/3", "--shard");
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->has(4));
  EXPECT_FALSE(s->has(3));
  EXPECT_EQ(s->str(), "1/3");
  for (const char* bad : {"3/3", "1", "-1/3", "a/b", "1/0"}) {
    const Expected<Shard> b = parse_shard(bad, "--shard");
    ASSERT_FALSE(b.ok()) << bad;
    EXPECT_EQ(b.error().message,
              std::string("--shard: '") + bad + "' is not a shard I/N (0 <= I < N, e.g. 0/4)");
  }
}

// sct_trial is `scstudio trials`: the automaton on, one of its tasks' templates; a
// template control without the automaton is no run of it.
TEST(BatchSpec, AnSctTrialTaskRunsOnlyTheAutomatonOnTheTrialsTemplates) {
  const Expected<BatchSpec> s = load_batch_spec_string(
      "id: t2\n"
      "robots: [panda]\n"
      "tasks:\n"
      "  adl: {scene: table, kind: sct_trial, time_limit_s: 60}\n"
      "controls:\n"
      "  a: {scheme: template, template: [pour, drawer-open], automaton: [true, false]}\n"
      "  g: {scheme: template, template: grasp, automaton: true}\n"
      "users: [expert]\n"
      "seeds: {first: 1, count: 3}\n",
      "s.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  std::vector<std::string> ids;
  for (const study::Condition& c : s->conditions) ids.push_back(c.id);
  EXPECT_THAT(ids, ElementsAre("panda.adl.a-pour-auto", "panda.adl.a-drawer-open-auto"));
  EXPECT_EQ(s->unfit_combinations, 3);  // by hand twice, and the grasp template
  EXPECT_EQ(s->runs.size(), 6u);
  EXPECT_EQ(s->conditions[0].task.kind, study::TaskKind::kSctTrial);
}

TEST(BatchSpec, TheShippedExampleLoads) {
  const Expected<BatchSpec> s =
      load_batch_spec_file(test::assets_dir() + "/batch/table-ii-pour.yaml");
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->conditions.size(), 2u);  // Panda and Jaco
  EXPECT_EQ(s->runs.size(), 90u);       // 45 seeds each, as Table II
}

}  // namespace
}  // namespace scs::batch
