#pragma once
// The simulation's private state and the steps it is built from. Only the
// simulation_*.cpp files include this: construction (simulation_build.cpp), the
// step and its explosion guard (simulation_step.cpp), contacts and the grasp
// (simulation_contacts.cpp), and the public interface (simulation.cpp).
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

#include "core/sim/body_near.h"
#include "core/sim/coupled_joints.h"
#include "core/sim/mesh_hull.h"
#include "core/sim/ray_caster.h"
#include "core/sim/simulation.h"

namespace scs {
namespace sim_detail {

// btCollisionObject user indices: what a collider stands for.
constexpr int kRobotBody = 1;   // user index 2 = robot body index
constexpr int kObjectBody = 2;  // user index 2 = scene object index

constexpr double kMinBodyMass_kg = 1e-3;           // massless movable links would make ABA singular
constexpr double kMinInertia_kg_m2 = 1e-7;         // same for rotational inertia
constexpr double kHullMargin_m = 0.001;            // hulls grow by their margin: keep it thin
constexpr double kMaxObjectAngularSpeed = 1000.0;  // rad/s, beyond = exploded
constexpr double kBaseTouchDistance_m = 0.005;     // the base's bumper reacts this close
constexpr double kEndStopBandwidth = 300.0;        // rad/s; times dt stays well below 1

inline btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline btMatrix3x3 to_bt(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}

inline Eigen::Matrix3d to_eigen(const btMatrix3x3& m) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = m[i][j];
  }
  return R;
}

inline btTransform to_bt(const Eigen::Isometry3d& X) {
  return btTransform(to_bt(Eigen::Matrix3d(X.linear())), to_bt(Eigen::Vector3d(X.translation())));
}

inline Eigen::Isometry3d to_eigen(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = to_eigen(T.getBasis());
  X.translation() = to_eigen(T.getOrigin());
  return X;
}

inline btQuaternion to_bt_quaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

inline bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

inline bool finite(const btTransform& T) {
  const btMatrix3x3& B = T.getBasis();
  return finite(T.getOrigin()) && finite(B[0]) && finite(B[1]) && finite(B[2]);
}

// A rotation whose x axis is `axis` (for Bullet's slider, which slides along x).
inline Eigen::Matrix3d frame_with_x_axis(const Eigen::Vector3d& axis) {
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

inline double geometry_volume(const Geometry& g, const btCollisionShape& shape) {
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

}  // namespace sim_detail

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
  std::unique_ptr<sim_detail::World> world;
  sim_detail::OverlapFilter filter;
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
  // The bodies outside the hand near the scene (Simulation::body_clearance); 0: not measured.
  double body_clearance_distance_m = 0.0;
  std::vector<BodyNear> body_near;
  double body_contact_force_N = 0.0;
  std::vector<Eigen::Vector3d> body_force_W;  // per body, scratch of scan_contacts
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

  static Diagnostic error(const std::string& file, const std::string& message);

  // A collision shape for one URDF/scene geometry, in the geometry's own frame.
  // For meshes, `X_FG` (if given) is baked into the hull's vertices.
  Expected<btCollisionShape*> make_shape(const Geometry& g, const std::string& owner,
                                         const Eigen::Isometry3d* X_FG = nullptr);

  // Shape made of several geometries placed at X_FG in a common frame F.
  Expected<btCollisionShape*> make_compound(
      const std::vector<std::pair<const Geometry*, Eigen::Isometry3d>>& parts,
      const std::string& owner);

  Expected<void> build_world();

  Expected<void> build_robot();

  // Welded joints (SimRobotConfig::welded_joints) and the mimic joints of welded masters.
  Expected<void> find_welded_joints();

  // A movable joint's motion at its initial position.
  Eigen::Isometry3d joint_motion(const Joint& joint) const;

  // Bodies: a fixed (or welded) joint merges the child link into its parent's body.
  Expected<void> group_links_into_bodies();

  // Mass, centre of mass and principal inertia of each body (parallel-axis theorem).
  void compute_body_inertias();

  // The multibody: Bullet's link frames are the bodies' principal frames C.
  Expected<void> create_multibody();

  // Roles: the flange (wrench frame), the hand (grasp attachment), the fingers.
  Expected<void> assign_robot_roles();

  // Self-collision pairs. Bodies one joint apart (adjacent) never collide; nor do
  // bodies two joints apart: convex hulls of a link and its grandparent overlap
  // around the link between them in many postures, and testing them would cost
  // more than the physics of the arm. Fingers do not collide with each other.
  void choose_self_collision_pairs();

  // The initial configuration, inside the joint limits.
  Eigen::VectorXd initial_q() const;

  void set_initial_configuration();

  // Colliders, in each body's C frame.
  Expected<void> create_robot_colliders();

  // Joint servo data: limits, efforts, bandwidths, the tree structure the
  // computed-torque servo walks.
  void set_up_servos();

  Expected<void> build_objects();

  // ----------------------------------------------------------------------------------
  // Stepping
  // ----------------------------------------------------------------------------------

  // Joint goals from the targets and the gripper command, inside the joint limits. A
  // commanded gripper's goal is not set here: advance_gripper_goals() ramps it.
  void update_goals();

  // The fingers move to the commanded opening at their velocity limit (URDF), not in a
  // step: a jump of the goal would make the servo slam them onto the object at whatever
  // speed its bandwidth and effort allow. They close gently, and squeeze with at most the
  // effort limit once the goal has passed the object.
  void advance_gripper_goals();

  // A mimic joint follows its master's goal, whatever its own target says: after every
  // change of the goals, the joint targets' and the fingers' ramp alike.
  void follow_masters();

  // The mobile base, before the physics: the step's velocity on its joints (their servo
  // goals the same, so the arm's computed torques see no base acceleration) and, after the
  // physics, the exactly integrated pose imposed.
  void drive_base(bool after_physics);
  void cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>* hits,
                 const RayCastOptions& ray_options) const;

  // Joint torques for this step, computed-torque style:
  //   tau = M(q) (w^2 e + 2 zeta w de) - tau_gravity(q), clamped to the effort limits,
  // with M the joint-space inertia (composite-rigid-body algorithm on the same bodies
  // Bullet simulates). Using the full M gives every joint motion the bandwidth w, also
  // the light modes of nearly parallel joints (Jaco's rolls), so w dt << 1 keeps this
  // explicit servo stable on any arm. Gravity compensation (including a grasped
  // object's weight) removes the sag; Coriolis terms are neglected (slow teleoperation).
  void apply_joint_control();

  // Events raised between steps (rejected inputs, a release by teleport) are reported
  // with the next step's events.
  void add_event(SimEvent::Kind kind, std::string what, std::string message);

  void step();

  void finish_step(bool physics_ran);

  void read_robot_state();

  Eigen::Isometry3d body_pose(int b) const;

  void note_base_touch(const btPersistentManifold& manifold, const RobotBody* ra,
                       const RobotBody* rb, bool a_robot, bool b_robot);

  // Whether body velocity u_B would move a point where the base touches the scene into it.
  [[nodiscard]] bool base_pushes_into_scene(const BaseVelocity& u_B) const;

  // What a manifold between a body outside the hand and the scene pushes on that body
  // (into body_force_W).
  void add_body_force(const btPersistentManifold& manifold, const RobotBody* ra,
                      const RobotBody* rb);

  // Contact bookkeeping after a step: finger touches (grasp) and the hand wrench.
  void scan_contacts();

  // Look-ahead where Bullet keeps no points apart (a box against a box only reports a
  // touch, and a pair enters the dispatcher only once their bounding boxes meet): the exact
  // distance (GJK on the convex parts) between each of the hand's bodies (and the held
  // object) and each other object nearer than the breaking threshold. The bounding boxes
  // only pick the pairs to measure. Touching or penetrating pairs are left to the
  // manifolds' points, which carry the contact's own normal.
  void add_exact_clearance();

  // The nearest points between each body outside the hand and each scene object (but the
  // held one) nearer than body_clearance_distance_m: GJK as add_exact_clearance, with the
  // bounding boxes (grown by the distance) picking the pairs.
  void measure_body_clearance();

  // The nearest points of two shapes (compounds taken apart into their convex children):
  // the distance (m), the normal from B towards A and the point on A.
  struct Gap {
    double distance_m = std::numeric_limits<double>::infinity();
    Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  };
  static void closest(const btCollisionShape& a, const btTransform& X_WA, const btCollisionShape& b,
                      const btTransform& X_WB, Gap* gap);

  // Keeps the kClearancePoints nearest, sorted (insertion into a short array).
  void add_clearance(double distance_m, const Eigen::Vector3d& n_W, const Eigen::Vector3d& p_W,
                     int object, bool finger);

  void attach(int object, const btVector3* pivot_A = nullptr, const btMatrix3x3* frame_A = nullptr);

  void release_grasp(bool report);

  // ----------------------------------------------------------------------------------
  // Explosion guard
  // ----------------------------------------------------------------------------------

  // Finds the first non-finite or absurd value; empty `what` = all good.
  void find_bad_state(std::string* what, std::string* message) const;

  // True if the state is good; otherwise restores the last snapshot and reports it.
  bool check_and_restore(const char* when);

  void take_snapshot();

  void restore_snapshot();

  // Moves an object body so that its object frame lands on X_WO.
  void place_object(std::size_t o, const Eigen::Isometry3d& X_WO);
};

}  // namespace scs
