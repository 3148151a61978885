#include "core/control/control_loop.h"

#include <algorithm>
#include <cmath>

namespace scs {

namespace {

Diagnostic error(const std::string& file, const std::string& message) {
  Diagnostic d;
  d.file = file;
  d.message = message;
  return d;
}

Eigen::Matrix3d orthonormalized(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

}  // namespace

ControlLoop::~ControlLoop() = default;

Expected<std::unique_ptr<ControlLoop>> ControlLoop::create(const RobotSpec& spec,
                                                           const Scene& scene,
                                                           const ControlLoopOptions& options) {
  // load_robot also checks the spec against the model (links, arm chain).
  Expected<Robot> robot = load_robot(spec);
  if (!robot.ok()) return robot.error();
  return create(robot->model, robot->spec, scene, options);
}

Expected<std::unique_ptr<ControlLoop>> ControlLoop::create(const RobotModel& model,
                                                           const RobotSpec& spec,
                                                           const Scene& scene,
                                                           const ControlLoopOptions& options) {
  std::unique_ptr<ControlLoop> loop(new ControlLoop());
  loop->model_ = std::make_unique<RobotModel>(model);
  loop->spec_ = spec;
  loop->options_ = options;
  const RobotModel& m = *loop->model_;
  const std::string& file = spec.urdf_path.empty() ? m.source_file : spec.urdf_path;

  loop->flange_link_ = m.link_index(spec.flange_link);
  if (loop->flange_link_ < 0)
    return error(file, "flange link '" + spec.flange_link + "' not found");
  loop->tcp_link_ = spec.tcp_link.empty() ? loop->flange_link_ : m.link_index(spec.tcp_link);
  if (loop->tcp_link_ < 0) return error(file, "tcp link '" + spec.tcp_link + "' not found");
  // The TCP must be rigidly attached to the flange (only fixed joints in between).
  const std::vector<int> flange_path = m.path_to_link(loop->flange_link_);
  const std::vector<int> tcp_path = m.path_to_link(loop->tcp_link_);
  const bool prefix = tcp_path.size() >= flange_path.size() &&
                      std::equal(flange_path.begin(), flange_path.end(), tcp_path.begin());
  if (!prefix) return error(file, "tcp link '" + spec.tcp_link + "' is not below the flange");
  for (std::size_t k = flange_path.size(); k < tcp_path.size(); ++k) {
    if (m.joints[static_cast<std::size_t>(tcp_path[k])].type != JointType::kFixed) {
      return error(file, "a movable joint lies between the flange and the tcp link");
    }
  }

  // Start configuration: home posture for the arm, gripper open, everything else 0.
  loop->q_home_ = Eigen::VectorXd::Zero(m.dof);
  if (spec.home_arm.size() != static_cast<Eigen::Index>(spec.arm_joints.size())) {
    return error(file, "home posture has " + std::to_string(spec.home_arm.size()) +
                           " entries for " + std::to_string(spec.arm_joints.size()) +
                           " arm joints");
  }
  for (std::size_t k = 0; k < spec.arm_joints.size(); ++k) {
    const int j = m.joint_index(spec.arm_joints[k]);
    if (j < 0 || m.joints[static_cast<std::size_t>(j)].q_index < 0) {
      return error(file, "arm joint '" + spec.arm_joints[k] + "' is not a movable joint");
    }
    loop->q_home_[m.joints[static_cast<std::size_t>(j)].q_index] =
        spec.home_arm[static_cast<Eigen::Index>(k)];
  }
  for (const std::string& name : spec.gripper.joints) {
    const int j = m.joint_index(name);
    if (j >= 0 && m.joints[static_cast<std::size_t>(j)].q_index >= 0) {
      loop->q_home_[m.joints[static_cast<std::size_t>(j)].q_index] = spec.gripper.open_position;
    }
  }
  const Eigen::VectorXd lo = m.lower_limits(), hi = m.upper_limits();
  loop->q_home_ = loop->q_home_.cwiseMax(lo).cwiseMin(hi);

  const Eigen::Isometry3d X_WB = scene.X_WB ? *scene.X_WB : spec.X_WB;
  loop->kinematics_ = std::make_unique<Kinematics>(m, X_WB);
  const Eigen::Isometry3d X_FT =
      loop->kinematics_->link_pose(loop->q_home_, loop->flange_link_).inverse() *
      loop->kinematics_->link_pose(loop->q_home_, loop->tcp_link_);
  loop->ik_ = std::make_unique<IkSolver>(*loop->kinematics_, loop->flange_link_, X_FT);
  loop->chain_q_ = loop->ik_->chain_q_indices();

  loop->v_limit_ = Eigen::VectorXd::Zero(m.dof);
  for (const Joint& j : m.joints) {
    if (j.q_index >= 0 && j.velocity_limit > 0.0) loop->v_limit_[j.q_index] = j.velocity_limit;
  }

  SimRobotConfig robot;
  robot.X_WB = X_WB;
  robot.gripper = spec.gripper;
  robot.flange_link = spec.flange_link;
  robot.q_initial = loop->q_home_;
  Expected<std::unique_ptr<Simulation>> sim = Simulation::create(m, robot, scene, options.sim);
  if (!sim.ok()) return sim.error();
  loop->sim_ = std::move(sim.value());
  if (!spec.gripper.joints.empty()) loop->sim_->set_gripper_command(GripperCommand::kOpen);

  loop->q_cmd_ = loop->q_home_;
  loop->qd_cmd_ = Eigen::VectorXd::Zero(m.dof);
  loop->X_WT_target_ = loop->ik_->tip_pose(loop->q_home_);
  return loop;
}

Eigen::Isometry3d ControlLoop::tcp_pose() const { return sim_->link_pose(tcp_link_); }

void ControlLoop::reset_target_to_actual() {
  X_WT_target_ = tcp_pose();
  q_cmd_ = sim_->q();
  qd_cmd_.setZero();
  sim_->set_joint_targets(q_cmd_, qd_cmd_);
}

SampleRecord ControlLoop::tick(const Command& command) {
  const double dt = sim_->dt_s();
  bool moving = false;

  // 1. TCP target: absolute pose, or the twist integrated; a zero command holds it.
  if (command.X_WT) {
    if (command.X_WT->matrix().allFinite()) {
      X_WT_target_ = *command.X_WT;
      X_WT_target_.linear() = orthonormalized(X_WT_target_.linear());
      moving = true;
    } else {
      pending_events_.push_back({sim_->step_count(), SimEvent::Kind::kInputRejected,
                                 "command target", "non-finite TCP target ignored"});
    }
  } else if (!command.twist_W.isZero(0.0)) {
    if (command.twist_W.allFinite()) {
      const Eigen::Vector3d v = command.twist_W.head<3>();
      const Eigen::Vector3d w = command.twist_W.tail<3>();
      X_WT_target_.translation() += v * dt;
      if (const double speed = w.norm(); speed > 0.0) {
        X_WT_target_.linear() = orthonormalized(
            Eigen::AngleAxisd(speed * dt, w / speed).toRotationMatrix() * X_WT_target_.linear());
      }
      // Leash: the target leads the actual TCP by a bounded amount.
      const Eigen::Isometry3d X_WT_actual = tcp_pose();
      const Eigen::Vector3d lead = X_WT_target_.translation() - X_WT_actual.translation();
      if (const double d = lead.norm(); d > options_.max_target_lead_m) {
        X_WT_target_.translation() =
            X_WT_actual.translation() + lead * (options_.max_target_lead_m / d);
      }
      const Eigen::AngleAxisd turn(X_WT_target_.linear() * X_WT_actual.linear().transpose());
      if (turn.angle() > options_.max_target_lead_rad) {
        X_WT_target_.linear() = orthonormalized(
            Eigen::AngleAxisd(options_.max_target_lead_rad, turn.axis()).toRotationMatrix() *
            X_WT_actual.linear());
      }
      moving = true;
    } else {
      pending_events_.push_back({sim_->step_count(), SimEvent::Kind::kInputRejected,
                                 "command twist", "non-finite twist ignored"});
    }
  }

  // 2. IK: one damped least-squares step from the joint command towards the target.
  //    A held target that is already reached freezes the joint command exactly (no
  //    null-space wandering either: the safety rule "zero command, no motion").
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(model_->dof);
  bool step_ik = moving;
  if (!moving) {
    const Vector6d e = pose_error(ik_->tip_pose(q_cmd_), X_WT_target_);
    step_ik = e.head<3>().norm() > options_.hold_tolerance_m ||
              e.tail<3>().norm() > options_.hold_tolerance_rad;
  }
  if (step_ik) {
    IkOptions ik_options = options_.ik;
    if (!moving) ik_options.posture_gain = 0.0;
    dq = ik_->step(X_WT_target_, q_cmd_, q_home_, ik_options);
    // Joint velocity limits: scale the whole step, keeping its direction.
    double scale = 1.0;
    for (int i : chain_q_) {
      if (v_limit_[i] > 0.0) scale = std::max(scale, std::abs(dq[i]) / (v_limit_[i] * dt));
    }
    if (scale > 1.0) dq /= scale;
  }
  q_cmd_ += dq;
  qd_cmd_ = dq / dt;

  // 3. Joint targets and gripper to the simulation, one physics step.
  sim_->set_joint_targets(q_cmd_, qd_cmd_);
  sim_->set_gripper_command(command.gripper);
  sim_->step();

  // 4. The sample.
  SampleRecord r;
  r.step = sim_->step_count();
  r.t_s = sim_->time_s();
  r.command = command;
  r.q = sim_->q();
  r.qd = sim_->qd();
  r.q_target = q_cmd_;
  r.X_WT = tcp_pose();
  r.X_WT_target = X_WT_target_;
  r.gripper = sim_->gripper_state();
  r.grasped_object = sim_->grasped_object_name();
  r.wrench_F = sim_->flange_wrench();
  r.events = std::move(pending_events_);
  pending_events_.clear();
  r.events.insert(r.events.end(), sim_->events().begin(), sim_->events().end());
  return r;
}

}  // namespace scs
