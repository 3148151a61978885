// The one command-line parser of every subcommand (app/cli.h), without a process: what a
// declared command accepts, and the exact message of each way a command line goes wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/cli.h"

namespace scs::app {
namespace {

using Kind = ParseResult::Kind;

CommandSpec plan_spec() {
  return {.name = "plan go",
          .usage = "usage: scstudio plan go PLAN --out FILE\n",
          .values = {"--out", "--also"},
          .integers = {"--count"},
          .switches = {"--quiet"},
          .json = true,
          .min_positionals = 1,
          .max_positionals = 1,
          .positionals_message = "expected one PLAN",
          .required = {{"--out", "FILE"}}};
}

std::string problem_of(const CommandSpec& spec, const std::vector<std::string>& argv) {
  const ParseResult r = parse_command_line(spec, argv);
  EXPECT_EQ(r.kind, Kind::kError) << r.error;
  return r.error;
}

TEST(CliParser, ReadsValuesSwitchesIntegersAndPositionals) {
  const ParseResult r =
      parse_command_line(plan_spec(), {"a.yaml", "--out", "x.db", "--also=one.db", "--also",
                                       "two.db", "--count", "-3", "--quiet", "--json"});
  ASSERT_EQ(r.kind, Kind::kOk) << r.error;
  EXPECT_EQ(r.args.positionals(), std::vector<std::string>{"a.yaml"});
  EXPECT_EQ(r.args.value("--out"), "x.db");
  EXPECT_EQ(r.args.values("--also"), (std::vector<std::string>{"one.db", "two.db"}));
  EXPECT_EQ(r.args.integer("--count", 1), -3);  // a negative number is a value, not a flag
  EXPECT_TRUE(r.args.has("--quiet"));
  EXPECT_TRUE(r.args.json());
  EXPECT_FALSE(r.args.has("--claims"));
  EXPECT_EQ(r.args.value("--claims"), std::nullopt);
}

TEST(CliParser, TheLastValueOfAFlagGivenTwiceCounts) {
  const ParseResult r = parse_command_line(plan_spec(), {"a", "--out", "1", "--out=2"});
  ASSERT_EQ(r.kind, Kind::kOk) << r.error;
  EXPECT_EQ(r.args.value("--out"), "2");
}

TEST(CliParser, AFlagNotGivenFallsBack) {
  const ParseResult r = parse_command_line(plan_spec(), {"a", "--out", "x"});
  ASSERT_EQ(r.kind, Kind::kOk) << r.error;
  EXPECT_EQ(r.args.integer("--count", 7), 7);
  EXPECT_FALSE(r.args.json());
}

TEST(CliParser, EachBadCommandLineHasItsMessage) {
  const CommandSpec spec = plan_spec();
  EXPECT_EQ(problem_of(spec, {"a", "--out", "x", "--no-such-option"}),
            "unknown option '--no-such-option'");
  EXPECT_EQ(problem_of(spec, {"a", "--out=x", "--nope=3"}), "unknown option '--nope'");
  EXPECT_EQ(problem_of(spec, {"a", "--out"}), "--out needs a value");
  EXPECT_EQ(problem_of(spec, {"a", "--out", "x", "--count", "four"}),
            "--count expects an integer, got 'four'");
  EXPECT_EQ(problem_of(spec, {"a", "--out", "x", "--count", "4x"}),
            "--count expects an integer, got '4x'");
  EXPECT_EQ(problem_of(spec, {"a", "--out", "x", "--json=yes"}), "--json takes no value");
  EXPECT_EQ(problem_of(spec, {"--out", "x"}), "expected one PLAN");
  EXPECT_EQ(problem_of(spec, {"a", "b", "--out", "x"}), "expected one PLAN");
  EXPECT_EQ(problem_of(spec, {"a"}), "--out FILE is required");
  // The first problem is the one told.
  EXPECT_EQ(problem_of(spec, {"--bad", "--count", "x"}), "unknown option '--bad'");
}

TEST(CliParser, WithoutPositionalsAnExtraArgumentIsNamed) {
  const CommandSpec spec{.name = "run", .usage = "usage: scstudio run\n"};
  EXPECT_EQ(problem_of(spec, {"extra", "more"}), "unexpected argument 'extra'");
  const CommandSpec two{.name = "x", .min_positionals = 2, .max_positionals = -1};
  EXPECT_EQ(problem_of(two, {"one"}), "expected 2 argument(s)");
  EXPECT_EQ(parse_command_line(two, {"1", "2", "3"}).kind, Kind::kOk);
}

TEST(CliParser, JsonIsASwitchOnlyWhereDeclared) {
  const CommandSpec spec{.name = "export", .switches = {"--no-notes"}};
  EXPECT_EQ(problem_of(spec, {"--json"}), "unknown option '--json'");
}

TEST(CliParser, HelpWinsOverEveryError) {
  const CommandSpec spec = plan_spec();
  EXPECT_EQ(parse_command_line(spec, {"--no-such-option", "--help"}).kind, Kind::kHelp);
  EXPECT_EQ(parse_command_line(spec, {"-h"}).kind, Kind::kHelp);
  // ... except as another flag's value, or after "--".
  const ParseResult as_value = parse_command_line(spec, {"a", "--out", "--help"});
  ASSERT_EQ(as_value.kind, Kind::kOk) << as_value.error;
  EXPECT_EQ(as_value.args.value("--out"), "--help");
  const ParseResult after = parse_command_line(spec, {"--out", "x", "--", "--help"});
  ASSERT_EQ(after.kind, Kind::kOk) << after.error;
  EXPECT_EQ(after.args.positionals(), std::vector<std::string>{"--help"});
}

TEST(CliParser, PassUnknownLeavesOtherOptionsAlone) {
  const CommandSpec spec{
      .name = "", .values = {"--robot"}, .max_positionals = -1, .pass_unknown = true};
  const ParseResult r =
      parse_command_line(spec, {"-platform", "offscreen", "--style=fusion", "--robot", "jaco"});
  ASSERT_EQ(r.kind, Kind::kOk) << r.error;
  EXPECT_EQ(r.args.value("--robot"), "jaco");
  EXPECT_EQ(problem_of(spec, {"--robot"}), "--robot needs a value");
}

TEST(CliParser, HelpGoesToStdoutWithExitZero) {
  CommandLine cmd(plan_spec());
  std::ostringstream out, err;
  EXPECT_EQ(cmd.parse({"--help"}, out, err), kExitOk);
  EXPECT_EQ(out.str(), "usage: scstudio plan go PLAN --out FILE\n");
  EXPECT_EQ(err.str(), "");
}

TEST(CliParser, ABadCommandLineGoesToStderrWithItsNameAndUsageAndExitTwo) {
  CommandLine cmd(plan_spec());
  std::ostringstream out, err;
  EXPECT_EQ(cmd.parse({"a", "--out", "x", "--no-such-option"}, out, err), kExitBadInput);
  EXPECT_EQ(out.str(), "");
  EXPECT_EQ(err.str(),
            "scstudio plan go: unknown option '--no-such-option'\n"
            "usage: scstudio plan go PLAN --out FILE\n");
}

TEST(CliParser, AGoodCommandLineLeavesItsArgumentsAndPrintsNothing) {
  CommandLine cmd(plan_spec());
  std::ostringstream out, err;
  EXPECT_EQ(cmd.parse({"a.yaml", "--out", "x.db"}, out, err), std::nullopt);
  EXPECT_EQ(out.str() + err.str(), "");
  EXPECT_EQ(cmd.args().value("--out"), "x.db");
  EXPECT_EQ(cmd.name(), "plan go");
}

}  // namespace
}  // namespace scs::app
