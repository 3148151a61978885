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

TEST(ControlLoop, AbsoluteTargetIsReached) {
  auto loop = make_loop();
  Command go;
  go.X_WT = loop->tcp_pose();
  go.X_WT->translation() += Eigen::Vector3d(0.0, 0.08, -0.10);
  ticks(*loop, go, 1.5);
  EXPECT_LT((loop->tcp_pose().translation() - go.X_WT->translation()).norm(), 1e-3);
  EXPECT_LT(angle_between(loop->tcp_pose().linear(), go.X_WT->linear()), 5e-3);
}

TEST(ControlLoop, BlockedArmDoesNotWindUpItsTarget) {
  auto loop = make_loop();
  // Push down into the table for 3 s: the target stays within reach of the hand.
  ticks(*loop, twist(0, 0, -0.2), 3.0);
  const double lead = (loop->target_pose().translation() - loop->tcp_pose().translation()).norm();
  EXPECT_LT(lead, 0.05 + 2e-3);  // the leash, checked against the pose before the step
  EXPECT_GT(loop->tcp_pose().translation().z(), 0.0) << "the hand did not go through the table";
  // The wrist feels the table pushing back up.
  const int flange = loop->model().link_index(loop->spec().flange_link);
  const Eigen::Vector3d f_W =
      loop->sim().link_pose(flange).linear() * loop->sim().flange_wrench().head<3>();
  EXPECT_GT(f_W.z(), 5.0) << f_W.transpose();
  // Going up again responds at once instead of first unwinding a deep target.
  const double z = loop->tcp_pose().translation().z();
  ticks(*loop, twist(0, 0, 0.1), 1.0);
  EXPECT_GT(loop->tcp_pose().translation().z(), z + 0.03);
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

// How each hand grasps a 5 cm cube from above. The Jaco's TCP (j2s7s300_end_effector)
// lies at its fingertips, which would scrape the table with the TCP at the cube's centre,
// and its open hand spans more than the 10 cm between the cubes.
struct PickCase {
  std::string robot;
  double tcp_above_centre_m;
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
  const Eigen::Vector3d p_grasp = p_cube + Eigen::Vector3d(0, 0, GetParam().tcp_above_centre_m);
  // Straight-line targets at 0.25 m/s: above the cube, down around it.
  auto go_to = [&](const Eigen::Vector3d& p, GripperCommand gripper) {
    const Eigen::Vector3d start = loop->target_pose().translation();
    const int n = std::max(1, static_cast<int>((p - start).norm() / 0.25 * 1000.0));
    Command c;
    c.gripper = gripper;
    SampleRecord r;
    for (int i = 1; i <= n; ++i) {
      c.X_WT = loop->target_pose();
      c.X_WT->translation() = start + (p - start) * (static_cast<double>(i) / n);
      r = loop->tick(c);
    }
    return r;
  };
  go_to(p_cube + Eigen::Vector3d(0, 0, 0.12), GripperCommand::kOpen);
  go_to(p_grasp, GripperCommand::kNone);
  ticks(*loop, Command{}, 0.3);
  EXPECT_LT((loop->tcp_pose().translation() - p_grasp).norm(), 2e-3);
  EXPECT_EQ(loop->sim().grasped_object(), -1);

  Command close;
  close.gripper = GripperCommand::kClose;
  SampleRecord r;
  for (int i = 0; i < 600; ++i) r = loop->tick(close);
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
                         ::testing::Values(PickCase{"panda", 0.0, false},
                                           PickCase{"jaco", 0.02, true}),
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
