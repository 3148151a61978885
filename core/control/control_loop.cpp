#include "core/control/control_loop.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/robot/joint_coupling.h"

namespace scs {

namespace {

Diagnostic error(const std::string& file, const std::string& message) {
  Diagnostic d;
  d.file = file;
  d.message = message;
  return d;
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Eigen::Matrix3d orthonormalized(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

// Joints no command reaches: neither the IK (whole-body or arm-only) nor the gripper command
// moves them, nor the base or a coupling; they hold their start posture (Justin's neck, the
// idle arm and its hand). The simulation welds them: each link in Bullet's articulated-body
// dynamics costs as much as an arm link, and Justin has 21 such links of 47.
std::vector<std::string> idle_joints(const RobotModel& m, const RobotSpec& spec, const IkSolver& ik,
                                     const std::optional<WholeBodyIk>& wbik) {
  std::vector<char> moved(static_cast<std::size_t>(m.dof), 0);
  const auto mark = [&](int i) {
    if (i >= 0 && i < m.dof) moved[static_cast<std::size_t>(i)] = 1;
  };
  const auto mark_joint = [&](const std::string& name) {
    const int j = m.joint_index(name);
    if (j >= 0) mark(m.joints[static_cast<std::size_t>(j)].q_index);
  };
  for (int i : ik.chain_q_indices()) mark(i);
  if (wbik) {
    for (bool whole_body : {true, false}) {
      for (int i : wbik->moved_q_indices(whole_body)) mark(i);
    }
  }
  for (const std::string& name : spec.gripper.joints) mark_joint(name);
  if (spec.mobile_base) {
    for (const std::string& name : spec.mobile_base->joints) mark_joint(name);
  }
  for (const JointCoupling& c : spec.couplings) {
    mark_joint(c.joint);
    for (const JointCoupling::Term& t : c.terms) mark_joint(t.joint);
  }
  std::vector<std::string> idle;
  for (const Joint& j : m.joints) {
    if (j.q_index < 0 || j.mimic || moved[static_cast<std::size_t>(j.q_index)]) continue;
    idle.push_back(j.name);
  }
  return idle;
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

  // Start configuration: Robot::home_q() (the arm at home, hands open, other arms at their
  // homes, everything else 0), within the joint limits, coupled joints from their terms.
  if (spec.home_arm.size() != static_cast<Eigen::Index>(spec.arm_joints.size())) {
    return error(file, "home posture has " + std::to_string(spec.home_arm.size()) +
                           " entries for " + std::to_string(spec.arm_joints.size()) +
                           " arm joints");
  }
  for (const std::string& name : spec.arm_joints) {
    const int j = m.joint_index(name);
    if (j < 0 || m.joints[static_cast<std::size_t>(j)].q_index < 0) {
      return error(file, "arm joint '" + name + "' is not a movable joint");
    }
  }
  loop->q_home_ = Robot{spec, m}.home_q();
  const Eigen::VectorXd lo = m.lower_limits(), hi = m.upper_limits();
  loop->q_home_ = loop->q_home_.cwiseMax(lo).cwiseMin(hi);
  apply_couplings(spec, m, loop->q_home_);

  const Eigen::Isometry3d X_WB =
      scene.base_for(spec.id, spec.mobile_base.has_value()).value_or(spec.X_WB);
  loop->kinematics_ = std::make_unique<Kinematics>(m, X_WB);
  const Eigen::Isometry3d X_FT =
      loop->kinematics_->link_pose(loop->q_home_, loop->flange_link_).inverse() *
      loop->kinematics_->link_pose(loop->q_home_, loop->tcp_link_);
  loop->ik_ = std::make_unique<IkSolver>(*loop->kinematics_, loop->flange_link_, X_FT);
  loop->chain_q_ = loop->ik_->chain_q_indices();
  if (spec.mobile_base || !spec.couplings.empty() || !spec.whole_body.torso_joints.empty()) {
    Expected<WholeBodyIk> wbik = WholeBodyIk::create(*loop->ik_, *loop->kinematics_, spec);
    if (!wbik.ok()) return wbik.error();
    loop->wbik_ = std::move(wbik.value());
    loop->chain_q_ = loop->wbik_->moved_q_indices(options.whole_body);
  }

  loop->v_limit_ = Eigen::VectorXd::Zero(m.dof);
  for (const Joint& j : m.joints) {
    if (j.q_index >= 0 && j.velocity_limit > 0.0) loop->v_limit_[j.q_index] = j.velocity_limit;
  }
  const auto n_speeds = std::min<std::size_t>(static_cast<std::size_t>(spec.max_joint_speed.size()),
                                              spec.arm_joints.size());
  for (std::size_t k = 0; k < n_speeds; ++k) {
    const int j = m.joint_index(spec.arm_joints[k]);
    if (j < 0) continue;
    double& v = loop->v_limit_[m.joints[static_cast<std::size_t>(j)].q_index];
    const double setting = spec.max_joint_speed[static_cast<Eigen::Index>(k)];
    v = v > 0.0 ? std::min(v, setting) : setting;
  }

  SimRobotConfig robot;
  robot.X_WB = X_WB;
  robot.gripper = spec.gripper;
  robot.flange_link = spec.flange_link;
  robot.q_initial = loop->q_home_;
  robot.mobile_base = spec.mobile_base;
  robot.couplings = spec.couplings;
  robot.welded_joints = idle_joints(m, spec, *loop->ik_, loop->wbik_);
  Expected<std::unique_ptr<Simulation>> sim = Simulation::create(m, robot, scene, options.sim);
  if (!sim.ok()) return sim.error();
  loop->sim_ = std::move(sim.value());
  if (loop->wbik_) loop->sim_->set_body_clearance_distance(options.body_avoid_influence_m);
  if (!spec.gripper.joints.empty()) loop->sim_->set_gripper_command(GripperCommand::kOpen);

  loop->q_cmd_ = loop->q_home_;
  loop->qd_cmd_ = Eigen::VectorXd::Zero(m.dof);
  loop->X_WT_target_ = loop->ik_->tip_pose(loop->q_home_);
  loop->X_WT_ik_ = loop->X_WT_target_;
  return loop;
}

void ControlLoop::set_whole_body(bool on) {
  options_.whole_body = on;
  if (wbik_) chain_q_ = wbik_->moved_q_indices(on);
}

Eigen::Isometry3d ControlLoop::tcp_pose() const { return sim_->link_pose(tcp_link_); }

void ControlLoop::reset_target_to_actual() {
  X_WT_target_ = tcp_pose();
  q_cmd_ = sim_->q();
  qd_cmd_.setZero();
  X_WT_ik_ = X_WT_target_;
  f_W_filtered_.setZero();
  t_since_contact_s_ = 1e9;
  refusing_ = false;
  sim_->set_joint_targets(q_cmd_, qd_cmd_);
}

bool ControlLoop::can_follow(const Eigen::Isometry3d& X_WT_next) const {
  // Towards the arm (or no further away), commanded or actual: always followed (a target
  // restarted from where the hand is, after a grasp pulled it, say).
  const auto no_further = [&](const Eigen::Isometry3d& X_WA) {
    const Vector6d now = pose_error(X_WA, X_WT_target_);
    const Vector6d next = pose_error(X_WA, X_WT_next);
    return next.head<3>().norm() <= now.head<3>().norm() &&
           next.tail<3>().norm() <= now.tail<3>().norm();
  };
  if (no_further(ik_->tip_pose(q_cmd_)) || no_further(tcp_pose())) return true;
  const Vector6d jump = pose_error(X_WT_target_, X_WT_next);
  return jump.head<3>().norm() <= options_.max_target_jump_m &&
         jump.tail<3>().norm() <= options_.max_target_jump_rad;
}

bool ControlLoop::take_target(const Command& command) {
  target_step_m_ = 0.0;
  Eigen::Isometry3d X_WT_next = X_WT_target_;
  if (command.X_WT) {
    if (!command.X_WT->matrix().allFinite()) {
      pending_events_.push_back({sim_->step_count(), SimEvent::Kind::kInputRejected,
                                 "command target", "non-finite TCP target ignored"});
      return false;
    }
    X_WT_next = *command.X_WT;
    X_WT_next.linear() = orthonormalized(X_WT_next.linear());
  } else if (!command.twist_W.isZero(0.0)) {
    if (!command.twist_W.allFinite()) {
      pending_events_.push_back({sim_->step_count(), SimEvent::Kind::kInputRejected,
                                 "command twist", "non-finite twist ignored"});
      return false;
    }
    const double dt = sim_->dt_s();
    const Eigen::Vector3d v = command.twist_W.head<3>();
    const Eigen::Vector3d w = command.twist_W.tail<3>();
    X_WT_next.translation() += v * dt;
    if (const double speed = w.norm(); speed > 0.0) {
      X_WT_next.linear() = orthonormalized(
          Eigen::AngleAxisd(speed * dt, w / speed).toRotationMatrix() * X_WT_next.linear());
    }
    // Leash: the target leads the actual TCP by a bounded amount.
    const Eigen::Isometry3d X_WT_actual = tcp_pose();
    const Eigen::Vector3d lead = X_WT_next.translation() - X_WT_actual.translation();
    if (const double d = lead.norm(); d > options_.max_target_lead_m) {
      X_WT_next.translation() = X_WT_actual.translation() + lead * (options_.max_target_lead_m / d);
    }
    const Eigen::AngleAxisd turn(X_WT_next.linear() * X_WT_actual.linear().transpose());
    if (turn.angle() > options_.max_target_lead_rad) {
      X_WT_next.linear() = orthonormalized(
          Eigen::AngleAxisd(options_.max_target_lead_rad, turn.axis()).toRotationMatrix() *
          X_WT_actual.linear());
    }
  } else {
    return false;  // zero command: the target holds
  }
  if (!can_follow(X_WT_next)) {
    if (!refusing_) {
      pending_events_.push_back({sim_->step_count(), SimEvent::Kind::kInputRejected,
                                 "command target",
                                 "TCP target refused: it jumps away from the hand by more than " +
                                     number_text(options_.max_target_jump_m) + " m or " +
                                     number_text(options_.max_target_jump_rad) +
                                     " rad in one tick; holding the previous target"});
    }
    refusing_ = true;
    return false;
  }
  refusing_ = false;
  // An absolute target equal to the last one is no motion: no posture pull either.
  const bool changed = !(X_WT_next.matrix().array() == X_WT_target_.matrix().array()).all();
  target_step_m_ = (X_WT_next.translation() - X_WT_target_.translation()).norm();
  X_WT_target_ = X_WT_next;
  return changed;
}

void ControlLoop::follow_target(bool commanded) {
  const double dt = sim_->dt_s();
  // Position: towards the target, what the contacts allow of it, as fast as the target
  // itself moved this tick plus a slow catch-up and never faster than
  // max_target_speed_m_s. A lag the contacts built up (the commanded target went on into
  // the bottle while the hand was held back) is made up at the catch-up speed: when what
  // held the hand back lets go (the fingers slip past the bottle's top, the hand lets go
  // of the bottle it pressed onto the table), the hand does not rush after the target onto
  // the next surface. Orientation: towards the target at a bounded rate, and no faster
  // than the contacts allow either (a hand turning about its TCP sweeps its fingers and
  // wrist into a shelf beside it).
  Eigen::Vector3d step = X_WT_target_.translation() - X_WT_ik_.translation();
  const Eigen::AngleAxisd turn(X_WT_target_.linear() * X_WT_ik_.linear().transpose());
  const double max_rad = options_.max_target_rate_rad_s * dt;
  Eigen::Vector3d dtheta = turn.axis() * std::min(turn.angle(), max_rad);
  const Eigen::Vector3d dtheta_free = dtheta;
  // The speed first, then the contacts: the guard limits this tick's motion into each
  // surface. Applied to the whole lag instead (the target 1 cm away, the allowance a
  // tenth of a millimetre per tick), projecting out the part into a slanted normal turned
  // the step sideways or upwards, and points flickering at the 2 cm edge turned it back:
  // the Panda hovered 10.8 mm short of its grasp pose, the IK target dithering in place.
  const double max_m = std::min(options_.max_target_speed_m_s * dt,
                                target_step_m_ + options_.catch_up_speed_m_s * dt);
  if (const double n = step.norm(); n > max_m) step *= max_m / n;
  const Eigen::Vector3d backoff = guard_contacts(commanded, &step, &dtheta);
  X_WT_ik_.translation() += step + backoff;
  if (turn.angle() <= max_rad && dtheta == dtheta_free) {
    X_WT_ik_.linear() = X_WT_target_.linear();
  } else if (const double a = dtheta.norm(); a > 0.0) {
    X_WT_ik_.linear() =
        orthonormalized(Eigen::AngleAxisd(a, dtheta / a).toRotationMatrix() * X_WT_ik_.linear());
  }
}

Eigen::Vector3d ControlLoop::guard_contacts(bool commanded, Eigen::Vector3d* step_io,
                                            Eigen::Vector3d* dtheta_io) {
  const double dt = sim_->dt_s();
  const double a = std::min(1.0, dt / std::max(options_.force_time_constant_s, dt));
  f_W_filtered_ += a * (sim_->contact_force_W() - f_W_filtered_);
  if (!(options_.approach_speed_m_s > 0.0)) return Eigen::Vector3d::Zero();
  const Simulation::Clearance& near = sim_->hand_clearance();
  t_since_contact_s_ += dt;
  if (near.count > 0 && near.points[0].distance_m <= 0.0) {
    n_W_contact_ = near.points[0].n_W;
    p_W_contact_ = near.points[0].p_W;
    t_since_contact_s_ = 0.0;
  }
  Eigen::Vector3d& step = *step_io;
  Eigen::Vector3d& dtheta = *dtheta_io;
  const Eigen::Vector3d p_WT = tcp_pose().translation();  // the turn is about the TCP
  // Removes the part of the step that goes against n (into what n points away from)
  // beyond `allowed` metres, and scales the turn down until it moves p_W into it by no more
  // than `allowed` either. (Each has its own allowance: shared, a hand approaching a
  // surface at the allowed speed could never turn near it.)
  const auto limit_into = [&](const Eigen::Vector3d& n, const Eigen::Vector3d& p_W,
                              double allowed) {
    if (const double into = -n.dot(step); into > allowed) step += n * (into - allowed);
    const double into_turn = -n.dot(dtheta.cross(p_W - p_WT));
    if (into_turn > allowed) dtheta *= std::max(0.0, allowed) / into_turn;
  };
  const double v_touch_m = commanded ? options_.approach_speed_m_s * dt : 0.0;
  for (int k = 0; k < near.count; ++k) {
    const Simulation::Clearance::Point& pt = near.points[static_cast<std::size_t>(k)];
    if (pt.distance_m >= options_.approach_slow_distance_m) break;
    const double d = std::max(0.0, pt.distance_m);
    limit_into(pt.n_W, pt.p_W, commanded ? v_touch_m + options_.approach_gain_per_s * d * dt : 0.0);
  }
  if (t_since_contact_s_ <= options_.contact_memory_s) {
    limit_into(n_W_contact_, p_W_contact_, v_touch_m);
  }
  if (const double f = f_W_filtered_.norm(); f > options_.push_limit_N) {
    const Eigen::Vector3d n = f_W_filtered_ / f;  // the push on the hand: back off along it
    limit_into(n, near.count > 0 ? near.points[0].p_W : p_WT, 0.0);
    return n * (options_.backoff_m_s_per_N * (f - options_.push_limit_N) * dt);
  }
  return Eigen::Vector3d::Zero();
}

Eigen::VectorXd ControlLoop::joint_step(bool moving, BaseVelocity* u_B) const {
  *u_B = {};
  // One damped least-squares step from the joint command towards the IK target. A held
  // target that is already reached freezes the joint
  // command exactly (no null-space wandering either: the safety rule "zero command, no
  // motion").
  const Eigen::Isometry3d& X_WT_ik = X_WT_ik_;
  if (!moving) {
    const Vector6d e = pose_error(ik_->tip_pose(q_cmd_), X_WT_ik);
    if (e.head<3>().norm() <= options_.hold_tolerance_m &&
        e.tail<3>().norm() <= options_.hold_tolerance_rad) {
      return Eigen::VectorXd::Zero(model_->dof);
    }
  }
  const double dt = sim_->dt_s();
  IkOptions ik_options = options_.ik;
  ik_options.posture_gain = moving ? options_.posture_rate_per_s * dt : 0.0;
  ik_options.max_posture_step_rad = options_.max_posture_speed_rad_s * dt;
  Eigen::VectorXd dq;
  if (wbik_) {
    WholeBodyIkOptions wb;
    wb.whole_body = options_.whole_body;
    wb.posture_gain = ik_options.posture_gain;
    wb.max_posture_step_rad = ik_options.max_posture_step_rad;
    wb.limit_gain_rad = moving ? options_.limit_avoidance_rad_s * dt : 0.0;
    wb.limit_band = options_.limit_band;
    wb.max_step_rad = ik_options.max_step_rad;
    wb.dt_s = dt;
    wb.avoid_influence_m = options_.body_avoid_influence_m;
    wb.avoid_safety_m = options_.body_avoid_safety_m;
    wb.avoid_speed_m_s = options_.body_avoid_speed_m_s;
    WholeBodyStep step;
    wbik_->step(X_WT_ik, q_cmd_, q_home_, wb, &step, sim_->body_clearance());
    dq = std::move(step.dq);
    *u_B = step.u_B;
  } else {
    dq = ik_->step(X_WT_ik, q_cmd_, q_home_, ik_options);
  }
  // Joint speed limits: a jump is spread over ticks, the whole step scaled (its
  // direction kept) so that no joint command moves faster than its limit.
  double scale = 1.0;
  for (int i : chain_q_) {
    if (v_limit_[i] > 0.0) scale = std::max(scale, std::abs(dq[i]) / (v_limit_[i] * dt));
  }
  if (scale > 1.0) {
    dq /= scale;
    *u_B = {u_B->v_x_mps / scale, u_B->v_y_mps / scale, u_B->omega_radps / scale};
  }
  return dq;
}

SampleRecord ControlLoop::tick(const Command& command) {
  const double dt = sim_->dt_s();
  // The base is velocity-controlled (its speed and acceleration limits, obstacles): the IK
  // starts from where it actually is, the arm making up what it did not do.
  if (const MobileBase* base = sim_->mobile_base()) {
    for (int i : base->q_indices()) q_cmd_[i] = sim_->q()[i];
  }
  // 1. TCP target: absolute pose, or the twist integrated; a zero command holds it.
  const bool moving = take_target(command);
  // 2. The IK target (jumps spread, the force-limited approach), then the IK within the
  //    joint speed limits.
  // An absolute target is a command to be there even when it holds still (the template
  // waits at the neck while the hand catches up); a zero twist is no command at all.
  follow_target(moving || command.X_WT.has_value());
  BaseVelocity u_B;
  const Eigen::VectorXd dq = joint_step(moving, &u_B);
  q_cmd_ += dq;
  qd_cmd_ = dq / dt;

  // 3. Joint targets, base velocity and gripper to the simulation, one physics step.
  sim_->set_joint_targets(q_cmd_, qd_cmd_);
  sim_->set_base_velocity(u_B);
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
