#include "core/sim/simulation.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <new>
#include <sstream>

#include "core/sim/coupled_joints.h"
#include "core/sim/mesh_hull.h"
#include "core/sim/ray_caster.h"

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

namespace {

// btCollisionObject user indices: what a collider stands for.
constexpr int kRobotBody = 1;   // user index 2 = robot body index
constexpr int kObjectBody = 2;  // user index 2 = scene object index

constexpr double kMinBodyMass_kg = 1e-3;           // massless movable links would make ABA singular
constexpr double kMinInertia_kg_m2 = 1e-7;         // same for rotational inertia
constexpr double kHullMargin_m = 0.001;            // hulls grow by their margin: keep it thin
constexpr double kMaxObjectAngularSpeed = 1000.0;  // rad/s, beyond = exploded
constexpr double kBaseTouchDistance_m = 0.005;     // the base's bumper reacts this close
constexpr double kEndStopBandwidth = 300.0;        // rad/s; times dt stays well below 1

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btMatrix3x3 to_bt(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}

Eigen::Matrix3d to_eigen(const btMatrix3x3& m) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = m[i][j];
  }
  return R;
}

btTransform to_bt(const Eigen::Isometry3d& X) {
  return btTransform(to_bt(Eigen::Matrix3d(X.linear())), to_bt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d to_eigen(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = to_eigen(T.getBasis());
  X.translation() = to_eigen(T.getOrigin());
  return X;
}

btQuaternion to_bt_quaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

bool finite(const btTransform& T) {
  const btMatrix3x3& B = T.getBasis();
  return finite(T.getOrigin()) && finite(B[0]) && finite(B[1]) && finite(B[2]);
}

// A rotation whose x axis is `axis` (for Bullet's slider, which slides along x).
Eigen::Matrix3d frame_with_x_axis(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d x = axis.normalized();
  const Eigen::Vector3d helper =
      std::abs(x.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d y = x.cross(helper).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return R;
}

double geometry_volume(const Geometry& g, const btCollisionShape& shape) {
  switch (g.type) {
    case Geometry::Type::kBox:
      return g.box_size_m.prod();
    case Geometry::Type::kCylinder:
      return M_PI * g.radius_m * g.radius_m * g.length_m;
    case Geometry::Type::kSphere:
      return 4.0 / 3.0 * M_PI * std::pow(g.radius_m, 3);
    case Geometry::Type::kMesh: {
      btVector3 lo, hi;
      shape.getAabb(btTransform::getIdentity(), lo, hi);
      return std::max(1e-9, (hi - lo).x() * (hi - lo).y() * (hi - lo).z());
    }
  }
  return 1e-9;
}

// Keeps Bullet from treating named pairs as colliding: self-collision rules for the robot.
struct OverlapFilter : public btOverlapFilterCallback {
  const std::vector<std::vector<char>>* robot_pairs = nullptr;  // [body][body] may collide

  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    if ((p0->m_collisionFilterGroup & p1->m_collisionFilterMask) == 0 ||
        (p1->m_collisionFilterGroup & p0->m_collisionFilterMask) == 0) {
      return false;
    }
    const auto* a = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(p1->m_clientObject);
    if (a->getUserIndex() == kRobotBody && b->getUserIndex() == kRobotBody) {
      return (*robot_pairs)[static_cast<std::size_t>(a->getUserIndex2())]
                           [static_cast<std::size_t>(b->getUserIndex2())] != 0;
    }
    return true;
  }
};

// Bullet joins simulation islands for every pair whose padded bounding boxes overlap,
// so a row of objects near the always-awake arm never sleeps (each object would cost
// contact solving every step). Here islands join only for bodies that actually have
// contact points; a sleeping object the arm touches gets points, joins the arm's island
// and wakes up.
class ContactIslandManager : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher* dispatcher) override {
    int index = 0;
    btCollisionObjectArray& objects = world->getCollisionObjectArray();
    for (int i = 0; i < objects.size(); ++i) {
      btCollisionObject* o = objects[i];
      if (!o->isStaticOrKinematicObject()) o->setIslandTag(index++);
      o->setCompanionId(-1);
      o->setHitFraction(1.0);
    }
    initUnionFind(index);
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
      if (m->getNumContacts() == 0) continue;
      const btCollisionObject* a = m->getBody0();
      const btCollisionObject* b = m->getBody1();
      if (a->mergesSimulationIslands() && b->mergesSimulationIslands()) {
        getUnionFind().unite(a->getIslandTag(), b->getIslandTag());
      }
    }
  }
};

class World : public btMultiBodyDynamicsWorld {
 public:
  World(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
        btMultiBodyConstraintSolver* solver, btCollisionConfiguration* config)
      : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, config) {
    // The base class owns the manager and frees it with btAlignedFree.
    m_islandManager->~btSimulationIslandManager();
    btAlignedFree(m_islandManager);
    void* memory = btAlignedAlloc(sizeof(ContactIslandManager), 16);
    m_islandManager = new (memory) ContactIslandManager();
  }
};

}  // namespace

struct Simulation::Impl {
  // One multibody body: a movable link plus every link fixed to it.
  struct RobotBody {
    int mb_link = -1;      // -1 = the multibody base
    int first_link = 0;    // model link whose frame is the body frame B
    int parent_body = -1;  // -1 for the base
    int joint = -1;        // model joint into this body (movable); -1 for the base
    int q_index = -1;
    std::vector<std::pair<int, Eigen::Isometry3d>> links;    // (model link, X_BL)
    Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();  // principal inertia frame C
    double mass_kg = 0.0;
    Eigen::Vector3d inertia_C = Eigen::Vector3d::Zero();
    btMultiBodyLinkCollider* collider = nullptr;
    bool in_hand = false;  // the flange body or one of its descendants
    bool finger = false;
  };
  struct ObjectBody {
    std::unique_ptr<btRigidBody> body;
    Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();  // object frame in the COM frame
    Eigen::Isometry3d X_WO_initial = Eigen::Isometry3d::Identity();
    std::unique_ptr<btSliderConstraint> joint;
    Eigen::Vector3d axis_W = Eigen::Vector3d::Zero();  // joint axis (the parent is static)
    double damping = 0.0;
    Eigen::Vector3d pending_force_W = Eigen::Vector3d::Zero();
    bool has_pending_force = false;
  };
  struct Snapshot {
    std::int64_t step = -1;
    std::vector<double> q, qd;  // per robot body (base entry unused)
    struct Object {
      btTransform X;
      btVector3 v, w;
      int activation = ACTIVE_TAG;
      btScalar deactivation_time = 0;
    };
    std::vector<Object> objects;
    int grasped = -1;
    btVector3 grasp_pivot_A;
    btMatrix3x3 grasp_frame_A;
  };

  RobotModel model;
  SimRobotConfig robot;
  Scene scene;
  SimOptions options;

  // Bullet world (declared first: destroyed last).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<World> world;
  OverlapFilter filter;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;

  // Robot.
  std::unique_ptr<btMultiBody> mb;
  std::vector<RobotBody> bodies;
  std::vector<int> link_body;           // model link -> body
  std::vector<Eigen::Isometry3d> X_BL;  // model link frame in its body's frame B
  std::vector<Eigen::Isometry3d> X_CL;  // model link frame in its body's C frame
  std::vector<int> q_body;              // q index -> body; -1 for a welded joint
  std::vector<int> q_joint;             // q index -> model joint
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  // Joint servo data per q index: goals after clamping, effort limit, bandwidth.
  std::vector<double> q_goal, qd_goal, effort, bandwidth;
  // Per body: its joint's pivot and axis in the body's C frame.
  std::vector<Eigen::Vector3d> p_CJ, axis_C;
  std::vector<std::vector<int>> ancestor_q;  // per q index: q indices of joints above it
  std::vector<char> joint_prismatic;         // per q index
  std::vector<char> welded_joint;            // per model joint
  // Scratch of apply_joint_control (sized once: no allocation in a step).
  std::vector<Eigen::Vector3d> c_W, comp_mc, joint_a_W, joint_p_W;
  std::vector<Eigen::Matrix3d> R_WC, comp_IO;
  std::vector<double> comp_m;
  Eigen::MatrixXd M;
  Eigen::VectorXd accel, tau_gravity, tau_command;
  std::vector<std::vector<char>> robot_pairs;
  std::vector<int> gripper_q;               // q indices of gripper joints
  std::vector<char> is_gripper_q;           // per q index
  std::vector<double> q_lo, q_hi, v_limit;  // per q index; v_limit 0 = none
  // Mimic joints (q index, master's q index, multiplier, offset): driven to follow.
  struct MimicServo {
    int q = -1, master_q = -1;
    double multiplier = 1.0, offset = 0.0;
  };
  std::vector<MimicServo> mimic_servos;
  std::vector<ResolvedCoupling> couplings;  // issue 19: servos follow their terms' goals
  std::optional<MobileBase> base;           // kinematic: imposed each step (mobile_base.h)
  // The base's bumper: where the base body touched the scene in the last step, and the
  // contact normal from the scene towards the base. The footprint rays see what is ahead
  // at a few heights only (a table top between them is missed); a command that moves a
  // touching point further into its surface stops the base instead.
  struct BaseTouch {
    Eigen::Vector3d p_W, n_W;
  };
  int base_body = -1;
  std::vector<BaseTouch> base_touches;
  int hand_body = 0;
  int flange_link = 0;
  int finger_count = 0;
  btAlignedObjectArray<btQuaternion> scratch_rot;
  btAlignedObjectArray<btVector3> scratch_pos;

  // Objects.
  std::vector<ObjectBody> objects;
  std::unique_ptr<btMultiBodyFixedConstraint> grasp;
  int grasped = -1;
  btVector3 grasp_pivot_A;
  btMatrix3x3 grasp_frame_A;
  std::vector<std::uint32_t> finger_touch;  // per object: bit per finger body touching it

  // State and commands.
  std::int64_t step_count = 0;
  Eigen::VectorXd q, qd, q_target, qd_target, tau_external;
  bool has_tau_external = false;
  GripperCommand gripper_command = GripperCommand::kNone;
  std::vector<Eigen::Isometry3d> X_WL;
  Vector6d wrench = Vector6d::Zero();
  Eigen::Vector3d contact_force_W = Eigen::Vector3d::Zero();
  double grip_force_N = 0.0;
  Simulation::Clearance clearance;
  std::vector<SimEvent> events, pending_events;
  bool stepping = false;
  Snapshot snapshot;

  ~Impl() {
    if (!world) return;
    release_grasp(false);
    for (auto& o : objects) {
      if (o.joint) world->removeConstraint(o.joint.get());
      if (o.body) world->removeRigidBody(o.body.get());
    }
    for (auto& c : colliders) world->removeCollisionObject(c.get());
    if (mb) world->removeMultiBody(mb.get());
  }

  // ----------------------------------------------------------------------------------
  // Construction
  // ----------------------------------------------------------------------------------

  static Diagnostic error(const std::string& file, const std::string& message) {
    Diagnostic d;
    d.file = file;
    d.message = message;
    return d;
  }

  // A collision shape for one URDF/scene geometry, in the geometry's own frame.
  // For meshes, `X_FG` (if given) is baked into the hull's vertices.
  Expected<btCollisionShape*> make_shape(const Geometry& g, const std::string& owner,
                                         const Eigen::Isometry3d* X_FG = nullptr) {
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

  // Shape made of several geometries placed at X_FG in a common frame F.
  Expected<btCollisionShape*> make_compound(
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

  Expected<bool> build_world() {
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
    return true;
  }

  Expected<bool> build_robot() {
    if (model.links.empty()) return error(model.source_file, "robot model has no links");
    if (Expected<bool> r = group_links_into_bodies(); !r.ok()) return r;
    compute_body_inertias();
    if (Expected<bool> r = create_multibody(); !r.ok()) return r;
    if (Expected<bool> r = assign_robot_roles(); !r.ok()) return r;
    choose_self_collision_pairs();
    set_initial_configuration();
    if (Expected<bool> r = create_robot_colliders(); !r.ok()) return r;
    set_up_servos();
    return true;
  }

  // Welded joints (SimRobotConfig::welded_joints) and the mimic joints of welded masters.
  Expected<bool> find_welded_joints() {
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
    return true;
  }

  // A movable joint's motion at its initial position.
  Eigen::Isometry3d joint_motion(const Joint& joint) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const double qi = q[joint.q_index];
    if (joint.type == JointType::kPrismatic) {
      X.translation() = qi * joint.axis_J.normalized();
    } else {
      X.linear() = Eigen::AngleAxisd(qi, joint.axis_J.normalized()).toRotationMatrix();
    }
    return X;
  }

  // Bodies: a fixed (or welded) joint merges the child link into its parent's body.
  Expected<bool> group_links_into_bodies() {
    const std::string& file = model.source_file;
    if (Expected<bool> r = find_welded_joints(); !r.ok()) return r;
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
    return true;
  }

  // Mass, centre of mass and principal inertia of each body (parallel-axis theorem).
  void compute_body_inertias() {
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
        I +=
            R * inertial->I_C * R.transpose() +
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

  // The multibody: Bullet's link frames are the bodies' principal frames C.
  Expected<bool> create_multibody() {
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
    return true;
  }

  // Roles: the flange (wrench frame), the hand (grasp attachment), the fingers.
  Expected<bool> assign_robot_roles() {
    const std::string& file = model.source_file;
    flange_link = 0;
    if (!robot.flange_link.empty()) {
      flange_link = model.link_index(robot.flange_link);
      if (flange_link < 0) return error(file, "flange link '" + robot.flange_link + "' not found");
    }
    const int flange_body = link_body[static_cast<std::size_t>(flange_link)];
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      for (int a = static_cast<int>(b); a >= 0;
           a = bodies[static_cast<std::size_t>(a)].parent_body) {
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
    return true;
  }

  // Self-collision pairs. Bodies one joint apart (adjacent) never collide; nor do
  // bodies two joints apart: convex hulls of a link and its grandparent overlap
  // around the link between them in many postures, and testing them would cost
  // more than the physics of the arm. Fingers do not collide with each other.
  void choose_self_collision_pairs() {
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

  // The initial configuration, inside the joint limits.
  Eigen::VectorXd initial_q() const {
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

  void set_initial_configuration() {
    for (int i = 0; i < model.dof; ++i) {
      if (const int b = q_body[static_cast<std::size_t>(i)]; b >= 0) {
        mb->setJointPos(bodies[static_cast<std::size_t>(b)].mb_link, q[i]);
      }
    }
    mb->forwardKinematics(scratch_rot, scratch_pos);
  }

  // Colliders, in each body's C frame.
  Expected<bool> create_robot_colliders() {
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
    return true;
  }

  // Joint servo data: limits, efforts, bandwidths, the tree structure the
  // computed-torque servo walks.
  void set_up_servos() {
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
        bandwidth[i] = options.gripper_bandwidth_rad_s;
      }
    }
    // A mimic joint of a gripper joint is part of the gripper (its force, its bandwidth).
    for (const Joint& joint : model.joints) {
      if (!joint.mimic || joint.q_index < 0) continue;
      const int master_q =
          model.joints[static_cast<std::size_t>(joint.mimic->master_joint)].q_index;
      mimic_servos.push_back(
          {joint.q_index, master_q, joint.mimic->multiplier, joint.mimic->offset});
      const auto k = static_cast<std::size_t>(joint.q_index);
      if (is_gripper_q[static_cast<std::size_t>(master_q)] && !is_gripper_q[k]) {
        effort[k] = std::min(effort[k], options.gripper_force_N);
        bandwidth[k] = options.gripper_bandwidth_rad_s;
      }
    }
    q_target = q;
    qd_target = Eigen::VectorXd::Zero(model.dof);
    qd = Eigen::VectorXd::Zero(model.dof);
    tau_external = Eigen::VectorXd::Zero(model.dof);
    update_goals();
  }

  Expected<bool> build_objects() {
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
    return true;
  }

  // ----------------------------------------------------------------------------------
  // Stepping
  // ----------------------------------------------------------------------------------

  // Joint goals from the targets and the gripper command, inside the joint limits. A
  // commanded gripper's goal is not set here: advance_gripper_goals() ramps it.
  void update_goals() {
    for (int i = 0; i < model.dof; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (is_gripper_q[k] && gripper_command != GripperCommand::kNone) continue;
      q_goal[k] = std::clamp(q_target[i], q_lo[k], q_hi[k]);
      qd_goal[k] =
          v_limit[k] > 0.0 ? std::clamp(qd_target[i], -v_limit[k], v_limit[k]) : qd_target[i];
    }
    follow_masters();
  }

  // The fingers move to the commanded opening at their velocity limit (URDF), not in a
  // step: a jump of the goal would make the servo slam them onto the object at whatever
  // speed its bandwidth and effort allow. They close gently, and squeeze with at most the
  // effort limit once the goal has passed the object.
  void advance_gripper_goals() {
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

  // A mimic joint follows its master's goal, whatever its own target says: after every
  // change of the goals, the joint targets' and the fingers' ramp alike.
  void follow_masters() {
    for (const MimicServo& m : mimic_servos) {
      const auto k = static_cast<std::size_t>(m.q), mk = static_cast<std::size_t>(m.master_q);
      q_goal[k] = std::clamp(m.multiplier * q_goal[mk] + m.offset, q_lo[k], q_hi[k]);
      const double velocity = m.multiplier * qd_goal[mk];
      qd_goal[k] = v_limit[k] > 0.0 ? std::clamp(velocity, -v_limit[k], v_limit[k]) : velocity;
    }
    follow_couplings(couplings, q_lo, q_hi, v_limit, &q_goal, &qd_goal);
  }

  // The mobile base, before the physics: the step's velocity on its joints (their servo
  // goals the same, so the arm's computed torques see no base acceleration) and, after the
  // physics, the exactly integrated pose imposed.
  void drive_base(bool after_physics) {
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
  void cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>* hits,
                 const RayCastOptions& ray_options) const;

  // Joint torques for this step, computed-torque style:
  //   tau = M(q) (w^2 e + 2 zeta w de) - tau_gravity(q), clamped to the effort limits,
  // with M the joint-space inertia (composite-rigid-body algorithm on the same bodies
  // Bullet simulates). Using the full M gives every joint motion the bandwidth w, also
  // the light modes of nearly parallel joints (Jaco's rolls), so w dt << 1 keeps this
  // explicit servo stable on any arm. Gravity compensation (including a grasped
  // object's weight) removes the sag; Coriolis terms are neglected (slow teleoperation).
  void apply_joint_control() {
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
    auto unit_motion = [&](int j, const Eigen::Vector3d& c, Eigen::Vector3d* v,
                           Eigen::Vector3d* w) {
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

  // Events raised between steps (rejected inputs, a release by teleport) are reported
  // with the next step's events.
  void add_event(SimEvent::Kind kind, std::string what, std::string message) {
    SimEvent e;
    e.step = step_count;
    e.kind = kind;
    e.what = std::move(what);
    e.message = std::move(message);
    (stepping ? events : pending_events).push_back(std::move(e));
  }

  void step() {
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

  void finish_step(bool physics_ran) {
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

  void read_robot_state() {
    for (int i = 0; i < model.dof; ++i) {
      if (q_body[static_cast<std::size_t>(i)] < 0) continue;  // welded: q keeps its value
      const int link =
          bodies[static_cast<std::size_t>(q_body[static_cast<std::size_t>(i)])].mb_link;
      q[i] = mb->getJointPos(link);
      qd[i] = mb->getJointVel(link);
    }
    X_WL.resize(model.links.size());
    for (std::size_t l = 0; l < model.links.size(); ++l) {
      X_WL[l] = body_pose(link_body[l]) * X_CL[l];
    }
  }

  Eigen::Isometry3d body_pose(int b) const {
    const RobotBody& body = bodies[static_cast<std::size_t>(b)];
    if (body.mb_link < 0) return to_eigen(mb->getBaseWorldTransform());
    return to_eigen(mb->getLink(body.mb_link).m_cachedWorldTransform);
  }

  void note_base_touch(const btPersistentManifold& manifold, const RobotBody* ra,
                       const RobotBody* rb, bool a_robot, bool b_robot) {
    const RobotBody* base_b = &bodies[static_cast<std::size_t>(base_body)];
    const bool a_base = ra == base_b, b_base = rb == base_b;
    if (a_base == b_base || (a_base ? b_robot : a_robot)) return;  // the scene only
    for (int c = 0; c < manifold.getNumContacts(); ++c) {
      const btManifoldPoint& pt = manifold.getContactPoint(c);
      if (pt.getDistance() > kBaseTouchDistance_m) continue;
      const Eigen::Vector3d n_W = to_eigen(pt.m_normalWorldOnB);  // B towards A
      base_touches.push_back(
          {to_eigen(a_base ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB()),
           a_base ? n_W : Eigen::Vector3d(-n_W)});
    }
  }

  // Whether body velocity u_B would move a point where the base touches the scene into it.
  [[nodiscard]] bool base_pushes_into_scene(const BaseVelocity& u_B) const {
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

  // Contact bookkeeping after a step: finger touches (grasp) and the hand wrench.
  void scan_contacts() {
    base_touches.clear();
    const bool want_grasp =
        gripper_command == GripperCommand::kClose && grasped < 0 && finger_count >= 2;
    if (want_grasp) std::fill(finger_touch.begin(), finger_touch.end(), 0u);
    const Eigen::Isometry3d& X_WF = X_WL[static_cast<std::size_t>(flange_link)];
    const Eigen::Vector3d p_WF = X_WF.translation();
    Eigen::Vector3d f_W = Eigen::Vector3d::Zero(), tau_W = Eigen::Vector3d::Zero();
    contact_force_W.setZero();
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
      const RobotBody* ra =
          a_robot ? &bodies[static_cast<std::size_t>(a->getUserIndex2())] : nullptr;
      const RobotBody* rb =
          b_robot ? &bodies[static_cast<std::size_t>(b->getUserIndex2())] : nullptr;
      const bool a_hand = ra != nullptr && ra->in_hand;
      const bool b_hand = rb != nullptr && rb->in_hand;
      const int contacts = manifold->getNumContacts();
      if (base_body >= 0) note_base_touch(*manifold, ra, rb, a_robot, b_robot);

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
          const btVector3 impulse_on_a = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                         pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                         pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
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
        const btVector3 impulse_on_a = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                       pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                       pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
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

  // Look-ahead where Bullet keeps no points apart (a box against a box only reports a
  // touch, and a pair enters the dispatcher only once their bounding boxes meet): the exact
  // distance (GJK on the convex parts) between each of the hand's bodies (and the held
  // object) and each other object nearer than the breaking threshold. The bounding boxes
  // only pick the pairs to measure. Touching or penetrating pairs are left to the
  // manifolds' points, which carry the contact's own normal.
  void add_exact_clearance() {
    const auto near_enough = [](const btCollisionObject& a, const btCollisionObject& b) {
      btVector3 alo, ahi, blo, bhi;
      a.getCollisionShape()->getAabb(a.getWorldTransform(), alo, ahi);
      b.getCollisionShape()->getAabb(b.getWorldTransform(), blo, bhi);
      for (int k = 0; k < 3; ++k) {
        if (std::max(blo[k] - ahi[k], alo[k] - bhi[k]) >= gContactBreakingThreshold) return false;
      }
      return true;
    };
    const auto gap_to_objects = [&](const btCollisionObject& hand, bool finger) {
      for (std::size_t o = 0; o < objects.size(); ++o) {
        if (static_cast<int>(o) == grasped) continue;
        const btCollisionObject& other = *objects[o].body;
        if (!near_enough(hand, other)) continue;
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

  // The nearest points of two shapes (compounds taken apart into their convex children):
  // the distance (m), the normal from B towards A and the point on A.
  struct Gap {
    double distance_m = std::numeric_limits<double>::infinity();
    Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  };
  static void closest(const btCollisionShape& a, const btTransform& X_WA, const btCollisionShape& b,
                      const btTransform& X_WB, Gap* gap) {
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

  // Keeps the kClearancePoints nearest, sorted (insertion into a short array).
  void add_clearance(double distance_m, const Eigen::Vector3d& n_W, const Eigen::Vector3d& p_W,
                     int object, bool finger) {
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

  void attach(int object, const btVector3* pivot_A = nullptr,
              const btMatrix3x3* frame_A = nullptr) {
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

  void release_grasp(bool report) {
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

  // ----------------------------------------------------------------------------------
  // Explosion guard
  // ----------------------------------------------------------------------------------

  // Finds the first non-finite or absurd value; empty `what` = all good.
  void find_bad_state(std::string* what, std::string* message) const {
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

  // True if the state is good; otherwise restores the last snapshot and reports it.
  bool check_and_restore(const char* when) {
    std::string what, message;
    find_bad_state(&what, &message);
    if (what.empty()) return true;
    restore_snapshot();
    add_event(
        SimEvent::Kind::kStateRestored, what,
        message + " (" + when + "); restored the state of step " + std::to_string(snapshot.step));
    return false;
  }

  void take_snapshot() {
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

  void restore_snapshot() {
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

  // Moves an object body so that its object frame lands on X_WO.
  void place_object(std::size_t o, const Eigen::Isometry3d& X_WO) {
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
};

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
  if (Expected<bool> r = impl->build_world(); !r.ok()) return r.error();
  impl->couplings = resolve_couplings(robot.couplings, model);
  if (robot.mobile_base) {
    Expected<MobileBase> base = MobileBase::create(*robot.mobile_base, model, model.source_file);
    if (!base.ok()) return base.error();
    impl->base = std::move(base.value());
  }
  if (Expected<bool> r = impl->build_robot(); !r.ok()) return r.error();
  if (impl->base) {  // the base's joints are imposed, never driven by torques
    for (int i : impl->base->q_indices()) impl->effort[static_cast<std::size_t>(i)] = 0.0;
    for (std::size_t b = 0; b < impl->bodies.size(); ++b) {
      if (impl->bodies[b].first_link == impl->base->base_link())
        impl->base_body = static_cast<int>(b);
    }
  }
  if (Expected<bool> r = impl->build_objects(); !r.ok()) return r.error();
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
  if (q_target.size() != s.model.dof || qd_target.size() != s.model.dof) {
    s.add_event(SimEvent::Kind::kInputRejected, "joint targets",
                "joint targets have " + std::to_string(q_target.size()) + "/" +
                    std::to_string(qd_target.size()) + " entries, expected " +
                    std::to_string(s.model.dof));
    return;
  }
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
  if (q.size() != s.model.dof || !q.allFinite()) {
    s.add_event(SimEvent::Kind::kInputRejected, "joint positions",
                "joint positions must have " + std::to_string(s.model.dof) + " finite entries");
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
  if (q_index < 0 || q_index >= s.model.dof || !std::isfinite(tau)) {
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
  if (object < 0 || object >= object_count() || !X_WO.matrix().allFinite()) {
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
  if (object < 0 || object >= object_count() || !f_W.allFinite()) {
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
