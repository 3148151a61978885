// `scstudio arbitration-study`: the reach-and-grasp study of adaptive-arbitration-expertise §V
// through the whole pipeline (Panda, table scene, Bullet, the shipped DQN as a_R), with a
// scripted beginner and a scripted expert, as an experimenter runs it for Figs. 5-7.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "integration/cli_process.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

// Method name -> its result, for one user and one user stream.
std::map<std::string, nlohmann::json> study(const std::string& user) {
  const auto r = test::run_scstudio({"arbitration-study", "--user", user, "--json"}, 900);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["agent"], "dqn") << "the shipped network is the default agent";
  std::map<std::string, nlohmann::json> by_method;
  for (const nlohmann::json& m : j["methods"]) {
    EXPECT_EQ(m["success"], true) << m["method"] << ": " << m["failure"];
    EXPECT_EQ(m["trials"].size(), 4u) << "the four cubes, each reached and grasped";
    by_method[m["method"].get<std::string>()] = m;
  }
  EXPECT_EQ(by_method.size(), 4u);
  return by_method;
}

TEST(CliArbitrationStudy, ABeginnerNeedsFewerStepsWithTheAdaptiveMethodThanDirectly) {
  auto beginner = study("beginner");
  const int direct = beginner["direct"]["steps"].get<int>();
  const int adaptive = beginner["adaptive"]["steps"].get<int>();
  EXPECT_LT(adaptive, direct);
  // Wrong presses cost two steps each under direct teleoperation (there and back); the
  // blend turns them into progress. The margin is large, not a coin toss.
  EXPECT_LT(adaptive, 0.6 * direct) << "adaptive " << adaptive << ", direct " << direct;
  EXPECT_LT(beginner["adaptive"]["completion_time_s"].get<double>(),
            beginner["direct"]["completion_time_s"].get<double>());
  EXPECT_EQ(beginner["direct"]["robot_authority"], 0.0);
  EXPECT_EQ(beginner["direct"]["intervention_share"], 0.0);
}

// Fig. 7 in the JSON, two ways, from the steps themselves: robot_authority is the mean of
// 1 - beta over the series, intervention_share the share of its steps with beta != 1.
void expect_intervention_matches_the_series(const nlohmann::json& m) {
  double authority = 0.0;
  int intervened = 0;
  for (const nlohmann::json& s : m["series"]) {
    authority += 1.0 - s["beta"].get<double>();
    intervened += s["beta"].get<double>() != 1.0 ? 1 : 0;
  }
  const double n = static_cast<double>(m["series"].size());
  ASSERT_EQ(m["steps"].get<int>(), static_cast<int>(n));
  EXPECT_NEAR(m["robot_authority"].get<double>(), authority / n, 1e-12) << m["method"];
  EXPECT_DOUBLE_EQ(m["intervention_share"].get<double>(), intervened / n) << m["method"];
}

// Fig. 7's first finding through the whole pipeline (one user seed; the multi-seed tests
// below run the kinematic mode): every blending method assists an expert less than a
// beginner, by either measure.
TEST(CliArbitrationStudy, EveryBlendingMethodIntervenesLessForTheExpertThanForTheBeginner) {
  auto expert = study("expert");
  auto beginner = study("beginner");
  for (const char* m : {"sa", "discretized", "adaptive"}) {
    EXPECT_LT(expert[m]["robot_authority"].get<double>(),
              0.5 * beginner[m]["robot_authority"].get<double>())
        << m;
    EXPECT_LT(expert[m]["intervention_share"].get<double>(),
              0.5 * beginner[m]["intervention_share"].get<double>())
        << m;
    EXPECT_LT(expert[m]["assisted"].get<double>(), 0.5 * beginner[m]["assisted"].get<double>())
        << m;
  }
  EXPECT_EQ(expert["direct"]["robot_authority"], 0.0);
  EXPECT_EQ(expert["direct"]["intervention_share"], 0.0);
  for (auto* group : {&expert, &beginner}) {
    for (const auto& [name, m] : *group) expect_intervention_matches_the_series(m);
  }
  // Every step of the series has beta in [0, 1]; the adaptive beta is (alpha + e_x) / 2 and
  // is 1 only for a fast correct press that the agent would not improve (alpha = 1); the
  // discretized beta is 1 exactly for the optimal action of the six.
  for (const auto& [name, m] : expert) {
    for (const nlohmann::json& s : m["series"]) {
      const double beta = s["beta"].get<double>();
      ASSERT_GE(beta, 0.0);
      ASSERT_LE(beta, 1.0);
      if (name == "adaptive") {
        const double e_x = s["e_x"].get<double>(), alpha = s["alpha"].get<double>();
        ASSERT_DOUBLE_EQ(beta, 0.5 * (alpha + e_x));
        ASSERT_EQ(beta == 1.0, e_x == 1.0 && alpha == 1.0);
      }
      if (name == "discretized") ASSERT_EQ(beta == 1.0, s["optimal"].get<bool>());
    }
  }
}

TEST(CliArbitrationStudy, SameSeedsSameRunAndTheGoalOrderFollowsTheSeed) {
  const auto run = [](const std::string& seed) {
    const auto r = test::run_scstudio({"arbitration-study", "--user", "expert", "--method",
                                       "adaptive", "--goals", "2", "--seed", seed, "--json"},
                                      300);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const nlohmann::json a = run("1"), b = run("1"), c = run("2");
  EXPECT_EQ(a["methods"][0]["series"], b["methods"][0]["series"]);
  EXPECT_EQ(a["methods"][0]["trials"], b["methods"][0]["trials"]);
  std::vector<std::string> order_a, order_c;
  for (const auto& t : a["methods"][0]["trials"]) order_a.push_back(t["goal"]);
  for (const auto& t : c["methods"][0]["trials"]) order_c.push_back(t["goal"]);
  EXPECT_EQ(order_a.size(), 2u);
  EXPECT_NE(order_a, order_c) << "seeds 1 and 2 give different goal orders";
}

TEST(CliArbitrationStudy, BadArgumentsAreExitCode2WithAMessage) {
  auto r = test::run_scstudio({"arbitration-study", "--user", "novice"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--user must be beginner or expert (got 'novice')"));
  r = test::run_scstudio({"arbitration-study", "--user", "expert", "--method", "blend"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown method 'blend'"));
  r = test::run_scstudio({"arbitration-study", "--user", "expert", "--scene", "shelf"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is not in scene 'shelf'"));
  r = test::run_scstudio({"arbitration-study", "--user", "expert", "--agent", "oracle"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown agent 'oracle' (dqn or greedy)"));
}

}  // namespace
}  // namespace scs
