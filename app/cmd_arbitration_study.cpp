// `scstudio arbitration-study`: the reach-and-grasp study of adaptive-arbitration-expertise §V
// with a scripted user, under each arbitration method, for the paper's metrics.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/robot_options.h"
#include "core/arbitration/agent_factory.h"
#include "core/common/numbers.h"
#include "core/study/arbitration_study.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio arbitration-study --user beginner|expert [--method M[,M...]|all]\n"
    "                                  [--robot R] [--scene S] [--goals N] [--seed N]\n"
    "                                  [--user-seed N] [--agent dqn|greedy] [--settings FILE]\n"
    "                                  [--sa-variant symmetric|printed]\n"
    "                                  [--discretized-rule optimal_action|reduces_distance]\n"
    "                                  [--kinematic [--runs N]] [--json]\n"
    "\n"
    "Runs the reach-and-grasp task (adaptive-arbitration-expertise §V) with a scripted user:\n"
    "the Panda reaches and grasps the four coloured cubes of the table scene in an order\n"
    "shuffled from --seed, one discrete action (+-x, +-y, +-z) per step. The same user stream\n"
    "(--user-seed) runs under each method. Prints per method: steps, completion time and\n"
    "intervention two ways: robot authority (the mean of 1 - beta over the steps) and the\n"
    "intervention share (the steps with beta != 1).\n"
    "  --user U      beginner (slow, often wrong) or expert (quick, mostly right), or a\n"
    "                participant model file (docs/synthetic-participants.md)\n"
    "  --method L    direct, sa, discretized, adaptive, or all (default)\n"
    "  --goals N     reach the first N goals of the shuffled order (default 4)\n"
    "  --seed N      goal order and annealer seed (default: the settings file's, 1)\n"
    "  --user-seed N the scripted user's random numbers (default 1)\n"
    "  --agent A     the autonomous agent a_R: dqn (the shipped network, default) or greedy\n"
    "  --settings F  arbitration settings (default: assets/settings/arbitration.yaml)\n"
    "  --sa-variant V          Algorithm 2 as we read it (symmetric) or as printed (printed);\n"
    "                          default: the settings file's annealing.variant\n"
    "  --discretized-rule R    the discretized baseline's beta = 1 test: optimal_action or\n"
    "                          reduces_distance; default: the settings file's discretized.rule\n"
    "  --kinematic   the reach task without physics (goals reached, not grasped): fast\n"
    "  --runs N      with --kinematic: N user seeds from --user-seed on, means and medians\n"
    "  --json        everything, per method and trial, with the beta/e_x series\n"
    "                (robot_authority and intervention_share are fractions in [0, 1])\n";

nlohmann::json trial_json(const ArbitrationTrial& t) {
  nlohmann::json trajectory = nlohmann::json::array();
  for (const Eigen::Vector3d& p : t.trajectory_W) trajectory.push_back({p.x(), p.y(), p.z()});
  return {{"goal", t.goal},
          {"method", arb::arbitration_method_name(t.method)},
          {"completion_time_s", t.completion_time_s()},
          {"steps", t.steps},
          {"intervened", t.intervened},
          {"robot_authority", t.robot_authority()},
          {"intervention_share", t.intervention_share()},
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

// Fig. 7 by e_x level: each level's share of the steps, its own robot authority and
// intervention share, and its part of the overall robot authority (the parts add up to it).
nlohmann::json by_expertise_json(const std::vector<study::ExpertiseLevelStats>& levels) {
  int total = 0;
  for (const study::ExpertiseLevelStats& l : levels) total += l.steps;
  nlohmann::json out = nlohmann::json::array();
  for (const study::ExpertiseLevelStats& l : levels) {
    const double n = l.steps;
    out.push_back({{"e_x", l.e_x},
                   {"steps", l.steps},
                   {"step_share", total > 0 ? n / total : 0.0},
                   {"robot_authority", n > 0 ? l.robot_authority_sum / n : 0.0},
                   {"intervention_share", n > 0 ? l.intervened / n : 0.0},
                   {"robot_authority_part", total > 0 ? l.robot_authority_sum / total : 0.0}});
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// Overrides of the settings' variant and rule from the command line; false with a message.
bool apply_variant_options(const Args& args, arb::ArbitrationSettings& settings,
                           std::string& message) {
  if (const auto v = args.value("--sa-variant")) {
    const auto variant = arb::annealing_variant_from_name(*v);
    if (!variant) {
      message = "--sa-variant must be symmetric or printed (got '" + *v + "')";
      return false;
    }
    settings.annealing.variant = *variant;
  }
  if (const auto r = args.value("--discretized-rule")) {
    const auto rule = arb::discretized_rule_from_name(*r);
    if (!rule) {
      message = "--discretized-rule must be optimal_action or reduces_distance (got '" + *r + "')";
      return false;
    }
    settings.discretized.rule = *rule;
  }
  return true;
}

// --method's list ("all", or names separated by commas); on a bad name its message.
Expected<std::vector<arb::ArbitrationMethod>> methods_from(const std::string& list) {
  std::vector<arb::ArbitrationMethod> methods;
  if (list == "all") {
    for (int m = 0; m < arb::kArbitrationMethodCount; ++m) {
      methods.push_back(static_cast<arb::ArbitrationMethod>(m));
    }
    return methods;
  }
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto m = arb::arbitration_method_from_name(item);
    if (!m) {
      return Diagnostic{
          "", 0, 0, "unknown method '" + item + "' (direct, sa, discretized, adaptive, all)", ""};
    }
    methods.push_back(*m);
  }
  return methods;
}

// One method on the kinematic reach task, `runs` user seeds from `user_seed` on: its JSON,
// or its line on stdout. False when a run failed.
bool kinematic_method(const study::KinematicReachSetup& kinematic, long long goals, long long runs,
                      long long user_seed, study::ArbitrationStudyOptions& options,
                      const arb::ReachAgent& agent, nlohmann::json* j_methods) {
  std::vector<Eigen::Vector3d> goals_W = kinematic.goals_W;
  goals_W.resize(static_cast<std::size_t>(goals));
  std::vector<double> steps, times, authority, share, assisted;
  std::vector<study::ExpertiseLevelStats> levels;
  int failures = 0;
  for (long long r = 0; r < runs; ++r) {
    options.user_seed = static_cast<std::uint64_t>(user_seed + r);
    const study::ArbitrationStudyResult result =
        study::run_kinematic_arbitration_study(goals_W, kinematic.p_WS0, options, agent);
    if (!result.success) ++failures;
    steps.push_back(result.total_steps());
    times.push_back(result.time_s);
    authority.push_back(result.robot_authority());
    share.push_back(result.intervention_share());
    assisted.push_back(result.assisted_fraction());
    study::add_by_expertise(result.steps, levels);
  }
  const char* name = arb::arbitration_method_name(options.method);
  if (j_methods) {
    // Fig. 7 is an average over runs: the means lead; per_run has every run.
    j_methods->push_back({{"method", name},
                          {"runs", runs},
                          {"failures", failures},
                          {"robot_authority", mean(authority)},
                          {"intervention_share", mean(share)},
                          {"assisted", mean(assisted)},
                          {"median_robot_authority", median(authority)},
                          {"median_intervention_share", median(share)},
                          {"median_steps", median(steps)},
                          {"median_time_s", median(times)},
                          {"by_expertise", by_expertise_json(levels)},
                          {"per_run",
                           {{"user_seed_first", user_seed},
                            {"steps", steps},
                            {"time_s", times},
                            {"robot_authority", authority},
                            {"intervention_share", share}}}});
  } else {
    std::cout << std::setw(12) << name << ": " << runs << " runs, " << failures
              << " failed, median steps " << std::setprecision(1) << median(steps)
              << ", median time " << median(times) << " s, robot authority "
              << 100.0 * mean(authority) << " %, intervention share " << 100.0 * mean(share)
              << " % (means; assisted " << 100.0 * mean(assisted) << " %)\n";
  }
  return failures == 0;
}

// One simulated run's JSON: totals, per trial, by expertise level, and the step series.
nlohmann::json simulated_json(arb::ArbitrationMethod method,
                              const study::ArbitrationStudyResult& result) {
  nlohmann::json trials = nlohmann::json::array();
  for (const ArbitrationTrial& t : result.trials) trials.push_back(trial_json(t));
  std::vector<study::ExpertiseLevelStats> levels;
  study::add_by_expertise(result.steps, levels);
  nlohmann::json series = nlohmann::json::array();
  for (const ArbitrationStepRecord& s : result.steps) {
    series.push_back({{"trial", s.trial},
                      {"step", s.step},
                      {"beta", s.result.beta},
                      {"e_x", s.result.e_x},
                      {"alpha", s.result.alpha},
                      {"tau_s", s.tau_s},
                      {"correct", s.result.correct},
                      {"optimal", s.result.optimal},
                      {"a_H", discrete_action_name(s.a_H)},
                      {"a_R", discrete_action_name(s.a_R)}});
  }
  return {{"method", arb::arbitration_method_name(method)},
          {"success", result.success},
          {"failure", result.failure},
          {"steps", result.total_steps()},
          {"completion_time_s", result.completion_time_s()},
          {"robot_authority", result.robot_authority()},
          {"intervention_share", result.intervention_share()},
          {"assisted", result.assisted_fraction()},
          {"by_expertise", by_expertise_json(levels)},
          {"trials", trials},
          {"series", series}};
}

void print_simulated(arb::ArbitrationMethod method, const study::ArbitrationStudyResult& result) {
  std::cout << std::setw(12) << arb::arbitration_method_name(method) << ": "
            << (result.success ? "done" : "FAILED (" + result.failure + ")") << ", steps "
            << result.total_steps() << ", time " << std::setprecision(1)
            << result.completion_time_s() << " s, robot authority "
            << 100.0 * result.robot_authority() << " %, intervention share "
            << 100.0 * result.intervention_share() << " % (assisted "
            << 100.0 * result.assisted_fraction() << " %)  [";
  for (const ArbitrationTrial& t : result.trials) std::cout << " " << t.goal << " " << t.steps;
  std::cout << " ]\n";
}

// The settings file (or the shipped one), with --seed, --sa-variant and
// --discretized-rule applied; nullopt after telling what is wrong.
std::optional<arb::ArbitrationSettings> settings_from(const CommandLine& cmd) {
  const Args& args = cmd.args();
  Expected<arb::ArbitrationSettings> settings =
      args.value("--settings") ? arb::load_arbitration_settings_file(*args.value("--settings"))
                               : arb::load_shipped_arbitration_settings();
  if (!settings) {
    std::cerr << "error: " << settings.error().str() << "\n";
    return std::nullopt;
  }
  const long long seed = args.integer("--seed", static_cast<long long>(settings->seed));
  if (seed < 0 || args.integer("--user-seed", 1) < 0) {
    cmd.fail("--seed and --user-seed must be >= 0");
    return std::nullopt;
  }
  settings->seed = static_cast<std::uint64_t>(seed);
  if (std::string message; !apply_variant_options(args, *settings, message)) {
    cmd.fail(message);
    return std::nullopt;
  }
  return std::move(settings.value());
}

}  // namespace

int cmd_arbitration_study(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "arbitration-study",
                   .usage = kUsage,
                   .values = {"--user", "--method", "--robot", "--scene", "--agent", "--settings",
                              "--package-path", "--ee", "--sa-variant", "--discretized-rule"},
                   .integers = {"--goals", "--seed", "--user-seed", "--runs"},
                   .switches = {"--kinematic"},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const std::string user_name = args.value("--user").value_or("");
  const Expected<study::ParticipantModel> user = study::resolve_participant(user_name);
  if (!user && study::names_participant_file(user_name)) return cmd.fail(user.error().str());
  if (!user) {
    return cmd.fail("--user must be beginner or expert" +
                    (user_name.empty() ? std::string() : " (got '" + user_name + "')") +
                    " or a participant model file");
  }
  const auto methods = methods_from(args.value("--method").value_or("all"));
  if (!methods) return cmd.fail(methods.error().message);
  const std::optional<arb::ArbitrationSettings> settings = settings_from(cmd);
  if (!settings) return kExitBadInput;
  const long long user_seed = args.integer("--user-seed", 1);
  const long long goals = args.integer("--goals", 4);
  const long long runs = args.integer("--runs", 1);
  const bool kinematic_run = args.has("--kinematic");
  if (goals < 1 || goals > 4) return cmd.fail("--goals must be 1 to 4");
  if (runs < 1 || (runs > 1 && !kinematic_run)) {
    return cmd.fail("--runs wants a number >= 1, and goes with --kinematic");
  }
  const Expected<std::shared_ptr<const arb::ReachAgent>> agent =
      arb::make_reach_agent(args.value("--agent").value_or("dqn"), settings->task);
  if (!agent) return cmd.fail(describe(agent.error()));

  study::ArbitrationStudyOptions options;
  options.user = *user;
  options.settings = *settings;
  options.controller.trials = static_cast<int>(goals);
  const std::optional<RobotAndScene> world =
      robot_and_scene_from(args, cmd.name(), "panda", "table");
  if (!world) return kExitBadInput;
  std::optional<study::KinematicReachSetup> kinematic;
  if (kinematic_run) {
    // The same start and goals (in the same shuffled order) as the simulated runs.
    Expected<study::KinematicReachSetup> setup =
        study::kinematic_reach_setup(world->robot, world->scene, options);
    if (!setup) {
      std::cerr << "error: " << describe(setup.error()) << "\n";
      return kExitBadInput;
    }
    kinematic = std::move(setup.value());
  }

  nlohmann::json j_methods = nlohmann::json::array();
  const bool json = args.json();
  bool all_ok = true;
  std::cout << std::fixed;
  if (!json) {
    std::cout << "user " << user->name << ", agent " << (*agent)->name() << ", seed "
              << settings->seed << ", user seed " << user_seed
              << (kinematic_run ? ", kinematic" : "") << ", SA "
              << arb::annealing_variant_name(settings->annealing.variant) << ", discretized "
              << arb::discretized_rule_name(settings->discretized.rule) << "\n";
  }
  for (const arb::ArbitrationMethod method : *methods) {
    options.method = method;
    if (kinematic_run) {
      all_ok = kinematic_method(*kinematic, goals, runs, user_seed, options, **agent,
                                json ? &j_methods : nullptr) &&
               all_ok;
      continue;
    }
    options.user_seed = static_cast<std::uint64_t>(user_seed);
    const Expected<study::ArbitrationStudyResult> result =
        study::run_arbitration_study(world->robot, world->scene, options, *agent);
    if (!result) {
      std::cerr << "error: " << describe(result.error()) << "\n";
      return kExitBadInput;
    }
    all_ok = all_ok && result->success;
    if (json) {
      j_methods.push_back(simulated_json(method, *result));
    } else {
      print_simulated(method, *result);
    }
  }
  if (json) {
    std::cout << nlohmann::json{{"user", user->name},
                                {"agent", (*agent)->name()},
                                {"seed", settings->seed},
                                {"user_seed", user_seed},
                                {"kinematic", kinematic_run},
                                {"annealing_variant",
                                 arb::annealing_variant_name(settings->annealing.variant)},
                                {"discretized_rule",
                                 arb::discretized_rule_name(settings->discretized.rule)},
                                {"methods", j_methods}}
                     .dump(2)
              << "\n";
  }
  return all_ok ? kExitOk : kExitCheckFailed;
}

}  // namespace scs::app
