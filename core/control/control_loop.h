#pragma once
// One tick of the control loop (docs/architecture.md): command -> TCP target -> IK -> joint
// targets -> one 1 kHz physics step -> a sample for the log. Pure and deterministic:
// the same command stream gives the same samples, bit for bit.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/control/whole_body_ik.h"
#include "core/robot/ik.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_model.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "core/sim/simulation.h"

namespace scs {

struct Command {
  // TCP twist [v; w] in W: linear m/s, angular rad/s about the TCP point.
  Vector6d twist_W = Vector6d::Zero();
  // Absolute TCP target; when set it replaces the twist for this tick.
  std::optional<Eigen::Isometry3d> X_WT;
  GripperCommand gripper = GripperCommand::kNone;
  std::uint32_t buttons = 0;  // input-device buttons (bit i = button i), passed through

  // Zero twist and no target: the robot must not move.
  [[nodiscard]] bool is_zero() const { return !X_WT && twist_W.isZero(0.0); }
};

// Everything a logger stores for one tick.
struct SampleRecord {
  std::int64_t step = 0;  // physics steps done after this tick (1 after the first tick)
  double t_s = 0.0;       // simulated time after this tick
  Command command;
  Eigen::VectorXd q, qd;     // model.dof
  Eigen::VectorXd q_target;  // joint targets sent this tick (gripper joints follow `gripper`)
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();         // actual TCP
  Eigen::Isometry3d X_WT_target = Eigen::Isometry3d::Identity();  // commanded TCP
  GripperState gripper;
  std::string grasped_object;            // empty if none
  Vector6d wrench_F = Vector6d::Zero();  // flange wrench [N; Nm] in the flange frame
  std::vector<SimEvent> events;
};

struct ControlLoopOptions {
  SimOptions sim;
  IkOptions ik;  // ik.posture_gain is replaced by the per-second posture rate below
  // While a twist is commanded the target may lead the actual TCP by at most this much,
  // so a blocked arm (pushing on the table) does not wind up a target far inside it.
  double max_target_lead_m = 0.05;
  double max_target_lead_rad = 0.5;
  // A held target counts as reached (joint targets frozen) below these errors.
  double hold_tolerance_m = 1e-7;
  double hold_tolerance_rad = 1e-6;
  // The null-space pull towards the home posture while the hand moves: a rate (1/s),
  // bounded per joint. Self-motion keeps the TCP still but sweeps the elbow and wrist:
  // at 50/s (0.05 per tick) a Panda shoulder swung 0.3 rad in 0.15 s at a trial start
  // and pressed the wrist into the shelf with 1.1 kN.
  double posture_rate_per_s = 0.5;
  double max_posture_speed_rad_s = 0.1;
  // Jumps of the TCP target. The IK target follows the commanded one at no more than
  // max_target_speed_m_s / max_target_rate_rad_s: a jump (a template snapping onto its
  // path, say) is spread over ticks at a speed safe near people, not taken at the joints'
  // full speed. A target that jumps away from the hand by more than max_target_jump_m or
  // max_target_jump_rad in one tick is refused with an event and the previous one kept:
  // the arm does not chase it. Targets moving back towards the hand are always taken. The
  // shipped controllers move targets at up to 0.15 m/s and 0.6 rad/s and snap by <= 2 cm.
  double max_target_speed_m_s = 0.25;
  double max_target_rate_rad_s = 1.0;
  // The IK target makes up a lag behind the commanded one (a jump, a hand held back by a
  // contact) at this speed on top of the commanded target's own motion.
  double catch_up_speed_m_s = 0.02;
  double max_target_jump_m = 0.05;
  double max_target_jump_rad = 0.5;
  // Force-limited approach (what the real arms' impedance control gives near contact):
  // towards a surface d metres away (from the hand or the object it holds, d <
  // approach_slow_distance_m) the IK target moves at most approach_speed_m_s +
  // approach_gain_per_s * d, and into a contact that pushes back harder than push_limit_N
  // (the contact force, low-passed with force_time_constant_s) not at all: above the limit
  // it backs off at backoff_m_s_per_N per newton over. Without a command it does not
  // advance. Bullet's rigid contacts flicker (a pressed hand touches on one tick and not
  // the next): a touch counts for contact_memory_s after it was last seen. 0 approach
  // speed = off.
  double approach_slow_distance_m = 0.02;
  double approach_speed_m_s = 0.01;
  double approach_gain_per_s = 4.0;
  double push_limit_N = 15.0;
  double backoff_m_s_per_N = 0.0003;
  double force_time_constant_s = 0.005;
  double contact_memory_s = 0.5;
  // Whole-body control (issue 19, core/control/whole_body_ik.h) for robots with a mobile
  // base, a torso or coupled joints: the TCP target is resolved over base, torso and arm.
  // false (`--arm-only`, the GUI's toggle): the arm alone moves, base and torso hold.
  bool whole_body = true;
  // Null-space joint-limit avoidance: the push (rad/s) at a limit, falling to zero at
  // limit_band (a fraction of the joint's range) from it. 0 = off.
  double limit_avoidance_rad_s = 1.0;
  double limit_band = 0.25;
  // The whole-body IK's collision avoidance of the bodies outside the hand (a velocity
  // damper, core/control/whole_body_ik.h): measured within the influence distance, no
  // nearer than the safety distance, approaching at most at the speed. Influence 0 = off.
  double body_avoid_influence_m = 0.12;
  double body_avoid_safety_m = 0.03;
  double body_avoid_speed_m_s = 0.2;
};

class ControlLoop {
 public:
  // Loads spec.urdf_path, places the robot at the scene's base pose if the scene gives
  // one (else spec.X_WB), starts at spec.home_arm with the gripper open.
  [[nodiscard]] static Expected<std::unique_ptr<ControlLoop>> create(
      const RobotSpec& spec, const Scene& scene, const ControlLoopOptions& options = {});
  // Same with an already loaded model of spec's robot.
  [[nodiscard]] static Expected<std::unique_ptr<ControlLoop>> create(
      const RobotModel& model, const RobotSpec& spec, const Scene& scene,
      const ControlLoopOptions& options = {});
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  SampleRecord tick(const Command& command);

  [[nodiscard]] Simulation& sim() { return *sim_; }
  [[nodiscard]] const Simulation& sim() const { return *sim_; }
  [[nodiscard]] const RobotModel& model() const { return *model_; }
  [[nodiscard]] const RobotSpec& spec() const { return spec_; }
  [[nodiscard]] const Kinematics& kinematics() const { return *kinematics_; }
  [[nodiscard]] const IkSolver& ik() const { return *ik_; }
  [[nodiscard]] int tcp_link() const { return tcp_link_; }
  [[nodiscard]] const Eigen::Isometry3d& target_pose() const { return X_WT_target_; }
  // The pose the IK steps towards: target_pose(), its jumps spread over ticks and held
  // back near and at contacts.
  [[nodiscard]] const Eigen::Isometry3d& ik_target_pose() const { return X_WT_ik_; }
  [[nodiscard]] Eigen::Isometry3d tcp_pose() const;  // actual, from the simulation
  // The grasp point (between the finger pads, RobotSpec::X_TG), actual: what a grasp aims.
  [[nodiscard]] Eigen::Isometry3d grasp_pose() const { return tcp_pose() * spec_.X_TG; }
  [[nodiscard]] const Eigen::Isometry3d& X_TG() const { return spec_.X_TG; }
  // Per q index: the speed the joint command never exceeds (rad/s or m/s; 0 = none), the
  // URDF velocity limit or robot.yaml's max_joint_speed_rad_s, the smaller.
  [[nodiscard]] const Eigen::VectorXd& joint_speed_limit() const { return v_limit_; }
  [[nodiscard]] const Eigen::VectorXd& joint_command() const { return q_cmd_; }
  [[nodiscard]] const Eigen::VectorXd& home() const { return q_home_; }
  // Whole-body or arm-only from the next tick on (no effect on a robot without whole-body
  // joints); the target stays where it is.
  void set_whole_body(bool on);
  [[nodiscard]] bool whole_body() const { return options_.whole_body; }
  [[nodiscard]] const WholeBodyIk* whole_body_ik() const { return wbik_ ? &*wbik_ : nullptr; }
  // Makes the current actual TCP pose the target and the actual q the joint command
  // (after teleporting the robot or objects, say).
  void reset_target_to_actual();

 private:
  ControlLoop() = default;
  // Step 1 of a tick: the command's target, or the previous one if it is refused.
  // Returns whether the command moves the hand.
  bool take_target(const Command& command);
  [[nodiscard]] bool can_follow(const Eigen::Isometry3d& X_WT_next) const;
  // The IK target: towards the commanded one at a bounded speed, held back near and at
  // contacts.
  void follow_target(bool commanded);
  // Takes from `step` (translation) and `dtheta` (turn about the TCP, in W) what would
  // move the hand too fast towards or into a surface; returns the back-off from a contact
  // pushing harder than push_limit_N.
  [[nodiscard]] Eigen::Vector3d guard_contacts(bool commanded, Eigen::Vector3d* step,
                                               Eigen::Vector3d* dtheta);
  // Step 2: the IK step towards the (compliant) target, within the joint speed limits.
  // The base's share goes to *u_B (zero without a base or in arm-only mode).
  [[nodiscard]] Eigen::VectorXd joint_step(bool moving, BaseVelocity* u_B) const;

  std::unique_ptr<RobotModel> model_;
  RobotSpec spec_;
  ControlLoopOptions options_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<IkSolver> ik_;
  std::optional<WholeBodyIk> wbik_;  // robots with whole-body joints only
  std::unique_ptr<Simulation> sim_;
  int flange_link_ = 0;
  int tcp_link_ = 0;
  std::vector<int> chain_q_;  // q indices the IK moves
  Eigen::VectorXd v_limit_;   // per q index, 0 = none
  Eigen::VectorXd q_home_;    // full configuration at start (also the IK posture)
  Eigen::VectorXd q_cmd_;     // joint command (integrated IK reference)
  Eigen::VectorXd qd_cmd_;
  Eigen::Isometry3d X_WT_target_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WT_ik_ = Eigen::Isometry3d::Identity();  // what the IK steps towards
  Eigen::Vector3d f_W_filtered_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_W_contact_ = Eigen::Vector3d::UnitZ();  // last seen surface normal
  Eigen::Vector3d p_W_contact_ = Eigen::Vector3d::Zero();   // and the hand's point there
  double t_since_contact_s_ = 1e9;
  double target_step_m_ = 0.0;  // how far the commanded target moved this tick
  bool refusing_ = false;       // a target is being refused (one event per episode)
  std::vector<SimEvent> pending_events_;
};

}  // namespace scs
