#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "app/commands.h"
#include "app/pose_format.h"
#include "app/robot_options.h"
#include "core/control/control_loop.h"
#include "core/input/bindings.h"
#include "core/input/input_pipeline.h"
#include "core/input/input_recording.h"
#include "core/input/input_source.h"
#include "core/robot/robot_registry.h"
#include "core/sct/sct_controller.h"
#include "core/sct/sct_yaml.h"
#include "core/session/session.h"
#include "core/sim/scene.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio run --robot ROBOTS|FILE.urdf [--scene NAME|FILE] --steps N --seed K\n"
    "                    [--package-path NAME=DIR]... [--ee LINK] [--json]\n"
    "                    [--keys SCRIPT | --input RECORDING] [--bindings NAME|FILE]...\n"
    "                    [--record FILE] [--template NAME|FILE[,NAME|FILE]...] [--arm-only]\n"
    "\n"
    "Runs the simulation headless at 1 kHz, as fast as the machine allows, and prints the\n"
    "final joint state, the end-effector pose and the real-time factor (simulated seconds\n"
    "per wall-clock second). With no input the robot holds its posture.\n"
    "  --scene NAME|FILE  a shipped scene (default: table) or a scene YAML file\n"
    "  --steps N          physics steps of 1 ms (default 1000; with --input: the recording's)\n"
    "  --seed K           seed for everything random in the run (default 1)\n"
    "  --keys SCRIPT      keyboard input from a script: lines '<time_s> press|release <key>'\n"
    "  --input FILE       replay a recorded input stream (robot, scene, seed, bindings and\n"
    "                     templates default to the recording's): the same run, bit for bit\n"
    "  --bindings X       bindings by shipped name (gamepad, keyboard, one-handed, switch)\n"
    "                     or file; repeatable (default: keyboard for --keys)\n"
    "  --arm-only         whole-body control off: the arm alone reaches, base and torso hold\n"
    "  --record FILE      save the run's input stream for --input\n"
    "  --template X       shared control through a template (grasp, pour, pick-and-place,\n"
    "                     drawer-open, or a file): the input drives the SCT, not the TCP;\n"
    "                     a comma-separated list runs them in turn (grasp,pour), each\n"
    "                     starting when the one before reaches its goal\n";

}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--robot", "--scene", "--steps", "--seed", "--package-path", "--ee", "--keys",
             "--input", "--bindings", "--record", "--template"},
            {"--json", "--help", kArmOnlyFlag});
  if (args.has("--help")) {
    std::cout << with_robot_ids(kUsage);
    return kExitOk;
  }
  if (args.has("--keys") && args.has("--input")) {
    std::cerr << "scstudio run: --keys and --input are two input sources; give one\n";
    return kExitBadInput;
  }
  // A replay defaults everything that shapes the run to what the recording says.
  std::shared_ptr<InputRecording> recording;
  if (const auto path = args.value("--input")) {
    Expected<InputRecording> loaded = load_input_recording(*path);
    if (!loaded) {
      std::cerr << "error: " << loaded.error().str() << "\n";
      return kExitBadInput;
    }
    recording = std::make_shared<InputRecording>(std::move(loaded.value()));
  }
  const long long steps = args.integer("--steps", recording ? recording->end_tick : 1000);
  const long long seed = args.integer("--seed", recording ? recording->header.seed : 1);
  if (!args.ok() || !args.positionals().empty()) {
    std::cerr << "scstudio run: "
              << (args.ok() ? "unexpected argument '" + args.positionals()[0] + "'" : args.error())
              << "\n"
              << with_robot_ids(kUsage);
    return kExitBadInput;
  }
  if (steps < 0) {
    std::cerr << "scstudio run: --steps must be >= 0\n";
    return kExitBadInput;
  }
  const auto urdf_options = urdf_options_from(args, "run");
  if (!urdf_options) return kExitBadInput;
  const std::string default_robot =
      recording && !recording->header.robot.empty() ? recording->header.robot : "panda";
  const std::string default_scene =
      recording && !recording->header.scene.empty() ? recording->header.scene : "table";
  const std::string robot_arg = args.value("--robot").value_or(default_robot);
  const std::string scene_arg = args.value("--scene").value_or(default_scene);
  auto robot = resolve_robot(robot_arg, *urdf_options, args.value("--ee").value_or(""));
  if (!robot) {
    std::cerr << "error: " << robot.error().str() << "\n";
    return kExitBadInput;
  }
  print_robot_warnings(*robot);
  auto scene = resolve_scene(scene_arg);
  if (!scene) {
    std::cerr << "error: " << scene.error().str() << "\n";
    return kExitBadInput;
  }
  // The session holds robot, scene and loop, and drives direct teleoperation; the scene
  // first, so the loop is built once.
  SessionOptions session_options;
  session_options.driving = SessionOptions::Driving::kHeadless;
  session_options.loop.ik.seed = static_cast<std::uint64_t>(seed);
  apply_arm_only(args, &session_options.loop);
  auto pipeline = std::make_shared<InputPipeline>();
  Session session(pipeline, session_options);
  const std::string robot_id = robot->spec.id;
  const std::string tcp_link = robot->spec.tcp_link;
  if (Expected<void> ok = session.set_scene(std::move(scene).value(), scene_arg); !ok) {
    std::cerr << "error: " << ok.error().str() << "\n";
    return kExitBadInput;
  }
  if (Expected<void> ok = session.set_robot(std::move(robot).value(), robot_arg); !ok) {
    std::cerr << "error: " << ok.error().str() << "\n";
    return kExitBadInput;
  }

  // Input: a key script or a recording through bindings, else none at all.
  std::vector<Bindings> bindings;
  std::vector<std::string> binding_args = args.values("--bindings");
  if (recording && binding_args.empty()) {
    for (std::size_t i = 0; i < recording->header.bindings_yaml.size(); ++i) {
      Expected<Bindings> b = load_bindings_string(
          recording->header.bindings_yaml[i],
          *args.value("--input") + " (recorded bindings " + std::to_string(i + 1) + ")");
      if (!b) {
        std::cerr << "error: " << b.error().str() << "\n";
        return kExitBadInput;
      }
      bindings.push_back(std::move(b.value()));
    }
  } else {
    if (binding_args.empty() && args.has("--keys")) binding_args.push_back("keyboard");
    for (const std::string& name : binding_args) {
      Expected<Bindings> b = resolve_bindings(name);
      if (!b) {
        std::cerr << "error: " << b.error().str() << "\n";
        return kExitBadInput;
      }
      bindings.push_back(std::move(b.value()));
    }
  }
  if (const auto path = args.value("--keys")) {
    Expected<KeyScript> script = KeyScript::load_file(*path);
    if (!script) {
      std::cerr << "error: " << script.error().str() << "\n";
      return kExitBadInput;
    }
    pipeline->add_source(std::make_shared<KeyScript>(std::move(script.value())));
  }
  if (recording) pipeline->add_source(std::make_shared<InputPlayback>(recording));
  pipeline->set_bindings(bindings);
  // Templates, loaded (and checked against the scene) before the run starts; a replay
  // without --template runs the ones the recording saved.
  std::vector<sct::Template> templates;
  if (const auto names = args.value("--template")) {
    std::string rest = *names;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string name = rest.substr(0, comma);
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      Expected<sct::Template> t = sct::resolve_template(name);
      if (!t) {
        std::cerr << "error: " << t.error().str() << "\n";
        return kExitBadInput;
      }
      templates.push_back(std::move(t.value()));
    }
  } else if (recording) {
    for (std::size_t i = 0; i < recording->header.templates_yaml.size(); ++i) {
      Expected<sct::Template> t = sct::load_template_string(
          recording->header.templates_yaml[i],
          *args.value("--input") + " (recorded template " + std::to_string(i + 1) + ")");
      if (!t) {
        std::cerr << "error: " << t.error().str() << "\n";
        return kExitBadInput;
      }
      templates.push_back(std::move(t.value()));
    }
  }
  // Templates run in turn as the session's scheme, from the input pipeline, on a fresh
  // loop (the same as the one built above: nothing has ticked yet).
  if (!templates.empty()) {
    SchemeSettings settings;
    settings.templates = templates;
    settings.from_input = true;
    settings.sct.automaton.seed = static_cast<std::uint64_t>(seed);  // the autonomy button's
    if (Expected<void> ok = session.start_trial({SchemeKind::kTemplate, "", {}}, settings); !ok) {
      std::cerr << "error: " << ok.error().str() << "\n";
      return kExitBadInput;
    }
  }
  ControlLoop& loop = *session.loop();  // never rebuilt: the run does not reset
  const Eigen::Isometry3d X_WT_start = loop.tcp_pose();
  std::shared_ptr<InputRecorder> recorder;
  if (const auto path = args.value("--record")) {
    RecordingHeader header;
    header.dt_s = loop.sim().dt_s();
    header.robot = robot_arg;
    header.scene = scene_arg;
    header.seed = seed;
    for (const Bindings& b : bindings) header.bindings_yaml.push_back(bindings_to_yaml(b));
    for (const sct::Template& t : templates)
      header.templates_yaml.push_back(sct::template_to_yaml(t));
    Expected<std::unique_ptr<InputRecorder>> opened = InputRecorder::open(*path, header);
    if (!opened) {
      std::cerr << "error: " << opened.error().str() << "\n";
      return kExitBadInput;
    }
    recorder = std::move(opened.value());
    pipeline->set_recorder(recorder);
  }
  const SctController* sct = nullptr;  // the session's running template
  auto start_template = [&]() -> bool {
    Expected<bool> started = session.next_template();
    if (!started) {
      std::cerr << "error: " << started.error().str() << "\n";
      return false;
    }
    sct = session.trial().sct.get();
    return true;
  };
  for (const sct::Template& t : templates) {  // every one fits the scene, checked now
    Expected<std::unique_ptr<SctController>> c = SctController::create(t, loop, nullptr);
    if (!c) {
      std::cerr << "error: " << c.error().str() << "\n";
      return kExitBadInput;
    }
  }
  if (!templates.empty() && !start_template()) return kExitBadInput;
  std::vector<std::string> templates_completed;
  std::vector<std::string> states_visited;
  std::optional<Eigen::Isometry3d> last_target;
  // Where the template starts: not a motion (the engine's H is the grasp point's pose).
  if (sct) last_target = sct->engine().pose() * loop.X_TG().inverse();
  if (sct) states_visited.push_back(sct->engine().templ().states[sct->engine().state()].name);

  // Without input every tick gets the zero command, so the robot must hold still (safety
  // rule); the drift is reported so it can be checked.
  SampleRecord last;
  std::size_t restored = 0;
  double max_drift_m = 0.0;
  long long motion_ticks = 0;
  double max_force_N = 0.0, force_window_N = 0.0;
  double max_contact_N = 0.0, contact_window_N = 0.0;
  double max_grip_N = 0.0, grip_window_N = 0.0;
  double max_speed_ratio = 0.0;
  Eigen::VectorXd last_q_command = loop.joint_command();
  std::vector<std::string> input_warnings;  // device notices
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    // The session's scheme: the running template, else direct teleoperation.
    Command command;
    last = session.tick(&command);
    // A tick with motion: a twist, or a TCP target that differs from the last one.
    motion_ticks += command.X_WT ? !(last_target && command.X_WT->matrix() == last_target->matrix())
                                 : !command.is_zero();
    last_target = command.X_WT;
    if (sct && sct->last().entered) {
      states_visited.push_back(sct->engine().templ().states[sct->last().state].name);
    }
    for (InputNotice& n : pipeline->take_notices()) input_warnings.push_back(std::move(n.text));
    if (sct && sct->engine().state() == sct->engine().goal() &&
        session.trial_template() < static_cast<int>(templates.size())) {
      // The next template takes over from here, at the pose the last one reached.
      templates_completed.push_back(sct->engine().templ().name);
      if (!start_template()) return kExitBadInput;
      last_target = sct->engine().pose() * loop.X_TG().inverse();  // the engine's H: grasp point
      states_visited.push_back(sct->engine().templ().states[sct->engine().state()].name);
    }
    for (const SimEvent& e : last.events) restored += e.kind == SimEvent::Kind::kStateRestored;
    max_drift_m =
        std::max(max_drift_m, (last.X_WT.translation() - X_WT_start.translation()).norm());
    // Peak force on the hand, over 10 ms windows: a single-tick contact spike is not the
    // force the task applies.
    force_window_N += loop.sim().flange_wrench().head<3>().norm();
    contact_window_N += loop.sim().contact_force_W().norm();
    grip_window_N += loop.sim().grip_force_N();
    if ((i + 1) % 10 == 0) {
      max_force_N = std::max(max_force_N, force_window_N / 10.0);
      max_contact_N = std::max(max_contact_N, contact_window_N / 10.0);
      max_grip_N = std::max(max_grip_N, grip_window_N / 10.0);
      force_window_N = contact_window_N = grip_window_N = 0.0;
    }
    // The joint command's speed against the joints' limits (1 = at the limit).
    const Eigen::VectorXd& v_limit = loop.joint_speed_limit();
    for (Eigen::Index k = 0; k < v_limit.size(); ++k) {
      if (v_limit[k] > 0.0 && last_q_command.size() == v_limit.size()) {
        const double v = std::abs(loop.joint_command()[k] - last_q_command[k]) / loop.sim().dt_s();
        max_speed_ratio = std::max(max_speed_ratio, v / v_limit[k]);
      }
    }
    last_q_command = loop.joint_command();
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (recorder && !recorder->finish()) {
    std::cerr << "error: " << recorder->path() << ": " << recorder->error() << "\n";
    return kExitBadInput;
  }
  const char* input_kind = recording ? "recording" : args.has("--keys") ? "keys" : "none";
  const double sim_s = loop.sim().time_s();
  const double rtf = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  const RobotModel& m = loop.model();
  const Eigen::VectorXd& q = loop.sim().q();
  const Eigen::Isometry3d X_WT = loop.tcp_pose();

  if (args.has("--json")) {
    nlohmann::json j;
    j["robot"] = robot_id;
    j["scene"] = session.scene()->name;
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
    j["end_effector"] = {{"link", tcp_link}, {"pose", pose_json(X_WT)}};
    j["max_tcp_drift_m"] = max_drift_m;
    j["max_hand_force_N"] = max_force_N;       // the wrist sensor: grip and load included
    j["max_contact_force_N"] = max_contact_N;  // the surroundings on hand and held object
    j["max_grip_force_N"] = max_grip_N;        // the hand squeezing what it holds
    j["max_joint_command_speed_ratio"] = max_speed_ratio;  // <= 1: within the speed limits
    j["grasped_object"] = loop.sim().grasped_object_name();
    nlohmann::json objects = nlohmann::json::array();
    for (int i = 0; i < loop.sim().object_count(); ++i) {
      const SceneObject& o = loop.sim().scene().objects[static_cast<std::size_t>(i)];
      if (o.is_static()) continue;
      const Eigen::Isometry3d X_WO = loop.sim().object_pose(i);
      // Upright: the angle between the object's z-axis and the world's.
      const double tilt = std::acos(std::clamp(X_WO.linear()(2, 2), -1.0, 1.0));
      objects.push_back({{"name", o.name}, {"pose", pose_json(X_WO)}, {"tilt_rad", tilt}});
    }
    j["objects"] = objects;
    j["states_restored"] = restored;
    nlohmann::json bindings_names = nlohmann::json::array();
    for (const Bindings& b : bindings) bindings_names.push_back(b.name);
    j["input"] = {{"source", input_kind},
                  {"bindings", bindings_names},
                  {"motion_ticks", motion_ticks},
                  {"warnings", input_warnings}};
    if (recorder) j["input"]["recorded"] = recorder->path();
    if (sct) {
      const sct::SctEngine& e = sct->engine();
      j["sct"] = {{"template", e.templ().name},
                  {"state", e.templ().states[static_cast<std::size_t>(e.state())].name},
                  {"goal", e.templ().goal},
                  {"goal_reached", e.state() == e.goal()},
                  {"states_visited", states_visited},
                  {"templates_completed", templates_completed}};
    }
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "robot: " << robot_id << "  scene: " << session.scene()->name << "  seed: " << seed
            << "\n"
            << "steps: " << steps << "  sim time: " << sim_s << " s  wall time: " << wall_s
            << " s\n"
            << "real_time_factor: " << rtf << "\n"
            << "final joint state:\n";
  for (int ji : m.movable_joints()) {
    const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
    std::cout << "  " << jt.name << " = " << q[jt.q_index] << "\n";
  }
  std::cout << "end-effector (" << tcp_link << "): " << pose_text(X_WT) << "\n"
            << "max TCP distance from the start: " << max_drift_m << " m\n"
            << "input: " << input_kind << ", " << motion_ticks << " ticks with motion\n";
  for (const std::string& w : input_warnings) std::cout << "input warning: " << w << "\n";
  if (recorder) std::cout << "input recorded to " << recorder->path() << "\n";
  if (sct) {
    std::cout << "template " << sct->engine().templ().name << ": states";
    for (const std::string& s : states_visited) std::cout << " " << s;
    std::cout << (sct->engine().state() == sct->engine().goal() ? " (goal reached)" : "") << "\n";
  }
  if (restored > 0) std::cout << "states restored after a numerical blow-up: " << restored << "\n";
  return kExitOk;
}

}  // namespace scs::app
