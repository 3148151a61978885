#include "core/sim/simulation_impl.h"

// Construction: the Bullet world, the robot multibody, its servos and the scene objects.

namespace scs {

using namespace sim_detail;

Diagnostic Simulation::Impl::error(const std::string& file, const std::string& message) {
  Diagnostic d;
  d.file = file;
  d.message = message;
  return d;
}

Expected<btCollisionShape*> Simulation::Impl::make_shape(const Geometry& g,
                                                         const std::string& owner,
                                                         const Eigen::Isometry3d* X_FG) {
  std::unique_ptr<btCollisionShape> shape;
  switch (g.type) {
    case Geometry::Type::kBox: {
      const Eigen::Vector3d h = 0.5 * g.box_size_m;
      if (!(h.minCoeff() > 0.0)) return error(owner, "box with a non-positive size");
      auto box = std::make_unique<btBoxShape>(to_bt(h));
      // Bullet's default 4 cm margin exceeds small boxes; the margin lies inside a box.
      box->setMargin(std::min(0.002, 0.25 * h.minCoeff()));
      shape = std::move(box);
      break;
    }
    case Geometry::Type::kCylinder: {
      if (!(g.radius_m > 0.0 && g.length_m > 0.0)) {
        return error(owner, "cylinder with a non-positive radius or length");
      }
      auto cyl =
          std::make_unique<btCylinderShapeZ>(btVector3(g.radius_m, g.radius_m, 0.5 * g.length_m));
      cyl->setMargin(std::min(0.002, 0.25 * std::min(g.radius_m, 0.5 * g.length_m)));
      shape = std::move(cyl);
      break;
    }
    case Geometry::Type::kSphere:
      if (!(g.radius_m > 0.0)) return error(owner, "sphere with a non-positive radius");
      shape = std::make_unique<btSphereShape>(g.radius_m);
      break;
    case Geometry::Type::kMesh: {
      const std::string& path = g.mesh_path.empty() ? g.mesh_uri : g.mesh_path;
      Expected<std::vector<Eigen::Vector3d>> points = convex_hull_points(path, g.mesh_scale);
      if (!points.ok()) return points.error();
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3d& p : points.value()) {
        hull->addPoint(to_bt(X_FG ? Eigen::Vector3d(*X_FG * p) : p), false);
      }
      hull->recalcLocalAabb();
      hull->setMargin(kHullMargin_m);
      shape = std::move(hull);
      break;
    }
  }
  shapes.push_back(std::move(shape));
  return shapes.back().get();
}

Expected<btCollisionShape*> Simulation::Impl::make_compound(
    const std::vector<std::pair<const Geometry*, Eigen::Isometry3d>>& parts,
    const std::string& owner) {
  if (parts.size() == 1 && parts[0].second.isApprox(Eigen::Isometry3d::Identity(), 0.0)) {
    return make_shape(*parts[0].first, owner);
  }
  // A lone mesh needs no compound: move its vertices instead (cheaper contact queries).
  if (parts.size() == 1 && parts[0].first->type == Geometry::Type::kMesh) {
    return make_shape(*parts[0].first, owner, &parts[0].second);
  }
  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/parts.size() > 8);
  for (const auto& [geometry, X_FG] : parts) {
    Expected<btCollisionShape*> child = make_shape(*geometry, owner);
    if (!child.ok()) return child.error();
    compound->addChildShape(to_bt(X_FG), child.value());
  }
  shapes.push_back(std::move(compound));
  return shapes.back().get();
}

Expected<void> Simulation::Impl::build_world() {
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  world = std::make_unique<World>(dispatcher.get(), broadphase.get(), solver.get(),
                                  collision_config.get());
  world->setGravity(to_bt(scene.gravity_W));
  world->getSolverInfo().m_numIterations = options.solver_iterations;
  filter.robot_pairs = &robot_pairs;
  world->getPairCache()->setOverlapFilterCallback(&filter);
  // Only moving things need new bounding boxes each step (sleeping objects cost nothing).
  world->setForceUpdateAllAabbs(false);
  return {};
}

Expected<void> Simulation::Impl::build_robot() {
  if (model.links.empty()) return error(model.source_file, "robot model has no links");
  if (Expected<void> r = group_links_into_bodies(); !r.ok()) return r;
  compute_body_inertias();
  if (Expected<void> r = create_multibody(); !r.ok()) return r;
  if (Expected<void> r = assign_robot_roles(); !r.ok()) return r;
  choose_self_collision_pairs();
  set_initial_configuration();
  if (Expected<void> r = create_robot_colliders(); !r.ok()) return r;
  set_up_servos();
  return {};
}

Expected<void> Simulation::Impl::find_welded_joints() {
  welded_joint.assign(model.joints.size(), 0);
  for (const std::string& name : robot.welded_joints) {
    const int j = model.joint_index(name);
    if (j < 0 || model.joints[static_cast<std::size_t>(j)].q_index < 0) {
      return error(model.source_file, "welded joint '" + name + "' is not a movable joint");
    }
    welded_joint[static_cast<std::size_t>(j)] = 1;
    const int i = model.joints[static_cast<std::size_t>(j)].q_index;
    if (base && std::find(base->q_indices().begin(), base->q_indices().end(), i) !=
                    base->q_indices().end()) {
      return error(model.source_file, "welded joint '" + name + "' is a mobile base joint");
    }
  }
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const auto& mimic = model.joints[j].mimic;
    if (mimic && welded_joint[static_cast<std::size_t>(mimic->master_joint)]) welded_joint[j] = 1;
  }
  q = initial_q();
  return {};
}

Eigen::Isometry3d Simulation::Impl::joint_motion(const Joint& joint) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double qi = q[joint.q_index];
  if (joint.type == JointType::kPrismatic) {
    X.translation() = qi * joint.axis_J.normalized();
  } else {
    X.linear() = Eigen::AngleAxisd(qi, joint.axis_J.normalized()).toRotationMatrix();
  }
  return X;
}

Expected<void> Simulation::Impl::group_links_into_bodies() {
  const std::string& file = model.source_file;
  if (Expected<void> r = find_welded_joints(); !r.ok()) return r;
  const int n_links = static_cast<int>(model.links.size());
  link_body.assign(static_cast<std::size_t>(n_links), -1);
  X_BL.assign(static_cast<std::size_t>(n_links), Eigen::Isometry3d::Identity());
  bodies.clear();
  bodies.push_back(RobotBody{});
  bodies[0].first_link = 0;
  bodies[0].links.emplace_back(0, Eigen::Isometry3d::Identity());
  link_body[0] = 0;
  for (int l = 1; l < n_links; ++l) {
    const Link& link = model.links[static_cast<std::size_t>(l)];
    if (link.parent_joint < 0) return error(file, "link '" + link.name + "' has no parent joint");
    const Joint& joint = model.joints[static_cast<std::size_t>(link.parent_joint)];
    const int parent_body = link_body[static_cast<std::size_t>(joint.parent_link)];
    if (parent_body < 0) return error(file, "links are not ordered parents first");
    if (joint.type == JointType::kFixed) {
      link_body[static_cast<std::size_t>(l)] = parent_body;
      X_BL[static_cast<std::size_t>(l)] =
          X_BL[static_cast<std::size_t>(joint.parent_link)] * joint.X_PJ;
    } else if (welded_joint[static_cast<std::size_t>(link.parent_joint)]) {
      link_body[static_cast<std::size_t>(l)] = parent_body;
      X_BL[static_cast<std::size_t>(l)] =
          X_BL[static_cast<std::size_t>(joint.parent_link)] * joint.X_PJ * joint_motion(joint);
    } else {
      RobotBody b;
      b.first_link = l;
      b.parent_body = parent_body;
      b.joint = link.parent_joint;
      b.q_index = joint.q_index;
      b.mb_link = static_cast<int>(bodies.size()) - 1;
      link_body[static_cast<std::size_t>(l)] = static_cast<int>(bodies.size());
      bodies.push_back(std::move(b));
    }
    bodies[static_cast<std::size_t>(link_body[static_cast<std::size_t>(l)])].links.emplace_back(
        l, X_BL[static_cast<std::size_t>(l)]);
  }
  return {};
}

void Simulation::Impl::compute_body_inertias() {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    RobotBody& body = bodies[b];
    double m = 0.0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& [l, X_BLl] : body.links) {
      const auto& inertial = model.links[static_cast<std::size_t>(l)].inertial;
      if (!inertial || !(inertial->mass_kg > 0.0)) continue;
      m += inertial->mass_kg;
      c += inertial->mass_kg * (X_BLl * inertial->X_LC).translation();
    }
    if (m > 0.0) c /= m;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const auto& [l, X_BLl] : body.links) {
      const auto& inertial = model.links[static_cast<std::size_t>(l)].inertial;
      if (!inertial || !(inertial->mass_kg > 0.0)) continue;
      const Eigen::Isometry3d X_BCl = X_BLl * inertial->X_LC;
      const Eigen::Matrix3d R = X_BCl.linear();
      const Eigen::Vector3d d = X_BCl.translation() - c;
      I += R * inertial->I_C * R.transpose() +
           inertial->mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    body.mass_kg = std::max(m, kMinBodyMass_kg);
    if (b == 0) {
      body.X_BC = Eigen::Isometry3d::Identity();  // the fixed base never moves: keep B
      body.inertia_C = Eigen::Vector3d::Constant(kMinInertia_kg_m2);
      continue;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (I + I.transpose()));
    Eigen::Matrix3d R_BC = eig.eigenvectors();
    if (R_BC.determinant() < 0.0) R_BC.col(2) = -R_BC.col(2);
    body.X_BC = Eigen::Isometry3d::Identity();
    body.X_BC.linear() = R_BC;
    body.X_BC.translation() = c;
    body.inertia_C = eig.eigenvalues().cwiseMax(kMinInertia_kg_m2);
  }
  X_CL.assign(model.links.size(), Eigen::Isometry3d::Identity());
  for (const RobotBody& body : bodies) {
    for (const auto& [l, X_BLl] : body.links) {
      X_CL[static_cast<std::size_t>(l)] = body.X_BC.inverse() * X_BLl;
    }
  }
}

Expected<void> Simulation::Impl::create_multibody() {
  const std::string& file = model.source_file;
  const int n_mb_links = static_cast<int>(bodies.size()) - 1;
  mb = std::make_unique<btMultiBody>(n_mb_links, bodies[0].mass_kg, to_bt(bodies[0].inertia_C),
                                     /*fixedBase=*/true, /*canSleep=*/false);
  mb->setBaseWorldTransform(to_bt(robot.X_WB * bodies[0].X_BC));
  p_CJ.assign(bodies.size(), Eigen::Vector3d::Zero());
  axis_C.assign(bodies.size(), Eigen::Vector3d::UnitZ());
  c_W.resize(bodies.size());
  R_WC.resize(bodies.size());
  comp_mc.resize(bodies.size());
  comp_IO.resize(bodies.size());
  comp_m.resize(bodies.size());
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    const RobotBody& body = bodies[b];
    const Joint& joint = model.joints[static_cast<std::size_t>(body.joint)];
    const RobotBody& parent = bodies[static_cast<std::size_t>(body.parent_body)];
    const Eigen::Isometry3d X_BpLp =
        X_BL[static_cast<std::size_t>(joint.parent_link)];  // parent link in parent body
    const Eigen::Isometry3d X_CpJ = parent.X_BC.inverse() * X_BpLp * joint.X_PJ;
    const Eigen::Isometry3d X_CJ = body.X_BC.inverse();  // child link frame = joint frame
    const Eigen::Matrix3d R_CCp = X_CJ.linear() * X_CpJ.linear().transpose();
    const Eigen::Vector3d axis_C_j = X_CJ.linear() * joint.axis_J.normalized();
    p_CJ[b] = X_CJ.translation();
    axis_C[b] = axis_C_j;
    const btQuaternion rot_parent_to_this = to_bt_quaternion(R_CCp);
    const btVector3 parent_com_to_pivot = to_bt(Eigen::Vector3d(X_CpJ.translation()));
    const btVector3 pivot_to_com = to_bt(Eigen::Vector3d(-X_CJ.translation()));
    if (joint.type == JointType::kPrismatic) {
      mb->setupPrismatic(body.mb_link, body.mass_kg, to_bt(body.inertia_C), parent.mb_link,
                         rot_parent_to_this, to_bt(axis_C_j), parent_com_to_pivot, pivot_to_com,
                         /*disableParentCollision=*/true);
    } else {
      mb->setupRevolute(body.mb_link, body.mass_kg, to_bt(body.inertia_C), parent.mb_link,
                        rot_parent_to_this, to_bt(axis_C_j), parent_com_to_pivot, pivot_to_com,
                        /*disableParentCollision=*/true);
    }
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setUseGyroTerm(true);
  // Let the guard, not a silent clamp, see runaway velocities.
  mb->setMaxCoordinateVelocity(10.0 * options.max_joint_speed);
  mb->setHasSelfCollision(options.self_collision);
  world->addMultiBody(mb.get());

  q_body.assign(static_cast<std::size_t>(model.dof), -1);
  q_joint.assign(static_cast<std::size_t>(model.dof), -1);
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const int i = model.joints[j].q_index;
    if (i >= 0 && i < model.dof) q_joint[static_cast<std::size_t>(i)] = static_cast<int>(j);
  }
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    if (bodies[b].q_index >= 0 && bodies[b].q_index < model.dof) {
      q_body[static_cast<std::size_t>(bodies[b].q_index)] = static_cast<int>(b);
    }
  }
  for (int i = 0; i < model.dof; ++i) {
    const int j = q_joint[static_cast<std::size_t>(i)];
    if (j >= 0 && welded_joint[static_cast<std::size_t>(j)]) continue;
    if (q_body[static_cast<std::size_t>(i)] < 0) {
      return error(file, "configuration index " + std::to_string(i) + " has no movable joint");
    }
  }
  return {};
}

Expected<void> Simulation::Impl::assign_robot_roles() {
  const std::string& file = model.source_file;
  flange_link = 0;
  if (!robot.flange_link.empty()) {
    flange_link = model.link_index(robot.flange_link);
    if (flange_link < 0) return error(file, "flange link '" + robot.flange_link + "' not found");
  }
  const int flange_body = link_body[static_cast<std::size_t>(flange_link)];
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (int a = static_cast<int>(b); a >= 0; a = bodies[static_cast<std::size_t>(a)].parent_body) {
      if (a == flange_body) bodies[b].in_hand = true;
    }
  }
  hand_body = flange_body;
  for (const std::string& name : robot.gripper.joints) {
    const int j = model.joint_index(name);
    if (j < 0) return error(file, "gripper joint '" + name + "' not found");
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    if (joint.q_index < 0) return error(file, "gripper joint '" + name + "' is not movable");
    gripper_q.push_back(joint.q_index);
    if (gripper_q.size() == 1) hand_body = link_body[static_cast<std::size_t>(joint.parent_link)];
  }
  for (const std::string& name : robot.gripper.finger_links) {
    const int l = model.link_index(name);
    if (l < 0) return error(file, "finger link '" + name + "' not found");
    RobotBody& body = bodies[static_cast<std::size_t>(link_body[static_cast<std::size_t>(l)])];
    if (!body.finger) ++finger_count;
    body.finger = true;
  }
  return {};
}

void Simulation::Impl::choose_self_collision_pairs() {
  std::vector<int> depth(bodies.size(), 0);
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    depth[b] = depth[static_cast<std::size_t>(bodies[b].parent_body)] + 1;
  }
  auto joints_between = [&](int a, int b) {
    int hops = 0;
    while (a != b) {
      if (depth[static_cast<std::size_t>(a)] >= depth[static_cast<std::size_t>(b)]) {
        a = bodies[static_cast<std::size_t>(a)].parent_body;
      } else {
        b = bodies[static_cast<std::size_t>(b)].parent_body;
      }
      ++hops;
    }
    return hops;
  };
  robot_pairs.assign(bodies.size(), std::vector<char>(bodies.size(), 0));
  for (std::size_t a = 0; a < bodies.size(); ++a) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const bool near = joints_between(static_cast<int>(a), static_cast<int>(b)) <=
                        options.self_collision_min_joints_apart - 1;
      const bool fingers = bodies[a].finger && bodies[b].finger;
      robot_pairs[a][b] = options.self_collision && !near && !fingers ? 1 : 0;
    }
  }
}

Eigen::VectorXd Simulation::Impl::initial_q() const {
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof);
  if (robot.q_initial.size() == model.dof) q0 = robot.q_initial;
  model.apply_mimic(&q0);
  apply_couplings(couplings, q0);
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  for (int i = 0; i < model.dof; ++i) {
    if (!std::isfinite(q0[i])) q0[i] = 0.0;
    if (std::isfinite(lo[i])) q0[i] = std::max(q0[i], lo[i]);
    if (std::isfinite(hi[i])) q0[i] = std::min(q0[i], hi[i]);
  }
  return q0;
}

void Simulation::Impl::set_initial_configuration() {
  for (int i = 0; i < model.dof; ++i) {
    if (const int b = q_body[static_cast<std::size_t>(i)]; b >= 0) {
      mb->setJointPos(bodies[static_cast<std::size_t>(b)].mb_link, q[i]);
    }
  }
  mb->forwardKinematics(scratch_rot, scratch_pos);
}

Expected<void> Simulation::Impl::create_robot_colliders() {
  const std::string& file = model.source_file;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    RobotBody& body = bodies[b];
    std::vector<std::pair<const Geometry*, Eigen::Isometry3d>> parts;
    for (const auto& [l, X_BLl] : body.links) {
      for (const Geometry& g : model.links[static_cast<std::size_t>(l)].collisions) {
        parts.emplace_back(&g, body.X_BC.inverse() * X_BLl * g.X_LG);
      }
    }
    if (parts.empty()) continue;
    Expected<btCollisionShape*> shape = make_compound(
        parts,
        file + " (link '" + model.links[static_cast<std::size_t>(body.first_link)].name + "')");
    if (!shape.ok()) return shape.error();
    auto collider = std::make_unique<btMultiBodyLinkCollider>(mb.get(), body.mb_link);
    collider->setCollisionShape(shape.value());
    collider->setFriction(1.0);
    collider->setUserIndex(kRobotBody);
    collider->setUserIndex2(static_cast<int>(b));
    int group = btBroadphaseProxy::DefaultFilter;
    int mask = btBroadphaseProxy::AllFilter;
    if (body.mb_link < 0) {
      // The fixed base is static: it stands on (and may overlap) the static table.
      collider->setCollisionFlags(collider->getCollisionFlags() |
                                  btCollisionObject::CF_STATIC_OBJECT);
      group = btBroadphaseProxy::StaticFilter;
      mask = btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter;
      mb->setBaseCollider(collider.get());
    } else {
      mb->getLink(body.mb_link).m_collider = collider.get();
    }
    world->addCollisionObject(collider.get(), group, mask);
    // The arm is always driven: its colliders must never fall asleep.
    collider->forceActivationState(DISABLE_DEACTIVATION);
    body.collider = collider.get();
    colliders.push_back(std::move(collider));
  }
  mb->updateCollisionObjectWorldTransforms(scratch_rot, scratch_pos);
  return {};
}

void Simulation::Impl::set_up_servos() {
  const auto n_q = static_cast<std::size_t>(model.dof);
  is_gripper_q.assign(n_q, 0);
  for (int i : gripper_q) is_gripper_q[static_cast<std::size_t>(i)] = 1;
  q_lo.assign(n_q, -std::numeric_limits<double>::infinity());
  q_hi.assign(n_q, std::numeric_limits<double>::infinity());
  v_limit.assign(n_q, 0.0);
  effort.assign(n_q, options.default_effort_limit);
  bandwidth.assign(n_q, options.joint_bandwidth_rad_s);
  q_goal.assign(n_q, 0.0);
  qd_goal.assign(n_q, 0.0);
  joint_prismatic.assign(n_q, 0);
  ancestor_q.assign(n_q, {});
  joint_a_W.resize(n_q);
  joint_p_W.resize(n_q);
  M = Eigen::MatrixXd::Zero(model.dof, model.dof);
  accel = Eigen::VectorXd::Zero(model.dof);
  tau_gravity = Eigen::VectorXd::Zero(model.dof);
  tau_command = Eigen::VectorXd::Zero(model.dof);
  for (std::size_t i = 0; i < n_q; ++i) {
    joint_prismatic[i] =
        model.joints[static_cast<std::size_t>(q_joint[i])].type == JointType::kPrismatic;
    if (q_body[i] < 0) continue;  // welded
    const RobotBody& body = bodies[static_cast<std::size_t>(q_body[i])];
    for (int a = body.parent_body; a > 0; a = bodies[static_cast<std::size_t>(a)].parent_body) {
      if (bodies[static_cast<std::size_t>(a)].q_index >= 0) {
        ancestor_q[i].push_back(bodies[static_cast<std::size_t>(a)].q_index);
      }
    }
  }
  const double gripper_w = robot.gripper.servo_bandwidth_rad_s > 0.0
                               ? robot.gripper.servo_bandwidth_rad_s
                               : options.gripper_bandwidth_rad_s;
  for (std::size_t i = 0; i < n_q; ++i) {
    const Joint& joint = model.joints[static_cast<std::size_t>(q_joint[i])];
    if (joint.type != JointType::kContinuous && std::isfinite(joint.lower) &&
        std::isfinite(joint.upper) && joint.lower <= joint.upper) {
      q_lo[i] = joint.lower;
      q_hi[i] = joint.upper;
    }
    v_limit[i] = joint.velocity_limit > 0.0 ? joint.velocity_limit : 0.0;
    if (joint.effort_limit > 0.0) effort[i] = joint.effort_limit;
    if (is_gripper_q[i]) {
      effort[i] = std::min(effort[i], options.gripper_force_N);
      bandwidth[i] = gripper_w;
    }
  }
  // A mimic joint of a gripper joint is part of the gripper (its force, its bandwidth).
  for (const Joint& joint : model.joints) {
    if (!joint.mimic || joint.q_index < 0) continue;
    const int master_q = model.joints[static_cast<std::size_t>(joint.mimic->master_joint)].q_index;
    mimic_servos.push_back({joint.q_index, master_q, joint.mimic->multiplier, joint.mimic->offset});
    const auto k = static_cast<std::size_t>(joint.q_index);
    if (is_gripper_q[static_cast<std::size_t>(master_q)] && !is_gripper_q[k]) {
      effort[k] = std::min(effort[k], options.gripper_force_N);
      bandwidth[k] = gripper_w;
    }
  }
  q_target = q;
  qd_target = Eigen::VectorXd::Zero(model.dof);
  qd = Eigen::VectorXd::Zero(model.dof);
  tau_external = Eigen::VectorXd::Zero(model.dof);
  update_goals();
}

Expected<void> Simulation::Impl::build_objects() {
  objects.resize(scene.objects.size());
  finger_touch.assign(scene.objects.size(), 0);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& so = scene.objects[i];
    ObjectBody& ob = objects[i];
    const std::string owner = scene.source_file + " (object '" + so.name + "')";
    if (so.parts.empty()) return error(owner, "object has no parts");
    std::vector<std::pair<const Geometry*, Eigen::Isometry3d>> parts;
    for (const Geometry& g : so.parts) parts.emplace_back(&g, g.X_LG);

    btCollisionShape* shape = nullptr;
    btVector3 inertia(0, 0, 0);
    if (so.is_static()) {
      Expected<btCollisionShape*> s = make_compound(parts, owner);
      if (!s.ok()) return s.error();
      shape = s.value();
    } else {
      // Mass split by part volume; the body frame is the compound's principal frame.
      std::vector<btCollisionShape*> part_shapes;
      for (const Geometry& g : so.parts) {
        Expected<btCollisionShape*> s = make_shape(g, owner);
        if (!s.ok()) return s.error();
        part_shapes.push_back(s.value());
      }
      std::vector<btScalar> masses;
      double volume = 0.0;
      for (std::size_t p = 0; p < so.parts.size(); ++p) {
        masses.push_back(geometry_volume(so.parts[p], *part_shapes[p]));
        volume += masses.back();
      }
      for (btScalar& m : masses) m = so.mass_kg * m / volume;
      btCompoundShape in_O(false);
      for (std::size_t p = 0; p < so.parts.size(); ++p) {
        in_O.addChildShape(to_bt(so.parts[p].X_LG), part_shapes[p]);
      }
      btTransform X_OC_bt;
      in_O.calculatePrincipalAxisTransform(masses.data(), X_OC_bt, inertia);
      const Eigen::Isometry3d X_OC = to_eigen(X_OC_bt);
      ob.X_CO = X_OC.inverse();
      const bool single_centered =
          so.parts.size() == 1 &&
          (ob.X_CO * so.parts[0].X_LG).isApprox(Eigen::Isometry3d::Identity(), 1e-12);
      if (single_centered) {
        shape = part_shapes[0];
        ob.X_CO = so.parts[0].X_LG.inverse();
      } else {
        auto compound = std::make_unique<btCompoundShape>(so.parts.size() > 8);
        for (std::size_t p = 0; p < so.parts.size(); ++p) {
          compound->addChildShape(to_bt(ob.X_CO * so.parts[p].X_LG), part_shapes[p]);
        }
        shape = compound.get();
        shapes.push_back(std::move(compound));
      }
      for (int k = 0; k < 3; ++k) inertia[k] = std::max<btScalar>(inertia[k], kMinInertia_kg_m2);
    }
    const double mass = so.is_static() ? 0.0 : std::max(so.mass_kg, kMinBodyMass_kg);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform = to_bt(so.X_WO * ob.X_CO.inverse());
    info.m_friction = so.friction;
    info.m_restitution = 0.0;
    info.m_linearDamping = 0.02;  // a little damping lets resting objects settle and sleep
    info.m_angularDamping = 0.05;
    info.m_linearSleepingThreshold = 0.02;   // m/s; Bullet's 0.8 would freeze slow slides
    info.m_angularSleepingThreshold = 0.05;  // rad/s
    ob.body = std::make_unique<btRigidBody>(info);
    ob.body->setUserIndex(kObjectBody);
    ob.body->setUserIndex2(static_cast<int>(i));
    ob.X_WO_initial = so.X_WO;
    if (so.is_static()) {
      world->addRigidBody(ob.body.get(), btBroadphaseProxy::StaticFilter,
                          btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      world->addRigidBody(ob.body.get(), btBroadphaseProxy::DefaultFilter,
                          btBroadphaseProxy::AllFilter);
    }
  }
  // Prismatic joints (drawers) once every body exists.
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& so = scene.objects[i];
    if (!so.joint) continue;
    const int parent = scene.object_index(so.joint->parent);
    if (parent < 0)
      return error(scene.source_file, "joint parent '" + so.joint->parent + "' not found");
    ObjectBody& ob = objects[i];
    btRigidBody& parent_body = *objects[static_cast<std::size_t>(parent)].body;
    const Eigen::Isometry3d X_WC = to_eigen(ob.body->getWorldTransform());
    const Eigen::Isometry3d X_WCp = to_eigen(parent_body.getWorldTransform());
    Eigen::Isometry3d X_CF = Eigen::Isometry3d::Identity();
    X_CF.translation() = ob.X_CO.translation();
    X_CF.linear() = frame_with_x_axis(ob.X_CO.linear() * so.joint->axis_O);
    const Eigen::Isometry3d X_CpF = X_WCp.inverse() * X_WC * X_CF;
    ob.joint = std::make_unique<btSliderConstraint>(parent_body, *ob.body, to_bt(X_CpF),
                                                    to_bt(X_CF), true);
    ob.joint->setLowerLinLimit(so.joint->lower_m);
    ob.joint->setUpperLinLimit(so.joint->upper_m);
    ob.joint->setLowerAngLimit(0.0);
    ob.joint->setUpperAngLimit(0.0);
    world->addConstraint(ob.joint.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
    ob.axis_W = (so.X_WO.linear() * so.joint->axis_O).normalized();
    ob.damping = so.joint->damping_N_s_per_m;
  }
  return {};
}

}  // namespace scs
