// `scstudio arbitration-study`: the reach-and-grasp study of adaptive-arbitration-expertise §V
// through the whole pipeline (Panda, table scene, Bullet, the shipped DQN as a_R), with a
// scripted beginner and a scripted expert, as an experimenter runs it for Figs. 5-7.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_process.h"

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
      if (name == "discretized") {
        ASSERT_EQ(beta == 1.0, s["optimal"].get<bool>());
      }
    }
  }
}

// The kinematic mode over 20 user seeds (1..20), method name -> its summary.
std::map<std::string, nlohmann::json> kinematic_study(const std::string& user,
                                                      const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {
      "arbitration-study", "--user", user, "--kinematic", "--runs", "20", "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = test::run_scstudio(argv, 120);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::map<std::string, nlohmann::json> by_method;
  for (const nlohmann::json& m : j["methods"]) {
    EXPECT_EQ(m["runs"], 20);
    EXPECT_EQ(m["failures"], 0) << m["method"];
    EXPECT_EQ(m["per_run"]["robot_authority"].size(), 20u);
    // The split by e_x level covers every step of every run: its parts add up to the
    // robot authority of all steps pooled.
    double pooled = 0.0, steps = 0.0, parts = 0.0, step_shares = 0.0;
    for (std::size_t k = 0; k < m["per_run"]["steps"].size(); ++k) {
      const double n = m["per_run"]["steps"][k].get<double>();
      pooled += n * m["per_run"]["robot_authority"][k].get<double>();
      steps += n;
    }
    for (const nlohmann::json& level : m["by_expertise"]) {
      parts += level["robot_authority_part"].get<double>();
      step_shares += level["step_share"].get<double>();
    }
    EXPECT_NEAR(parts, pooled / steps, 1e-9) << m["method"];
    EXPECT_NEAR(step_shares, 1.0, 1e-9) << m["method"];
    by_method[m["method"].get<std::string>()] = m;
  }
  return by_method;
}

// Fig. 7's first finding over 20 user seeds, for both readings of Algorithm 2 and both
// discretized rules: every blending method gives the expert far less assistance than the
// beginner, as robot authority (mean 1 - beta) and as intervention share (beta != 1).
TEST(CliArbitrationStudy,
     OverTwentyUserSeedsEveryBlendingMethodAssistsTheExpertLessThanTheBeginner) {
  for (const std::string variant : {"symmetric", "printed"}) {
    for (const std::string rule : {"optimal_action", "reduces_distance"}) {
      SCOPED_TRACE(variant + ", " + rule);
      const std::vector<std::string> extra = {"--sa-variant", variant, "--discretized-rule", rule};
      auto expert = kinematic_study("expert", extra);
      auto beginner = kinematic_study("beginner", extra);
      for (const char* m : {"sa", "discretized", "adaptive"}) {
        for (const char* figure : {"robot_authority", "intervention_share"}) {
          const double e = expert[m][figure].get<double>(), b = beginner[m][figure].get<double>();
          EXPECT_GT(e, 0.0) << m << " " << figure << ": the expert errs sometimes";
          EXPECT_LT(e, 0.5 * b) << m << " " << figure;
        }
      }
      EXPECT_EQ(expert["direct"]["robot_authority"], 0.0);
      EXPECT_EQ(beginner["direct"]["intervention_share"], 0.0);
    }
  }
}

// Figs. 5-6 over 20 user seeds: the blend saves a beginner steps. With our reading of
// Algorithm 2 the adaptive method needs well under 0.6 of direct teleoperation's steps;
// the printed reading saves far less (docs/arbitration.md: its beta sticks at 1), but
// still some in every run.
TEST(CliArbitrationStudy, OverTwentyUserSeedsABeginnerNeedsFewerStepsWithTheAdaptiveMethod) {
  std::map<std::string, double> median_adaptive;
  for (const std::string variant : {"symmetric", "printed"}) {
    SCOPED_TRACE(variant);
    auto beginner =
        kinematic_study("beginner", {"--method", "direct,adaptive", "--sa-variant", variant});
    const auto& direct = beginner["direct"]["per_run"]["steps"];
    const auto& adaptive = beginner["adaptive"]["per_run"]["steps"];
    ASSERT_EQ(direct.size(), adaptive.size());
    for (std::size_t k = 0; k < direct.size(); ++k) {
      EXPECT_LT(adaptive[k].get<double>(), direct[k].get<double>()) << "user seed " << k + 1;
    }
    if (variant == "symmetric") {
      EXPECT_LT(beginner["adaptive"]["median_steps"].get<double>(),
                0.6 * beginner["direct"]["median_steps"].get<double>());
    }
    median_adaptive[variant] = beginner["adaptive"]["median_steps"].get<double>();
  }
  EXPECT_LT(median_adaptive["symmetric"], median_adaptive["printed"]);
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
  r = test::run_scstudio({"arbitration-study", "--user", "expert", "--sa-variant", "fixed"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--sa-variant must be symmetric or printed (got 'fixed')"));
  r = test::run_scstudio({"arbitration-study", "--user", "expert", "--discretized-rule", "best"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--discretized-rule must be optimal_action or reduces_distance "
                               "(got 'best')"));
}

}  // namespace
}  // namespace scs
