#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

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
#include "core/study/headless_run.h"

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

// Everything a run reads before its first tick: the replayed recording (if any), the robot
// and scene it runs, its bindings and templates.
struct RunInputs {
  std::shared_ptr<InputRecording> recording;
  std::string robot_arg, scene_arg;
  long long steps = 1000, seed = 1;
  std::vector<Bindings> bindings;
  std::vector<sct::Template> templates;
};

// --bindings by name or file; a replay without them the recording's; --keys alone: keyboard.
Expected<std::vector<Bindings>> load_bindings(const Args& args, const InputRecording* recording) {
  std::vector<Bindings> bindings;
  std::vector<std::string> names = args.values("--bindings");
  if (recording && names.empty()) {
    for (std::size_t i = 0; i < recording->header.bindings_yaml.size(); ++i) {
      Expected<Bindings> b = load_bindings_string(
          recording->header.bindings_yaml[i],
          *args.value("--input") + " (recorded bindings " + std::to_string(i + 1) + ")");
      if (!b) return b.error();
      bindings.push_back(std::move(b.value()));
    }
    return bindings;
  }
  if (names.empty() && args.has("--keys")) names.push_back("keyboard");
  for (const std::string& name : names) {
    Expected<Bindings> b = resolve_bindings(name);
    if (!b) return b.error();
    bindings.push_back(std::move(b.value()));
  }
  return bindings;
}

// --template's comma-separated list; a replay without it the templates the recording saved.
Expected<std::vector<sct::Template>> load_templates(const Args& args,
                                                    const InputRecording* recording) {
  std::vector<sct::Template> templates;
  if (const auto names = args.value("--template")) {
    std::string rest = *names;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string name = rest.substr(0, comma);
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      Expected<sct::Template> t = sct::resolve_template(name);
      if (!t) return t.error();
      templates.push_back(std::move(t.value()));
    }
  } else if (recording) {
    for (std::size_t i = 0; i < recording->header.templates_yaml.size(); ++i) {
      Expected<sct::Template> t = sct::load_template_string(
          recording->header.templates_yaml[i],
          *args.value("--input") + " (recorded template " + std::to_string(i + 1) + ")");
      if (!t) return t.error();
      templates.push_back(std::move(t.value()));
    }
  }
  return templates;
}

// The robot and scene into the session (the scene first, so the loop is built once), the
// input sources into the pipeline, the templates as the session's scheme.
Expected<void> set_up_session(const Args& args, RunInputs& in, Session& session,
                              InputPipeline& pipeline) {
  const auto urdf_options = urdf_options_from(args, "run");
  if (!urdf_options) return Diagnostic{};  // told already
  auto robot = resolve_robot(in.robot_arg, *urdf_options, args.value("--ee").value_or(""));
  if (!robot) return robot.error();
  print_robot_warnings(*robot);
  auto scene = resolve_scene(in.scene_arg);
  if (!scene) return scene.error();
  if (Expected<void> ok = session.set_scene(std::move(scene).value(), in.scene_arg); !ok) return ok;
  if (Expected<void> ok = session.set_robot(std::move(robot).value(), in.robot_arg); !ok) return ok;
  Expected<std::vector<Bindings>> bindings = load_bindings(args, in.recording.get());
  if (!bindings) return bindings.error();
  in.bindings = std::move(bindings.value());
  if (const auto path = args.value("--keys")) {
    Expected<KeyScript> script = KeyScript::load_file(*path);
    if (!script) return script.error();
    pipeline.add_source(std::make_shared<KeyScript>(std::move(script.value())));
  }
  if (in.recording) pipeline.add_source(std::make_shared<InputPlayback>(in.recording));
  pipeline.set_bindings(in.bindings);
  // Templates, loaded (and checked against the scene) before the run starts.
  Expected<std::vector<sct::Template>> templates = load_templates(args, in.recording.get());
  if (!templates) return templates.error();
  in.templates = std::move(templates.value());
  if (in.templates.empty()) return {};
  // They run in turn as the session's scheme, from the input pipeline, on a fresh loop (the
  // same as the one built above: nothing has ticked yet).
  SchemeSettings settings;
  settings.templates = in.templates;
  settings.from_input = true;
  settings.sct.automaton.seed = static_cast<std::uint64_t>(in.seed);  // the autonomy button's
  if (Expected<void> ok = session.start_trial({SchemeKind::kTemplate, "", {}}, settings); !ok) {
    return ok;
  }
  for (const sct::Template& t : in.templates) {  // every one fits the scene, checked now
    Expected<std::unique_ptr<SctController>> c = SctController::create(t, *session.loop(), nullptr);
    if (!c) return c.error();
  }
  return {};
}

// --record: the run's input stream, with what a replay needs to run it again.
Expected<std::shared_ptr<InputRecorder>> open_recorder(const std::string& path, const RunInputs& in,
                                                       const ControlLoop& loop) {
  RecordingHeader header;
  header.dt_s = loop.sim().dt_s();
  header.robot = in.robot_arg;
  header.scene = in.scene_arg;
  header.seed = in.seed;
  for (const Bindings& b : in.bindings) header.bindings_yaml.push_back(bindings_to_yaml(b));
  for (const sct::Template& t : in.templates)
    header.templates_yaml.push_back(sct::template_to_yaml(t));
  Expected<std::unique_ptr<InputRecorder>> opened = InputRecorder::open(path, header);
  if (!opened) return opened.error();
  return std::shared_ptr<InputRecorder>(std::move(opened.value()));
}

// What a run reports, with where it came from.
struct RunReport {
  const Session& session;
  const RunInputs& in;
  const study::HeadlessRunStats& stats;
  const char* input_kind;
  const InputRecorder* recorder;
};

nlohmann::json run_json(const RunReport& r) {
  const ControlLoop& loop = *r.session.loop();
  const study::HeadlessRunStats& s = r.stats;
  const double sim_s = loop.sim().time_s();
  nlohmann::json j;
  j["robot"] = r.session.robot()->spec.id;
  j["scene"] = r.session.scene()->name;
  j["seed"] = r.in.seed;
  j["steps"] = r.in.steps;
  j["sim_time_s"] = sim_s;
  j["wall_time_s"] = s.wall_s;
  j["real_time_factor"] = s.wall_s > 0.0 ? sim_s / s.wall_s : 0.0;
  nlohmann::json joints = nlohmann::json::array();
  const RobotModel& m = loop.model();
  for (int ji : m.movable_joints()) {
    const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
    joints.push_back({{"name", jt.name},
                      {"q", loop.sim().q()[jt.q_index]},
                      {"qd", loop.sim().qd()[jt.q_index]}});
  }
  j["joints"] = joints;
  j["end_effector"] = {{"link", r.session.robot()->spec.tcp_link},
                       {"pose", pose_json(loop.tcp_pose())}};
  j["max_tcp_drift_m"] = s.max_tcp_drift_m;
  j["max_hand_force_N"] = s.max_hand_force_N;        // the wrist sensor: grip and load included
  j["max_contact_force_N"] = s.max_contact_force_N;  // the surroundings on hand and held object
  j["max_grip_force_N"] = s.max_grip_force_N;        // the hand squeezing what it holds
  j["max_joint_command_speed_ratio"] =
      s.max_joint_command_speed_ratio;  // <= 1: within the speed limits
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
  j["states_restored"] = s.states_restored;
  nlohmann::json bindings_names = nlohmann::json::array();
  for (const Bindings& b : r.in.bindings) bindings_names.push_back(b.name);
  j["input"] = {{"source", r.input_kind},
                {"bindings", bindings_names},
                {"motion_ticks", s.motion_ticks},
                {"warnings", s.input_warnings}};
  if (r.recorder) j["input"]["recorded"] = r.recorder->path();
  if (const SctController* sct = r.session.trial().sct.get()) {
    const sct::SctEngine& e = sct->engine();
    j["sct"] = {{"template", e.templ().name},
                {"state", e.templ().states[static_cast<std::size_t>(e.state())].name},
                {"goal", e.templ().goal},
                {"goal_reached", e.state() == e.goal()},
                {"states_visited", s.states_visited},
                {"templates_completed", s.templates_completed}};
  }
  return j;
}

void print_run(const RunReport& r) {
  const ControlLoop& loop = *r.session.loop();
  const study::HeadlessRunStats& s = r.stats;
  const double sim_s = loop.sim().time_s();
  std::cout << "robot: " << r.session.robot()->spec.id << "  scene: " << r.session.scene()->name
            << "  seed: " << r.in.seed << "\n"
            << "steps: " << r.in.steps << "  sim time: " << sim_s << " s  wall time: " << s.wall_s
            << " s\n"
            << "real_time_factor: " << (s.wall_s > 0.0 ? sim_s / s.wall_s : 0.0) << "\n"
            << "final joint state:\n";
  const RobotModel& m = loop.model();
  for (int ji : m.movable_joints()) {
    const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
    std::cout << "  " << jt.name << " = " << loop.sim().q()[jt.q_index] << "\n";
  }
  std::cout << "end-effector (" << r.session.robot()->spec.tcp_link
            << "): " << pose_text(loop.tcp_pose()) << "\n"
            << "max TCP distance from the start: " << s.max_tcp_drift_m << " m\n"
            << "input: " << r.input_kind << ", " << s.motion_ticks << " ticks with motion\n";
  for (const std::string& w : s.input_warnings) std::cout << "input warning: " << w << "\n";
  if (r.recorder) std::cout << "input recorded to " << r.recorder->path() << "\n";
  if (const SctController* sct = r.session.trial().sct.get()) {
    std::cout << "template " << sct->engine().templ().name << ": states";
    for (const std::string& st : s.states_visited) std::cout << " " << st;
    std::cout << (sct->engine().state() == sct->engine().goal() ? " (goal reached)" : "") << "\n";
  }
  if (s.states_restored > 0) {
    std::cout << "states restored after a numerical blow-up: " << s.states_restored << "\n";
  }
}

int bad(const Diagnostic& d) {
  if (!d.message.empty()) std::cerr << "error: " << d.str() << "\n";
  return kExitBadInput;
}

}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "run",
                   .usage = with_robot_ids(kUsage),
                   .values = {"--robot", "--scene", "--package-path", "--ee", "--keys", "--input",
                              "--bindings", "--record", "--template"},
                   .integers = {"--steps", "--seed"},
                   .switches = {kArmOnlyFlag},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  if (args.has("--keys") && args.has("--input")) {
    return cmd.fail("--keys and --input are two input sources; give one");
  }
  // A replay defaults everything that shapes the run to what the recording says.
  RunInputs in;
  if (const auto path = args.value("--input")) {
    Expected<InputRecording> loaded = load_input_recording(*path);
    if (!loaded) return bad(loaded.error());
    in.recording = std::make_shared<InputRecording>(std::move(loaded.value()));
  }
  const InputRecording* rec = in.recording.get();
  in.steps = args.integer("--steps", rec ? rec->end_tick : 1000);
  in.seed = args.integer("--seed", rec ? rec->header.seed : 1);
  if (in.steps < 0) return cmd.fail("--steps must be >= 0");
  in.robot_arg = args.value("--robot").value_or(
      rec && !rec->header.robot.empty() ? rec->header.robot : "panda");
  in.scene_arg = args.value("--scene").value_or(
      rec && !rec->header.scene.empty() ? rec->header.scene : "table");
  // The session holds robot, scene and loop, and drives direct teleoperation.
  SessionOptions session_options;
  session_options.driving = SessionOptions::Driving::kHeadless;
  session_options.loop.ik.seed = static_cast<std::uint64_t>(in.seed);
  apply_arm_only(args, &session_options.loop);
  auto pipeline = std::make_shared<InputPipeline>();
  Session session(pipeline, session_options);
  if (Expected<void> ok = set_up_session(args, in, session, *pipeline); !ok) return bad(ok.error());
  std::shared_ptr<InputRecorder> recorder;
  if (const auto path = args.value("--record")) {
    Expected<std::shared_ptr<InputRecorder>> opened = open_recorder(*path, in, *session.loop());
    if (!opened) return bad(opened.error());
    recorder = opened.value();
    pipeline->set_recorder(recorder);
  }
  const Expected<study::HeadlessRunStats> stats =
      study::run_headless(session, *pipeline, in.steps, in.templates.size());
  if (!stats) return bad(stats.error());
  if (recorder && !recorder->finish()) {
    std::cerr << "error: " << recorder->path() << ": " << recorder->error() << "\n";
    return kExitBadInput;
  }
  const RunReport report{session, in, *stats,
                         rec                  ? "recording"
                         : args.has("--keys") ? "keys"
                                              : "none",
                         recorder.get()};
  if (args.json()) {
    std::cout << run_json(report).dump(2) << "\n";
  } else {
    print_run(report);
  }
  return kExitOk;
}

}  // namespace scs::app
