#include "core/sim/simulation_impl.h"

// One physics step: goals, the servo torques, the mobile base, and the explosion guard.

namespace scs {

using namespace sim_detail;

void Simulation::Impl::update_goals() {
  for (int i = 0; i < model.dof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (is_gripper_q[k] && gripper_command != GripperCommand::kNone) continue;
    q_goal[k] = std::clamp(q_target[i], q_lo[k], q_hi[k]);
    qd_goal[k] =
        v_limit[k] > 0.0 ? std::clamp(qd_target[i], -v_limit[k], v_limit[k]) : qd_target[i];
  }
  follow_masters();
}

void Simulation::Impl::advance_gripper_goals() {
  if (gripper_command == GripperCommand::kNone) return;
  const double end = gripper_command == GripperCommand::kOpen ? robot.gripper.open_position
                                                              : robot.gripper.closed_position;
  for (int i : gripper_q) {
    const auto k = static_cast<std::size_t>(i);
    const double goal = std::clamp(end, q_lo[k], q_hi[k]);
    const double step =
        v_limit[k] > 0.0 ? v_limit[k] * options.dt_s : std::numeric_limits<double>::infinity();
    const double dq = std::clamp(goal - q_goal[k], -step, step);
    q_goal[k] += dq;
    qd_goal[k] = q_goal[k] == goal ? 0.0 : dq / options.dt_s;
  }
  follow_masters();
}

void Simulation::Impl::follow_masters() {
  for (const MimicServo& m : mimic_servos) {
    const auto k = static_cast<std::size_t>(m.q), mk = static_cast<std::size_t>(m.master_q);
    q_goal[k] = std::clamp(m.multiplier * q_goal[mk] + m.offset, q_lo[k], q_hi[k]);
    const double velocity = m.multiplier * qd_goal[mk];
    qd_goal[k] = v_limit[k] > 0.0 ? std::clamp(velocity, -v_limit[k], v_limit[k]) : velocity;
  }
  follow_couplings(couplings, q_lo, q_hi, v_limit, &q_goal, &qd_goal);
}

void Simulation::Impl::drive_base(bool after_physics) {
  if (!base) return;
  if (!after_physics) {
    base->advance(options.dt_s, q, X_WL, [this](const std::vector<Ray>& rays, auto* hits) {
      cast_rays(rays, hits, RayCastOptions{.hit_robot = false, .ignored_links = {}});
    });
  }
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(base->q_indices()[static_cast<std::size_t>(k)]);
    const int link = bodies[static_cast<std::size_t>(q_body[i])].mb_link;
    if (after_physics) mb->setJointPos(link, base->q_next()[k]);
    mb->setJointVel(link, base->qd_next()[k]);
    q_goal[i] = mb->getJointPos(link);
    qd_goal[i] = base->qd_next()[k];
  }
}

void Simulation::Impl::apply_joint_control() {
  const std::size_t nb = bodies.size();
  for (std::size_t b = 0; b < nb; ++b) {
    const btTransform& X = bodies[b].mb_link < 0
                               ? mb->getBaseWorldTransform()
                               : mb->getLink(bodies[b].mb_link).m_cachedWorldTransform;
    c_W[b] = to_eigen(X.getOrigin());
    R_WC[b] = to_eigen(X.getBasis());
    const double m = bodies[b].mass_kg;
    comp_m[b] = m;
    comp_mc[b] = m * c_W[b];
    comp_IO[b] =
        R_WC[b] * bodies[b].inertia_C.asDiagonal() * R_WC[b].transpose() +
        m * (c_W[b].squaredNorm() * Eigen::Matrix3d::Identity() - c_W[b] * c_W[b].transpose());
  }
  if (grasped >= 0) {
    const btRigidBody& held = *objects[static_cast<std::size_t>(grasped)].body;
    const double m = held.getMass();
    const Eigen::Vector3d c = to_eigen(held.getWorldTransform().getOrigin());
    const Eigen::Matrix3d R = to_eigen(held.getWorldTransform().getBasis());
    const btVector3 inv = held.getInvInertiaDiagLocal();
    Eigen::Vector3d I_diag;
    for (int k = 0; k < 3; ++k) I_diag[k] = inv[k] > 0.0 ? 1.0 / inv[k] : 0.0;
    const auto h = static_cast<std::size_t>(hand_body);
    comp_m[h] += m;
    comp_mc[h] += m * c;
    comp_IO[h] += R * I_diag.asDiagonal() * R.transpose() +
                  m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  // Composite bodies (each subtree as one rigid body), children before parents.
  for (std::size_t b = nb - 1; b >= 1; --b) {
    const auto p = static_cast<std::size_t>(bodies[b].parent_body);
    comp_m[p] += comp_m[b];
    comp_mc[p] += comp_mc[b];
    comp_IO[p] += comp_IO[b];
  }
  const int n = model.dof;
  for (int i = 0; i < n; ++i) {
    if (q_body[static_cast<std::size_t>(i)] < 0) continue;  // welded
    const auto b = static_cast<std::size_t>(q_body[static_cast<std::size_t>(i)]);
    joint_a_W[static_cast<std::size_t>(i)] = R_WC[b] * axis_C[b];
    joint_p_W[static_cast<std::size_t>(i)] = c_W[b] + R_WC[b] * p_CJ[b];
  }
  // Velocity of a composite's COM (v) and its angular velocity (w) per unit rate of joint j.
  auto unit_motion = [&](int j, const Eigen::Vector3d& c, Eigen::Vector3d* v, Eigen::Vector3d* w) {
    const auto k = static_cast<std::size_t>(j);
    if (joint_prismatic[k]) {
      *v = joint_a_W[k];
      w->setZero();
    } else {
      *v = joint_a_W[k].cross(c - joint_p_W[k]);
      *w = joint_a_W[k];
    }
  };
  const Eigen::Vector3d& g_W = scene.gravity_W;
  for (int i = 0; i < n; ++i) {
    const auto ki = static_cast<std::size_t>(i);
    if (q_body[ki] < 0) continue;  // welded: its row of M and accel stay zero
    const auto b = static_cast<std::size_t>(q_body[ki]);
    const double m = comp_m[b];
    const Eigen::Vector3d c = comp_mc[b] / m;
    const Eigen::Matrix3d I_c =
        comp_IO[b] - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    Eigen::Vector3d vi, wi, vj, wj;
    unit_motion(i, c, &vi, &wi);
    // M_ij = m v_i.v_j + w_i' I_c w_j for j = i and every ancestor joint j of i.
    M(i, i) = m * vi.dot(vi) + wi.dot(I_c * wi);
    for (int j : ancestor_q[ki]) {
      unit_motion(j, c, &vj, &wj);
      M(i, j) = M(j, i) = m * vi.dot(vj) + wi.dot(I_c * wj);
    }
    tau_gravity[i] = joint_prismatic[ki] ? joint_a_W[ki].dot(m * g_W)
                                         : joint_a_W[ki].dot((c - joint_p_W[ki]).cross(m * g_W));
    const int link = bodies[b].mb_link;
    const double w = bandwidth[ki];
    accel[i] = w * w * (q_goal[ki] - mb->getJointPos(link)) +
               2.0 * options.damping_ratio * w * (qd_goal[ki] - mb->getJointVel(link));
  }
  tau_command.noalias() = M * accel;
  for (int i = 0; i < n; ++i) {
    const auto ki = static_cast<std::size_t>(i);
    if (q_body[ki] < 0) continue;
    const int link = bodies[static_cast<std::size_t>(q_body[ki])].mb_link;
    double tau = std::clamp(tau_command[i] - tau_gravity[i], -effort[ki], effort[ki]);
    // End stops: a stiff spring-damper beyond a joint limit, not bounded by the motor's
    // effort (it is the mechanism). Cheaper than Bullet's limit constraints.
    const double qi = mb->getJointPos(link);
    const double qdi = mb->getJointVel(link);
    const double ws = kEndStopBandwidth;
    if (qi < q_lo[ki]) {
      tau += M(i, i) * (ws * ws * (q_lo[ki] - qi) - 2.0 * ws * std::min(qdi, 0.0));
    } else if (qi > q_hi[ki]) {
      tau += M(i, i) * (ws * ws * (q_hi[ki] - qi) - 2.0 * ws * std::max(qdi, 0.0));
    }
    mb->addJointTorque(link, tau);
  }
}

void Simulation::Impl::add_event(SimEvent::Kind kind, std::string what, std::string message) {
  SimEvent e;
  e.step = step_count;
  e.kind = kind;
  e.what = std::move(what);
  e.message = std::move(message);
  (stepping ? events : pending_events).push_back(std::move(e));
}

void Simulation::Impl::step() {
  events.clear();
  events.swap(pending_events);
  stepping = true;
  if (!check_and_restore("before the step")) {
    finish_step(/*physics_ran=*/false);
    stepping = false;
    return;
  }
  if (gripper_command == GripperCommand::kOpen && grasped >= 0) release_grasp(true);

  for (ObjectBody& ob : objects) {
    if (ob.joint && ob.damping > 0.0 && ob.body->isActive()) {
      const double v = to_eigen(ob.body->getLinearVelocity()).dot(ob.axis_W);
      ob.body->applyCentralForce(to_bt(Eigen::Vector3d(-ob.damping * v * ob.axis_W)));
    }
    if (ob.has_pending_force) {
      const Eigen::Vector3d p_CO = ob.X_CO.translation();
      const btVector3 r_W = ob.body->getWorldTransform().getBasis() * to_bt(p_CO);
      ob.body->activate(true);
      ob.body->applyForce(to_bt(ob.pending_force_W), r_W);
      ob.pending_force_W.setZero();
      ob.has_pending_force = false;
    }
  }
  if (has_tau_external) {
    for (int i = 0; i < model.dof; ++i) {
      if (tau_external[i] != 0.0 && q_body[static_cast<std::size_t>(i)] >= 0) {
        mb->addJointTorque(
            bodies[static_cast<std::size_t>(q_body[static_cast<std::size_t>(i)])].mb_link,
            tau_external[i]);
      }
    }
    tau_external.setZero();
    has_tau_external = false;
  }

  advance_gripper_goals();
  drive_base(/*after_physics=*/false);
  apply_joint_control();
  // Exactly one fixed step: maxSubSteps = 0 means "advance by timeStep", no accumulator.
  world->stepSimulation(options.dt_s, 0, options.dt_s);
  drive_base(/*after_physics=*/true);
  finish_step(/*physics_ran=*/true);
  stepping = false;
}

void Simulation::Impl::finish_step(bool physics_ran) {
  ++step_count;
  if (physics_ran) {
    mb->forwardKinematics(scratch_rot, scratch_pos);
    if (check_and_restore("after the step") &&
        step_count % std::max(1, options.snapshot_interval_steps) == 0) {
      take_snapshot();
    }
  }
  read_robot_state();
  scan_contacts();
}

void Simulation::Impl::read_robot_state() {
  for (int i = 0; i < model.dof; ++i) {
    if (q_body[static_cast<std::size_t>(i)] < 0) continue;  // welded: q keeps its value
    const int link = bodies[static_cast<std::size_t>(q_body[static_cast<std::size_t>(i)])].mb_link;
    q[i] = mb->getJointPos(link);
    qd[i] = mb->getJointVel(link);
  }
  X_WL.resize(model.links.size());
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    X_WL[l] = body_pose(link_body[l]) * X_CL[l];
  }
}

Eigen::Isometry3d Simulation::Impl::body_pose(int b) const {
  const RobotBody& body = bodies[static_cast<std::size_t>(b)];
  if (body.mb_link < 0) return to_eigen(mb->getBaseWorldTransform());
  return to_eigen(mb->getLink(body.mb_link).m_cachedWorldTransform);
}

void Simulation::Impl::find_bad_state(std::string* what, std::string* message) const {
  for (int i = 0; i < model.dof; ++i) {
    if (q_body[static_cast<std::size_t>(i)] < 0) continue;
    const RobotBody& body = bodies[static_cast<std::size_t>(q_body[static_cast<std::size_t>(i)])];
    const std::string& joint = model.joints[static_cast<std::size_t>(body.joint)].name;
    const double qi = mb->getJointPos(body.mb_link);
    const double qdi = mb->getJointVel(body.mb_link);
    if (!std::isfinite(qi)) {
      *what = joint + " position";
      *message = "non-finite position of joint '" + joint + "'";
      return;
    }
    if (!std::isfinite(qdi) || std::abs(qdi) > options.max_joint_speed) {
      std::ostringstream s;
      s << "joint '" << joint << "' velocity " << qdi << " beyond " << options.max_joint_speed;
      *what = joint + " velocity";
      *message = s.str();
      return;
    }
  }
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const btRigidBody& body = *objects[o].body;
    if (body.isStaticObject()) continue;
    const std::string& name = scene.objects[o].name;
    const btTransform& X = body.getWorldTransform();
    if (!finite(X) || X.getOrigin().length() > options.max_object_distance_m) {
      *what = "object '" + name + "' position";
      *message = "object '" + name + "' has a non-finite pose or is farther than " +
                 std::to_string(options.max_object_distance_m) + " m";
      return;
    }
    const btVector3& v = body.getLinearVelocity();
    const btVector3& w = body.getAngularVelocity();
    if (!finite(v) || !finite(w) || v.length() > options.max_object_speed_m_s ||
        w.length() > kMaxObjectAngularSpeed) {
      *what = "object '" + name + "' velocity";
      *message = "object '" + name + "' has a non-finite or absurd velocity";
      return;
    }
  }
}

bool Simulation::Impl::check_and_restore(const char* when) {
  std::string what, message;
  find_bad_state(&what, &message);
  if (what.empty()) return true;
  restore_snapshot();
  add_event(
      SimEvent::Kind::kStateRestored, what,
      message + " (" + when + "); restored the state of step " + std::to_string(snapshot.step));
  return false;
}

void Simulation::Impl::take_snapshot() {
  snapshot.step = step_count;
  snapshot.q.resize(bodies.size());
  snapshot.qd.resize(bodies.size());
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    snapshot.q[b] = mb->getJointPos(bodies[b].mb_link);
    snapshot.qd[b] = mb->getJointVel(bodies[b].mb_link);
  }
  snapshot.objects.resize(objects.size());
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const btRigidBody& body = *objects[o].body;
    Snapshot::Object& s = snapshot.objects[o];
    s.X = body.getWorldTransform();
    s.v = body.getLinearVelocity();
    s.w = body.getAngularVelocity();
    s.activation = body.getActivationState();
    s.deactivation_time = body.getDeactivationTime();
  }
  snapshot.grasped = grasped;
  snapshot.grasp_pivot_A = grasp_pivot_A;
  snapshot.grasp_frame_A = grasp_frame_A;
}

void Simulation::Impl::restore_snapshot() {
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    mb->setJointPos(bodies[b].mb_link, snapshot.q[b]);
    mb->setJointVel(bodies[b].mb_link, snapshot.qd[b]);
  }
  mb->clearForcesAndTorques();
  mb->clearConstraintForces();
  mb->forwardKinematics(scratch_rot, scratch_pos);
  mb->updateCollisionObjectWorldTransforms(scratch_rot, scratch_pos);
  for (auto& collider : colliders) {
    // An overflowing AABB makes Bullet disable the object: undo that too.
    collider->forceActivationState(DISABLE_DEACTIVATION);
  }
  if (grasped != snapshot.grasped) {
    release_grasp(false);
  }
  for (std::size_t o = 0; o < objects.size(); ++o) {
    btRigidBody& body = *objects[o].body;
    const Snapshot::Object& s = snapshot.objects[o];
    body.setWorldTransform(s.X);
    body.setInterpolationWorldTransform(s.X);
    body.setLinearVelocity(s.v);
    body.setAngularVelocity(s.w);
    body.setInterpolationLinearVelocity(s.v);
    body.setInterpolationAngularVelocity(s.w);
    body.clearForces();
    body.forceActivationState(s.activation);
    body.setDeactivationTime(s.deactivation_time);
    objects[o].has_pending_force = false;
    objects[o].pending_force_W.setZero();
  }
  if (snapshot.grasped >= 0 && grasped < 0) {
    attach(snapshot.grasped, &snapshot.grasp_pivot_A, &snapshot.grasp_frame_A);
  }
  if (grasp) {
    for (int r = 0; r < grasp->getNumRows(); ++r) grasp->internalSetAppliedImpulse(r, 0.0);
  }
  tau_external.setZero();
  has_tau_external = false;
  // Cached contacts hold garbage from the bad state.
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    dispatcher->getManifoldByIndexInternal(m)->clearManifold();
  }
  for (int i = 0; i < world->getNumCollisionObjects(); ++i) {
    world->updateSingleAabb(world->getCollisionObjectArray()[i]);
  }
}

void Simulation::Impl::place_object(std::size_t o, const Eigen::Isometry3d& X_WO) {
  ObjectBody& ob = objects[o];
  const btTransform X = to_bt(X_WO * ob.X_CO.inverse());
  ob.body->setWorldTransform(X);
  ob.body->setInterpolationWorldTransform(X);
  ob.body->setLinearVelocity(btVector3(0, 0, 0));
  ob.body->setAngularVelocity(btVector3(0, 0, 0));
  ob.body->setInterpolationLinearVelocity(btVector3(0, 0, 0));
  ob.body->setInterpolationAngularVelocity(btVector3(0, 0, 0));
  ob.body->clearForces();
  if (!ob.body->isStaticObject()) ob.body->activate(true);
  world->updateSingleAabb(ob.body.get());
}

}  // namespace scs
