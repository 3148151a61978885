// The DQN autonomous agent of adaptive-arbitration-expertise §IV-B: the shipped weights
// reach the goal like the greedy policy, weight files are checked, training is
// deterministic, and reward and features are the paper's.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/arbitration/arbitration_settings.h"
#include "core/arbitration/dqn_agent.h"
#include "support/test_paths.h"

namespace scs::arb {
namespace {

using ::testing::HasSubstr;

ReachTask shipped_task() {
  const Expected<ArbitrationSettings> s = load_shipped_arbitration_settings();
  EXPECT_TRUE(s.ok()) << s.error().str();
  return ReachTask(s ? s->task : ReachTaskSettings{});
}

std::string shipped_text() { return test::read_file(shipped_dqn_agent_path()); }

// The shipped text with the first occurrence of `from` replaced by `to`.
std::string shipped_with(const std::string& from, const std::string& to) {
  std::string text = shipped_text();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = test::make_temp_dir("dqn_agent") + "/" + name;
  test::write_file(path, text);
  return path;
}

// The acceptance criterion of the issue on the weights in assets/, with evaluation
// episodes the training never saw.
TEST(DqnReachAgent, ShippedWeightsLoadActAndReachTheGoalLikeTheGreedyPolicy) {
  const ReachTask task = shipped_task();
  auto agent = DqnReachAgent::load(shipped_dqn_agent_path(), task);
  ASSERT_TRUE(agent.ok()) << agent.error().str();
  EXPECT_EQ((*agent)->name(), "dqn");
  // Far along one axis the greedy action in Q is the step towards the goal.
  EXPECT_EQ((*agent)->act({0.2, 0.0, 0.3}, {0.7, 0.0, 0.3}), DiscreteAction::kPlusX);
  EXPECT_EQ((*agent)->act({0.4, 0.3, 0.3}, {0.4, -0.3, 0.3}), DiscreteAction::kMinusY);
  EXPECT_EQ((*agent)->act({0.4, 0.0, 0.5}, {0.4, 0.0, 0.1}), DiscreteAction::kMinusZ);

  for (const std::uint64_t seed : {1000001ull, 77ull}) {
    const AgentEvaluation e = evaluate_reach_agent(**agent, task, 1000, seed, 300);
    EXPECT_EQ(e.episodes, 1000);
    EXPECT_GE(e.success_rate, 0.99) << "seed " << seed;
    EXPECT_LE(e.step_ratio, 1.10) << "seed " << seed;
    EXPECT_GT(e.greedy_mean_steps, 20.0);  // the episodes are not trivially short
    EXPECT_TRUE(meets_dqn_acceptance(e));
  }
}

TEST(DqnReachAgent, ShippedFileRecordsHowItWasMadeAndRewritesByteForByte) {
  const Expected<DqnAgentFile> f = load_dqn_agent_file(shipped_dqn_agent_path());
  ASSERT_TRUE(f.ok()) << f.error().str();
  EXPECT_EQ(f->version, kDqnFileVersion);
  EXPECT_EQ(f->command,
            "scstudio train-agent --seed 1 --episodes 3000 --out assets/agents/reach_dqn.json");
  EXPECT_EQ(f->training.seed, 1u);
  EXPECT_EQ(f->training.episodes, 3000);
  EXPECT_EQ(dqn_task_mismatch(f->task, shipped_task().settings()), std::nullopt);
  ASSERT_TRUE(f->evaluation.has_value());
  EXPECT_TRUE(meets_dqn_acceptance(*f->evaluation));
  // Every number reads back to the same double: writing the loaded file gives its text.
  EXPECT_EQ(dqn_agent_file_text(*f), shipped_text());
}

TEST(DqnReachAgent, AMissingOrMalformedFileIsAnErrorNamingTheFileAndTheKey) {
  const ReachTask task = shipped_task();
  auto missing = DqnReachAgent::load("/nonexistent/reach_dqn.json", task);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().str(), "/nonexistent/reach_dqn.json: cannot open file");

  const std::string truncated = write_temp("truncated.json", shipped_text().substr(0, 2000));
  auto t = DqnReachAgent::load(truncated, task);
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.error().str(), HasSubstr(truncated + ":"));
  EXPECT_GT(t.error().line, 0);

  // A weight that is not a number: file, line and the weight's key path.
  const std::string bad_number =
      write_temp("bad_number.json", shipped_with("\"bias\": [", "\"bias\": [\"x\", "));
  auto b = DqnReachAgent::load(bad_number, task);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().file, bad_number);
  EXPECT_GT(b.error().line, 1);
  EXPECT_THAT(b.error().str(), HasSubstr("layers[0].bias"));

  const std::string not_dqn =
      write_temp("other.json", shipped_with("scstudio-reach-dqn", "something-else"));
  auto o = DqnReachAgent::load(not_dqn, task);
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.error().str(), not_dqn +
                                 ":2:13: not a DQN weight file: format is 'something-else', "
                                 "expected 'scstudio-reach-dqn' (format)");

  const std::string no_layers = write_temp("empty.json", "{\"format\": \"scstudio-reach-dqn\"}\n");
  auto n = DqnReachAgent::load(no_layers, task);
  ASSERT_FALSE(n.ok());
  EXPECT_THAT(n.error().str(), HasSubstr(no_layers + ":1:1: missing required key 'version'"));

  const std::string future =
      write_temp("v2.json", shipped_with("\"version\": 1", "\"version\": 2"));
  auto v = DqnReachAgent::load(future, task);
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.error().str(), HasSubstr("unsupported version 2 (this build reads 1)"));
}

TEST(DqnReachAgent, AWrongShapeFileIsRejected) {
  const ReachTask task = shipped_task();
  const std::string sizes = write_temp(
      "sizes.json",
      shipped_with("\"layer_sizes\": [6, 64, 64, 6]", "\"layer_sizes\": [6, 128, 64, 6]"));
  auto s = DqnReachAgent::load(sizes, task);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().str(), HasSubstr(sizes + ":"));
  EXPECT_THAT(s.error().str(), HasSubstr("wrong shape: layer sizes [6, 128, 64, 6], this build's "
                                         "network is [6, 64, 64, 6] (layer_sizes)"));

  // The sizes claim 64 inputs of layer 1 but a row is one short.
  std::string text = shipped_text();
  const std::size_t layer1 = text.find("\"weights\"", text.find("\"bias\""));
  const std::size_t row_start = text.find('[', text.find('[', layer1) + 1);
  const std::size_t first_comma = text.find(", ", row_start);
  text.erase(row_start + 1, first_comma + 2 - (row_start + 1));
  const std::string short_row = write_temp("short_row.json", text);
  auto r = DqnReachAgent::load(short_row, task);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().str(),
              HasSubstr("expected a list of 64 numbers, got 63 entries (layers[1].weights[0])"));
}

TEST(DqnReachAgent, WeightsForAnotherTaskAreRejectedWithTheDifference) {
  ReachTaskSettings other = shipped_task().settings();
  other.step_m = 0.03;
  other.workspace_max_W.z() = 0.7;
  auto a = DqnReachAgent::load(shipped_dqn_agent_path(), ReachTask(other));
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.error().str(), HasSubstr(shipped_dqn_agent_path() + ": the weights were trained "
                                                                    "for another reach task"));
  EXPECT_THAT(a.error().str(), HasSubstr("step_m 0.02 (the task has 0.03)"));
  EXPECT_THAT(a.error().str(),
              HasSubstr("workspace_max_W [0.75, 0.45, 0.6] (the task has [0.75, 0.45, 0.7])"));
}

DqnTrainingOptions short_training(std::uint64_t seed) {
  DqnTrainingOptions o;
  o.seed = seed;
  o.episodes = 40;
  o.max_episode_steps = 60;
  o.warmup_transitions = 256;
  o.replay_capacity = 1000;  // smaller than the run: the ring buffer wraps
  o.target_sync_updates = 100;
  return o;
}

TEST(DqnReachAgent, TrainingIsBitIdenticalForASeedAndDiffersForAnother) {
  const ReachTask task = shipped_task();
  int reports = 0;
  const DqnTrainingResult a = train_dqn(task, short_training(7), [&](const DqnProgress& p) {
    ++reports;
    EXPECT_GE(p.success_rate, 0.0);
    EXPECT_LE(p.success_rate, 1.0);
    EXPECT_TRUE(std::isfinite(p.mean_loss));
  });
  const DqnTrainingResult b = train_dqn(task, short_training(7));
  const DqnTrainingResult c = train_dqn(task, short_training(8));
  EXPECT_EQ(reports, 1);  // at the last episode (every 250 by default)
  EXPECT_GT(a.updates, 1000);
  EXPECT_GT(a.transitions, a.updates);
  EXPECT_TRUE(a.network == b.network);
  EXPECT_FALSE(a.network == c.network);
  // ... and so the files are too.
  DqnAgentFile fa, fb;
  fa.network = a.network;
  fb.network = b.network;
  EXPECT_EQ(dqn_agent_file_text(fa), dqn_agent_file_text(fb));
  EXPECT_TRUE(a.network.W1.allFinite() && a.network.W3.allFinite());
}

TEST(DqnReachAgent, RewardAndFeaturesAreThePapers) {
  const ReachTask task = shipped_task();
  const ReachTaskSettings& s = task.settings();
  const DqnFeatureScaling scaling = DqnFeatureScaling::for_task(s);
  const Eigen::Vector3d p_WG(0.5, 0.1, 0.3);
  const Eigen::Vector3d p_WS(0.3, 0.2, 0.25);
  // r = -||s - g*||^2 (§IV-B), times the constant 1 / step_m^2.
  const double c = 1.0 / (s.step_m * s.step_m);
  EXPECT_DOUBLE_EQ(dqn_reward_scale(s), c);
  EXPECT_DOUBLE_EQ(dqn_reward(s, p_WS, p_WG), -c * (p_WS - p_WG).squaredNorm());
  EXPECT_EQ(dqn_reward(s, p_WG, p_WG), 0.0);

  // A transition scores the state it leads to and ends at the goal.
  const DqnTransition tr = dqn_transition(task, scaling, p_WS, p_WG, DiscreteAction::kPlusX);
  const Eigen::Vector3d p_WS1(0.32, 0.2, 0.25);
  EXPECT_TRUE(tr.p_WS_next.isApprox(p_WS1, 1e-15));
  EXPECT_DOUBLE_EQ(tr.reward, -c * (p_WS1 - p_WG).squaredNorm());
  EXPECT_EQ(tr.action, static_cast<int>(DiscreteAction::kPlusX));
  EXPECT_FALSE(tr.terminal);
  EXPECT_TRUE(tr.x == dqn_features(scaling, p_WS, p_WG));
  EXPECT_TRUE(tr.x_next == dqn_features(scaling, p_WS1, p_WG));
  const Eigen::Vector3d p_WNear = p_WG - Eigen::Vector3d(0.025, 0.0, 0.0);
  const DqnTransition last = dqn_transition(task, scaling, p_WNear, p_WG, DiscreteAction::kPlusX);
  EXPECT_TRUE(last.terminal);
  EXPECT_NEAR(last.reward, -c * 0.005 * 0.005, 1e-12);  // 0.005 m = a quarter step: -1/16
  // Walls clip: a step out of the box stays on the wall.
  const Eigen::Vector3d p_WWall(0.75, 0.0, 0.3);
  EXPECT_EQ(dqn_transition(task, scaling, p_WWall, p_WG, DiscreteAction::kPlusX).p_WS_next,
            p_WWall);

  // Features: (g* - s) / delta_scale_m and s mapped into [-1, 1]^3 by the box.
  const DqnFeatures x = dqn_features(scaling, p_WS, p_WG);
  EXPECT_TRUE(x.head<3>().isApprox((p_WG - p_WS) / scaling.delta_scale_m, 1e-15));
  const DqnFeatures lo = dqn_features(scaling, s.workspace_min_W, p_WG);
  const DqnFeatures hi = dqn_features(scaling, s.workspace_max_W, p_WG);
  EXPECT_TRUE(lo.tail<3>().isApprox(-Eigen::Vector3d::Ones(), 1e-15)) << lo.transpose();
  EXPECT_TRUE(hi.tail<3>().isApprox(Eigen::Vector3d::Ones(), 1e-15)) << hi.transpose();

  // The value rescaling keeps the order of Q values (the greedy action) and inverts.
  double previous = -1e300;
  for (const double q : {-5000.0, -100.0, -1.0, -0.01, 0.0, 0.5, 30.0}) {
    const double h = dqn_value_rescale(q);
    EXPECT_GT(h, previous);
    previous = h;
    EXPECT_NEAR(dqn_value_unrescale(h), q, 1e-9 * std::max(1.0, std::abs(q)));
  }
  DqnQValues q;
  q << -3.0, -1.0, -2.0, -1.0, -5.0, -4.0;
  EXPECT_EQ(greedy_action(q), DiscreteAction::kMinusX);  // ties: the first in A's order
}

// The evaluation is a real check: the greedy policy passes against itself, a policy that
// ignores the goal does not.
TEST(DqnReachAgent, EvaluationPassesTheGreedyPolicyAndFailsAGoalBlindOne) {
  const ReachTask task = shipped_task();
  const GreedyReachAgent greedy(task);
  const AgentEvaluation g = evaluate_reach_agent(greedy, task, 200, 5, 300);
  EXPECT_EQ(g.successes, 200);
  EXPECT_DOUBLE_EQ(g.step_ratio, 1.0);
  EXPECT_TRUE(meets_dqn_acceptance(g));

  class AlwaysPlusX final : public ReachAgent {
   public:
    DiscreteAction act(const Eigen::Vector3d&, const Eigen::Vector3d&) const override {
      return DiscreteAction::kPlusX;
    }
    std::string name() const override { return "+x"; }
  };
  const AgentEvaluation blind = evaluate_reach_agent(AlwaysPlusX(), task, 200, 5, 300);
  EXPECT_LT(blind.success_rate, 0.1);
  EXPECT_FALSE(meets_dqn_acceptance(blind));
}

}  // namespace
}  // namespace scs::arb
