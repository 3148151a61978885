// Physics of the robot in the table scene: what a user would see go right or wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "core/common/precondition.h"
#include "core/robot/ik.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_registry.h"
#include "core/robot/urdf_loader.h"
#include "core/sim/scene.h"
#include "core/sim/simulation.h"

namespace scs {
namespace {

constexpr double kG = 9.81;

// The shipped Panda in the shipped table scene.
struct Panda {
  RobotSpec spec;
  RobotModel model;
  Scene scene;
  Eigen::VectorXd q_home;  // arm at home, gripper open
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();

  Panda() {
    const RobotSpec* s = RobotRegistry::builtin().find("panda");
    if (s == nullptr) throw std::runtime_error("the registry has no panda");
    spec = *s;
    Expected<RobotModel> m = load_urdf_file(spec.urdf_path);
    if (!m.ok()) throw std::runtime_error(m.error().str());
    model = std::move(m.value());
    Expected<Scene> sc = load_scene_by_name("table");
    if (!sc.ok()) throw std::runtime_error(sc.error().str());
    scene = std::move(sc.value());
    X_WB = scene.X_WB.value_or(spec.X_WB);
    q_home = Eigen::VectorXd::Zero(model.dof);
    for (std::size_t k = 0; k < spec.arm_joints.size(); ++k) {
      q_home[q_index(spec.arm_joints[k])] = spec.home_arm[static_cast<Eigen::Index>(k)];
    }
    for (const std::string& j : spec.gripper.joints)
      q_home[q_index(j)] = spec.gripper.open_position;
  }

  int q_index(const std::string& joint) const {
    return model.joints[static_cast<std::size_t>(model.joint_index(joint))].q_index;
  }

  std::unique_ptr<Simulation> sim(const SimOptions& options = {},
                                  const Eigen::VectorXd* q0 = nullptr) const {
    SimRobotConfig robot;
    robot.X_WB = X_WB;
    robot.gripper = spec.gripper;
    robot.flange_link = spec.flange_link;
    robot.q_initial = q0 ? *q0 : q_home;
    Expected<std::unique_ptr<Simulation>> s = Simulation::create(model, robot, scene, options);
    if (!s.ok()) throw std::runtime_error(s.error().str());
    s.value()->set_gripper_command(GripperCommand::kOpen);
    return std::move(s.value());
  }

  // Joint configuration with the TCP at X_WT (arm solved by IK, gripper open).
  Eigen::VectorXd ik(const Eigen::Isometry3d& X_WT, const Eigen::VectorXd& seed) const {
    const Kinematics kin(model, X_WB);
    const int flange = model.link_index(spec.flange_link);
    const int tcp = model.link_index(spec.tcp_link);
    const Eigen::Isometry3d X_FT =
        kin.link_pose(q_home, flange).inverse() * kin.link_pose(q_home, tcp);
    const IkSolver solver(kin, flange, X_FT);
    const IkResult r = solver.solve(X_WT, seed, q_home);
    if (!r.converged) throw std::runtime_error("IK did not converge");
    return r.q;
  }

  Eigen::Isometry3d tcp_home() const {
    return Kinematics(model, X_WB).link_pose(q_home, model.link_index(spec.tcp_link));
  }
};

const Panda& panda() {
  static const Panda p;
  return p;
}

void run(Simulation& sim, double seconds) {
  const auto n = static_cast<int>(std::lround(seconds / sim.dt_s()));
  for (int i = 0; i < n; ++i) sim.step();
}

bool has_event(const Simulation& sim, SimEvent::Kind kind) {
  for (const SimEvent& e : sim.events()) {
    if (e.kind == kind) return true;
  }
  return false;
}

double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

// --- objects ------------------------------------------------------------------------

TEST(Simulation, TableSceneStartsAtRestAndFallsAsleep) {
  auto sim = panda().sim();
  std::vector<Eigen::Isometry3d> start;
  for (int o = 0; o < sim->object_count(); ++o) start.push_back(sim->object_pose(o));
  run(*sim, 3.0);
  for (int o = 0; o < sim->object_count(); ++o) {
    const std::string& name = sim->scene().objects[static_cast<std::size_t>(o)].name;
    EXPECT_LT((sim->object_pose(o).translation() - start[static_cast<std::size_t>(o)].translation())
                  .norm(),
              2e-3)
        << name << " moved although nothing touched it";
    EXPECT_LT(
        angle_between(sim->object_pose(o).linear(), start[static_cast<std::size_t>(o)].linear()),
        1e-2)
        << name;
    // Resting objects sleep: they cost nothing per step.
    EXPECT_TRUE(sim->object_sleeping(o)) << name;
  }
}

TEST(Simulation, GravityDropsACubeOntoTheTableWhereItComesToRest) {
  auto sim = panda().sim();
  const int cube = sim->object_index("red_cube");
  ASSERT_GE(cube, 0);
  Eigen::Isometry3d X_WO = sim->object_pose(cube);
  const Eigen::Vector2d xy = X_WO.translation().head<2>();
  X_WO.translation().z() = 0.30;
  sim->set_object_pose(cube, X_WO);
  run(*sim, 0.2);
  // Free fall: z = z0 - g t^2 / 2 (a little air damping).
  EXPECT_NEAR(sim->object_pose(cube).translation().z(), 0.30 - 0.5 * kG * 0.2 * 0.2, 5e-3);
  EXPECT_LT(sim->object_velocity(cube)[2], -1.5);
  run(*sim, 1.8);
  const Eigen::Isometry3d X_end = sim->object_pose(cube);
  EXPECT_NEAR(X_end.translation().z(), 0.025, 2e-3) << "rests on the table top (z = 0)";
  EXPECT_LT((X_end.translation().head<2>() - xy).norm(), 5e-3) << "fell straight down";
  EXPECT_GT((X_end.linear() * Eigen::Vector3d::UnitZ()).z(), 0.999) << "landed flat";
  EXPECT_LT(sim->object_velocity(cube).norm(), 1e-2);
  run(*sim, 2.5);
  EXPECT_TRUE(sim->object_sleeping(cube));
  EXPECT_NEAR(sim->object_pose(cube).translation().z(), 0.025, 2e-3);
}

TEST(Simulation, DrawerSlidesAlongItsAxisOnlyAndWithinItsLimits) {
  auto sim = panda().sim();
  const int drawer = sim->object_index("drawer");
  ASSERT_GE(drawer, 0);
  const SceneObject& so = sim->scene().objects[static_cast<std::size_t>(drawer)];
  const Eigen::Vector3d axis_W = so.X_WO.linear() * so.joint->axis_O;
  const Eigen::Isometry3d X_0 = sim->object_pose(drawer);
  auto off_axis = [&] {
    const Eigen::Vector3d d = sim->object_pose(drawer).translation() - X_0.translation();
    return (d - d.dot(axis_W) * axis_W).norm();
  };
  // Pull it out hard: it stops at the upper limit.
  double max_position = 0.0;
  for (int i = 0; i < 1500; ++i) {
    sim->apply_object_force(drawer, 30.0 * axis_W);
    sim->step();
    max_position = std::max(max_position, sim->object_joint_position(drawer));
  }
  EXPECT_NEAR(sim->object_joint_position(drawer), so.joint->upper_m, 5e-3);
  EXPECT_LT(max_position, so.joint->upper_m + 5e-3);
  EXPECT_LT(off_axis(), 1e-3);
  EXPECT_LT(angle_between(sim->object_pose(drawer).linear(), X_0.linear()), 1e-2);
  // Sideways and upwards pushes do not move it.
  const double out = sim->object_joint_position(drawer);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d f(0.0, 30.0, 30.0);
    sim->apply_object_force(drawer, f - f.dot(axis_W) * axis_W);
    sim->step();
  }
  EXPECT_LT(off_axis(), 1e-3);
  EXPECT_NEAR(sim->object_joint_position(drawer), out, 2e-3);
  // Pushed back in, it stops at the lower limit.
  double min_position = 1.0;
  for (int i = 0; i < 2000; ++i) {
    sim->apply_object_force(drawer, -30.0 * axis_W);
    sim->step();
    min_position = std::min(min_position, sim->object_joint_position(drawer));
  }
  EXPECT_NEAR(sim->object_joint_position(drawer), so.joint->lower_m, 5e-3);
  EXPECT_GT(min_position, so.joint->lower_m - 5e-3);
  EXPECT_LT(off_axis(), 1e-3);
}

// --- robot --------------------------------------------------------------------------

TEST(Simulation, RobotHoldsItsHomePostureUnderGravity) {
  auto sim = panda().sim();
  const int tcp = panda().model.link_index(panda().spec.tcp_link);
  const Eigen::Vector3d p0 = sim->link_pose(tcp).translation();
  double max_q_error = 0.0, max_tcp_error = 0.0;
  for (int i = 0; i < 2000; ++i) {
    sim->step();
    max_q_error = std::max(max_q_error, (sim->q() - panda().q_home).cwiseAbs().maxCoeff());
    max_tcp_error = std::max(max_tcp_error, (sim->link_pose(tcp).translation() - p0).norm());
  }
  EXPECT_LT(max_q_error, 1e-4);
  EXPECT_LT(max_tcp_error, 1e-4);
  EXPECT_TRUE(sim->q().allFinite());
  EXPECT_TRUE(sim->events().empty());
}

TEST(Simulation, ServosTrackAStepWithSmallLagAndNoOvershoot) {
  auto sim = panda().sim();
  const int j4 = panda().q_index("panda_joint4");
  Eigen::VectorXd target = panda().q_home;
  target[j4] += 0.1;
  sim->set_joint_targets(target, Eigen::VectorXd::Zero(target.size()));
  double overshoot = 0.0;
  for (int i = 0; i < 100; ++i) {
    sim->step();
    overshoot = std::max(overshoot, sim->q()[j4] - target[j4]);
  }
  EXPECT_LT(std::abs(sim->q()[j4] - target[j4]), 5e-3) << "within 5% after 0.1 s";
  run(*sim, 0.3);
  EXPECT_LT(std::abs(sim->q()[j4] - target[j4]), 1e-4);
  EXPECT_LT(overshoot, 2e-3);
  // The other joints hardly notice.
  for (int i = 0; i < 7; ++i) {
    if (i != j4) {
      EXPECT_NEAR(sim->q()[i], panda().q_home[i], 2e-3) << "joint " << i;
    }
  }
}

TEST(Simulation, JointTorquesAreBoundedByTheEffortLimitAndJointsByTheirEndStops) {
  const Joint& joint =
      panda().model.joints[static_cast<std::size_t>(panda().model.joint_index("panda_joint7"))];
  const int j7 = joint.q_index;
  ASSERT_GT(joint.effort_limit, 0.0);
  // A push below the limit is held: the joint settles at a small deflection ...
  auto sim = panda().sim();
  for (int i = 0; i < 1000; ++i) {
    sim->add_joint_torque(j7, 0.5 * joint.effort_limit);
    sim->step();
  }
  EXPECT_LT(std::abs(sim->q()[j7] - panda().q_home[j7]), 0.3);
  EXPECT_LT(std::abs(sim->qd()[j7]), 1e-3) << "at rest: the servo balances the push";
  // ... one beyond it wins: the servo saturates and the joint is driven to its end stop,
  // where the mechanism (not the motor) holds it.
  auto weak = panda().sim();
  for (int i = 0; i < 1000; ++i) {
    weak->add_joint_torque(j7, 2.0 * joint.effort_limit);
    weak->step();
  }
  EXPECT_NEAR(weak->q()[j7], joint.upper, 0.02);
  EXPECT_LT(std::abs(weak->qd()[j7]), 1e-2);
  EXPECT_TRUE(weak->events().empty());
}

// --- grasping -----------------------------------------------------------------------

// Places the open hand around the red cube on the table (TCP at the cube centre).
std::unique_ptr<Simulation> hand_around_red_cube(Eigen::VectorXd* q_grasp,
                                                 Eigen::Isometry3d* X_WT_grasp) {
  const Panda& p = panda();
  const Scene& scene = p.scene;
  Eigen::Isometry3d X_WT = p.tcp_home();  // pointing down, fingers across the cube
  X_WT.translation() = scene.find("red_cube")->X_WO.translation();
  *q_grasp = p.ik(X_WT, p.q_home);
  *X_WT_grasp = X_WT;
  auto sim = p.sim({}, q_grasp);
  sim->set_joint_targets(*q_grasp, Eigen::VectorXd::Zero(q_grasp->size()));
  return sim;
}

// Moves the joint targets linearly from a to b in `seconds`, then holds for 0.3 s.
void move_joints(Simulation& sim, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                 double seconds) {
  const auto n = static_cast<int>(std::lround(seconds / sim.dt_s()));
  const Eigen::VectorXd qd = (b - a) / seconds;
  for (int i = 1; i <= n; ++i) {
    sim.set_joint_targets(a + (b - a) * (static_cast<double>(i) / n), qd);
    sim.step();
  }
  sim.set_joint_targets(b, Eigen::VectorXd::Zero(b.size()));
  run(sim, 0.3);
}

TEST(Simulation, ClosingOnACubeAttachesItAndLiftingCarriesIt) {
  Eigen::VectorXd q_grasp;
  Eigen::Isometry3d X_WT_grasp;
  auto sim = hand_around_red_cube(&q_grasp, &X_WT_grasp);
  const int cube = sim->object_index("red_cube");
  run(*sim, 0.05);
  EXPECT_EQ(sim->grasped_object(), -1) << "an open hand holds nothing";

  sim->set_gripper_command(GripperCommand::kClose);
  bool grasp_event = false;
  for (int i = 0; i < 500 && sim->grasped_object() < 0; ++i) {
    sim->step();
    for (const SimEvent& e : sim->events()) {
      grasp_event = grasp_event || (e.kind == SimEvent::Kind::kGrasped && e.what == "red_cube");
    }
  }
  ASSERT_EQ(sim->grasped_object(), cube);
  EXPECT_EQ(sim->grasped_object_name(), "red_cube");
  EXPECT_TRUE(grasp_event);
  run(*sim, 0.2);
  // The fingers stopped at the cube's faces (5 cm apart), they did not pass through it.
  const GripperState g = sim->gripper_state();
  EXPECT_NEAR(g.opening, 0.025 / 0.04, 0.06);
  EXPECT_EQ(g.command, GripperCommand::kClose);

  const int tcp = panda().model.link_index(panda().spec.tcp_link);
  const Eigen::Isometry3d X_TO_before = sim->link_pose(tcp).inverse() * sim->object_pose(cube);
  Eigen::Isometry3d X_WT_lift = X_WT_grasp;
  X_WT_lift.translation().z() += 0.15;
  const Eigen::VectorXd q_lift = panda().ik(X_WT_lift, q_grasp);
  move_joints(*sim, q_grasp, q_lift, 1.0);
  EXPECT_EQ(sim->grasped_object(), cube);
  EXPECT_NEAR(sim->object_pose(cube).translation().z(), 0.025 + 0.15, 0.01);
  const Eigen::Isometry3d X_TO_after = sim->link_pose(tcp).inverse() * sim->object_pose(cube);
  EXPECT_LT((X_TO_after.translation() - X_TO_before.translation()).norm(), 2e-3)
      << "the cube moves with the hand";

  // Held still in the air, the wrist feels the cube's weight (0.1 kg) pulling down.
  const Eigen::Matrix3d R_WF =
      sim->link_pose(panda().model.link_index(panda().spec.flange_link)).linear();
  const Eigen::Vector3d f_W = R_WF * sim->flange_wrench().head<3>();
  const double weight = panda().scene.find("red_cube")->mass_kg * kG;
  EXPECT_NEAR(f_W.z(), -weight, 0.15 * weight) << f_W.transpose();
  EXPECT_LT(f_W.head<2>().norm(), 0.15 * weight) << f_W.transpose();
}

// The surroundings push on the hand *and* what it holds: a held cube pressed onto the
// table is a contact force, even though no robot link touches anything.
TEST(Simulation, AHeldCubePressedOntoTheTableIsAContactForce) {
  Eigen::VectorXd q_grasp;
  Eigen::Isometry3d X_WT_grasp;
  auto sim = hand_around_red_cube(&q_grasp, &X_WT_grasp);
  const int cube = sim->object_index("red_cube");
  sim->set_gripper_command(GripperCommand::kClose);
  for (int i = 0; i < 500 && sim->grasped_object() < 0; ++i) sim->step();
  ASSERT_EQ(sim->grasped_object(), cube);

  Eigen::Isometry3d X_WT_up = X_WT_grasp;
  X_WT_up.translation().z() += 0.05;
  const Eigen::VectorXd q_up = panda().ik(X_WT_up, q_grasp);
  move_joints(*sim, q_grasp, q_up, 0.5);
  ASSERT_EQ(sim->grasped_object(), cube);
  EXPECT_LT(sim->contact_force_W().norm(), 0.5) << "held in the air: nothing pushes back";
  // The squeeze is the grip, reported apart: two fingers at most 40 N each.
  EXPECT_GT(sim->grip_force_N(), 5.0);
  EXPECT_LT(sim->grip_force_N(), 2 * 40.0 + 5.0);

  // Down to 1 cm below where the cube rests: the cube, not the fingers (their pads end
  // above the cube's bottom face), is pressed onto the table.
  Eigen::Isometry3d X_WT_down = X_WT_grasp;
  X_WT_down.translation().z() -= 0.01;
  const Eigen::VectorXd q_down = panda().ik(X_WT_down, q_up);
  move_joints(*sim, q_up, q_down, 0.5);
  ASSERT_EQ(sim->grasped_object(), cube);
  EXPECT_GT(sim->contact_force_W().z(), 5.0)
      << "the table pushes the held cube up: " << sim->contact_force_W().transpose();
}

TEST(Simulation, ClosingInFreeAirAttachesNothing) {
  auto sim = panda().sim();
  sim->set_gripper_command(GripperCommand::kClose);
  for (int i = 0; i < 1000; ++i) {
    sim->step();
    EXPECT_FALSE(has_event(*sim, SimEvent::Kind::kGrasped));
  }
  EXPECT_EQ(sim->grasped_object(), -1);
  EXPECT_LT(sim->gripper_state().opening, 0.05) << "the fingers closed all the way";
}

// A close (or open) command does not slam the fingers: they move at their URDF speed limit
// (Panda: 0.05 m/s per finger), so they touch an object gently.
TEST(Simulation, TheFingersMoveNoFasterThanTheirSpeedLimit) {
  auto sim = panda().sim();
  run(*sim, 0.1);
  const int finger = panda().q_index(panda().spec.gripper.joints[0]);
  const double v_limit = panda()
                             .model
                             .joints[static_cast<std::size_t>(
                                 panda().model.joint_index(panda().spec.gripper.joints[0]))]
                             .velocity_limit;
  ASSERT_DOUBLE_EQ(v_limit, 0.05);
  for (GripperCommand command : {GripperCommand::kClose, GripperCommand::kOpen}) {
    sim->set_gripper_command(command);
    double max_speed = 0.0;
    for (int i = 0; i < 1200; ++i) {
      sim->step();
      max_speed = std::max(max_speed, std::abs(sim->qd()[finger]));
    }
    // The finger servo follows the goal ramp with a little overshoot.
    EXPECT_LT(max_speed, 1.2 * v_limit) << to_string(command);
    EXPECT_GT(max_speed, 0.9 * v_limit) << to_string(command) << ": moving at the limit";
  }
  EXPECT_GT(sim->gripper_state().opening, 0.95) << "open again within 1.2 s";
}

TEST(Simulation, OpeningReleasesTheCubeWhichFallsBackOntoTheTable) {
  Eigen::VectorXd q_grasp;
  Eigen::Isometry3d X_WT;
  auto sim = hand_around_red_cube(&q_grasp, &X_WT);
  const int cube = sim->object_index("red_cube");
  sim->set_gripper_command(GripperCommand::kClose);
  run(*sim, 0.4);
  ASSERT_EQ(sim->grasped_object(), cube);
  X_WT.translation().z() += 0.10;
  move_joints(*sim, q_grasp, panda().ik(X_WT, q_grasp), 0.8);
  ASSERT_EQ(sim->grasped_object(), cube);
  EXPECT_GT(sim->object_pose(cube).translation().z(), 0.1);

  sim->set_gripper_command(GripperCommand::kOpen);
  sim->step();
  EXPECT_EQ(sim->grasped_object(), -1);
  EXPECT_TRUE(has_event(*sim, SimEvent::Kind::kReleased));
  run(*sim, 1.5);
  EXPECT_NEAR(sim->object_pose(cube).translation().z(), 0.025, 3e-3) << "back on the table";
  EXPECT_GT(sim->gripper_state().opening, 0.95);
}

// --- explosion guard ----------------------------------------------------------------

struct Recorded {
  Eigen::VectorXd q, qd;
  std::vector<Eigen::Isometry3d> objects;
};

Recorded record(const Simulation& sim) {
  Recorded r{sim.q(), sim.qd(), {}};
  for (int o = 0; o < sim.object_count(); ++o) r.objects.push_back(sim.object_pose(o));
  return r;
}

// Runs 150 steps with the arm moving (so the snapshot differs from the start), returns
// the state at the last snapshot (step 100).
Recorded run_to_snapshot(Simulation& sim) {
  Eigen::VectorXd target = panda().q_home;
  Recorded at_snapshot;
  for (int i = 0; i < 150; ++i) {
    target[0] = panda().q_home[0] + 0.2 * std::sin(0.01 * i);
    sim.set_joint_targets(target, Eigen::VectorXd::Zero(target.size()));
    sim.step();
    if (sim.step_count() == 100) at_snapshot = record(sim);
  }
  return at_snapshot;
}

void expect_restored(const Simulation& sim, const Recorded& good) {
  ASSERT_TRUE(has_event(sim, SimEvent::Kind::kStateRestored));
  EXPECT_EQ(sim.last_good_snapshot_step(), 100);
  ASSERT_TRUE(sim.q().allFinite());
  ASSERT_TRUE(sim.qd().allFinite());
  for (int i = 0; i < sim.q().size(); ++i) {
    EXPECT_EQ(sim.q()[i], good.q[i]) << "joint " << i;
    EXPECT_EQ(sim.qd()[i], good.qd[i]) << "joint " << i;
  }
  for (int o = 0; o < sim.object_count(); ++o) {
    EXPECT_TRUE(sim.object_pose(o).matrix() == good.objects[static_cast<std::size_t>(o)].matrix())
        << sim.scene().objects[static_cast<std::size_t>(o)].name;
  }
}

void expect_keeps_running(Simulation& sim) {
  sim.set_joint_targets(panda().q_home, Eigen::VectorXd::Zero(panda().q_home.size()));
  run(sim, 1.0);
  EXPECT_TRUE(sim.q().allFinite());
  EXPECT_LT((sim.q() - panda().q_home).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_FALSE(has_event(sim, SimEvent::Kind::kStateRestored));
}

TEST(SimulationGuard, NanJointPositionIsReplacedByTheLastGoodSnapshot) {
  auto sim = panda().sim();
  const Recorded good = run_to_snapshot(*sim);
  sim->inject_fault_for_testing(SimFault::kNanJointPosition);
  sim->step();
  expect_restored(*sim, good);
  EXPECT_NE(sim->events().front().what.find("position"), std::string::npos)
      << sim->events().front().message;
  expect_keeps_running(*sim);
}

TEST(SimulationGuard, ExplodingJointVelocityIsRestored) {
  auto sim = panda().sim();
  const Recorded good = run_to_snapshot(*sim);
  sim->inject_fault_for_testing(SimFault::kHugeJointTorque);
  sim->step();
  expect_restored(*sim, good);
  EXPECT_NE(sim->events().front().message.find("velocity"), std::string::npos)
      << sim->events().front().message;
  expect_keeps_running(*sim);
}

TEST(SimulationGuard, NanObjectPoseIsRestored) {
  auto sim = panda().sim();
  const Recorded good = run_to_snapshot(*sim);
  sim->inject_fault_for_testing(SimFault::kNanObjectPose);
  sim->step();
  expect_restored(*sim, good);
  EXPECT_NE(sim->events().front().what.find("object"), std::string::npos);
  expect_keeps_running(*sim);
}

TEST(SimulationGuard, NonFiniteInputsAreRejectedAndReported) {
  auto sim = panda().sim();
  Eigen::VectorXd bad = panda().q_home;
  bad[2] = std::nan("");
  sim->set_joint_targets(bad, Eigen::VectorXd::Zero(bad.size()));
  sim->step();
  EXPECT_TRUE(has_event(*sim, SimEvent::Kind::kInputRejected));
  EXPECT_EQ(sim->joint_targets(), panda().q_home) << "the previous targets stay";
  sim->apply_object_force(0, Eigen::Vector3d(INFINITY, 0, 0));
  sim->set_object_pose(1, Eigen::Isometry3d(Eigen::Translation3d(NAN, 0, 0)));
  sim->step();
  EXPECT_EQ(
      std::count_if(sim->events().begin(), sim->events().end(),
                    [](const SimEvent& e) { return e.kind == SimEvent::Kind::kInputRejected; }),
      2);
  run(*sim, 0.5);
  EXPECT_TRUE(sim->q().allFinite());
  EXPECT_LT((sim->q() - panda().q_home).cwiseAbs().maxCoeff(), 1e-4);
}

// A caller's bug (a vector of another robot's size, an index past the end) is not input
// to survive: it stops the caller with what was wrong and where it was caught.
TEST(SimulationGuard, WrongSizesAndIndicesAreProgrammerErrorsNamingWhatWasWrong) {
  auto sim = panda().sim();
  const Eigen::VectorXd three = Eigen::VectorXd::Zero(3);
  try {
    sim->set_joint_targets(three, three);
    FAIL() << "a 3-entry target was accepted by a 9-joint robot";
  } catch (const PreconditionError& e) {
    EXPECT_STREQ(e.what(), "joint targets have 3/3 entries, expected 9");
    EXPECT_NE(e.where().find("core/sim/simulation.cpp:"), std::string::npos) << e.where();
  }
  EXPECT_THROW(sim->set_joint_positions(three), PreconditionError);
  EXPECT_THROW(sim->add_joint_torque(9, 1.0), PreconditionError);
  EXPECT_THROW(sim->set_object_pose(sim->object_count(), Eigen::Isometry3d::Identity()),
               PreconditionError);
  EXPECT_THROW(sim->apply_object_force(-1, Eigen::Vector3d::Zero()), PreconditionError);
  EXPECT_EQ(sim->joint_targets(), panda().q_home) << "nothing was applied";
}

// --- determinism --------------------------------------------------------------------

// A scripted run with arm motion, a dropped cube, a grasp attempt and a release.
std::vector<double> scripted_run(int steps) {
  auto sim = panda().sim();
  const int cube = sim->object_index("green_cube");
  Eigen::Isometry3d X_WO = sim->object_pose(cube);
  X_WO.translation().z() += 0.2;
  X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  sim->set_object_pose(cube, X_WO);
  std::vector<double> trace;
  Eigen::VectorXd target = panda().q_home;
  for (int i = 0; i < steps; ++i) {
    const double t = i * sim->dt_s();
    target[0] = panda().q_home[0] + 0.3 * std::sin(2.0 * t);
    target[3] = panda().q_home[3] + 0.2 * std::sin(3.0 * t);
    sim->set_joint_targets(target, Eigen::VectorXd::Zero(target.size()));
    if (i == 500) sim->set_gripper_command(GripperCommand::kClose);
    if (i == 1500) sim->set_gripper_command(GripperCommand::kOpen);
    sim->step();
    trace.insert(trace.end(), sim->q().data(), sim->q().data() + sim->q().size());
    trace.insert(trace.end(), sim->qd().data(), sim->qd().data() + sim->qd().size());
    for (int o = 0; o < sim->object_count(); ++o) {
      const Eigen::Matrix4d X = sim->object_pose(o).matrix();
      trace.insert(trace.end(), X.data(), X.data() + 16);
    }
    trace.insert(trace.end(), sim->flange_wrench().data(), sim->flange_wrench().data() + 6);
  }
  return trace;
}

TEST(Simulation, SameInputsGiveBitIdenticalRuns) {
  const std::vector<double> a = scripted_run(2000);
  const std::vector<double> b = scripted_run(2000);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  // And the run did something: the cube fell and the arm moved.
  const std::size_t per_step = a.size() / 2000;
  EXPECT_GT(std::abs(a[per_step * 1999] - a[0]), 0.1);
}

TEST(Simulation, RejectsModelsItCannotDrive) {
  const Panda& p = panda();
  SimRobotConfig robot;
  robot.flange_link = "no_such_link";
  const auto bad_flange = Simulation::create(p.model, robot, p.scene);
  ASSERT_FALSE(bad_flange.ok());
  EXPECT_NE(bad_flange.error().message.find("no_such_link"), std::string::npos);
  robot.flange_link = p.spec.flange_link;
  robot.gripper.joints = {"panda_finger_joint9"};
  const auto bad_gripper = Simulation::create(p.model, robot, p.scene);
  ASSERT_FALSE(bad_gripper.ok());
  EXPECT_NE(bad_gripper.error().message.find("panda_finger_joint9"), std::string::npos);
  robot.gripper = p.spec.gripper;
  robot.welded_joints = {"panda_hand_joint"};  // a fixed joint
  const auto bad_weld = Simulation::create(p.model, robot, p.scene);
  ASSERT_FALSE(bad_weld.ok());
  EXPECT_EQ(bad_weld.error().message, "welded joint 'panda_hand_joint' is not a movable joint");
}

// A welded joint is held rigidly at its initial position: its link does not sag under
// gravity (a servoed one does, by a little), its target is ignored, and the mimic follower
// of a welded master is welded with it. The joints around it still move.
TEST(Simulation, WeldedJointsHoldTheirInitialPositionExactly) {
  const Panda& p = panda();
  SimRobotConfig robot;
  robot.X_WB = p.X_WB;
  robot.flange_link = p.spec.flange_link;
  robot.q_initial = p.q_home;
  robot.welded_joints = {"panda_joint6", "panda_finger_joint1"};
  auto made = Simulation::create(p.model, robot, p.scene);
  ASSERT_TRUE(made.ok()) << made.error().str();
  Simulation& sim = *made.value();
  const int q4 = p.q_index("panda_joint4"), q6 = p.q_index("panda_joint6");
  const int f1 = p.q_index("panda_finger_joint1"), f2 = p.q_index("panda_finger_joint2");
  const int link6 = p.model.link_index("panda_link6"), link7 = p.model.link_index("panda_link7");
  const Eigen::Isometry3d X_67 = sim.link_pose(link6).inverse() * sim.link_pose(link7);
  Eigen::VectorXd target = p.q_home;
  target[q4] += 0.2;
  target[q6] += 0.5;
  target[f1] = 0.0;
  for (int i = 0; i < 500; ++i) {
    sim.set_joint_targets(target, Eigen::VectorXd::Zero(p.model.dof));
    sim.step();
  }
  EXPECT_EQ(sim.q()[q6], p.q_home[q6]);
  EXPECT_EQ(sim.q()[f1], p.q_home[f1]);
  EXPECT_EQ(sim.q()[f2], p.q_home[f1]);
  const Eigen::Isometry3d X_67_after = sim.link_pose(link6).inverse() * sim.link_pose(link7);
  EXPECT_TRUE(X_67_after.isApprox(X_67, 1e-12)) << (X_67_after.matrix() - X_67.matrix());
  EXPECT_NEAR(sim.q()[q4], target[q4], 1e-3);
}

}  // namespace
}  // namespace scs
