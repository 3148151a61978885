#pragma once
// One live set-up of the studio: the robot, the scene, what simulates them and the active
// control scheme. The GUI shows a Session, the subcommands run one; neither builds a runner
// or a command source itself. Qt-free.
//
// Three ways to run it (SessionOptions::driving):
// - kRealtime (the GUI): a RealtimeRunner ticks on its own thread, paced to wall time;
//   pause, step, speed and the command source carry over to every runner it builds.
// - kHeadless (subcommands, tests): a ControlLoop that tick() advances on the caller's
//   thread, as fast as the machine allows, the same commands in the same order.
// - kDisplay (`scstudio screenshot`, `bench render`, the Results window's replay): robot,
//   scene and a pose someone else gives (set_pose()), nothing simulated: no Bullet world,
//   no runner, no loop is built, so loading costs what parsing the files costs.
//
// Every load or choice either succeeds or leaves the session as it was: a bad robot
// file, scene or template returns its Diagnostic and the old one keeps running. One
// command source drives at a time; without a user command (and the automaton off) it
// commands nothing, and the robot holds still.
//
// Threads: call Session from one thread (the GUI's). The listener is called on that
// thread, after the change.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/adaptive_dof/adaptive_dof_controller.h"
#include "core/adaptive_dof/dof_command_source.h"
#include "core/arbitration/adaptive_arbitration.h"
#include "core/arbitration/arbitration_command_source.h"
#include "core/arbitration/arbitration_controller.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/common/diagnostic.h"
#include "core/control/command_source.h"
#include "core/control/control_loop.h"
#include "core/control/realtime_runner.h"
#include "core/input/input_pipeline.h"
#include "core/robot/robot_registry.h"
#include "core/robot/urdf_loader.h"
#include "core/sct/sct_controller.h"
#include "core/sct/template_command_source.h"
#include "core/sim/scene.h"

namespace scs::arb {
class ReachAgent;
}

namespace scs {

// The control schemes of the three papers, plus plain teleoperation.
enum class SchemeKind {
  kDirect,        // the device's twist moves the TCP
  kClassicModes,  // cardinal DoF modes, the adaptive-DoF paper's baseline
  kAdaptiveDof,   // adaptive DoF suggestions from the wrist camera
  kTemplate,      // a Shared Control Template; the autonomy button switches its automaton
  kArbitration,   // the reach-and-grasp task, blended with the agent a_R
};
[[nodiscard]] const char* scheme_kind_name(SchemeKind kind);  // "direct", "classic", ...

struct SchemeSpec {
  SchemeKind kind = SchemeKind::kDirect;
  std::string template_name;  // kTemplate: a shipped template or a template file
  arb::ArbitrationMethod method = arb::ArbitrationMethod::kAdaptive;  // kArbitration
};

// A trial's settings beyond its scheme (kHeadless, start_trial()): the seeds and options a
// study trial and its replay share, so both build the same controllers.
struct SchemeSettings {
  // The controllers read the session's input pipeline (a participant at a device, or a
  // recording of one); false: nobody but the caller's overrides (a scripted user).
  bool from_input = false;
  // kTemplate: the templates run in turn on one loop, each started by next_template().
  // Empty: SchemeSpec::template_name alone.
  std::vector<sct::Template> templates;
  SctControllerOptions sct;
  // kTemplate: the k-th template's automaton samples from seed + k (each trial, and each
  // template in it, its own stream). None: sct.automaton.seed for every template.
  std::optional<std::uint64_t> automaton_seed;
  AdaptiveDofControllerOptions dof;  // kClassicModes, kAdaptiveDof: its scheme from the kind
  // kArbitration: the settings (none: the shipped file), the seed of the goal order and the
  // annealer (none: the settings' own), the controller's options (method and first_trial
  // are the session's: SchemeSpec::method, the goal's index).
  std::optional<arb::ArbitrationSettings> arbitration;
  std::optional<std::uint64_t> goal_order_seed;
  ArbitrationControllerOptions arbitration_controller;
};

// What changed; the session is already in its new state when a call comes.
class SessionListener {
 public:
  virtual ~SessionListener() = default;
  virtual void robot_changed() {}
  virtual void scene_changed() {}
  // A new command source (a new scheme, or the same one afresh).
  virtual void scheme_changed() {}
  // Back to t = 0 in the same robot, scene and scheme.
  virtual void session_reset() {}
};

struct SessionOptions {
  enum class Driving { kRealtime, kHeadless, kDisplay };
  Driving driving = Driving::kRealtime;
  RealtimeRunnerOptions runner;  // kRealtime
  ControlLoopOptions loop;       // kHeadless
  UrdfLoadOptions urdf;          // for load_robot / load_robot_file
  // load_robot_file(): the end-effector link of a URDF without robot.yaml (`--ee`); empty:
  // the link where the arm's chain branches. A shipped robot's robot.yaml names its own.
  std::string ee_link;
};

// The scheme's controller of a headless trial (start_trial()), on the session's loop.
struct TrialControllers {
  std::unique_ptr<SctController> sct;  // kTemplate, after next_template()
  std::unique_ptr<AdaptiveDofController> dof;
  std::unique_ptr<ArbitrationController> arbitration;
};

class Session {
 public:
  // `input` is what every command source reads (devices, bindings); it outlives the
  // runner, whose thread steps it.
  explicit Session(std::shared_ptr<InputPipeline> input, SessionOptions options = {});
  ~Session();  // stops the runner's thread before anything it reads goes away
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void set_listener(SessionListener* listener) { listener_ = listener; }
  // The wall clock of the runners built from now on (null: the steady clock).
  void set_clock(std::shared_ptr<Clock> clock) { clock_ = std::move(clock); }
  [[nodiscard]] UrdfLoadOptions& urdf_options() { return options_.urdf; }
  // a_R of the arbitration scheme: the shipped DQN. On failure (returned) the greedy
  // policy stands in.
  Expected<void> load_reach_agent();
  void set_reach_agent(std::shared_ptr<const arb::ReachAgent> agent) { agent_ = std::move(agent); }

  // --- loading: on failure the diagnostic, and nothing changed -------------------------
  // A robot id of RobotRegistry::builtin() ("panda": through its robot.yaml), else a
  // path to a .urdf file.
  Expected<void> load_robot(const std::string& id_or_path);
  // A URDF file without robot.yaml: flange and gripper are inferred.
  Expected<void> load_robot_file(const std::string& path);
  // `source`: where it came from, for robot_source().
  Expected<void> set_robot(Robot robot, std::string source);
  // Shared, not copied: sessions of one study read the same robot (and scene).
  Expected<void> set_robot(std::shared_ptr<const Robot> robot, std::string source);
  // A shipped scene's name ("table"), else a path to a scene .yaml file.
  Expected<void> load_scene(const std::string& name_or_path);
  Expected<void> load_scene_file(const std::string& path);
  Expected<void> set_scene(Scene scene, std::string source);
  Expected<void> set_scene(std::shared_ptr<const Scene> scene, std::string source);
  // No scene: the robot stands alone (`--scene none`); scene() is null afterwards.
  Expected<void> clear_scene();

  // Builds the scheme's command source afresh (a new trial: counters from zero, the
  // template in its initial state) and hands it to the runner or loop; robot and scene
  // stay. A template that does not load, or arbitration without its settings, returns
  // the diagnostic and the scheme before keeps driving.
  Expected<void> choose_scheme(const SchemeSpec& spec);
  // The running arbitration's method, from its next step (remembered for the next start).
  void set_arbitration_method(arb::ArbitrationMethod method);
  // Robot and scene back to their initial state (t = 0, home posture); scheme kept. In a
  // headless arbitration trial (start_trial()) the next goal's controller takes over on the
  // fresh scene, as the GUI's arbitration source moves on at a runner reset; another
  // trial's controller is built afresh (a template trial starts its sequence again).
  void reset();
  // Replaces what drives the ticks (a study's participant, a live one or a scripted one);
  // choose_scheme() installs the scheme's own again.
  void set_command_source(std::shared_ptr<CommandSource> source);

  // --- pacing (kRealtime): applied to the runner and carried over to the next one ------
  void set_paused(bool paused);
  void step();  // one tick while paused
  void set_speed(double speed);
  [[nodiscard]] bool paused() const { return paused_; }
  [[nodiscard]] double speed() const { return speed_; }

  // --- kHeadless: one control tick with the active scheme's command --------------------
  // Precondition: a robot is loaded (loop() != nullptr). `issued`: the command it sent.
  // In a trial (start_trial()) the trial's template or DoF controller commands, unless
  // set_command_source() gave another source since.
  SampleRecord tick(Command* issued = nullptr);
  // One control tick with `command` (a study's scripted user computes it from the trial's
  // controller).
  SampleRecord tick_with(const Command& command);
  [[nodiscard]] ControlLoop* loop() const { return loop_.get(); }
  // Ticks since the loop was built (0 after reset()).
  [[nodiscard]] std::int64_t ticks() const { return ticks_; }
  // The options of the loops built from now on (a trial's IK seed, say).
  void set_loop_options(const ControlLoopOptions& options) { options_.loop = options; }
  // Whole-body control or the arm alone (issue 19), for the loop now and those built later.
  void set_whole_body(bool on) {
    options_.loop.whole_body = on;
    if (loop_) loop_->set_whole_body(on);
    if (runner_) runner_->set_whole_body(on);  // the running loop too, not only the next
  }
  [[nodiscard]] bool whole_body() const { return options_.loop.whole_body; }

  // --- kHeadless trials: the one set-up of each scheme for a study trial and its replay --
  // A fresh loop (t = 0, the loop options of now) and the scheme's controller on it, for
  // the scripted user or the recording to drive (trial()). A template's controllers come
  // from next_template(), so the arm may be placed first. On failure the diagnostic.
  Expected<void> start_trial(const SchemeSpec& spec, const SchemeSettings& settings = {});
  // kTemplate: the next template of the sequence takes over on the same loop, from where
  // the last one left the robot. False when the sequence is done.
  Expected<bool> next_template();
  // The experimenter puts the arm back at its start pose between two retrievals (the hand
  // open); the DoF controller starts a new trial, the camera keeps what it has seen.
  void put_arm_home();
  [[nodiscard]] const TrialControllers& trial() const { return trial_; }
  [[nodiscard]] int trial_goal() const { return goal_; }  // kArbitration: the goal's index
  [[nodiscard]] int trial_template() const { return next_template_; }  // templates started

  // --- kDisplay: the pose shown, set from outside (a logged sample, a benchmark's sway) ---
  // The full q of the robot (RobotModel order, gripper included); home after every robot
  // load and reset(). A q of another size, or any call outside kDisplay, returns the
  // diagnostic and changes nothing.
  Expected<void> set_pose(const Eigen::VectorXd& q_rad);
  [[nodiscard]] const Eigen::VectorXd& pose() const { return pose_q_; }
  // Where the scene's objects are shown, in Scene::objects order; the scene's own poses
  // after every load and reset(). Same rules as set_pose().
  Expected<void> set_object_poses(std::vector<Eigen::Isometry3d> X_WO);
  [[nodiscard]] const std::vector<Eigen::Isometry3d>& object_poses() const { return X_WO_; }
  [[nodiscard]] bool display_only() const {
    return options_.driving == SessionOptions::Driving::kDisplay;
  }

  // --- what there is to show -----------------------------------------------------------
  [[nodiscard]] const Robot* robot() const { return robot_ ? &*robot_ : nullptr; }
  [[nodiscard]] const std::string& robot_source() const { return robot_source_; }
  [[nodiscard]] const Scene* scene() const { return scene_ ? &*scene_ : nullptr; }
  [[nodiscard]] const std::string& scene_source() const { return scene_source_; }
  [[nodiscard]] RealtimeRunner* runner() const { return runner_.get(); }
  [[nodiscard]] const SchemeSpec& scheme() const { return scheme_; }
  [[nodiscard]] const std::shared_ptr<CommandSource>& command_source() const { return source_; }
  // The active scheme's own source, null for the others.
  [[nodiscard]] const std::shared_ptr<TemplateCommandSource>& template_source() const {
    return template_source_;
  }
  [[nodiscard]] const std::shared_ptr<DofCommandSource>& dof_source() const { return dof_source_; }
  [[nodiscard]] const std::shared_ptr<ArbitrationCommandSource>& arbitration_source() const {
    return arbitration_source_;
  }
  [[nodiscard]] const std::shared_ptr<InputPipeline>& input() const { return input_; }
  [[nodiscard]] const std::shared_ptr<const arb::ReachAgent>& reach_agent() const { return agent_; }

 private:
  // Builds what simulates `robot` in `scene` (a runner or a loop) before anything is
  // replaced, so a failure changes nothing.
  Expected<void> rebuild(const Robot& robot, const Scene& scene);
  [[nodiscard]] Expected<std::shared_ptr<CommandSource>> make_source(const SchemeSpec& spec);
  void install_source(std::shared_ptr<CommandSource> source);
  // The trial's controllers for the loop now (start_trial(), reset()).
  Expected<void> build_trial_controllers();
  void show_home();  // kDisplay: robot at home, objects at their scene poses
  [[nodiscard]] std::shared_ptr<InputPipeline> trial_input() const {
    return trial_settings_.from_input ? input_ : nullptr;
  }

  std::shared_ptr<InputPipeline> input_;
  SessionOptions options_;
  std::shared_ptr<Clock> clock_;
  SessionListener* listener_ = nullptr;
  std::shared_ptr<const arb::ReachAgent> agent_;  // null: the greedy policy

  std::shared_ptr<const Robot> robot_;
  std::string robot_source_;
  std::shared_ptr<const Scene> scene_;
  std::string scene_source_;
  Eigen::VectorXd pose_q_;               // kDisplay
  std::vector<Eigen::Isometry3d> X_WO_;  // kDisplay

  SchemeSpec scheme_;
  std::shared_ptr<CommandSource> source_;  // never null
  std::shared_ptr<TemplateCommandSource> template_source_;
  std::shared_ptr<DofCommandSource> dof_source_;
  std::shared_ptr<ArbitrationCommandSource> arbitration_source_;

  // The headless trial (start_trial()).
  bool in_trial_ = false;
  bool source_given_ = false;  // set_command_source() since the trial started
  SchemeSpec trial_spec_;
  SchemeSettings trial_settings_;
  std::vector<sct::Template> trial_templates_;
  arb::ArbitrationSettings trial_arbitration_;
  int goal_ = 0;
  int next_template_ = 0;

  bool paused_ = false;
  double speed_ = 1.0;
  // Declared last, destroyed first: the runner's thread reads the sources above.
  std::unique_ptr<ControlLoop> loop_;  // kHeadless
  TrialControllers trial_;             // declared after loop_: destroyed before it
  std::int64_t ticks_ = 0;
  std::unique_ptr<RealtimeRunner> runner_;  // kRealtime
};

}  // namespace scs
