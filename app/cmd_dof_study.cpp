// `scstudio dof-study`: the Shelf task of adaptive-dof-heuristic-behaviors §5 with a
// scripted user, in classic or adaptive DoF control, for the study's counters.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/args.h"
#include "app/commands.h"
#include "app/robot_options.h"
#include "core/common/numbers.h"
#include "core/control/dof_study.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio dof-study --control classic|adaptive [--robot R] [--scene NAME|FILE]\n"
    "                          [--objects A,B] [--timeout S] [--json]\n"
    "\n"
    "Runs the Shelf task (adaptive-dof-heuristic-behaviors §5) with a scripted user: each\n"
    "object from the shelf into the basket, driving the 2-axis input in classic cardinal\n"
    "modes or in the adaptive DoF control. Prints the study's counters: mode switches and\n"
    "UI selection gestures.\n"
    "  --control C   classic (cardinal modes cycled with a button) or adaptive\n"
    "  --robot R     a shipped robot id or a URDF file (default: jaco, the paper's robot)\n"
    "  --scene S     default: shelf\n"
    "  --objects L   the objects to put into the basket, in order (default: shelf_can)\n"
    "  --timeout S   simulated seconds for the whole task (default 120)\n"
    "  --json        success, time, counters and the subgoal log\n";

}  // namespace

int cmd_dof_study(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--control", "--robot", "--scene", "--objects", "--timeout", "--package-path", "--ee"},
            {"--json", "--help"});
  if (args.has("--help")) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (!args.ok() || !args.positionals().empty()) {
    std::cerr << "scstudio dof-study: "
              << (args.ok() ? "unexpected argument '" + args.positionals()[0] + "'" : args.error())
              << "\n"
              << kUsage;
    return kExitBadInput;
  }
  DofStudyOptions options;
  const std::string control = args.value("--control").value_or("");
  if (control == "classic") {
    options.scheme = adof::DofScheme::kClassic;
  } else if (control == "adaptive") {
    options.scheme = adof::DofScheme::kAdaptive;
  } else {
    std::cerr << "scstudio dof-study: --control must be classic or adaptive"
              << (control.empty() ? "" : " (got '" + control + "')") << "\n";
    return kExitBadInput;
  }
  if (const auto list = args.value("--objects")) {
    options.objects.clear();
    std::stringstream ss(*list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (!item.empty()) options.objects.push_back(item);
    }
    if (options.objects.empty()) {
      std::cerr << "scstudio dof-study: --objects wants a comma-separated list of names\n";
      return kExitBadInput;
    }
  }
  if (const auto t = args.value("--timeout")) {
    const std::optional<double> s = parse_double(*t);
    if (!s || !(*s > 0.0)) {
      std::cerr << "scstudio dof-study: --timeout must be a positive number of seconds\n";
      return kExitBadInput;
    }
    options.timeout_s = *s;
  }
  std::optional<RobotAndScene> world = robot_and_scene_from(args, "dof-study", "jaco", "shelf");
  if (!world) return kExitBadInput;
  const Robot& robot = world->robot;
  const Scene& scene = world->scene;
  const Expected<DofStudyResult> r = run_dof_study(robot, scene, options);
  if (!r) {
    std::cerr << "error: " << r.error().str() << "\n";
    return kExitBadInput;
  }
  const adof::DofModeCounters& c = r->counters;
  if (args.has("--json")) {
    nlohmann::json j{{"control", control},
                     {"robot", robot.spec.id},
                     {"success", r->success},
                     {"failure", r->failure},
                     {"time_s", r->time_s},
                     {"placed", r->placed},
                     {"mode_switches", c.mode_switches},
                     {"selection_gestures", c.selection_gestures},
                     {"mode_changes", c.mode_changes},
                     {"accepts", c.accepts},
                     {"time_adaptive_s", c.time_adaptive_s},
                     {"time_cardinal_s", c.time_cardinal_s},
                     {"log", r->log}};
    std::cout << j.dump(2) << "\n";
  } else {
    for (const std::string& line : r->log) std::cout << "  " << line << "\n";
    std::cout << std::fixed << std::setprecision(1) << control << " on " << robot.spec.id << ": "
              << (r->success ? "done" : "FAILED (" + r->failure + ")") << " in " << r->time_s
              << " s, mode switches " << c.mode_switches << ", selection gestures "
              << c.selection_gestures << "\n";
  }
  return r->success ? kExitOk : kExitCheckFailed;
}

}  // namespace scs::app
