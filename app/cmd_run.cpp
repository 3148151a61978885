#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "app/commands.h"
#include "app/pose_format.h"
#include "app/robot_options.h"
#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio run --robot panda|jaco|FILE.urdf [--scene NAME|FILE] --steps N --seed K\n"
    "                    [--package-path NAME=DIR]... [--ee LINK] [--json]\n"
    "\n"
    "Runs the simulation headless at 1 kHz, as fast as the machine allows, and prints the\n"
    "final joint state, the end-effector pose and the real-time factor (simulated seconds\n"
    "per wall-clock second). With no input device the robot holds its posture.\n"
    "  --scene NAME|FILE  a shipped scene (default: table) or a scene YAML file\n"
    "  --steps N          physics steps of 1 ms (default 1000)\n"
    "  --seed K           seed for everything random in the run (default 1)\n";

Expected<Scene> resolve_scene(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_path, ec)) return load_scene_file(name_or_path);
  return load_scene_by_name(name_or_path);
}

}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
  Args args(argv, {"--robot", "--scene", "--steps", "--seed", "--package-path", "--ee"},
            {"--json", "--help"});
  if (args.has("--help")) {
    std::cout << kUsage;
    return kExitOk;
  }
  const long long steps = args.integer("--steps", 1000);
  const long long seed = args.integer("--seed", 1);
  if (!args.ok() || !args.positionals().empty()) {
    std::cerr << "scstudio run: "
              << (args.ok() ? "unexpected argument '" + args.positionals()[0] + "'" : args.error())
              << "\n"
              << kUsage;
    return kExitBadInput;
  }
  if (steps < 0) {
    std::cerr << "scstudio run: --steps must be >= 0\n";
    return kExitBadInput;
  }
  const auto urdf_options = urdf_options_from(args, "run");
  if (!urdf_options) return kExitBadInput;
  auto robot = resolve_robot(args.value("--robot").value_or("panda"), *urdf_options,
                             args.value("--ee").value_or(""));
  if (!robot) {
    std::cerr << "error: " << robot.error().str() << "\n";
    return kExitBadInput;
  }
  auto scene = resolve_scene(args.value("--scene").value_or("table"));
  if (!scene) {
    std::cerr << "error: " << scene.error().str() << "\n";
    return kExitBadInput;
  }
  ControlLoopOptions options;
  options.ik.seed = static_cast<std::uint64_t>(seed);
  auto created = ControlLoop::create(robot->model, robot->spec, scene.value(), options);
  if (!created) {
    std::cerr << "error: " << created.error().str() << "\n";
    return kExitBadInput;
  }
  ControlLoop& loop = *created.value();
  const Eigen::Isometry3d X_WT_start = loop.tcp_pose();

  // No input device in a headless run: every tick gets the zero command, so the
  // robot must hold still (safety rule); the drift is reported so it can be checked.
  const Command idle;
  SampleRecord last;
  std::size_t restored = 0;
  double max_drift_m = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    last = loop.tick(idle);
    for (const SimEvent& e : last.events) restored += e.kind == SimEvent::Kind::kStateRestored;
    max_drift_m =
        std::max(max_drift_m, (last.X_WT.translation() - X_WT_start.translation()).norm());
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sim_s = loop.sim().time_s();
  const double rtf = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  const RobotModel& m = loop.model();
  const Eigen::VectorXd& q = loop.sim().q();
  const Eigen::Isometry3d X_WT = loop.tcp_pose();

  if (args.has("--json")) {
    nlohmann::json j;
    j["robot"] = robot->spec.id;
    j["scene"] = scene->name;
    j["seed"] = seed;
    j["steps"] = steps;
    j["sim_time_s"] = sim_s;
    j["wall_time_s"] = wall_s;
    j["real_time_factor"] = rtf;
    nlohmann::json joints = nlohmann::json::array();
    for (int ji : m.movable_joints()) {
      const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
      joints.push_back(
          {{"name", jt.name}, {"q", q[jt.q_index]}, {"qd", loop.sim().qd()[jt.q_index]}});
    }
    j["joints"] = joints;
    j["end_effector"] = {{"link", robot->spec.tcp_link}, {"pose", pose_json(X_WT)}};
    j["max_tcp_drift_m"] = max_drift_m;
    j["grasped_object"] = loop.sim().grasped_object_name();
    j["states_restored"] = restored;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "robot: " << robot->spec.id << "  scene: " << scene->name << "  seed: " << seed
            << "\n"
            << "steps: " << steps << "  sim time: " << sim_s << " s  wall time: " << wall_s
            << " s\n"
            << "real_time_factor: " << rtf << "\n"
            << "final joint state:\n";
  for (int ji : m.movable_joints()) {
    const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
    std::cout << "  " << jt.name << " = " << q[jt.q_index] << "\n";
  }
  std::cout << "end-effector (" << robot->spec.tcp_link << "): " << pose_text(X_WT) << "\n"
            << "max TCP drift with no input: " << max_drift_m << " m\n";
  if (restored > 0) std::cout << "states restored after a numerical blow-up: " << restored << "\n";
  return kExitOk;
}

}  // namespace scs::app
