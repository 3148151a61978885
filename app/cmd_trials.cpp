// `scstudio trials`: the automaton's experiments of sct-integrated-autonomy §V-B.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/robot_options.h"
#include "core/common/numbers.h"
#include "core/study/sct_trials.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio trials --task pour|grasp-release|drawer|pick-and-place|far-drawer\n"
    "                       [--robot ROBOTS|FILE.urdf] [--trials N] [--first I] [--seed K]\n"
    "                       [--start-box X0,Y0,Z0,X1,Y1,Z1]\n"
    "                       [--scene NAME|FILE] [--timeout S] [--manipulability]\n"
    "                       [--escape-blocked] [--arm-only] [--json]\n"
    "\n"
    "Runs a task again and again with the automaton switched on from the start (sct-\n"
    "integrated-autonomy §V-B, Table II): the hand starts at a random point of the start\n"
    "box, the task's object (the mug for pour, the bottle for grasp-release) at a random\n"
    "place near its scene position. Prints one line per trial and the success rate. A trial\n"
    "fails when the task's criterion does not hold at its end, or when the surroundings\n"
    "pushed on the hand, the held object or another robot body with more than 40 N.\n"
    "  --task T           pour (grasp the bottle, pour over the mug), grasp-release\n"
    "                     (pick-and-place, bottle at random), drawer, pick-and-place,\n"
    "                     far-drawer (the kitchen's drawer, out of the arm's reach from\n"
    "                     the start: the base has to move)\n"
    "  --scene S          default: table (kitchen for far-drawer)\n"
    "  --robot R          a shipped robot (ROBOTS) or a URDF file (default: panda)\n"
    "  --trials N         how many (default 15)\n"
    "  --first I          start at trial I (default 0): trial I alone reproduces row I\n"
    "  --seed K           trial i draws from its own stream of seed K (default 1)\n"
    "  --start-box B      hand start box in the world frame, metres (default: the home\n"
    "                     TCP +- 8, 8, 4 cm)\n"
    "  --timeout S        simulated seconds per trial before it counts as failed (60;\n"
    "                     120 for far-drawer)\n"
    "  --manipulability   add the robot's manipulability and joint-limit terms to the\n"
    "                     automaton's loss (beyond the paper)\n"
    "  --escape-blocked   the automaton remembers directions the engine kept refusing\n"
    "                     (a contact pushing back, a hand that cannot follow) and turns\n"
    "                     away from them (beyond the paper)\n"
    "  --arm-only         whole-body control off: the arm alone reaches, base and torso hold\n"
    "  --json             trials, successes, and one row per trial (start, the object at\n"
    "                     the start and at the end, result, peak contact and grip force)\n";

std::optional<Eigen::AlignedBox3d> parse_box(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::optional<double> d = parse_double(item);
    if (!d) return std::nullopt;
    v.push_back(*d);
  }
  if (v.size() != 6) return std::nullopt;
  const Eigen::Vector3d a(v[0], v[1], v[2]), b(v[3], v[4], v[5]);
  if ((a.array() > b.array()).any()) return std::nullopt;
  return Eigen::AlignedBox3d(a, b);
}

}  // namespace

int cmd_trials(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "trials",
                   .usage = with_robot_ids(kUsage),
                   .values = {"--task", "--robot", "--start-box", "--scene", "--timeout",
                              "--package-path", "--ee"},
                   .integers = {"--trials", "--first", "--seed"},
                   .switches = {"--manipulability", "--escape-blocked", kArmOnlyFlag},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  study::SctTrialOptions options;
  options.trials = static_cast<int>(args.integer("--trials", 15));
  options.first_trial = static_cast<int>(args.integer("--first", 0));
  options.seed = static_cast<std::uint64_t>(args.integer("--seed", 1));
  options.manipulability = args.has("--manipulability");
  options.escape_blocked = args.has("--escape-blocked");
  options.whole_body = !args.has(kArmOnlyFlag);
  const std::string task_name = args.value("--task").value_or("");
  const std::optional<study::TrialTask> task = study::trial_task_from_name(task_name);
  if (!task) {
    return cmd.fail("--task must be pour, grasp-release, drawer, pick-and-place or far-drawer" +
                    (task_name.empty() ? "" : " (got '" + task_name + "')"));
  }
  options.task = *task;
  options.timeout_s = study::default_timeout_s(*task);
  if (options.trials < 1) return cmd.fail("--trials must be >= 1");
  if (options.first_trial < 0) return cmd.fail("--first must be >= 0");
  if (const auto box = args.value("--start-box")) {
    options.start_box_W = parse_box(*box);
    if (!options.start_box_W) {
      return cmd.fail(
          "--start-box wants X0,Y0,Z0,X1,Y1,Z1 in metres with X0 <= X1, Y0 <= Y1, Z0 <= Z1 "
          "(got '" +
          *box + "')");
    }
  }
  if (const auto t = args.value("--timeout")) {
    const std::optional<double> s = parse_double(*t);
    if (!s || !(*s > 0.0)) return cmd.fail("--timeout must be a positive number of seconds");
    options.timeout_s = *s;
  }
  std::optional<RobotAndScene> world =
      robot_and_scene_from(args, cmd.name(), "panda", study::default_scene(*task));
  if (!world) return kExitBadInput;
  const Robot& robot = world->robot;
  const Scene& scene = world->scene;

  const bool json = args.json();
  // Progress on stderr: a long run shows it is alive; stdout stays the result.
  const Expected<study::SctTrialsReport> report =
      study::run_trials(robot, scene, options, [&](int done, int total) {
        std::cerr << "\rtrial " << done << "/" << total << std::flush;
        if (done == total) std::cerr << "\n";
      });
  if (!report) {
    std::cerr << "error: " << report.error().str() << "\n";
    return kExitBadInput;
  }
  const study::SctTrialsReport& r = report.value();
  if (json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const study::SctTrialResult& row : r.rows) {
      nlohmann::json j = study::trial_row_json(row);
      j["success"] = row.success;
      j["time_s"] = row.time_s;
      j["failure"] = row.failure;
      rows.push_back(std::move(j));
    }
    nlohmann::json j{{"task", to_string(r.task)},
                     {"robot", robot.spec.id},
                     {"seed", options.seed},
                     {"manipulability", options.manipulability},
                     {"escape_blocked", options.escape_blocked},
                     {"trials", static_cast<int>(r.rows.size())},
                     {"successes", r.successes()},
                     {"rows", rows}};
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "task " << to_string(r.task) << " on " << robot.spec.id << ", seed " << options.seed
            << (options.manipulability ? ", manipulability term on" : "")
            << (options.escape_blocked ? ", blocked-direction memory on" : "") << "\n";
  std::cout << " trial   start x     y     z    object x    y   final x     y   result   time s"
               "  contact N  grip N  reason\n";
  for (const study::SctTrialResult& row : r.rows) {
    std::cout << std::fixed << std::setprecision(3) << std::setw(6) << row.index << "  "
              << std::setw(7) << row.p_WT_start.x() << std::setw(7) << row.p_WT_start.y()
              << std::setw(7) << row.p_WT_start.z() << std::setw(9) << row.p_WO_target.x()
              << std::setw(7) << row.p_WO_target.y() << std::setw(9) << row.p_WO_final.x()
              << std::setw(7) << row.p_WO_final.y() << "   " << (row.success ? "ok    " : "FAIL  ")
              << std::setprecision(2) << std::setw(7) << row.time_s << std::setprecision(1)
              << std::setw(11) << row.max_contact_force_N << std::setw(8) << row.max_grip_force_N
              << "  " << row.failure << "\n";
  }
  const int n = static_cast<int>(r.rows.size());
  std::cout << "successes: " << r.successes() << "/" << n << " (" << std::setprecision(0)
            << 100.0 * r.successes() / n << " %)\n";
  return kExitOk;
}

}  // namespace scs::app
