// `scstudio arbitration-study`: the reach-and-grasp study of adaptive-arbitration-expertise §V
// with a scripted user, under each arbitration method, for the paper's metrics.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/args.h"
#include "app/commands.h"
#include "app/robot_options.h"
#include "core/arbitration/agent_factory.h"
#include "core/common/numbers.h"
#include "core/control/arbitration_study.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio arbitration-study --user beginner|expert [--method M[,M...]|all]\n"
    "                                  [--robot R] [--scene S] [--goals N] [--seed N]\n"
    "                                  [--user-seed N] [--agent dqn|greedy] [--settings FILE]\n"
    "                                  [--kinematic [--runs N]] [--json]\n"
    "\n"
    "Runs the reach-and-grasp task (adaptive-arbitration-expertise §V) with a scripted user:\n"
    "the Panda reaches and grasps the four coloured cubes of the table scene in an order\n"
    "shuffled from --seed, one discrete action (+-x, +-y, +-z) per step. The same user stream\n"
    "(--user-seed) runs under each method. Prints per method: steps, completion time and\n"
    "intervention (steps with beta != 1).\n"
    "  --user U      beginner (slow, often wrong) or expert (quick, mostly right)\n"
    "  --method L    direct, sa, discretized, adaptive, or all (default)\n"
    "  --goals N     reach the first N goals of the shuffled order (default 4)\n"
    "  --seed N      goal order and annealer seed (default: the settings file's, 1)\n"
    "  --user-seed N the scripted user's random numbers (default 1)\n"
    "  --agent A     the autonomous agent a_R: dqn (the shipped network, default) or greedy\n"
    "  --settings F  arbitration settings (default: assets/settings/arbitration.yaml)\n"
    "  --kinematic   the reach task without physics (goals reached, not grasped): fast\n"
    "  --runs N      with --kinematic: N user seeds from --user-seed on, medians reported\n"
    "  --json        everything, per method and trial, with the beta/e_x series\n";

nlohmann::json trial_json(const ArbitrationTrial& t) {
  nlohmann::json trajectory = nlohmann::json::array();
  for (const Eigen::Vector3d& p : t.trajectory_W) trajectory.push_back({p.x(), p.y(), p.z()});
  return {{"goal", t.goal},
          {"method", arb::arbitration_method_name(t.method)},
          {"completion_time_s", t.completion_time_s()},
          {"steps", t.steps},
          {"intervened", t.intervened},
          {"intervention", t.intervention_fraction()},
          {"assisted", t.assisted_fraction()},
          {"trajectory", trajectory}};
}

// A diagnostic without a file (a bad option, not a bad file) reads better without "<input>".
std::string describe(const Diagnostic& d) { return d.file.empty() ? d.message : d.str(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int cmd_arbitration_study(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--user", "--method", "--robot", "--scene", "--goals", "--seed", "--user-seed",
             "--agent", "--settings", "--runs", "--package-path", "--ee"},
            {"--json", "--kinematic", "--help"});
  if (args.has("--help")) {
    std::cout << kUsage;
    return kExitOk;
  }
  const auto fail = [](const std::string& message) {
    std::cerr << "scstudio arbitration-study: " << message << "\n";
    return kExitBadInput;
  };
  if (!args.ok() || !args.positionals().empty()) {
    return fail((args.ok() ? "unexpected argument '" + args.positionals()[0] + "'" : args.error()) +
                "\n" + kUsage);
  }
  const std::string user_name = args.value("--user").value_or("");
  const std::optional<ScriptedUserProfile> user = scripted_profile_from_name(user_name);
  if (!user) {
    return fail("--user must be beginner or expert" +
                (user_name.empty() ? std::string() : " (got '" + user_name + "')"));
  }
  std::vector<arb::ArbitrationMethod> methods;
  const std::string method_list = args.value("--method").value_or("all");
  if (method_list == "all") {
    for (int m = 0; m < arb::kArbitrationMethodCount; ++m) {
      methods.push_back(static_cast<arb::ArbitrationMethod>(m));
    }
  } else {
    std::stringstream ss(method_list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto m = arb::arbitration_method_from_name(item);
      if (!m) return fail("unknown method '" + item + "' (direct, sa, discretized, adaptive, all)");
      methods.push_back(*m);
    }
  }
  Expected<arb::ArbitrationSettings> settings =
      args.value("--settings") ? arb::load_arbitration_settings_file(*args.value("--settings"))
                               : arb::load_shipped_arbitration_settings();
  if (!settings) {
    std::cerr << "error: " << settings.error().str() << "\n";
    return kExitBadInput;
  }
  const long long seed = args.integer("--seed", static_cast<long long>(settings->seed));
  const long long user_seed = args.integer("--user-seed", 1);
  const long long goals = args.integer("--goals", 4);
  const long long runs = args.integer("--runs", 1);
  if (!args.ok()) return fail(args.error());
  if (seed < 0 || user_seed < 0) return fail("--seed and --user-seed must be >= 0");
  if (goals < 1 || goals > 4) return fail("--goals must be 1 to 4");
  if (runs < 1 || (runs > 1 && !args.has("--kinematic"))) {
    return fail("--runs wants a number >= 1, and goes with --kinematic");
  }
  settings->seed = static_cast<std::uint64_t>(seed);
  const std::string agent_name = args.value("--agent").value_or("dqn");
  Expected<std::shared_ptr<const arb::ReachAgent>> agent =
      arb::make_reach_agent(agent_name, settings->task);
  if (!agent) {
    std::cerr << "scstudio arbitration-study: " << describe(agent.error()) << "\n";
    return kExitBadInput;
  }

  ArbitrationStudyOptions options;
  options.user = *user;
  options.settings = *settings;
  options.controller.trials = static_cast<int>(goals);
  const std::optional<RobotAndScene> world =
      robot_and_scene_from(args, "arbitration-study", "panda", "table");
  if (!world) return kExitBadInput;
  std::optional<KinematicReachSetup> kinematic;
  if (args.has("--kinematic")) {
    // The same start and goals (in the same shuffled order) as the simulated runs.
    Expected<KinematicReachSetup> setup =
        kinematic_reach_setup(world->robot, world->scene, options);
    if (!setup) {
      std::cerr << "error: " << describe(setup.error()) << "\n";
      return kExitBadInput;
    }
    kinematic = std::move(setup.value());
  }

  nlohmann::json j_methods = nlohmann::json::array();
  bool all_ok = true;
  std::cout << std::fixed;
  if (!args.has("--json")) {
    std::cout << "user " << user->name << ", agent " << (*agent)->name() << ", seed " << seed
              << ", user seed " << user_seed << (args.has("--kinematic") ? ", kinematic" : "")
              << "\n";
  }
  for (const arb::ArbitrationMethod method : methods) {
    options.method = method;
    if (args.has("--kinematic")) {
      std::vector<Eigen::Vector3d> goals_W = kinematic->goals_W;
      goals_W.resize(static_cast<std::size_t>(goals));
      std::vector<double> steps, times, interventions, assisted;
      int failures = 0;
      for (long long r = 0; r < runs; ++r) {
        options.user_seed = static_cast<std::uint64_t>(user_seed + r);
        const ArbitrationStudyResult result =
            run_kinematic_arbitration_study(goals_W, kinematic->p_WS0, options, **agent);
        if (!result.success) ++failures;
        steps.push_back(result.total_steps());
        times.push_back(result.time_s);
        interventions.push_back(100.0 * result.intervention_fraction());
        assisted.push_back(100.0 * result.assisted_fraction());
      }
      all_ok = all_ok && failures == 0;
      if (args.has("--json")) {
        j_methods.push_back({{"method", arb::arbitration_method_name(method)},
                             {"runs", runs},
                             {"failures", failures},
                             {"median_steps", median(steps)},
                             {"median_time_s", median(times)},
                             {"median_intervention_percent", median(interventions)},
                             {"median_assisted_percent", median(assisted)},
                             {"steps", steps},
                             {"intervention_percent", interventions}});
      } else {
        std::cout << std::setw(12) << arb::arbitration_method_name(method) << ": " << runs
                  << " runs, " << failures << " failed, median steps " << std::setprecision(1)
                  << median(steps) << ", median time " << median(times)
                  << " s, median intervention " << median(interventions) << " % (assisted "
                  << median(assisted) << " %)\n";
      }
      continue;
    }
    options.user_seed = static_cast<std::uint64_t>(user_seed);
    const Expected<ArbitrationStudyResult> result =
        run_arbitration_study(world->robot, world->scene, options, *agent);
    if (!result) {
      std::cerr << "error: " << describe(result.error()) << "\n";
      return kExitBadInput;
    }
    all_ok = all_ok && result->success;
    if (args.has("--json")) {
      nlohmann::json trials = nlohmann::json::array();
      for (const ArbitrationTrial& t : result->trials) trials.push_back(trial_json(t));
      nlohmann::json series = nlohmann::json::array();
      for (const ArbitrationStepRecord& s : result->steps) {
        series.push_back({{"trial", s.trial},
                          {"step", s.step},
                          {"beta", s.result.beta},
                          {"e_x", s.result.e_x},
                          {"alpha", s.result.alpha},
                          {"tau_s", s.tau_s},
                          {"a_H", discrete_action_name(s.a_H)},
                          {"a_R", discrete_action_name(s.a_R)}});
      }
      j_methods.push_back({{"method", arb::arbitration_method_name(method)},
                           {"success", result->success},
                           {"failure", result->failure},
                           {"steps", result->total_steps()},
                           {"completion_time_s", result->completion_time_s()},
                           {"intervention", result->intervention_fraction()},
                           {"assisted", result->assisted_fraction()},
                           {"trials", trials},
                           {"series", series}});
    } else {
      std::cout << std::setw(12) << arb::arbitration_method_name(method) << ": "
                << (result->success ? "done" : "FAILED (" + result->failure + ")") << ", steps "
                << result->total_steps() << ", time " << std::setprecision(1)
                << result->completion_time_s() << " s, intervention " << std::setprecision(1)
                << 100.0 * result->intervention_fraction() << " % (assisted "
                << 100.0 * result->assisted_fraction() << " %)  [";
      for (const ArbitrationTrial& t : result->trials) {
        std::cout << " " << t.goal << " " << t.steps;
      }
      std::cout << " ]\n";
    }
  }
  if (args.has("--json")) {
    std::cout << nlohmann::json{{"user", user->name},
                                {"agent", (*agent)->name()},
                                {"seed", seed},
                                {"user_seed", user_seed},
                                {"kinematic", args.has("--kinematic")},
                                {"methods", j_methods}}
                     .dump(2)
              << "\n";
  }
  return all_ok ? kExitOk : kExitCheckFailed;
}

}  // namespace scs::app
