#include "core/sim/simulation_impl.h"

// Contact bookkeeping after a step: the base's bumper, finger touches, the grasp, clearance.

namespace scs {

using namespace sim_detail;

namespace {

// What the solver's last step pushed on a manifold's body 0 at one point: the normal and
// both friction impulses (N s).
btVector3 impulse_on_body0(const btManifoldPoint& pt) {
  return pt.m_normalWorldOnB * pt.m_appliedImpulse +
         pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
         pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
}

// Whether the two objects' bounding boxes are less than `distance_m` apart on every axis
// (a cheap test before GJK).
bool boxes_within(const btCollisionObject& a, const btCollisionObject& b, double distance_m) {
  btVector3 alo, ahi, blo, bhi;
  a.getCollisionShape()->getAabb(a.getWorldTransform(), alo, ahi);
  b.getCollisionShape()->getAabb(b.getWorldTransform(), blo, bhi);
  for (int k = 0; k < 3; ++k) {
    if (std::max(blo[k] - ahi[k], alo[k] - bhi[k]) >= distance_m) return false;
  }
  return true;
}

}  // namespace

void Simulation::Impl::note_base_touch(const btPersistentManifold& manifold, const RobotBody* ra,
                                       const RobotBody* rb, bool a_robot, bool b_robot) {
  const RobotBody* base_b = &bodies[static_cast<std::size_t>(base_body)];
  const bool a_base = ra == base_b, b_base = rb == base_b;
  if (a_base == b_base || (a_base ? b_robot : a_robot)) return;  // the scene only
  for (int c = 0; c < manifold.getNumContacts(); ++c) {
    const btManifoldPoint& pt = manifold.getContactPoint(c);
    if (pt.getDistance() > kBaseTouchDistance_m) continue;
    const Eigen::Vector3d n_W = to_eigen(pt.m_normalWorldOnB);  // B towards A
    base_touches.push_back({to_eigen(a_base ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB()),
                            a_base ? n_W : Eigen::Vector3d(-n_W)});
  }
}

[[nodiscard]] bool Simulation::Impl::base_pushes_into_scene(const BaseVelocity& u_B) const {
  if (base_touches.empty() || u_B.is_zero()) return false;
  const Eigen::Isometry3d& X_WB = X_WL[static_cast<std::size_t>(base->base_link())];
  const Eigen::Vector3d v_W = X_WB.linear() * Eigen::Vector3d(u_B.v_x_mps, u_B.v_y_mps, 0.0);
  const Eigen::Vector3d w_W = u_B.omega_radps * X_WB.linear().col(2);  // yaw about B's z
  for (const BaseTouch& t : base_touches) {
    const Eigen::Vector3d v_p = v_W + w_W.cross(t.p_W - X_WB.translation());
    if (v_p.dot(t.n_W) < -1e-9) return true;
  }
  return false;
}

void Simulation::Impl::scan_contacts() {
  base_touches.clear();
  const bool want_grasp =
      gripper_command == GripperCommand::kClose && grasped < 0 && finger_count >= 2;
  if (want_grasp) std::fill(finger_touch.begin(), finger_touch.end(), 0u);
  const Eigen::Isometry3d& X_WF = X_WL[static_cast<std::size_t>(flange_link)];
  const Eigen::Vector3d p_WF = X_WF.translation();
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero(), tau_W = Eigen::Vector3d::Zero();
  contact_force_W.setZero();
  body_force_W.assign(bodies.size(), Eigen::Vector3d::Zero());
  grip_force_N = 0.0;
  clearance.count = 0;
  const double inv_dt = 1.0 / options.dt_s;

  const int n = dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool a_robot = a->getUserIndex() == kRobotBody;
    const bool b_robot = b->getUserIndex() == kRobotBody;
    const RobotBody* ra = a_robot ? &bodies[static_cast<std::size_t>(a->getUserIndex2())] : nullptr;
    const RobotBody* rb = b_robot ? &bodies[static_cast<std::size_t>(b->getUserIndex2())] : nullptr;
    const bool a_hand = ra != nullptr && ra->in_hand;
    const bool b_hand = rb != nullptr && rb->in_hand;
    const int contacts = manifold->getNumContacts();
    if (base_body >= 0) note_base_touch(*manifold, ra, rb, a_robot, b_robot);
    add_body_force(*manifold, ra, rb);

    // The hand and what it holds are one body for the surroundings. Checked before the
    // robot-only filter below: a held bottle touching the cabinet is an object-object
    // manifold, and it is exactly the collision a user must not miss.
    const bool a_held = a->getUserIndex() == kObjectBody && a->getUserIndex2() == grasped;
    const bool b_held = b->getUserIndex() == kObjectBody && b->getUserIndex2() == grasped;
    if ((a_hand && b_held) || (a_held && b_hand)) {
      for (int c = 0; c < contacts; ++c) {
        grip_force_N += inv_dt * manifold->getContactPoint(c).m_appliedImpulse;
      }
    }
    if ((a_hand || a_held) != (b_hand || b_held)) {
      const double sign = (a_hand || a_held) ? 1.0 : -1.0;
      int nearest = -1;
      for (int c = 0; c < contacts; ++c) {
        if (nearest < 0 || manifold->getContactPoint(c).getDistance() <
                               manifold->getContactPoint(nearest).getDistance()) {
          nearest = c;
        }
      }
      if (nearest >= 0) {
        const btManifoldPoint& pt = manifold->getContactPoint(nearest);
        const btVector3& p_hand =
            (a_hand || a_held) ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
        const btCollisionObject* other = (a_hand || a_held) ? b : a;
        const RobotBody* hand_side = (a_hand || a_held) ? ra : rb;
        add_clearance(pt.getDistance(), sign * to_eigen(pt.m_normalWorldOnB),  // B to A
                      to_eigen(p_hand),
                      other->getUserIndex() == kObjectBody ? other->getUserIndex2() : -1,
                      hand_side != nullptr && hand_side->finger);
      }
      for (int c = 0; c < contacts; ++c) {
        const btManifoldPoint& pt = manifold->getContactPoint(c);
        const btVector3 impulse_on_a = impulse_on_body0(pt);
        contact_force_W += sign * inv_dt * to_eigen(impulse_on_a);
      }
    }
    if (!a_robot && !b_robot) continue;

    if (want_grasp) {
      const RobotBody* finger = (ra && ra->finger) ? ra : ((rb && rb->finger) ? rb : nullptr);
      const btCollisionObject* other = finger == ra ? b : a;
      if (finger != nullptr && other->getUserIndex() == kObjectBody) {
        const auto o = static_cast<std::size_t>(other->getUserIndex2());
        const SceneObject& so = scene.objects[o];
        if (so.graspable && !so.is_static()) {
          for (int c = 0; c < contacts; ++c) {
            if (manifold->getContactPoint(c).getDistance() <= options.grasp_contact_distance_m) {
              const auto bit = static_cast<std::size_t>(finger - bodies.data()) % 32;
              finger_touch[o] |= (1u << bit);
              break;
            }
          }
        }
      }
    }

    if (a_hand == b_hand) continue;  // internal to the hand, or not touching it
    for (int c = 0; c < contacts; ++c) {
      const btManifoldPoint& pt = manifold->getContactPoint(c);
      const btVector3 impulse_on_a = impulse_on_body0(pt);
      Eigen::Vector3d f = to_eigen(impulse_on_a) * inv_dt;
      Eigen::Vector3d p = to_eigen(pt.getPositionWorldOnA());
      if (b_hand) {
        f = -f;
        p = to_eigen(pt.getPositionWorldOnB());
      }
      f_W += f;
      tau_W += (p - p_WF).cross(f);
    }
  }
  if (grasp) {
    // The attachment's impulses act on the hand at the pivot (rows: world x, y, z,
    // then the three axes of the hand-side frame).
    const btVector3 pivot_W =
        mb->localPosToWorld(bodies[static_cast<std::size_t>(hand_body)].mb_link, grasp_pivot_A);
    const btMatrix3x3 frame_W =
        mb->localFrameToWorld(bodies[static_cast<std::size_t>(hand_body)].mb_link, grasp_frame_A);
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r) f[r] = grasp->getAppliedImpulse(r) * inv_dt;
    for (int r = 0; r < 3; ++r)
      t += to_eigen(frame_W.getColumn(r)) * grasp->getAppliedImpulse(3 + r) * inv_dt;
    f_W += f;
    tau_W += (to_eigen(pivot_W) - p_WF).cross(f) + t;
  }
  add_exact_clearance();
  body_contact_force_N = 0.0;
  for (const Eigen::Vector3d& f : body_force_W)
    body_contact_force_N = std::max(body_contact_force_N, f.norm());
  measure_body_clearance();
  const Eigen::Matrix3d R_FW = X_WF.linear().transpose();
  wrench.head<3>() = R_FW * f_W;
  wrench.tail<3>() = R_FW * tau_W;

  if (want_grasp) {
    for (std::size_t o = 0; o < finger_touch.size(); ++o) {
      if (std::popcount(finger_touch[o]) >= 2) {
        attach(static_cast<int>(o));
        break;
      }
    }
  }
}

void Simulation::Impl::add_exact_clearance() {
  const auto gap_to_objects = [&](const btCollisionObject& hand, bool finger) {
    for (std::size_t o = 0; o < objects.size(); ++o) {
      if (static_cast<int>(o) == grasped) continue;
      const btCollisionObject& other = *objects[o].body;
      if (!boxes_within(hand, other, gContactBreakingThreshold)) continue;
      Gap gap;
      closest(*hand.getCollisionShape(), hand.getWorldTransform(), *other.getCollisionShape(),
              other.getWorldTransform(), &gap);
      if (gap.distance_m > 0.0 && gap.distance_m < gContactBreakingThreshold) {
        add_clearance(gap.distance_m, gap.n_W, gap.p_W, static_cast<int>(o), finger);
      }
    }
  };
  for (const RobotBody& body : bodies) {
    if (body.in_hand && body.collider != nullptr) gap_to_objects(*body.collider, body.finger);
  }
  if (grasped >= 0) gap_to_objects(*objects[static_cast<std::size_t>(grasped)].body, false);
}

void Simulation::Impl::add_body_force(const btPersistentManifold& manifold, const RobotBody* ra,
                                      const RobotBody* rb) {
  // One robot body outside the hand against a scene object other than the held one.
  const auto scene_side = [&](const btCollisionObject* o) {
    return o->getUserIndex() == kObjectBody && o->getUserIndex2() != grasped;
  };
  const RobotBody* body = nullptr;
  double sign = 1.0;  // the impulse below acts on body 0
  if (ra != nullptr && !ra->in_hand && scene_side(manifold.getBody1())) {
    body = ra;
  } else if (rb != nullptr && !rb->in_hand && scene_side(manifold.getBody0())) {
    body = rb;
    sign = -1.0;
  }
  if (body == nullptr) return;
  Eigen::Vector3d& f_W = body_force_W[static_cast<std::size_t>(body - bodies.data())];
  for (int c = 0; c < manifold.getNumContacts(); ++c) {
    const btManifoldPoint& pt = manifold.getContactPoint(c);
    const btVector3 impulse_on_a = impulse_on_body0(pt);
    f_W += sign / options.dt_s * to_eigen(impulse_on_a);
  }
}

void Simulation::Impl::measure_body_clearance() {
  body_near.clear();
  const double reach_m = body_clearance_distance_m;
  if (reach_m <= 0.0) return;
  for (const RobotBody& body : bodies) {
    if (body.in_hand || body.collider == nullptr) continue;
    for (std::size_t o = 0; o < objects.size(); ++o) {
      if (static_cast<int>(o) == grasped) continue;
      const btCollisionObject& other = *objects[o].body;
      if (!boxes_within(*body.collider, other, reach_m)) continue;
      Gap gap;
      closest(*body.collider->getCollisionShape(), body.collider->getWorldTransform(),
              *other.getCollisionShape(), other.getWorldTransform(), &gap);
      if (gap.distance_m < reach_m) {
        body_near.push_back(
            {body.first_link, static_cast<int>(o), gap.distance_m, gap.n_W, gap.p_W});
      }
    }
  }
}

void Simulation::Impl::closest(const btCollisionShape& a, const btTransform& X_WA,
                               const btCollisionShape& b, const btTransform& X_WB, Gap* gap) {
  if (a.isCompound()) {
    const auto& c = static_cast<const btCompoundShape&>(a);
    for (int i = 0; i < c.getNumChildShapes(); ++i) {
      closest(*c.getChildShape(i), X_WA * c.getChildTransform(i), b, X_WB, gap);
    }
    return;
  }
  if (b.isCompound()) {
    const auto& c = static_cast<const btCompoundShape&>(b);
    for (int i = 0; i < c.getNumChildShapes(); ++i) {
      closest(a, X_WA, *c.getChildShape(i), X_WB * c.getChildTransform(i), gap);
    }
    return;
  }
  if (!a.isConvex() || !b.isConvex()) return;
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(static_cast<const btConvexShape*>(&a),
                        static_cast<const btConvexShape*>(&b), &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = X_WA;
  input.m_transformB = X_WB;
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  if (!out.m_hasResult || !(out.m_distance < gap->distance_m)) return;
  gap->distance_m = out.m_distance;
  gap->n_W = to_eigen(out.m_normalOnBInWorld);
  gap->p_W = to_eigen(out.m_pointInWorld + out.m_normalOnBInWorld * out.m_distance);
}

void Simulation::Impl::add_clearance(double distance_m, const Eigen::Vector3d& n_W,
                                     const Eigen::Vector3d& p_W, int object, bool finger) {
  auto& pts = clearance.points;
  int i = std::min(clearance.count, Simulation::kClearancePoints - 1);
  if (clearance.count == Simulation::kClearancePoints &&
      distance_m >= pts[static_cast<std::size_t>(i)].distance_m) {
    return;
  }
  for (; i > 0 && pts[static_cast<std::size_t>(i - 1)].distance_m > distance_m; --i) {
    pts[static_cast<std::size_t>(i)] = pts[static_cast<std::size_t>(i - 1)];
  }
  pts[static_cast<std::size_t>(i)] = {distance_m, n_W, p_W, object, finger};
  clearance.count = std::min(clearance.count + 1, Simulation::kClearancePoints);
}

void Simulation::Impl::attach(int object, const btVector3* pivot_A, const btMatrix3x3* frame_A) {
  ObjectBody& ob = objects[static_cast<std::size_t>(object)];
  const int hand_link = bodies[static_cast<std::size_t>(hand_body)].mb_link;
  const btTransform X_WH =
      hand_link < 0 ? mb->getBaseWorldTransform() : mb->getLink(hand_link).m_cachedWorldTransform;
  const btTransform& X_WC = ob.body->getWorldTransform();
  // Hold the object where it is now, relative to the hand (no snapping).
  grasp_pivot_A = pivot_A ? *pivot_A : X_WH.inverse() * X_WC.getOrigin();
  grasp_frame_A = frame_A ? *frame_A : X_WH.getBasis().transpose() * X_WC.getBasis();
  grasp = std::make_unique<btMultiBodyFixedConstraint>(mb.get(), hand_link, ob.body.get(),
                                                       grasp_pivot_A, btVector3(0, 0, 0),
                                                       grasp_frame_A, btMatrix3x3::getIdentity());
  grasp->setMaxAppliedImpulse(options.grasp_max_force_N * options.dt_s);
  world->addMultiBodyConstraint(grasp.get());
  ob.body->forceActivationState(DISABLE_DEACTIVATION);
  grasped = object;
  if (pivot_A == nullptr) {
    const std::string& name = scene.objects[static_cast<std::size_t>(object)].name;
    add_event(SimEvent::Kind::kGrasped, name, "grasped '" + name + "'");
  }
}

void Simulation::Impl::release_grasp(bool report) {
  if (!grasp) return;
  world->removeMultiBodyConstraint(grasp.get());
  grasp.reset();
  ObjectBody& ob = objects[static_cast<std::size_t>(grasped)];
  ob.body->forceActivationState(ACTIVE_TAG);
  ob.body->activate(true);
  if (report) {
    const std::string& name = scene.objects[static_cast<std::size_t>(grasped)].name;
    add_event(SimEvent::Kind::kReleased, name, "released '" + name + "'");
  }
  grasped = -1;
}

}  // namespace scs
