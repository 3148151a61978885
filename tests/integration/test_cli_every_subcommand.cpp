// Every subcommand answers --help and a bad option the same way, from the one parser:
// usage on stdout and exit 0; "scstudio CMD: unknown option '...'" and the usage on stderr
// and exit 2, before it does any work.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>

#include "support/cli_process.h"

namespace scs {
namespace {

using ::testing::StartsWith;

// Every command a user can type, groups ("batch") and their subcommands ("batch run").
const std::vector<std::string> kCommands = {
    "urdf-info",    "run",       "screenshot",    "bench",
    "bench render", "bench gui", "bench editor",  "validate",
    "trials",       "dof-study", "train-agent",   "arbitration-study",
    "study",        "study run", "study summary", "export",
    "replay",       "batch",     "batch run",     "batch merge",
    "batch slurm",  "reproduce"};

std::vector<std::string> words(const std::string& command) {
  std::istringstream in(command);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::set<std::string> listed(const std::string& prefix, std::size_t depth) {
  std::set<std::string> out;
  for (const std::string& c : kCommands) {
    const std::vector<std::string> w = words(c);
    if (w.size() == depth && c.rfind(prefix, 0) == 0) out.insert(w.back());
  }
  return out;
}

TEST(CliEverySubcommand, TheListHereIsEverySubcommandOfTheHelp) {
  const auto top = test::run_scstudio({"--help"});
  ASSERT_EQ(top.exit_code, 0);
  const std::size_t at = top.out.find("Subcommands:\n");
  ASSERT_NE(at, std::string::npos) << top.out;
  std::set<std::string> in_help;
  std::istringstream lines(top.out.substr(at));
  const std::regex entry("^  ([a-z][a-z-]*) .*");
  for (std::string line; std::getline(lines, line);) {
    if (std::smatch m; std::regex_match(line, m, entry)) in_help.insert(m[1]);
  }
  EXPECT_EQ(in_help, listed("", 1));
  // A group names its subcommands when it gets none.
  for (const std::string group : {"bench", "study", "batch"}) {
    const auto r = test::run_scstudio({group});
    EXPECT_EQ(r.exit_code, 2) << group;
    const std::regex expected("^scstudio " + group + ": expected ([a-z, ]*)\n");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, expected)) << r.err;
    std::set<std::string> named;
    for (std::string w : words(std::regex_replace(std::string(m[1]), std::regex(",| or "), " "))) {
      named.insert(w);
    }
    EXPECT_EQ(named, listed(group + " ", 2)) << r.err;
  }
}

TEST(CliEverySubcommand, HelpPrintsTheUsageOnStdout) {
  for (const std::string& c : kCommands) {
    std::vector<std::string> args = words(c);
    args.push_back("--help");
    const auto r = test::run_scstudio(args, 30);
    EXPECT_EQ(r.exit_code, 0) << c << ": " << r.err;
    EXPECT_THAT(r.out, StartsWith("usage: scstudio " + c + " ")) << c;
    EXPECT_EQ(r.err, "") << c;
  }
}

TEST(CliEverySubcommand, AnUnknownOptionIsExitTwoWithTheNameAndTheUsage) {
  for (const std::string& c : kCommands) {
    std::vector<std::string> args = words(c);
    args.push_back("--no-such-option");
    const auto r = test::run_scstudio(args, 30);
    EXPECT_EQ(r.exit_code, 2) << c << ": " << r.err;
    EXPECT_THAT(r.err, StartsWith("scstudio " + c + ": unknown option '--no-such-option'\n" +
                                  "usage: scstudio " + c + " "))
        << c;
    EXPECT_EQ(r.out, "") << c;
  }
}

}  // namespace
}  // namespace scs
