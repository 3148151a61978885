#pragma once
// The SCT engine (sct-integrated-autonomy §III): runs a Template's state machine on the
// world the simulation reports, mapping the command x to end-effector poses,
//   eq. (1)  H_t = phi_s(x_t, H_{t-1}),
// with the guarantee of eq. (2): H_{t-1} in M(s)  =>  phi_s(x_t, H_{t-1}) in M(s).
//
// phi_s = the state's input mapping, then its active constraints as projections; when the
// projections cannot satisfy every constraint at once, the step is refused (phi_s returns
// H_{t-1}), so (2) holds by construction. M(s) = the poses whose constraints hold and whose
// orientation follows the mapping (orient-towards, orientation locks).
//
// Frame names are resolved once, at creation, to a root (world, base, tcp, a scene
// object) and a fixed offset, so phi_s costs a few matrix products: the automaton
// evaluates it hundreds of times per tick.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/sct/sct_template.h"

namespace scs::sct {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// What the SCT reads from the world each tick (the simulation now, perception later).
struct WorldState {
  double t_s = 0.0;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // robot base
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // actual TCP
  std::vector<Eigen::Isometry3d> X_WO;                     // per object of object_names
  Vector6 wrench_W = Vector6::Zero();  // [force; torque] the environment puts on the hand
  // Contacts of the surroundings on the hand and the object it holds (no grip, no weight).
  Eigen::Vector3d contact_force_W = Eigen::Vector3d::Zero();
  std::string grasped_object;  // "" if none
};

struct EngineOptions {
  double dt_s = 0.001;
  std::string robot_id;  // picks the template's per-robot override, if any
  // Numerical tolerance of "on the manifold" (metres, radians).
  double tolerance = 1e-6;
  // Passes of the position projections before giving up (and refusing the step).
  int projection_passes = 4;
  // Transitions fire on the world as it is: frames that ride with the hand are placed by
  // the actual TCP pose (a drawer that lags the commanded pull is not open yet). Unit
  // tests of the mapping alone model a robot that tracks perfectly: false = the target H.
  bool transitions_on_actual_pose = true;
  // How far the target H may lead the actual TCP: a step beyond is refused, so a blocked
  // or unreachable target does not wind up. Generous, because a target that keeps moving
  // is what gets the IK out of a stall (the Jaco lags ~5 cm while it turns at 30 deg/s).
  // While something pushes back on the hand or the held object harder than
  // max_push_force_N (WorldState::contact_force_W), no step may go further into it: that
  // is what bounds contact forces. Unit tests of a perfectly tracking
  // robot: infinity.
  double max_lead_m = 0.15;
  double max_lead_rad = 1.0;
  double max_push_force_N = 40.0;
  // The alignment on entering a state whose manifold the pose is not on yet.
  double align_speed_m_s = 0.1;
  double align_rate_rad_s = 0.5;
};

struct TransitionStatus {
  std::string to;
  double value = 0.0;      // the metric D now
  double threshold = 0.0;  // in effect (hysteresis included)
  Comparison when = Comparison::kBelow;
  bool fires = false;
};

struct StepResult {
  Eigen::Isometry3d X_WT_target = Eigen::Isometry3d::Identity();  // H_t for the TCP
  int state = 0;
  bool entered = false;        // the state changed this tick
  bool user_silenced = false;  // an automatic motion runs: the command x was ignored
  bool held_back = false;      // the step was refused: the hand lags (blocked by contact)
  GripperAction gripper = GripperAction::kNone;  // on entering a state
  bool goal_reached = false;
  std::vector<TransitionStatus> transitions;  // of the current state, after this tick
};

class SctEngine {
 public:
  // Resolves every frame of `t` against `object_names` (the scene's objects, by index of
  // WorldState::X_WO). Fails naming the frame if a template object is not in the scene.
  [[nodiscard]] static Expected<std::unique_ptr<SctEngine>> create(
      Template t, const std::vector<std::string>& object_names, const EngineOptions& options = {});
  ~SctEngine();
  SctEngine(const SctEngine&) = delete;
  SctEngine& operator=(const SctEngine&) = delete;

  // Back to the initial state with H = the actual TCP pose of `world`. The initial
  // state's on_enter gripper action is pending: it runs on the first tick with a command.
  void reset(const WorldState& world);
  // Into state s with H = `H` (a hot reload: the previous engine's H_t), the world as in
  // reset(). Entering s as a jump does: locks take H's orientation, and if H is not on
  // M(s) the robot aligns (only while a command is given: with none nothing moves). No
  // gripper action: the state goes on.
  void resume(const WorldState& world, int s, const Eigen::Isometry3d& H);
  // Into state s from the actual TCP pose of `world` (a template author's jump): as
  // reset() for a state other than the initial one, its on_enter action pending likewise.
  void jump(const WorldState& world, int s);
  // Into state s as if a transition had led there (template authors debugging a state,
  // tests): orientation locks take the current orientation, an auto motion starts.
  void jump_to(int s) { enter(s, -1); }
  // One control tick: automatic motion or phi_s(x), then the transitions. An automatic
  // motion advances only while x is non-zero (its direction is ignored): with no command
  // nothing moves.
  StepResult step(const Eigen::Vector3d& x, const WorldState& world);

  // --- pure functions of the current tick's world (the automaton's interface) ------------
  // eq. (1) for state `s` from H_prev, without changing anything. A zero command returns
  // H_prev bit for bit: with no command nothing moves.
  [[nodiscard]] Eigen::Isometry3d phi(int s, const Eigen::Vector3d& x,
                                      const Eigen::Isometry3d& H_prev) const;
  // The automaton's candidates at once (Alg. 1 lines 5-6): H_i = phi(s, scale u[i], H_prev)
  // and L[i] = loss(s, k, H_i, H_prev), bit for bit as those calls, with what no candidate
  // changes (the poses of frames that do not ride with the hand, the controlled frame's
  // offset and its pose at H_prev) computed once. Returns the H_i, held by the engine until
  // the next call (allocated only when u is longer than ever before). L: u's size.
  [[nodiscard]] std::span<const Eigen::Isometry3d> phi_and_loss(int s, int k, double scale,
                                                                std::span<const Eigen::Vector3d> u,
                                                                const Eigen::Isometry3d& H_prev,
                                                                std::span<double> L) const;
  // The pose the constraints and the mapping's orientation make of H (the alignment on
  // entering a state starts from here); H itself if that fails.
  [[nodiscard]] Eigen::Isometry3d project(int s, const Eigen::Isometry3d& H) const;
  // Whether H lies on M(s): every constraint holds and the orientation follows the mapping.
  [[nodiscard]] bool on_manifold(int s, const Eigen::Isometry3d& H) const;
  // The worst constraint violation of H in state s (0 = on M(s)); for tests and the UI.
  [[nodiscard]] double violation(int s, const Eigen::Isometry3d& H) const;
  // The metric D of transition `k` of state `s` at TCP pose H.
  [[nodiscard]] double metric(int s, int k, const Eigen::Isometry3d& H) const;
  // The automaton's loss for transition k (docs/paper-readings.md): below-thresholds the metric
  // itself, above-thresholds threshold - metric, force transitions the angle between the motion
  // H_prev -> H of the controlled frame and the expected motion.
  [[nodiscard]] double loss(int s, int k, const Eigen::Isometry3d& H,
                            const Eigen::Isometry3d& H_prev) const;
  // Pose of a named frame at TCP pose H (for the UI's 3-D cues).
  [[nodiscard]] std::optional<Eigen::Isometry3d> frame_pose(const std::string& name,
                                                            const Eigen::Isometry3d& H) const;
  // Pose of state s's controlled frame at TCP pose H, as its constraints see it: the TCP
  // itself while that frame does not ride with the hand (its object is not grasped).
  [[nodiscard]] Eigen::Isometry3d controlled_pose(int s, const Eigen::Isometry3d& H) const;

  // Transitions from `from` to the goal (or `to`), by breadth-first search: (state,
  // transition index) pairs; empty if already there or unreachable.
  [[nodiscard]] std::vector<std::pair<int, int>> plan(int from, int to = -1) const;

  [[nodiscard]] const Template& templ() const { return t_; }
  [[nodiscard]] int state() const { return state_; }
  [[nodiscard]] int goal() const { return goal_; }
  [[nodiscard]] const Eigen::Isometry3d& pose() const { return H_; }  // H_{t}
  [[nodiscard]] double time_in_state_s() const { return t_in_state_s_; }
  [[nodiscard]] bool silenced() const { return moving_to_.has_value(); }

  struct Impl;

 private:
  SctEngine() = default;
  void enter(int s, int from);
  // What phi_s needs from H_prev that no candidate x changes.
  struct TickConstants {
    Eigen::Isometry3d X_TC;    // the controlled frame in the TCP frame
    Eigen::Isometry3d X_CT;    // its inverse
    Eigen::Isometry3d C_prev;  // H_prev X_TC
    bool frames_ride = false;  // a constraint or orient frame moves with the hand
  };
  [[nodiscard]] TickConstants tick_constants(int s, const Eigen::Isometry3d& H_prev) const;
  [[nodiscard]] Eigen::Isometry3d map_and_project(int s, const Eigen::Vector3d& x,
                                                  const Eigen::Isometry3d& H_prev,
                                                  const TickConstants& tc) const;
  [[nodiscard]] double violation(int s, const Eigen::Isometry3d& H,
                                 const Eigen::Isometry3d& X_TC) const;
  // Orientation locks without a given orientation keep the one of this moment.
  void capture_locks();
  // The condition of transition k of the current state holds now (hold_s not counted).
  [[nodiscard]] bool fires(int s, int k, double value) const;

  Template t_;
  EngineOptions options_;
  std::unique_ptr<Impl> impl_;
  int state_ = 0;
  int goal_ = 0;
  int came_from_ = -1;
  double t_in_state_s_ = 0.0;
  std::vector<double> held_s_;  // per transition of the current state: how long it has held
  Eigen::Isometry3d H_ = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> moving_to_;  // TCP goal of the running auto motion
  // The on_enter action of a state entered without a transition (reset, jump): a gripper
  // is a motion too, so it waits for a command (the safety rule).
  GripperAction pending_gripper_ = GripperAction::kNone;
  double moving_speed_m_s_ = 0.1;
  double moving_rate_rad_s_ = 0.5;
};

// The pose in W of frame `name` (world, base, tcp, a scene object, or one of `frames`,
// resolved as the engine resolves them) in `world`, the TCP at world.X_WT: the Template
// Editor's "insert the current pose". Fails naming the frame.
[[nodiscard]] Expected<Eigen::Isometry3d> frame_pose_in_world(
    const std::vector<FrameDef>& frames, const std::vector<std::string>& object_names,
    const WorldState& world, const std::string& name);

}  // namespace scs::sct
