// `scstudio dof-study`: the Shelf task of adaptive-dof-heuristic-behaviors §5 with a
// scripted user, in classic or adaptive DoF control, for the study's counters.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/robot_options.h"
#include "core/common/numbers.h"
#include "core/study/dof_study.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio dof-study --control classic|adaptive [--robot R] [--scene NAME|FILE]\n"
    "                          [--objects A,B] [--user-seed N] [--timeout S] [--json]\n"
    "\n"
    "Runs the Shelf task (adaptive-dof-heuristic-behaviors §5) with a scripted user: the\n"
    "objects from the shelf into the basket one after the other, the robot put back at its\n"
    "start pose after each, driving the 2-axis input in classic cardinal modes or in the\n"
    "adaptive DoF control. Prints per object (as the paper's Figs. 5-7) the time from the\n"
    "first motion to the start of opening at the basket, the mode switches and the UI\n"
    "selection gestures, and their sums.\n"
    "  --control C    classic (cardinal modes cycled with a button) or adaptive\n"
    "  --robot R      a shipped robot id or a URDF file (default: jaco, the paper's robot)\n"
    "  --scene S      default: shelf\n"
    "  --objects L    the objects to retrieve, in order (default: shelf_can,shelf_box)\n"
    "  --user-seed N  which scripted participant, and its reactions (default 1)\n"
    "  --timeout S    simulated seconds for the whole task (default 240)\n"
    "  --json         success, counters per object and summed, and the subgoal log\n";

nlohmann::json counters_json(const adof::DofModeCounters& c) {
  return {{"mode_switches", c.mode_switches},     {"selection_gestures", c.selection_gestures},
          {"mode_changes", c.mode_changes},       {"accepts", c.accepts},
          {"time_adaptive_s", c.time_adaptive_s}, {"time_cardinal_s", c.time_cardinal_s}};
}

nlohmann::json result_json(const std::string& control, const Robot& robot,
                           const study::DofStudyOptions& options, const study::DofStudyResult& r) {
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    const study::DofObjectResult& o = r.objects[k];
    nlohmann::json j = counters_json(o.counters);
    j["object"] = o.object;
    j["order"] = k + 1;
    j["retrieved"] = o.retrieved;
    j["placed"] = o.placed;
    j["time_s"] = o.time_s;
    j["max_contact_force_N"] = o.max_contact_force_N;
    j["final_xyz"] = {o.p_W_final.x(), o.p_W_final.y(), o.p_W_final.z()};
    objects.push_back(j);
  }
  nlohmann::json j = counters_json(r.counters);
  j["control"] = control;
  j["robot"] = robot.spec.id;
  j["user_seed"] = options.user_seed;
  j["success"] = r.success;
  j["failure"] = r.failure;
  j["session_time_s"] = r.time_s;
  double task_time_s = 0.0;
  for (const study::DofObjectResult& o : r.objects) task_time_s += o.time_s;
  j["time_s"] = task_time_s;
  j["placed"] = r.placed;
  j["objects"] = objects;
  j["log"] = r.log;
  return j;
}

void print_result(const std::string& control, const Robot& robot, const study::DofStudyResult& r) {
  for (const std::string& line : r.log) std::cout << "  " << line << "\n";
  std::cout << std::fixed << std::setprecision(1);
  double task_time_s = 0.0;
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    const study::DofObjectResult& o = r.objects[k];
    task_time_s += o.time_s;
    std::cout << "object " << k + 1 << " (" << o.object
              << "): " << (o.placed ? "in the basket" : "not in the basket") << ", " << o.time_s
              << " s, mode switches " << o.counters.mode_switches << ", selection gestures "
              << o.counters.selection_gestures << "\n";
  }
  std::cout << control << " on " << robot.spec.id << ": "
            << (r.success ? "done" : "FAILED (" + r.failure + ")") << "; the objects together "
            << task_time_s << " s, mode switches " << r.counters.mode_switches
            << ", selection gestures " << r.counters.selection_gestures << "\n";
}

}  // namespace

int cmd_dof_study(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "dof-study",
                   .usage = kUsage,
                   .values = {"--control", "--robot", "--scene", "--objects", "--timeout",
                              "--package-path", "--ee"},
                   .integers = {"--user-seed"},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  study::DofStudyOptions options;
  const std::string control = args.value("--control").value_or("");
  if (control == "classic") {
    options.scheme = adof::DofScheme::kClassic;
  } else if (control == "adaptive") {
    options.scheme = adof::DofScheme::kAdaptive;
  } else {
    return cmd.fail("--control must be classic or adaptive" +
                    (control.empty() ? "" : " (got '" + control + "')"));
  }
  if (const auto list = args.value("--objects")) {
    options.objects.clear();
    std::stringstream ss(*list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (!item.empty()) options.objects.push_back(item);
    }
    if (options.objects.empty()) {
      return cmd.fail("--objects wants a comma-separated list of names");
    }
  }
  if (const auto t = args.value("--timeout")) {
    const std::optional<double> s = parse_double(*t);
    if (!s || !(*s > 0.0)) return cmd.fail("--timeout must be a positive number of seconds");
    options.timeout_s = *s;
  }
  const long long user_seed = args.integer("--user-seed", 1);
  if (user_seed < 0) return cmd.fail("--user-seed must be >= 0");
  options.user_seed = static_cast<std::uint64_t>(user_seed);
  std::optional<RobotAndScene> world = robot_and_scene_from(args, cmd.name(), "jaco", "shelf");
  if (!world) return kExitBadInput;
  const Robot& robot = world->robot;
  const Scene& scene = world->scene;
  const Expected<study::DofStudyResult> r = study::run_dof_study(robot, scene, options);
  if (!r) {
    std::cerr << "error: " << r.error().str() << "\n";
    return kExitBadInput;
  }
  if (args.json()) {
    std::cout << result_json(control, robot, options, *r).dump(2) << "\n";
  } else {
    print_result(control, robot, *r);
  }
  return r->success ? kExitOk : kExitCheckFailed;
}

}  // namespace scs::app
