#pragma once
// Rigid-body simulation of one robot arm in a scene (Bullet Featherstone multibody).
// One call of step() advances exactly dt (1 ms by default): no wall clock, no
// substeps, no threads, so the same inputs give a bit-identical trajectory.
// Bullet stays behind this header (pimpl): callers see Eigen types only.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/robot_model.h"
#include "core/robot/robot_registry.h"
#include "core/sim/body_near.h"
#include "core/sim/mobile_base.h"
#include "core/sim/scene.h"

namespace scs {

using Vector6d = Eigen::Matrix<double, 6, 1>;

enum class GripperCommand { kNone, kOpen, kClose };  // kNone keeps the last command
[[nodiscard]] const char* to_string(GripperCommand command);

struct SimOptions {
  double dt_s = 0.001;
  int solver_iterations = 10;  // contact solver (the servos need none)
  // Joint servos, computed-torque style: tau = M(q) (w^2 e + 2 zeta w de) - tau_gravity(q),
  // so every joint motion settles with bandwidth w (critically damped by default); torques
  // are bounded by the URDF effort limits; beyond a joint limit a stiff end stop pushes back.
  double joint_bandwidth_rad_s = 80.0;
  double gripper_bandwidth_rad_s = 200.0;
  double damping_ratio = 1.0;
  double default_effort_limit = 100.0;      // Nm or N, for joints whose URDF gives none
  double gripper_force_N = 40.0;            // per finger joint, also bounded by its effort limit
  double grasp_max_force_N = 500.0;         // strength of the attachment of a grasped object
  double grasp_contact_distance_m = 0.002;  // a finger "touches" within this distance
  // Self-collision between robot bodies at least this many joints apart (fixed joints
  // merge links into one body; 3 = not with the parent, nor the grandparent).
  bool self_collision = true;
  int self_collision_min_joints_apart = 3;
  // Explosion guard: a state beyond these is restored to the last good snapshot.
  int snapshot_interval_steps = 100;
  double max_joint_speed = 100.0;        // rad/s or m/s
  double max_object_distance_m = 100.0;  // from the world origin
  double max_object_speed_m_s = 100.0;
};

struct SimRobotConfig {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // base placement
  GripperSpec gripper;                                     // no joints = no gripper
  std::string flange_link;    // frame of the wrist force/torque sensor; empty = root link
  Eigen::VectorXd q_initial;  // model.dof entries; empty = zero (clamped into the limits)
  // A mobile base on the URDF's virtual joints (core/sim/mobile_base.h), driven by
  // set_base_velocity() only; and joints whose servos follow others (Justin's torso).
  std::optional<MobileBaseSpec> mobile_base;
  std::vector<JointCoupling> couplings;
  // Movable joints held rigidly at their initial position (with the mimic joints that follow
  // them): no Bullet link, no servo, their targets and teleports ignored, q keeps the
  // initial value. For joints no command reaches (ControlLoop: Justin's neck, idle arm and
  // hand): each link in the articulated-body dynamics costs as much as an arm link.
  std::vector<std::string> welded_joints;
};

// A contact point between two bodies. A body is a robot link (link >= 0, the first
// link of a body merged over fixed joints) or a scene object (object >= 0).
struct ContactPoint {
  std::string name_a, name_b;
  int link_a = -1, object_a = -1;
  int link_b = -1, object_b = -1;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();     // point on A
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();     // point on B
  Eigen::Vector3d n_BA_W = Eigen::Vector3d::UnitZ();  // normal from B towards A
  double distance_m = 0.0;                            // < 0 when penetrating
  double normal_force_N = 0.0;                        // last step
};

struct SimEvent {
  enum class Kind { kStateRestored, kInputRejected, kGrasped, kReleased };
  std::int64_t step = 0;
  Kind kind = Kind::kStateRestored;
  std::string what;     // e.g. "panda_joint4 velocity", "object 'mug' position", "mug"
  std::string message;  // a sentence for the log
};
[[nodiscard]] const char* to_string(SimEvent::Kind kind);

struct GripperState {
  GripperCommand command = GripperCommand::kNone;  // last open/close command
  double opening = 0.0;  // 0 = closed ... 1 = open (mean over the gripper joints)
  Eigen::VectorXd q;     // gripper joint positions, in GripperSpec::joints order
  int grasped_object = -1;
};

// A ray for Simulation::ray_cast, from p_WA to p_WB (the segment, not a half-line).
struct Ray {
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WB = Eigen::Vector3d::UnitZ();
};

// The first body a ray meets: a scene object (object >= 0) or a robot link (link >= 0,
// the first link of the body merged over fixed joints, as in ContactPoint).
struct RayHit {
  bool hit = false;
  double fraction = 1.0;                          // along A -> B at the hit point; 1 without a hit
  double distance_m = 0.0;                        // |hit - p_WA|; the ray's length without a hit
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // hit point (p_WB without a hit)
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  // surface normal at the hit (unit)
  int object = -1;
  int link = -1;
};

struct RayCastOptions {
  bool hit_robot = true;  // false: rays pass through every robot link
  // Model links the rays pass through; a link stands for its whole body (the links
  // merged with it over fixed joints), e.g. the hand a camera is mounted on.
  std::vector<int> ignored_links;
};

// Ways to break the state on purpose, to test the explosion guard.
enum class SimFault { kNanJointPosition, kNanObjectPose, kHugeJointTorque };

class Simulation {
 public:
  // Builds the world: the robot as a fixed-base multibody at X_WB (links joined by
  // fixed joints merged into one body), the scene's objects as rigid bodies.
  [[nodiscard]] static Expected<std::unique_ptr<Simulation>> create(const RobotModel& model,
                                                                    const SimRobotConfig& robot,
                                                                    const Scene& scene,
                                                                    const SimOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances by dt. Afterwards events() lists what happened (inputs rejected since
  // the last step, grasp/release, a restored state).
  void step();
  [[nodiscard]] std::int64_t step_count() const;
  [[nodiscard]] double time_s() const;  // step_count() * dt
  [[nodiscard]] double dt_s() const;

  // --- robot -----------------------------------------------------------------------
  [[nodiscard]] const RobotModel& model() const;
  [[nodiscard]] const Eigen::VectorXd& q() const;
  [[nodiscard]] const Eigen::VectorXd& qd() const;
  // Position + velocity targets (model.dof entries) for the joint servos. Positions are
  // clamped into the joint limits, velocities to the velocity limits. Entries of gripper
  // joints are ignored (set_gripper_command drives them). Non-finite input is rejected.
  void set_joint_targets(const Eigen::VectorXd& q_target, const Eigen::VectorXd& qd_target);
  [[nodiscard]] const Eigen::VectorXd& joint_targets() const;
  // Teleports the robot (zero velocity) and makes q the servo target; a grasped object
  // is released. The new state becomes the guard's last good snapshot.
  void set_joint_positions(const Eigen::VectorXd& q);
  // A joint torque (or force) applied during the next step only, on top of the servos.
  void add_joint_torque(int q_index, double tau);
  void set_gripper_command(GripperCommand command);
  // The mobile base's velocity for the next step only (its frame; a differential drive
  // takes v_x and omega): without one each step, it brakes to a standstill. Its joints'
  // entries in set_joint_targets are ignored. No-op without a base; non-finite is rejected.
  void set_base_velocity(const BaseVelocity& u_B);
  [[nodiscard]] const MobileBase* mobile_base() const;  // nullptr without one
  [[nodiscard]] GripperState gripper_state() const;
  [[nodiscard]] int grasped_object() const;               // -1 if none
  [[nodiscard]] std::string grasped_object_name() const;  // empty if none
  // X_WL of every model link (indexed like model().links), as of the last step.
  [[nodiscard]] const std::vector<Eigen::Isometry3d>& link_poses() const;
  [[nodiscard]] const Eigen::Isometry3d& link_pose(int link) const;
  // The wrench the environment exerts on the hand (the bodies from the flange on):
  // [force N; torque Nm about the flange origin], expressed in the flange frame.
  // Contacts with the world, self-contacts with the arm, and a grasped object's load.
  [[nodiscard]] const Vector6d& flange_wrench() const;
  // What the surroundings push on the hand and on the object it holds with, in W: the
  // contacts only. Unlike flange_wrench() the grip itself (fingers squeezing the object,
  // the attachment holding it) and the object's weight are not in it.
  [[nodiscard]] const Eigen::Vector3d& contact_force_W() const;
  // The surroundings near the hand and the object it holds, the kClearancePoints nearest:
  // per contact manifold (a pair of bodies) its nearest point among those Bullet keeps (a
  // millimetre or so apart at most; boxes against boxes only once they touch), and per
  // object the gap
  // between its bounding box and those of the hand's bodies when they are less than 2 cm
  // apart (a lower bound of the distance). Distance (m, < 0 when penetrating), the unit
  // normal from the surroundings towards the hand and the point on the hand's side. What the
  // control loop slows the approach with.
  static constexpr int kClearancePoints = 8;
  struct Clearance {
    struct Point {
      double distance_m = 0.0;
      Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
      Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // the point on the hand's side
      int object = -1;      // the scene object on the surroundings' side, -1 for the arm
      bool finger = false;  // the hand's side is a finger
    };
    std::array<Point, kClearancePoints> points;
    int count = 0;  // nearest first
  };
  [[nodiscard]] const Clearance& hand_clearance() const;
  // The surroundings near the robot's bodies outside the hand (base, torso, arm, head): per
  // body and scene object nearer than set_body_clearance_distance(), the nearest points
  // (GJK on the collision shapes, margins included), after each step. The held object is
  // the hand's, not in it. What the whole-body IK keeps the body away from the scene with.
  [[nodiscard]] const std::vector<BodyNear>& body_clearance() const;
  void set_body_clearance_distance(double distance_m);  // 0 (the default): not measured
  // What the scene pushes on the robot's bodies outside the hand: the largest force on one
  // body in the last step (N). The safety rule's 40 N holds for these bodies too.
  [[nodiscard]] double body_contact_force_N() const;
  // The grip: the sum of the normal forces between the hand and the object it holds (N).
  // 0 while nothing is held; fingers closing on an object not yet held push on the
  // surroundings, so that is in contact_force_W().
  [[nodiscard]] double grip_force_N() const;

  // --- scene -----------------------------------------------------------------------
  [[nodiscard]] const Scene& scene() const;
  [[nodiscard]] int object_count() const;
  [[nodiscard]] int object_index(const std::string& name) const;  // -1 if absent
  [[nodiscard]] Eigen::Isometry3d object_pose(int object) const;  // X_WO
  // [v; w] of the object's centre of mass, in W.
  [[nodiscard]] Vector6d object_velocity(int object) const;
  // Position along a prismatic scene joint (m, 0 = pose in the scene file); 0 without one.
  [[nodiscard]] double object_joint_position(int object) const;
  [[nodiscard]] bool object_sleeping(int object) const;
  // Teleports an object (zero velocity); releases it if it was grasped. The new state
  // becomes the guard's last good snapshot.
  void set_object_pose(int object, const Eigen::Isometry3d& X_WO);
  // A force at the object's frame origin during the next step only.
  void apply_object_force(int object, const Eigen::Vector3d& f_W);
  [[nodiscard]] std::vector<ContactPoint> contacts() const;

  // --- sensing ---------------------------------------------------------------------
  // Casts every ray against the bodies where they are now (closest hit; the colliders'
  // current poses, not the broadphase, which is stale before the first step). Boxes,
  // spheres and cylinders are hit exactly (analytic), hulls by Bullet's rayTestSingle
  // (core/sim/ray_caster.h). `hits` is resized to rays.size(). Out-of-range links in
  // options.ignored_links are ignored. Changes no state: a run that casts rays steps
  // exactly as one that does not.
  void ray_cast(const std::vector<Ray>& rays, std::vector<RayHit>* hits,
                const RayCastOptions& options = {}) const;

  // --- guard -----------------------------------------------------------------------
  [[nodiscard]] const std::vector<SimEvent>& events() const;
  [[nodiscard]] std::int64_t last_good_snapshot_step() const;
  void inject_fault_for_testing(SimFault fault);

 private:
  struct Impl;
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace scs
