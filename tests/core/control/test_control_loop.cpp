// The control tick: command -> TCP target -> IK -> joint targets -> physics -> sample.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/scenes.h"

namespace scs {
namespace {

std::unique_ptr<ControlLoop> make_loop(const std::string& robot = "panda") {
  const RobotSpec* spec = RobotRegistry::builtin().find(robot);
  if (spec == nullptr) throw std::runtime_error("the registry has no " + robot);
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, test::table_scene());
  if (!loop.ok()) throw std::runtime_error(loop.error().str());
  return std::move(loop.value());
}

void ticks(ControlLoop& loop, const Command& command, double seconds) {
  const auto n = static_cast<int>(std::lround(seconds / loop.sim().dt_s()));
  for (int i = 0; i < n; ++i) loop.tick(command);
}

Command twist(double vx, double vy, double vz, double wx = 0, double wy = 0, double wz = 0) {
  Command c;
  c.twist_W << vx, vy, vz, wx, wy, wz;
  return c;
}

double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

// Both shipped arms obey the basic rules of the tick.
class ControlLoopArms : public ::testing::TestWithParam<std::string> {};

TEST_P(ControlLoopArms, ZeroCommandKeepsTheTcpStill) {
  auto loop = make_loop(GetParam());
  const Command zero;
  ticks(*loop, zero, 0.5);  // settle
  const Eigen::Isometry3d X_0 = loop->tcp_pose();
  const Eigen::Isometry3d X_target_0 = loop->target_pose();
  const Eigen::VectorXd q_cmd_0 = loop->joint_command();
  double max_drift = 0.0, max_turn = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const SampleRecord r = loop->tick(zero);
    max_drift = std::max(max_drift, (r.X_WT.translation() - X_0.translation()).norm());
    max_turn = std::max(max_turn, angle_between(r.X_WT.linear(), X_0.linear()));
  }
  EXPECT_LT(max_drift, 1e-3) << "5 s of zero command";
  EXPECT_LT(max_turn, 1e-3);
  EXPECT_TRUE(loop->target_pose().matrix() == X_target_0.matrix()) << "the target does not drift";
  EXPECT_EQ(loop->joint_command(), q_cmd_0) << "nor do the joint targets";
}

TEST_P(ControlLoopArms, ConstantPlusXTwistMovesTheTcpAlongPlusX) {
  auto loop = make_loop(GetParam());
  ticks(*loop, Command{}, 0.2);
  const Eigen::Isometry3d X_0 = loop->tcp_pose();
  const Command forward = twist(0.05, 0, 0);
  double last_x = X_0.translation().x();
  for (int chunk = 0; chunk < 10; ++chunk) {
    ticks(*loop, forward, 0.1);
    const double x = loop->tcp_pose().translation().x();
    EXPECT_GT(x, last_x + 0.003) << "moving forward in every 0.1 s";
    last_x = x;
  }
  const Eigen::Isometry3d X_1 = loop->tcp_pose();
  const Eigen::Vector3d d = X_1.translation() - X_0.translation();
  EXPECT_NEAR(d.x(), 0.05, 0.004) << "1 s at 5 cm/s, small lag";
  EXPECT_LT(std::abs(d.y()), 2e-3);
  EXPECT_LT(std::abs(d.z()), 2e-3);
  EXPECT_LT(angle_between(X_1.linear(), X_0.linear()), 0.01);
  // Let go of the stick: it stops where the target is and stays.
  ticks(*loop, Command{}, 0.3);
  const Eigen::Vector3d p_stop = loop->tcp_pose().translation();
  EXPECT_LT((p_stop - loop->target_pose().translation()).norm(), 1e-3);
  const Eigen::VectorXd q_stop = loop->sim().q();
  ticks(*loop, Command{}, 2.0);
  EXPECT_LT((loop->tcp_pose().translation() - p_stop).norm(), 1e-3);
  EXPECT_LT((loop->sim().q() - q_stop).cwiseAbs().maxCoeff(), 1e-3) << "no null-space wandering";
}

TEST(ControlLoop, AngularTwistTurnsAboutTheTcp) {
  auto loop = make_loop();
  ticks(*loop, Command{}, 0.2);
  const Eigen::Isometry3d X_0 = loop->tcp_pose();
  ticks(*loop, twist(0, 0, 0, 0, 0, 0.2), 1.0);
  ticks(*loop, Command{}, 0.3);
  const Eigen::Isometry3d X_1 = loop->tcp_pose();
  const Eigen::AngleAxisd turn(X_1.linear() * X_0.linear().transpose());
  EXPECT_NEAR(turn.angle(), 0.2, 0.01);
  EXPECT_GT(turn.axis().z(), 0.99);
  EXPECT_LT((X_1.translation() - X_0.translation()).norm(), 2e-3);
}

// Absolute targets moving at `speed` in a straight line from the current target to p.
SampleRecord slide_to(ControlLoop& loop, const Eigen::Vector3d& p, double speed_m_s,
                      GripperCommand gripper = GripperCommand::kNone) {
  const Eigen::Vector3d start = loop.target_pose().translation();
  const int n = std::max(1, static_cast<int>((p - start).norm() / speed_m_s * 1000.0));
  Command c;
  c.gripper = gripper;
  SampleRecord r;
  for (int i = 1; i <= n; ++i) {
    c.X_WT = loop.target_pose();
    c.X_WT->translation() = start + (p - start) * (static_cast<double>(i) / n);
    r = loop.tick(c);
  }
  return r;
}

TEST(ControlLoop, AbsoluteTargetIsReached) {
  auto loop = make_loop();
  const Eigen::Isometry3d X_0 = loop->tcp_pose();
  const Eigen::Vector3d p = X_0.translation() + Eigen::Vector3d(0.0, 0.08, -0.10);
  slide_to(*loop, p, 0.2);
  ticks(*loop, Command{}, 0.5);
  EXPECT_LT((loop->tcp_pose().translation() - p).norm(), 1e-3);
  EXPECT_LT(angle_between(loop->tcp_pose().linear(), X_0.linear()), 5e-3);
}

bool has_event(const SampleRecord& r, SimEvent::Kind kind, const std::string& text) {
  for (const SimEvent& e : r.events) {
    if (e.kind == kind && e.message.find(text) != std::string::npos) return true;
  }
  return false;
}

// A target 13 cm away from one tick to the next: following it would need the joints at
// many times their speed limits. The loop refuses it (one event) and holds, instead of
// swinging the arm across at full joint speed; a target that moves on from where the hand
// is gets taken again.
TEST(ControlLoop, ATargetThatJumpsFasterThanTheArmCanFollowIsRefusedNotChased) {
  auto loop = make_loop();
  ticks(*loop, Command{}, 0.2);
  const Eigen::Isometry3d X_0 = loop->tcp_pose();
  const Eigen::Isometry3d X_target_0 = loop->target_pose();
  Command jump;
  jump.X_WT = X_0;
  jump.X_WT->translation() += Eigen::Vector3d(0.0, 0.08, -0.10);
  int refusals = 0;
  double max_move_m = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const SampleRecord r = loop->tick(jump);
    refusals += has_event(r, SimEvent::Kind::kInputRejected, "TCP target refused");
    max_move_m = std::max(max_move_m, (r.X_WT.translation() - X_0.translation()).norm());
  }
  EXPECT_EQ(refusals, 1) << "one event for the whole refusal";
  EXPECT_LT(max_move_m, 1e-3) << "the arm did not chase the target";
  EXPECT_TRUE(loop->target_pose().matrix() == X_target_0.matrix());
  // A target that moves on continuously from where the hand is: followed.
  const Eigen::Vector3d p = X_0.translation() + Eigen::Vector3d(0.0, 0.05, 0.0);
  slide_to(*loop, p, 0.1);
  ticks(*loop, Command{}, 0.3);
  EXPECT_LT((loop->tcp_pose().translation() - p).norm(), 1e-3);
}

// robot.yaml's max_joint_speed_rad_s below the URDF limits: a hand motion that needs
// faster joints is spread over more ticks, never commanding a joint faster than allowed.
TEST(ControlLoop, TheJointCommandNeverMovesFasterThanTheRobotsSpeedLimit) {
  RobotSpec spec = *RobotRegistry::builtin().find("panda");
  spec.max_joint_speed = Eigen::VectorXd::Constant(7, 0.2);  // URDF: 2.175 / 2.61 rad/s
  Expected<std::unique_ptr<ControlLoop>> made = ControlLoop::create(spec, test::table_scene());
  ASSERT_TRUE(made.ok()) << made.error().str();
  ControlLoop& loop = *made.value();
  const std::vector<int> arm = {0, 1, 2, 3, 4, 5, 6};
  for (int i : arm) EXPECT_DOUBLE_EQ(loop.joint_speed_limit()[i], 0.2);
  const Eigen::Vector3d p_0 = loop.tcp_pose().translation();
  Eigen::VectorXd q_last = loop.joint_command();
  double max_ratio = 0.0;
  // 0.15 m/s sideways and down needs joints faster than 0.2 rad/s.
  for (int i = 0; i < 1000; ++i) {
    loop.tick(twist(0.0, 0.12, -0.09));
    for (int k : arm) {
      const double v = std::abs(loop.joint_command()[k] - q_last[k]) / loop.sim().dt_s();
      max_ratio = std::max(max_ratio, v / 0.2);
    }
    q_last = loop.joint_command();
  }
  EXPECT_LE(max_ratio, 1.0 + 1e-12);
  EXPECT_GT(max_ratio, 0.999) << "the limit was reached: the motion was slowed by it";
  const double moved_m = (loop.tcp_pose().translation() - p_0).norm();
  EXPECT_GT(moved_m, 0.02) << "the hand still moves";
  EXPECT_LT(moved_m, 0.14) << "but slower than the 0.15 m/s commanded";
}

// Peak over 10 ms windows of what the surroundings push on the hand, over `seconds`.
double peak_contact_force_N(ControlLoop& loop, const Command& command, double seconds) {
  const auto n = static_cast<int>(std::lround(seconds / loop.sim().dt_s()));
  double window = 0.0, peak = 0.0;
  for (int i = 0; i < n; ++i) {
    loop.tick(command);
    window += loop.sim().contact_force_W().norm();
    if ((i + 1) % 10 == 0) {
      peak = std::max(peak, window / 10.0);
      window = 0.0;
    }
  }
  return peak;
}

TEST(ControlLoop, BlockedArmDoesNotWindUpItsTarget) {
  auto loop = make_loop();
  // Push down into the table for 6 s (the last 2 cm slowly: the force-limited approach):
  // the target stays within reach of the hand.
  ticks(*loop, twist(0, 0, -0.2), 6.0);
  const double lead = (loop->target_pose().translation() - loop->tcp_pose().translation()).norm();
  EXPECT_LT(lead, 0.05 + 2e-3);  // the leash, checked against the pose before the step
  EXPECT_GT(loop->tcp_pose().translation().z(), 0.0) << "the hand did not go through the table";
  // Still pushing, the hand presses on the table with about the force-limited approach's
  // 15 N (rigid contacts flicker from tick to tick: the mean over 0.2 s).
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < 200; ++i) {
    loop->tick(twist(0, 0, -0.2));
    f_W += loop->sim().contact_force_W() / 200.0;
  }
  EXPECT_GT(f_W.z(), 5.0) << f_W.transpose();
  EXPECT_LT(f_W.norm(), 25.0) << f_W.transpose();
  // Going up again responds at once instead of first unwinding a deep target.
  const double z = loop->tcp_pose().translation().z();
  ticks(*loop, twist(0, 0, 0.1), 1.0);
  EXPECT_GT(loop->tcp_pose().translation().z(), z + 0.03);
}

// Pressed into the table at a template's speed (5 cm/s) for 3 s: the force-limited
// approach holds the push near 15 N, never over 40 N in any 10 ms window. Without it the
// position servo (~100 kN/m at the hand) pressed with hundreds of newtons.
TEST_P(ControlLoopArms, PressingOnTheTableStaysUnderFortyNewtons) {
  auto loop = make_loop(GetParam());
  // Quickly down to 12 cm above the table, then at 5 cm/s on into it for 5 s.
  while (loop->tcp_pose().translation().z() > 0.12) loop->tick(twist(0, 0, -0.15));
  const Command down = twist(0, 0, -0.05);
  EXPECT_LT(peak_contact_force_N(*loop, down, 5.0), 40.0);
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < 200; ++i) {
    loop->tick(down);
    f_W += loop->sim().contact_force_W() / 200.0;
  }
  EXPECT_GT(f_W.z(), 5.0) << "it is on the table, pressing: " << f_W.transpose();
}

// The force-limited approach slows the hand only in its last 2 cm to a surface (measured
// exactly): straight down at 10 cm/s onto a clear part of the table, the IK target keeps
// the commanded speed until the hand is about 2 cm above where it first touches. (With a
// bounding-box bound of the distance the Panda slowed 6 cm above where it touched, and
// the arbitration reach timed out.)
TEST_P(ControlLoopArms, TheApproachSlowsOnlyInTheLastTwoCentimetres) {
  auto loop = make_loop(GetParam());
  ticks(*loop, twist(0, 0.15, 0), 2.0);  // 30 cm to the left: no object below
  ticks(*loop, Command{}, 0.3);
  const Command down = twist(0, 0, -0.1);
  const double dt = loop->sim().dt_s();
  double z_slow = NAN, z_touch = NAN;
  for (int i = 0; i < 10000 && std::isnan(z_touch); ++i) {
    const double z_ik = loop->ik_target_pose().translation().z();
    loop->tick(down);
    const double step = z_ik - loop->ik_target_pose().translation().z();
    const double z = loop->tcp_pose().translation().z();
    const Simulation::Clearance& near = loop->sim().hand_clearance();
    if (i > 100 && std::isnan(z_slow) && step < 0.099 * dt) {
      z_slow = z;
    }
    if (near.count > 0 && near.points[0].distance_m <= 0.0) z_touch = z;
  }
  ASSERT_FALSE(std::isnan(z_touch)) << "the hand reaches the table";
  ASSERT_FALSE(std::isnan(z_slow)) << "and slows before it";
  EXPECT_LT(z_slow - z_touch, 0.03) << "slowed at z = " << z_slow << ", touched at " << z_touch;
  EXPECT_GT(z_slow - z_touch, 0.005) << "slowed at z = " << z_slow << ", touched at " << z_touch;
}

TEST(ControlLoop, SampleRecordDescribesTheTick) {
  auto loop = make_loop();
  Command c = twist(0.01, 0, 0);
  c.buttons = 0b101;
  const SampleRecord r1 = loop->tick(c);
  const SampleRecord r2 = loop->tick(c);
  EXPECT_EQ(r1.step, 1);
  EXPECT_EQ(r2.step, 2);
  EXPECT_DOUBLE_EQ(r2.t_s, 0.002);
  EXPECT_EQ(r2.command.buttons, 0b101u);
  EXPECT_EQ(r2.command.twist_W, c.twist_W);
  EXPECT_EQ(r2.q.size(), loop->model().dof);
  EXPECT_EQ(r2.qd.size(), loop->model().dof);
  EXPECT_EQ(r2.q_target, loop->joint_command());
  EXPECT_TRUE(r2.X_WT_target.isApprox(loop->target_pose()));
  EXPECT_TRUE(r2.X_WT.isApprox(loop->tcp_pose()));
  EXPECT_EQ(r2.grasped_object, "");
  EXPECT_EQ(r2.gripper.command, GripperCommand::kOpen);
  EXPECT_TRUE(r2.events.empty());
  // A broken command is reported in the sample of its tick and changes nothing.
  Command bad = twist(NAN, 0, 0);
  const Eigen::Isometry3d X_target = loop->target_pose();
  const SampleRecord r3 = loop->tick(bad);
  ASSERT_EQ(r3.events.size(), 1u);
  EXPECT_EQ(r3.events[0].kind, SimEvent::Kind::kInputRejected);
  EXPECT_TRUE(loop->target_pose().matrix() == X_target.matrix());
  EXPECT_TRUE(r3.q.allFinite());
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, ControlLoopArms, ::testing::Values("panda", "jaco"));

// How each hand grasps a 5 cm cube from above: its grasp point (robot.yaml) at the cube's
// centre. The Jaco's closing fingers reach 4 cm past its tool frame, so aiming the tool
// frame there would scrape them on the table; its open hand spans more than the 10 cm
// between the cubes.
struct PickCase {
  std::string robot;
  bool clear_neighbour;
};

class Pick : public ::testing::TestWithParam<PickCase> {};

TEST_P(Pick, PicksUpTheRedCubeAndPutsItDown) {
  auto loop = make_loop(GetParam().robot);
  const int cube = loop->sim().object_index("red_cube");
  if (GetParam().clear_neighbour) {
    const int green = loop->sim().object_index("green_cube");
    Eigen::Isometry3d X = loop->sim().object_pose(green);
    X.translation() += Eigen::Vector3d(-0.1, 0.3, 0.0);
    loop->sim().set_object_pose(green, X);
  }
  const Eigen::Vector3d p_cube = loop->sim().object_pose(cube).translation();
  // The TCP where the grasp point is at the cube's centre, the hand pointing down.
  const Eigen::Vector3d p_grasp = p_cube - loop->tcp_pose().linear() * loop->X_TG().translation();
  // Straight-line targets at 0.25 m/s: above the cube, down around it.
  const auto go_to = [&](const Eigen::Vector3d& p, GripperCommand gripper) {
    return slide_to(*loop, p, 0.25, gripper);
  };
  go_to(p_cube + Eigen::Vector3d(0, 0, 0.12), GripperCommand::kOpen);
  go_to(p_grasp, GripperCommand::kNone);
  // Near the cube and the table the hand slows down (the force-limited approach): the
  // target held there, it arrives.
  Command hold;
  hold.X_WT = loop->target_pose();
  ticks(*loop, hold, 5.0);
  EXPECT_LT((loop->tcp_pose().translation() - p_grasp).norm(), 2e-3);
  EXPECT_EQ(loop->sim().grasped_object(), -1);

  Command close;
  close.gripper = GripperCommand::kClose;
  SampleRecord r;
  for (int i = 0; i < 1500; ++i) r = loop->tick(close);  // the fingers at their speed limit
  EXPECT_EQ(r.grasped_object, "red_cube");
  EXPECT_EQ(r.gripper.command, GripperCommand::kClose);

  const double tcp_z = loop->tcp_pose().translation().z();
  const double cube_z = loop->sim().object_pose(cube).translation().z();
  ticks(*loop, twist(0, 0, 0.1), 1.0);  // lift 10 cm
  ticks(*loop, Command{}, 0.3);
  EXPECT_EQ(loop->sim().grasped_object(), cube);
  const double lift = loop->tcp_pose().translation().z() - tcp_z;
  EXPECT_NEAR(lift, 0.10, 0.01);
  EXPECT_NEAR(loop->sim().object_pose(cube).translation().z() - cube_z, lift, 3e-3)
      << "the cube rose with the hand";

  Command open;
  open.gripper = GripperCommand::kOpen;
  r = loop->tick(open);
  EXPECT_EQ(r.grasped_object, "");
  bool released = false;
  for (const SimEvent& e : r.events) released = released || e.kind == SimEvent::Kind::kReleased;
  EXPECT_TRUE(released);
  ticks(*loop, Command{}, 1.5);
  EXPECT_NEAR(loop->sim().object_pose(cube).translation().z(), p_cube.z(), 3e-3);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, Pick,
                         ::testing::Values(PickCase{"panda", false}, PickCase{"jaco", true}),
                         [](const ::testing::TestParamInfo<PickCase>& c) { return c.param.robot; });

TEST(ControlLoop, SameCommandsGiveTheSameSamples) {
  auto run = [] {
    auto loop = make_loop();
    std::vector<double> trace;
    for (int i = 0; i < 1500; ++i) {
      const double t = 0.001 * i;
      Command c = twist(0.05 * std::sin(3 * t), 0.04 * std::cos(2 * t), -0.02, 0, 0, 0.1);
      if (i == 700) c.gripper = GripperCommand::kClose;
      const SampleRecord r = loop->tick(c);
      trace.insert(trace.end(), r.q.data(), r.q.data() + r.q.size());
      trace.insert(trace.end(), r.X_WT.data(), r.X_WT.data() + 16);
      trace.insert(trace.end(), r.wrench_F.data(), r.wrench_F.data() + 6);
    }
    return trace;
  };
  const std::vector<double> a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
}

// Every graspable object of the table scene (and the drawer handle) can be reached by
// every shipped arm: top-down on the table, horizontally into the shelf and at the drawer.
class Reach : public ::testing::TestWithParam<std::string> {};

TEST_P(Reach, EveryGraspableObjectOfTheTableScene) {
  const RobotSpec* spec = RobotRegistry::builtin().find(GetParam());
  ASSERT_NE(spec, nullptr) << GetParam() << " is shipped but not in the registry";
  auto loop = make_loop(GetParam());
  const Eigen::Matrix3d R_down = loop->tcp_pose().linear();  // home: pointing down
  const Eigen::Matrix3d R_forward =
      Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_down;
  const Eigen::Matrix3d R_left =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix() * R_down;
  const Eigen::VectorXd& home = loop->home();
  auto reachable = [&](const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                       const std::string& what) {
    Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
    goal.linear() = R;
    goal.translation() = p;
    const IkResult r = loop->ik().solve(goal, home, home);
    EXPECT_TRUE(r.converged) << GetParam() << " cannot reach " << what << " (error "
                             << r.position_error_m << " m)";
  };
  for (const SceneObject& o : test::table_scene().objects) {
    if (!o.graspable || o.joint) continue;  // the drawer: by its handle, below
    const Eigen::Vector3d p = o.X_WO.translation();
    if (o.X_WO.translation().y() > 0.35 && o.X_WO.translation().z() > 0.15) {
      reachable(p, R_left, o.name + " (on the shelf, from the open side)");
    } else {
      reachable(p + Eigen::Vector3d(0, 0, 0.05), R_down, o.name + " (from above)");
    }
  }
  const SceneObject* drawer = test::table_scene().find("drawer");
  reachable((drawer->X_WO * drawer->frames.at("handle")).translation(), R_forward,
            "the drawer handle");
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, Reach, ::testing::Values("panda", "jaco"));

}  // namespace
}  // namespace scs
