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
  IkOptions ik;
  // While a twist is commanded the target may lead the actual TCP by at most this much,
  // so a blocked arm (pushing on the table) does not wind up a target far inside it.
  double max_target_lead_m = 0.05;
  double max_target_lead_rad = 0.5;
  // A held target counts as reached (joint targets frozen) below these errors.
  double hold_tolerance_m = 1e-7;
  double hold_tolerance_rad = 1e-6;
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
  [[nodiscard]] Eigen::Isometry3d tcp_pose() const;  // actual, from the simulation
  [[nodiscard]] const Eigen::VectorXd& joint_command() const { return q_cmd_; }
  [[nodiscard]] const Eigen::VectorXd& home() const { return q_home_; }
  // Makes the current actual TCP pose the target and the actual q the joint command
  // (after teleporting the robot or objects, say).
  void reset_target_to_actual();

 private:
  ControlLoop() = default;

  std::unique_ptr<RobotModel> model_;
  RobotSpec spec_;
  ControlLoopOptions options_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<IkSolver> ik_;
  std::unique_ptr<Simulation> sim_;
  int flange_link_ = 0;
  int tcp_link_ = 0;
  std::vector<int> chain_q_;  // q indices the IK moves
  Eigen::VectorXd v_limit_;   // per q index, 0 = none
  Eigen::VectorXd q_home_;    // full configuration at start (also the IK posture)
  Eigen::VectorXd q_cmd_;     // joint command (integrated IK reference)
  Eigen::VectorXd qd_cmd_;
  Eigen::Isometry3d X_WT_target_ = Eigen::Isometry3d::Identity();
  std::vector<SimEvent> pending_events_;
};

}  // namespace scs
