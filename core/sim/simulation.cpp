#include "core/common/precondition.h"
#include "core/sim/simulation_impl.h"

namespace scs {

const char* to_string(GripperCommand command) {
  switch (command) {
    case GripperCommand::kNone:
      return "none";
    case GripperCommand::kOpen:
      return "open";
    case GripperCommand::kClose:
      return "close";
  }
  return "none";
}

const char* to_string(SimEvent::Kind kind) {
  switch (kind) {
    case SimEvent::Kind::kStateRestored:
      return "state_restored";
    case SimEvent::Kind::kInputRejected:
      return "input_rejected";
    case SimEvent::Kind::kGrasped:
      return "grasped";
    case SimEvent::Kind::kReleased:
      return "released";
  }
  return "unknown";
}

using namespace sim_detail;

// ------------------------------------------------------------------------------------
// Public interface
// ------------------------------------------------------------------------------------

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;

Expected<std::unique_ptr<Simulation>> Simulation::create(const RobotModel& model,
                                                         const SimRobotConfig& robot,
                                                         const Scene& scene,
                                                         const SimOptions& options) {
  if (!(options.dt_s > 0.0) || options.solver_iterations < 1) {
    Diagnostic d;
    d.message = "simulation options: dt must be > 0 and solver_iterations >= 1";
    return d;
  }
  auto impl = std::make_unique<Impl>();
  impl->model = model;
  impl->robot = robot;
  impl->scene = scene;
  impl->options = options;
  if (Expected<void> r = impl->build_world(); !r.ok()) return r.error();
  impl->couplings = resolve_couplings(robot.couplings, model);
  if (robot.mobile_base) {
    Expected<MobileBase> base = MobileBase::create(*robot.mobile_base, model, model.source_file);
    if (!base.ok()) return base.error();
    impl->base = std::move(base.value());
  }
  if (Expected<void> r = impl->build_robot(); !r.ok()) return r.error();
  if (impl->base) {  // the base's joints are imposed, never driven by torques
    for (int i : impl->base->q_indices()) impl->effort[static_cast<std::size_t>(i)] = 0.0;
    for (std::size_t b = 0; b < impl->bodies.size(); ++b) {
      if (impl->bodies[b].first_link == impl->base->base_link())
        impl->base_body = static_cast<int>(b);
    }
  }
  if (Expected<void> r = impl->build_objects(); !r.ok()) return r.error();
  impl->read_robot_state();
  impl->take_snapshot();
  return std::unique_ptr<Simulation>(new Simulation(std::move(impl)));
}

void Simulation::step() { impl_->step(); }
std::int64_t Simulation::step_count() const { return impl_->step_count; }
double Simulation::time_s() const {
  return static_cast<double>(impl_->step_count) * impl_->options.dt_s;
}
double Simulation::dt_s() const { return impl_->options.dt_s; }

const RobotModel& Simulation::model() const { return impl_->model; }
const Eigen::VectorXd& Simulation::q() const { return impl_->q; }
const Eigen::VectorXd& Simulation::qd() const { return impl_->qd; }
const Eigen::VectorXd& Simulation::joint_targets() const { return impl_->q_target; }

void Simulation::set_joint_targets(const Eigen::VectorXd& q_target,
                                   const Eigen::VectorXd& qd_target) {
  Impl& s = *impl_;
  SCS_PRECONDITION(q_target.size() == s.model.dof && qd_target.size() == s.model.dof,
                   "joint targets have " + std::to_string(q_target.size()) + "/" +
                       std::to_string(qd_target.size()) + " entries, expected " +
                       std::to_string(s.model.dof));
  if (!q_target.allFinite() || !qd_target.allFinite()) {
    s.add_event(SimEvent::Kind::kInputRejected, "joint targets",
                "non-finite joint target ignored; keeping the previous targets");
    return;
  }
  s.q_target = q_target;
  s.qd_target = qd_target;
  s.update_goals();
}

void Simulation::set_joint_positions(const Eigen::VectorXd& q) {
  Impl& s = *impl_;
  SCS_PRECONDITION(q.size() == s.model.dof, "joint positions have " + std::to_string(q.size()) +
                                                " entries, expected " +
                                                std::to_string(s.model.dof));
  if (!q.allFinite()) {
    s.add_event(SimEvent::Kind::kInputRejected, "joint positions",
                "non-finite joint positions ignored");
    return;
  }
  // A teleported hand would yank a held object through its attachment: let go first.
  s.release_grasp(true);
  Eigen::VectorXd q_set = q;
  s.model.apply_mimic(&q_set);
  apply_couplings(s.couplings, q_set);
  if (s.base) s.base->stop();
  for (int i = 0; i < s.model.dof; ++i) {
    if (s.q_body[static_cast<std::size_t>(i)] < 0) {  // welded: stays where it is
      q_set[i] = s.q[i];
      continue;
    }
    const int link =
        s.bodies[static_cast<std::size_t>(s.q_body[static_cast<std::size_t>(i)])].mb_link;
    s.mb->setJointPos(link, q_set[i]);
    s.mb->setJointVel(link, 0.0);
  }
  s.mb->forwardKinematics(s.scratch_rot, s.scratch_pos);
  s.mb->updateCollisionObjectWorldTransforms(s.scratch_rot, s.scratch_pos);
  for (auto& c : s.colliders) s.world->updateSingleAabb(c.get());
  s.q_target = q_set;
  s.qd_target.setZero();
  s.update_goals();
  for (int i : s.gripper_q) {  // the fingers' ramp starts from where they now are
    const auto k = static_cast<std::size_t>(i);
    s.q_goal[k] = std::clamp(q[i], s.q_lo[k], s.q_hi[k]);
    s.qd_goal[k] = 0.0;
  }
  s.read_robot_state();
  s.take_snapshot();
}

void Simulation::add_joint_torque(int q_index, double tau) {
  Impl& s = *impl_;
  SCS_PRECONDITION(
      q_index >= 0 && q_index < s.model.dof,
      "joint torque for index " + std::to_string(q_index) + " of " + std::to_string(s.model.dof));
  if (!std::isfinite(tau)) {
    s.add_event(SimEvent::Kind::kInputRejected, "joint torque",
                "joint torque for index " + std::to_string(q_index) + " ignored");
    return;
  }
  s.tau_external[q_index] += tau;
  s.has_tau_external = true;
}

void Simulation::set_gripper_command(GripperCommand command) {
  Impl& s = *impl_;
  if (command == GripperCommand::kNone || command == s.gripper_command) return;
  s.gripper_command = command;
  // The fingers' ramp starts where they are: opening a hand squeezing an object lets go at
  // once, instead of first unwinding the goal that pressed them onto it.
  for (int i : s.gripper_q) {
    const auto k = static_cast<std::size_t>(i);
    s.q_goal[k] = std::clamp(s.q[i], s.q_lo[k], s.q_hi[k]);
    s.qd_goal[k] = 0.0;
  }
  s.update_goals();
}

GripperState Simulation::gripper_state() const {
  const Impl& s = *impl_;
  GripperState g;
  g.command = s.gripper_command;
  g.grasped_object = s.grasped;
  g.q.resize(static_cast<Eigen::Index>(s.gripper_q.size()));
  const double span = s.robot.gripper.open_position - s.robot.gripper.closed_position;
  double sum = 0.0;
  for (std::size_t k = 0; k < s.gripper_q.size(); ++k) {
    const double qk = s.q[s.gripper_q[k]];
    g.q[static_cast<Eigen::Index>(k)] = qk;
    sum += span != 0.0 ? std::clamp((qk - s.robot.gripper.closed_position) / span, 0.0, 1.0) : 0.0;
  }
  g.opening = s.gripper_q.empty() ? 0.0 : sum / static_cast<double>(s.gripper_q.size());
  return g;
}

int Simulation::grasped_object() const { return impl_->grasped; }

std::string Simulation::grasped_object_name() const {
  return impl_->grasped < 0 ? std::string()
                            : impl_->scene.objects[static_cast<std::size_t>(impl_->grasped)].name;
}

const std::vector<Eigen::Isometry3d>& Simulation::link_poses() const { return impl_->X_WL; }
const Eigen::Isometry3d& Simulation::link_pose(int link) const {
  return impl_->X_WL.at(static_cast<std::size_t>(link));
}
const Vector6d& Simulation::flange_wrench() const { return impl_->wrench; }
const Eigen::Vector3d& Simulation::contact_force_W() const { return impl_->contact_force_W; }
double Simulation::grip_force_N() const { return impl_->grip_force_N; }
const Simulation::Clearance& Simulation::hand_clearance() const { return impl_->clearance; }
const std::vector<BodyNear>& Simulation::body_clearance() const { return impl_->body_near; }
void Simulation::set_body_clearance_distance(double distance_m) {
  impl_->body_clearance_distance_m = std::isfinite(distance_m) ? std::max(0.0, distance_m) : 0.0;
  impl_->measure_body_clearance();
}
double Simulation::body_contact_force_N() const { return impl_->body_contact_force_N; }

const Scene& Simulation::scene() const { return impl_->scene; }
int Simulation::object_count() const { return static_cast<int>(impl_->objects.size()); }
int Simulation::object_index(const std::string& name) const {
  return impl_->scene.object_index(name);
}

Eigen::Isometry3d Simulation::object_pose(int object) const {
  const auto& ob = impl_->objects.at(static_cast<std::size_t>(object));
  return to_eigen(ob.body->getWorldTransform()) * ob.X_CO;
}

Vector6d Simulation::object_velocity(int object) const {
  const auto& ob = impl_->objects.at(static_cast<std::size_t>(object));
  Vector6d v;
  v.head<3>() = to_eigen(ob.body->getLinearVelocity());
  v.tail<3>() = to_eigen(ob.body->getAngularVelocity());
  return v;
}

double Simulation::object_joint_position(int object) const {
  const auto& ob = impl_->objects.at(static_cast<std::size_t>(object));
  if (!ob.joint) return 0.0;
  const Eigen::Vector3d p_WO = object_pose(object).translation();
  return (p_WO - ob.X_WO_initial.translation()).dot(ob.axis_W);
}

bool Simulation::object_sleeping(int object) const {
  const auto& ob = impl_->objects.at(static_cast<std::size_t>(object));
  return ob.body->getActivationState() == ISLAND_SLEEPING;
}

void Simulation::set_object_pose(int object, const Eigen::Isometry3d& X_WO) {
  Impl& s = *impl_;
  SCS_PRECONDITION(
      object >= 0 && object < object_count(),
      "object pose for index " + std::to_string(object) + " of " + std::to_string(object_count()));
  if (!X_WO.matrix().allFinite()) {
    s.add_event(SimEvent::Kind::kInputRejected, "object pose",
                "object pose for index " + std::to_string(object) + " ignored");
    return;
  }
  if (s.grasped == object) s.release_grasp(true);
  s.place_object(static_cast<std::size_t>(object), X_WO);
  s.take_snapshot();
}

void Simulation::apply_object_force(int object, const Eigen::Vector3d& f_W) {
  Impl& s = *impl_;
  SCS_PRECONDITION(
      object >= 0 && object < object_count(),
      "object force for index " + std::to_string(object) + " of " + std::to_string(object_count()));
  if (!f_W.allFinite()) {
    s.add_event(SimEvent::Kind::kInputRejected, "object force",
                "object force for index " + std::to_string(object) + " ignored");
    return;
  }
  auto& ob = s.objects[static_cast<std::size_t>(object)];
  ob.pending_force_W += f_W;
  ob.has_pending_force = true;
}

std::vector<ContactPoint> Simulation::contacts() const {
  const Impl& s = *impl_;
  std::vector<ContactPoint> out;
  auto describe = [&](const btCollisionObject* o, std::string* name, int* link, int* object) {
    if (o->getUserIndex() == kRobotBody) {
      *link = s.bodies[static_cast<std::size_t>(o->getUserIndex2())].first_link;
      *name = s.model.links[static_cast<std::size_t>(*link)].name;
    } else if (o->getUserIndex() == kObjectBody) {
      *object = o->getUserIndex2();
      *name = s.scene.objects[static_cast<std::size_t>(*object)].name;
    }
  };
  const double inv_dt = 1.0 / s.options.dt_s;
  for (int m = 0; m < s.dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = s.dispatcher->getManifoldByIndexInternal(m);
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& pt = manifold->getContactPoint(c);
      if (pt.getDistance() > s.options.grasp_contact_distance_m) continue;
      ContactPoint cp;
      describe(manifold->getBody0(), &cp.name_a, &cp.link_a, &cp.object_a);
      describe(manifold->getBody1(), &cp.name_b, &cp.link_b, &cp.object_b);
      cp.p_WA = to_eigen(pt.getPositionWorldOnA());
      cp.p_WB = to_eigen(pt.getPositionWorldOnB());
      cp.n_BA_W = to_eigen(pt.m_normalWorldOnB);
      cp.distance_m = pt.getDistance();
      cp.normal_force_N = pt.m_appliedImpulse * inv_dt;
      out.push_back(std::move(cp));
    }
  }
  return out;
}

void Simulation::Impl::cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>* hits,
                                 const RayCastOptions& ray_options) const {
  const Impl& s = *this;
  std::vector<char> ignored(s.bodies.size(), 0);
  for (int l : ray_options.ignored_links) {
    if (l < 0 || static_cast<std::size_t>(l) >= s.link_body.size()) continue;
    const int b = s.link_body[static_cast<std::size_t>(l)];
    if (b >= 0) ignored[static_cast<std::size_t>(b)] = 1;
  }
  std::vector<sim_detail::RayTarget> targets;
  const btCollisionObjectArray& colliding = s.world->getCollisionObjectArray();
  targets.reserve(static_cast<std::size_t>(colliding.size()));
  for (int i = 0; i < colliding.size(); ++i) {
    const btCollisionObject* o = colliding[i];
    const auto index = static_cast<std::size_t>(o->getUserIndex2());
    if (o->getUserIndex() == kRobotBody) {
      if (!ray_options.hit_robot || (index < ignored.size() && ignored[index] != 0)) continue;
      targets.push_back({o, s.bodies[index].first_link, -1});
    } else if (o->getUserIndex() == kObjectBody) {
      targets.push_back({o, -1, static_cast<int>(index)});
    }
  }
  sim_detail::cast_rays(targets, rays, hits);
}

void Simulation::ray_cast(const std::vector<Ray>& rays, std::vector<RayHit>* hits,
                          const RayCastOptions& options) const {
  impl_->cast_rays(rays, hits, options);
}

void Simulation::set_base_velocity(const BaseVelocity& u_B) {
  Impl& s = *impl_;
  if (!s.base) return;
  if (!std::isfinite(u_B.v_x_mps) || !std::isfinite(u_B.v_y_mps) ||
      !std::isfinite(u_B.omega_radps)) {
    s.add_event(SimEvent::Kind::kInputRejected, "base velocity",
                "non-finite base velocity ignored");
    return;
  }
  if (s.base_pushes_into_scene(u_B)) {  // the bumper: stop at once, not brake into it
    s.base->stop();
    s.base->set_command({});
    return;
  }
  s.base->set_command(u_B);
}
const MobileBase* Simulation::mobile_base() const { return impl_->base ? &*impl_->base : nullptr; }

const std::vector<SimEvent>& Simulation::events() const { return impl_->events; }
std::int64_t Simulation::last_good_snapshot_step() const { return impl_->snapshot.step; }

void Simulation::inject_fault_for_testing(SimFault fault) {
  Impl& s = *impl_;
  switch (fault) {
    case SimFault::kNanJointPosition:
      if (s.bodies.size() > 1) {
        s.mb->setJointPos(s.bodies[1].mb_link, std::numeric_limits<double>::quiet_NaN());
      }
      break;
    case SimFault::kNanObjectPose:
      for (auto& ob : s.objects) {
        if (ob.body->isStaticObject()) continue;
        btTransform X = ob.body->getWorldTransform();
        X.setOrigin(btVector3(std::numeric_limits<double>::quiet_NaN(), 0, 0));
        ob.body->setWorldTransform(X);
        break;
      }
      break;
    case SimFault::kHugeJointTorque:
      if (s.model.dof > 0) add_joint_torque(0, 1e9);
      break;
  }
}

}  // namespace scs
