// `scstudio validate` as a template author runs it: a good file says how its goal is
// reached, every error of every bad file is printed as file:line:col: message (key), and
// the exit code says whether all were valid.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/sct/sct_yaml.h"
#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr const char* kGood = R"(name: pour
objects: [bottle, mug]
initial: translate
goal: retreat
frames:
  bottle_tip: {parent: bottle, xyz: [0, 0, 0.24]}
states:
  translate:
    mapping:
      controlled: bottle_tip
      axes: [{input: x1, translate: [1, 0, 0], gain: 0.08}]
    transitions:
      - to: tilt
        when: {distance: {a: bottle_tip, b: mug}, below: 0.12}
  tilt:
    constraints: [{max_tilt: {max_deg: 100}}]
    transitions:
      - {to: retreat, when: {angle: {a: bottle, b: world}, above_deg: 60}}
      - {to: translate, when: {distance: {a: bottle_tip, b: mug}, above: 0.2}}
  retreat: {}
)";

// Three mistakes: a misspelt frame (line 10), a rotation gain without _deg (line 11), an
// angle threshold without _deg (line 18).
constexpr const char* kThreeMistakes = R"(name: pour
objects: [bottle, mug]
initial: translate
goal: retreat
frames:
  bottle_tip: {parent: bottle, xyz: [0, 0, 0.24]}
states:
  translate:
    mapping:
      controlled: bottel
      axes: [{input: x1, rotate: [1, 0, 0], gain: 0.3}]
    transitions:
      - to: tilt
        when: {distance: {a: bottle_tip, b: mug}, below: 0.12}
  tilt:
    constraints: [{max_tilt: {max_deg: 100}}]
    transitions:
      - {to: retreat, when: {angle: {a: bottle, b: world}, above: 60}}
  retreat: {}
)";

struct Files {
  std::string dir, good, bad, unreachable;
};

Files write_files() {
  Files f;
  f.dir = test::make_temp_dir("cli-validate");
  f.good = f.dir + "/good.yaml";
  f.bad = f.dir + "/bad.yaml";
  f.unreachable = f.dir + "/unreachable.yaml";
  test::write_file(f.good, kGood);
  test::write_file(f.bad, kThreeMistakes);
  std::string unreachable = kGood;
  unreachable.replace(unreachable.find("to: retreat"), 11, "to: tilt");
  test::write_file(f.unreachable, unreachable);
  return f;
}

TEST(CliValidate, AGoodFileSaysHowItsGoalIsReached) {
  const Files f = write_files();
  const auto r = test::run_scstudio({"validate", f.good});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, f.good + ": ok (3 states, goal retreat reachable in 2 transitions)\n");
  EXPECT_EQ(r.err, "");
}

TEST(CliValidate, EveryErrorOfEveryFileIsPrintedAndTheExitCodeIsTwo) {
  const Files f = write_files();
  const auto r = test::run_scstudio({"validate", f.bad, f.good, f.unreachable});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, f.good + ": ok (3 states, goal retreat reachable in 2 transitions)\n");
  EXPECT_EQ(r.err,
            f.bad +
                ":10:19: unknown frame 'bottel'; did you mean 'bottle'? (frames are world, "
                "base, tcp, the objects [bottle, mug] and frames: [bottle_tip]) "
                "(states.translate.mapping.controlled)\n" +
                f.bad +
                ":11:45: rotation gains are in degrees per second: write gain_deg "
                "(states.translate.mapping.axes[0].gain)\n" +
                f.bad +
                ":18:60: angle thresholds are in degrees: write above_deg "
                "(states.tilt.transitions[0].when.above)\n" +
                f.unreachable +
                ":4:7: goal state 'retreat' cannot be reached from initial state 'translate' "
                "(reachable: translate, tilt) (goal)\n");
}

TEST(CliValidate, JsonListsEachFileWithItsErrors) {
  const Files f = write_files();
  const auto r = test::run_scstudio({"validate", "--json", f.good, f.bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["file"], f.good);
  EXPECT_EQ(j[0]["ok"], true);
  EXPECT_EQ(j[0]["errors"], nlohmann::json::array());
  EXPECT_EQ(j[0]["states"], 3);
  EXPECT_EQ(j[0]["goal"], "retreat");
  EXPECT_EQ(j[0]["transitions_to_goal"], 2);
  EXPECT_EQ(j[1]["file"], f.bad);
  EXPECT_EQ(j[1]["ok"], false);
  ASSERT_EQ(j[1]["errors"].size(), 3u);
  const auto& e = j[1]["errors"][1];
  EXPECT_EQ(e["line"], 11);
  EXPECT_EQ(e["column"], 45);
  EXPECT_EQ(e["message"], "rotation gains are in degrees per second: write gain_deg");
  EXPECT_EQ(e["key"], "states.translate.mapping.axes[0].gain");
  EXPECT_EQ(j[1]["errors"][0]["line"], 10);
  EXPECT_EQ(j[1]["errors"][2]["line"], 18);
}

TEST(CliValidate, ASyntaxErrorIsOneErrorWithItsLine) {
  const Files f = write_files();
  test::write_file(f.dir + "/syntax.yaml", "name: [pour\nobjects: []\n");
  const auto r = test::run_scstudio({"validate", f.dir + "/syntax.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, StartsWith(f.dir + "/syntax.yaml:"));
  EXPECT_THAT(r.err, HasSubstr(": YAML syntax error: "));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(CliValidate, AMissingFileOrUnknownNameIsBadInput) {
  const auto r = test::run_scstudio({"validate", "no-such-template", "/nonexistent/t.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no-such-template: no such file, and no shipped template of that "
                               "name (shipped: "));
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/t.yaml: no such file"));
}

TEST(CliValidate, ShippedTemplatesValidateByName) {
  for (const std::string& name : sct::shipped_template_names()) {
    const auto r = test::run_scstudio({"validate", name});
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    EXPECT_THAT(r.out, StartsWith(name + ": ok ("));
  }
}

// A protocol is told from a template by its top-level keys, wherever the file lies.
constexpr const char* kProtocol = R"(id: p
title: A protocol
trials_per_condition: 2
practice_trials: 1
conditions:
  - id: a
    robot: jacco
    scene: shelf
    control: {scheme: classic_modes}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 240}
)";

TEST(CliValidate, AProtocolIsCheckedByTheProtocolLoader) {
  const std::string dir = test::make_temp_dir("cli-validate-protocol");
  const std::string bad = dir + "/bad.yaml";
  const std::string good = dir + "/good.yaml";
  test::write_file(bad, kProtocol);
  std::string fixed = kProtocol;
  fixed.replace(fixed.find("jacco"), 5, "jaco");
  test::write_file(good, fixed);
  const auto r = test::run_scstudio({"validate", good, bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, good +
                       ": ok (protocol p: 1 condition, within-subject, latin_square order, 2 "
                       "trials + 1 practice per condition)\n");
  EXPECT_EQ(r.err,
            bad +
                ":7:12: no robot 'jacco' (known: edan, jaco, justin, panda); did you mean 'jaco'? "
                "(conditions[0].robot)\n");

  const auto j = test::run_scstudio({"validate", "--json", bad});
  EXPECT_EQ(j.exit_code, 2);
  const auto report = nlohmann::json::parse(j.out);
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0]["kind"], "protocol");
  EXPECT_EQ(report[0]["ok"], false);
  ASSERT_EQ(report[0]["errors"].size(), 1u);
  EXPECT_EQ(report[0]["errors"][0]["line"], 7);
  EXPECT_EQ(report[0]["errors"][0]["column"], 12);
  EXPECT_EQ(report[0]["errors"][0]["key"], "conditions[0].robot");
}

TEST(CliValidate, ShippedProtocolsValidateByName) {
  const auto r = test::run_scstudio(
      {"validate", "arbitration-reach", "dof-shelf-jaco", "sct-pour-automaton", "pour"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "arbitration-reach: ok (protocol arbitration-reach: 4 conditions, within-subject, "
            "latin_square order, 4 trials + 0 practice per condition)\n"
            "dof-shelf-jaco: ok (protocol dof-shelf-jaco: 2 conditions, within-subject, "
            "latin_square order, 3 trials + 1 practice per condition)\n"
            "sct-pour-automaton: ok (protocol sct-pour-automaton: 2 conditions, "
            "within-subject, latin_square order, 5 trials + 1 practice per condition)\n"
            "pour: ok (5 states, goal done reachable in 4 transitions)\n");
}

TEST(CliValidate, HelpAndUsageErrors) {
  const auto help = test::run_scstudio({"validate", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, StartsWith("usage: scstudio validate FILE.yaml|NAME... [--json]"));
  const auto none = test::run_scstudio({"validate"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("expected at least one FILE"));
  const auto bad_option = test::run_scstudio({"validate", "--jsn", "x.yaml"});
  EXPECT_EQ(bad_option.exit_code, 2);
  EXPECT_THAT(bad_option.err, HasSubstr("scstudio validate: unknown option '--jsn'\n"));
  const auto top = test::run_scstudio({"--help"});
  EXPECT_THAT(top.out, HasSubstr("  validate    check template and study protocol files"));
}

}  // namespace
}  // namespace scs
