// `scstudio train-agent`: the DQN agent of adaptive-arbitration-expertise §IV-B trained and
// evaluated from the command line, as a developer retrains the shipped weights.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

TEST(CliTrainAgent, HelpShowsTheDocumentedCommand) {
  const auto r = test::run_scstudio({"train-agent", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("--seed 1 --episodes 3000 --out assets/agents/reach_dqn.json"));
}

TEST(CliTrainAgent, TheShippedWeightsPassTheAcceptanceCheck) {
  const std::string shipped = test::assets_dir() + "/agents/reach_dqn.json";
  const auto r = test::run_scstudio({"train-agent", "--evaluate", shipped, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["evaluation"]["episodes"], 1000);
  EXPECT_GE(j["evaluation"]["success_rate"].get<double>(), 0.99);
  EXPECT_LE(j["evaluation"]["step_ratio"].get<double>(), 1.10);
  EXPECT_EQ(j["evaluation"]["pass"], true);
  EXPECT_NE(j["evaluation"]["seed"], 1) << "evaluated on other episodes than the training's";
}

TEST(CliTrainAgent, AShortRunWritesALoadableFileAndMissesTheCriterion) {
  const std::string out = test::make_temp_dir("cli_train_agent") + "/tiny.json";
  const auto r = test::run_scstudio(
      {"train-agent", "--episodes", "30", "--seed", "4", "--eval-episodes", "50", "--out", out});
  // 30 episodes are too few to learn the task: the weights are written, the check fails.
  EXPECT_EQ(r.exit_code, 1) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("wrote " + out));
  EXPECT_THAT(r.out, HasSubstr("FAIL: needs success >= 99 % and ratio <= 1.10"));
  EXPECT_THAT(r.err, HasSubstr("episode     30/30"));
  const auto j = nlohmann::json::parse(test::read_file(out));  // the weight file is JSON
  EXPECT_EQ(j["format"], "scstudio-reach-dqn");
  EXPECT_EQ(j["training"]["seed"], 4);
  EXPECT_EQ(j["command"],
            "scstudio train-agent --episodes 30 --seed 4 --eval-episodes 50 --out " + out);
  const auto e = test::run_scstudio({"train-agent", "--evaluate", out, "--eval-episodes", "50"});
  EXPECT_NE(e.exit_code, 2) << e.err;
  EXPECT_THAT(e.out, HasSubstr("evaluation: 50 random episodes (seed 1000004"));
}

TEST(CliTrainAgent, BadInputIsExitCode2WithAMessageNamingTheFile) {
  const std::string dir = test::make_temp_dir("cli_train_agent");
  const std::string bad = dir + "/bad.json";
  test::write_file(bad, "{\"format\": \"scstudio-reach-dqn\", \"version\": [1]}\n");
  auto r = test::run_scstudio({"train-agent", "--evaluate", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(bad + ":1:45: expected a number, got a list (version)"));
  r = test::run_scstudio({"train-agent", "--evaluate", dir + "/missing.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(dir + "/missing.json: cannot open file"));
  r = test::run_scstudio({"train-agent", "--episodes", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--episodes must be from 1 to 10000000"));
  r = test::run_scstudio({"train-agent", "--out", dir + "/no/such/dir/x.json", "--episodes", "1",
                          "--eval-episodes", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(dir + "/no/such/dir/x.json: cannot open for writing"));
}

}  // namespace
}  // namespace scs
