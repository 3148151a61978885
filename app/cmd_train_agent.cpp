// `scstudio train-agent`: deep Q-learning of the reach task's autonomous agent a_R
// (adaptive-arbitration-expertise §IV-B), its weight file, and the acceptance check
// against the greedy policy on random episodes.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/arbitration/dqn_agent.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio train-agent [--seed N] [--episodes N] [--out FILE]\n"
    "                            [--eval-episodes N] [--eval-seed N] [--json]\n"
    "       scstudio train-agent --evaluate FILE [--eval-episodes N] [--eval-seed N] [--json]\n"
    "\n"
    "Trains the DQN agent of the reach task (adaptive-arbitration-expertise §IV-B: reward\n"
    "-||s - g*||^2, random starts and goals, experience replay, a target network, decaying\n"
    "epsilon-greedy) for the task of assets/settings/arbitration.yaml, writes its weights,\n"
    "then lets it act greedily on random episodes next to the greedy policy. Passes when it\n"
    "reaches the goal in >= 99 % of them in at most 1.10 x the greedy policy's steps.\n"
    "Deterministic: the same seed writes the same file, byte for byte. The shipped weights:\n"
    "  scstudio train-agent --seed 1 --episodes 3000 --out assets/agents/reach_dqn.json\n"
    "  --seed N          training seed (default 1)\n"
    "  --episodes N      training episodes (default 3000)\n"
    "  --out FILE        where to write the weights (default reach_dqn.json)\n"
    "  --evaluate FILE   evaluate an existing weight file instead of training\n"
    "  --eval-episodes N random evaluation episodes (default 1000)\n"
    "  --eval-seed N     their seed (default 1000000 + the training seed)\n"
    "  --json            the evaluation (and training summary) as JSON on stdout\n";

constexpr int kEvalMaxSteps = 300;
constexpr std::uint64_t kEvalSeedOffset = 1000000;

std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789-_./=+:,@%") == std::string::npos) {
    return s;
  }
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

nlohmann::json evaluation_json(const arb::AgentEvaluation& e, std::uint64_t seed) {
  return {{"episodes", e.episodes},
          {"seed", seed},
          {"max_steps", kEvalMaxSteps},
          {"successes", e.successes},
          {"success_rate", e.success_rate},
          {"mean_steps", e.mean_steps},
          {"greedy_mean_steps", e.greedy_mean_steps},
          {"step_ratio", e.step_ratio},
          {"min_success_rate", arb::kDqnRequiredSuccessRate},
          {"max_step_ratio", arb::kDqnMaxStepRatio},
          {"pass", arb::meets_dqn_acceptance(e)}};
}

void print_evaluation(const arb::AgentEvaluation& e, std::uint64_t seed) {
  std::cout << std::fixed << "evaluation: " << e.episodes << " random episodes (seed " << seed
            << ", at most " << kEvalMaxSteps << " steps): success " << std::setprecision(2)
            << 100.0 * e.success_rate << " % (" << e.successes << "/" << e.episodes
            << "), mean steps " << std::setprecision(2) << e.mean_steps << " vs greedy "
            << e.greedy_mean_steps << ", ratio " << std::setprecision(3) << e.step_ratio << "\n"
            << (arb::meets_dqn_acceptance(e) ? "PASS" : "FAIL")
            << ": needs success >= " << std::setprecision(0) << 100.0 * arb::kDqnRequiredSuccessRate
            << " % and ratio <= " << std::setprecision(2) << arb::kDqnMaxStepRatio << "\n";
}

}  // namespace

int cmd_train_agent(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "train-agent",
                   .usage = kUsage,
                   .values = {"--out", "--evaluate"},
                   .integers = {"--seed", "--episodes", "--eval-episodes", "--eval-seed"},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const auto bad = [&cmd](const std::string& message) { return cmd.fail(message); };
  const long long seed = args.integer("--seed", 1);
  const long long episodes = args.integer("--episodes", arb::DqnTrainingOptions{}.episodes);
  const long long eval_episodes = args.integer("--eval-episodes", 1000);
  const long long eval_seed_arg = args.integer("--eval-seed", -1);
  if (seed < 0) return bad("--seed must be >= 0");
  if (episodes < 1 || episodes > 10000000) return bad("--episodes must be from 1 to 10000000");
  if (eval_episodes < 1 || eval_episodes > 10000000) {
    return bad("--eval-episodes must be from 1 to 10000000");
  }
  if (args.has("--eval-seed") && eval_seed_arg < 0) return bad("--eval-seed must be >= 0");
  const auto evaluate_path = args.value("--evaluate");
  if (evaluate_path && (args.has("--seed") || args.has("--episodes") || args.has("--out"))) {
    return bad("--evaluate takes an existing file: --seed, --episodes and --out train one");
  }

  const Expected<arb::ArbitrationSettings> settings = arb::load_shipped_arbitration_settings();
  if (!settings) {
    std::cerr << "error: " << settings.error().str() << "\n";
    return kExitBadInput;
  }
  const arb::ReachTask task(settings->task);
  const bool json = args.json();
  auto eval_seed_for = [&](std::uint64_t training_seed) {
    return eval_seed_arg >= 0 ? static_cast<std::uint64_t>(eval_seed_arg)
                              : kEvalSeedOffset + training_seed;
  };

  if (evaluate_path) {
    const Expected<arb::DqnAgentFile> file = arb::load_dqn_agent_file(*evaluate_path);
    if (!file) {
      std::cerr << "error: " << file.error().str() << "\n";
      return kExitBadInput;
    }
    if (const auto mismatch = arb::dqn_task_mismatch(file->task, task.settings())) {
      std::cerr << "error: " << Diagnostic{*evaluate_path, 0, 0, *mismatch, "task"}.str() << "\n";
      return kExitBadInput;
    }
    const arb::DqnReachAgent agent(file->network, file->scaling);
    const std::uint64_t eval_seed = eval_seed_for(file->training.seed);
    const arb::AgentEvaluation e = arb::evaluate_reach_agent(
        agent, task, static_cast<int>(eval_episodes), eval_seed, kEvalMaxSteps);
    if (json) {
      std::cout << nlohmann::json{{"file", *evaluate_path},
                                  {"command", file->command},
                                  {"evaluation", evaluation_json(e, eval_seed)}}
                       .dump(2)
                << "\n";
    } else {
      std::cout << *evaluate_path << ": trained by `" << file->command << "`\n";
      print_evaluation(e, eval_seed);
    }
    return arb::meets_dqn_acceptance(e) ? kExitOk : kExitCheckFailed;
  }

  arb::DqnAgentFile file;
  file.command = "scstudio train-agent";
  for (const std::string& a : argv) file.command += " " + shell_word(a);
  file.training.seed = static_cast<std::uint64_t>(seed);
  file.training.episodes = static_cast<int>(episodes);
  file.task = task.settings();
  const std::string out = args.value("--out").value_or("reach_dqn.json");
  // Fail before a minute of training, not after it.
  const std::filesystem::path out_dir = std::filesystem::path(out).parent_path();
  std::error_code ec;
  if (!out_dir.empty() && !std::filesystem::is_directory(out_dir, ec)) {
    std::cerr << "error: " << out << ": cannot open for writing (no directory " << out_dir.string()
              << ")\n";
    return kExitBadInput;
  }

  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  std::cerr << "training " << episodes << " episodes, seed " << seed << "\n";
  const arb::DqnTrainingResult trained =
      arb::train_dqn(task, file.training, [&](const arb::DqnProgress& p) {
        char line[160];
        std::snprintf(line, sizeof line,
                      "episode %6d/%lld  epsilon %.3f  success %5.1f %%  loss %.4g  (%.0f s)\n",
                      p.episode, episodes, p.epsilon, 100.0 * p.success_rate, p.mean_loss,
                      std::chrono::duration<double>(Clock::now() - t0).count());
        std::cerr << line;
      });
  const double train_s = std::chrono::duration<double>(Clock::now() - t0).count();
  file.network = trained.network;
  file.scaling = trained.scaling;

  const arb::DqnReachAgent agent(trained.network, trained.scaling);
  const std::uint64_t eval_seed = eval_seed_for(file.training.seed);
  const arb::AgentEvaluation e = arb::evaluate_reach_agent(
      agent, task, static_cast<int>(eval_episodes), eval_seed, kEvalMaxSteps);
  file.evaluation = e;
  file.evaluation_seed = eval_seed;
  file.evaluation_max_steps = kEvalMaxSteps;
  if (const auto error = arb::save_dqn_agent_file(file, out)) {
    std::cerr << "error: " << error->str() << "\n";
    return kExitBadInput;
  }
  if (json) {
    std::cout << nlohmann::json{{"file", out},
                                {"command", file.command},
                                {"training",
                                 {{"seed", file.training.seed},
                                  {"episodes", file.training.episodes},
                                  {"transitions", trained.transitions},
                                  {"updates", trained.updates},
                                  {"wall_time_s", train_s}}},
                                {"evaluation", evaluation_json(e, eval_seed)}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(1) << "wrote " << out << " (trained in " << train_s
              << " s: " << trained.transitions << " transitions, " << trained.updates
              << " updates)\n";
    print_evaluation(e, eval_seed);
  }
  return arb::meets_dqn_acceptance(e) ? kExitOk : kExitCheckFailed;
}

}  // namespace scs::app
