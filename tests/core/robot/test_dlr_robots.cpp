// DLR's EDAN and Rollin' Justin as shipped: the arm has the LWR-III's published lengths,
// Justin's torso its published heights, the coupled torso joint keeps the upper body's
// orientation, and one grasp command closes every finger of the hands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>

#include "core/control/control_loop.h"
#include "core/robot/joint_coupling.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/test_paths.h"

namespace scs {
namespace {

Robot shipped(const char* id) {
  const RobotSpec* spec = RobotRegistry::builtin().find(id);
  EXPECT_NE(spec, nullptr) << id;
  if (!spec) return {};
  auto robot = load_robot(*spec);
  EXPECT_TRUE(robot.ok()) << robot.error().str();
  return robot.ok() ? std::move(robot.value()) : Robot{};
}

// The shipped robot `id` on a bare floor (or `scene`), as the GUI and the trials build it.
std::unique_ptr<ControlLoop> shipped_loop(const char* id, const ControlLoopOptions& options = {},
                                          const std::string& scene_file = "") {
  const RobotSpec* spec = RobotRegistry::builtin().find(id);
  EXPECT_NE(spec, nullptr) << id;
  if (!spec) return nullptr;
  Expected<Scene> scene =
      scene_file.empty()
          ? load_scene_string(
                "name: floor\nrobot:\n  base: {xyz: [0, 0, 0]}\nobjects:\n  - {name: floor, "
                "shape: box, size: [6, 6, 0.1], mass: 0, pose: {xyz: [0, 0, -0.05]}}\n",
                "floor")
          : load_scene_file(scene_file);
  EXPECT_TRUE(scene.ok()) << scene.error().str();
  if (!scene.ok()) return nullptr;
  auto made = ControlLoop::create(*spec, scene.value(), options);
  EXPECT_TRUE(made.ok()) << made.error().str();
  return made.ok() ? std::move(made.value()) : nullptr;
}

int link(const Robot& r, const std::string& name) {
  const int i = r.model.link_index(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

// The LWR-III at its zero pose, in its arm base frame: the shoulder (joint 2 axis) 0.3105 m
// above the base, upper arm 0.40, forearm 0.39, wrist (joint 6) to flange 0.078, all along
// the base's z axis.
void expect_lwr_lengths(const Robot& r, const std::string& prefix) {
  const Kinematics kin(r.model);
  const auto X = kin.forward(Eigen::VectorXd::Zero(r.model.dof));
  const Eigen::Isometry3d X_WA = X[static_cast<std::size_t>(link(r, prefix + "arm_base"))];
  auto p_A = [&](const std::string& l) {
    return Eigen::Vector3d(X_WA.inverse() *
                           X[static_cast<std::size_t>(link(r, prefix + l))].translation());
  };
  const double tol = 1e-9;
  EXPECT_TRUE(p_A("link2").isApprox(Eigen::Vector3d(0, 0, 0.3105), tol))
      << prefix << p_A("link2").transpose();
  EXPECT_TRUE(p_A("link4").isApprox(Eigen::Vector3d(0, 0, 0.7105), tol))
      << prefix << p_A("link4").transpose();
  EXPECT_TRUE(p_A("link6").isApprox(Eigen::Vector3d(0, 0, 1.1005), tol))
      << prefix << p_A("link6").transpose();
  EXPECT_TRUE(p_A("flange").isApprox(Eigen::Vector3d(0, 0, 1.1785), tol))
      << prefix << p_A("flange").transpose();
  // The kardanic wrist: joints 6 and 7 intersect at the wrist point, at right angles.
  const Joint& j6 =
      r.model.joints[static_cast<std::size_t>(r.model.joint_index(prefix + "joint6"))];
  const Joint& j7 =
      r.model.joints[static_cast<std::size_t>(r.model.joint_index(prefix + "joint7"))];
  EXPECT_TRUE(j7.X_PJ.translation().isZero(tol)) << prefix;
  EXPECT_NEAR(j6.axis_J.dot(j7.X_PJ.linear() * j7.axis_J), 0.0, tol) << prefix;
  EXPECT_NEAR(j6.lower, -45.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(j7.upper, 135.0 * M_PI / 180.0, 1e-9);
}

TEST(DlrRobots, EdanArmHasTheLwrIIILengths) { expect_lwr_lengths(shipped("edan"), "edan_"); }

TEST(DlrRobots, JustinArmsHaveTheLwrIIILengths) {
  const Robot r = shipped("justin");
  expect_lwr_lengths(r, "justin_right_");
  expect_lwr_lengths(r, "justin_left_");
}

TEST(DlrRobots, JustinTorsoHeightsAndShoulderWidth) {
  const Robot r = shipped("justin");
  const Kinematics kin(r.model);
  const auto X = kin.forward(Eigen::VectorXd::Zero(r.model.dof));
  auto z = [&](const char* l) { return X[static_cast<std::size_t>(link(r, l))].translation().z(); };
  EXPECT_NEAR(z("justin_torso_link1"), 0.59, 1e-12);                  // pan joint
  EXPECT_NEAR(z("justin_torso_link2"), 0.59 + 0.1055, 1e-12);         // tilt axis
  EXPECT_NEAR(z("justin_torso_link3"), 0.59 + 0.1055 + 0.30, 1e-12);  // first link
  EXPECT_NEAR(z("justin_torso_link4"), 0.59 + 0.1055 + 0.60, 1e-12);  // second link
  // Shoulders (joint 2 centres) 0.512 m apart; the arms leave the chest 30 deg below level.
  const Eigen::Vector3d p_r =
      X[static_cast<std::size_t>(link(r, "justin_right_link2"))].translation();
  const Eigen::Vector3d p_l =
      X[static_cast<std::size_t>(link(r, "justin_left_link2"))].translation();
  EXPECT_NEAR((p_l - p_r).norm(), 0.512, 1e-9);
  const Eigen::Vector3d z_r =
      X[static_cast<std::size_t>(link(r, "justin_right_link1"))].linear().col(2);
  EXPECT_NEAR(std::asin(-z_r.z()), 30.0 * M_PI / 180.0, 1e-9);
  // About 1.9 m tall: the head's top (its collision box) above the floor.
  const Link& head = r.model.links[static_cast<std::size_t>(link(r, "justin_head"))];
  ASSERT_FALSE(head.collisions.empty());
  const Geometry& box = head.collisions[0];
  const double top = z("justin_head") + box.X_LG.translation().z() + 0.5 * box.box_size_m.z();
  EXPECT_NEAR(top, 1.9, 0.05);
}

// q2, q3 drawn inside Justin's coupled range q3 in [max(0, -q2), 135 deg - max(0, q2)],
// q4 from the coupling: the chest keeps its orientation relative to the pan frame.
TEST(DlrRobots, JustinTorsoCouplingKeepsTheUpperBodyOrientation) {
  const Robot r = shipped("justin");
  const Kinematics kin(r.model);
  const auto q_of = [&](const char* j) {
    return r.model.joints[static_cast<std::size_t>(r.model.joint_index(j))].q_index;
  };
  const int pan = link(r, "justin_torso_link1"), chest = link(r, "justin_torso_link4");
  const int shoulder = link(r, "justin_right_arm_base");
  Eigen::VectorXd q = r.home_q();
  const auto X0 = kin.forward(q);
  const Eigen::Matrix3d R_PS0 = X0[static_cast<std::size_t>(pan)].linear().transpose() *
                                X0[static_cast<std::size_t>(shoulder)].linear();
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double deg = M_PI / 180.0;
  double worst_rad = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double q2 = (-90.0 + 180.0 * u(rng)) * deg;
    const double lo = std::max(0.0, -q2), hi = 135.0 * deg - std::max(0.0, q2);
    q[q_of("justin_torso_joint1")] = (-120.0 + 240.0 * u(rng)) * deg;
    q[q_of("justin_torso_joint2")] = q2;
    q[q_of("justin_torso_joint3")] = lo + (hi - lo) * u(rng);
    q[q_of("justin_torso_joint4")] = 123.0;  // whatever was there: the coupling overwrites it
    apply_couplings(r.spec, r.model, q);
    const double q4 = q[q_of("justin_torso_joint4")];
    EXPECT_GE(q4, r.model.lower_limits()[q_of("justin_torso_joint4")] - 1e-12);
    EXPECT_LE(q4, r.model.upper_limits()[q_of("justin_torso_joint4")] + 1e-12);
    const auto X = kin.forward(q);
    const Eigen::Matrix3d R_PS = X[static_cast<std::size_t>(pan)].linear().transpose() *
                                 X[static_cast<std::size_t>(shoulder)].linear();
    worst_rad = std::max(worst_rad, Eigen::AngleAxisd(R_PS0.transpose() * R_PS).angle());
    // The chest is upright in the pan frame, whatever the tilt.
    EXPECT_NEAR(X[static_cast<std::size_t>(chest)].linear().col(2).z(), 1.0, 1e-9);
  }
  EXPECT_LT(worst_rad, 1e-9);
}

// The grasp command drives one joint per hand; every other finger joint is its <mimic>.
void expect_one_command_closes_the_hand(const Robot& r, std::size_t fingers) {
  ASSERT_EQ(r.spec.gripper.joints.size(), 1u);
  const int master = r.model.joint_index(r.spec.gripper.joints[0]);
  std::size_t followers = 0;
  for (const Joint& j : r.model.joints) {
    if (j.mimic && j.mimic->master_joint == master) ++followers;
  }
  EXPECT_EQ(followers + 1, 3 * fingers);
  EXPECT_EQ(r.spec.gripper.finger_links.size(), 3 * fingers);
  Eigen::VectorXd q = r.home_q();
  const int mq = r.model.joints[static_cast<std::size_t>(master)].q_index;
  for (double cmd : {r.spec.gripper.open_position, r.spec.gripper.closed_position}) {
    q[mq] = cmd;
    r.model.apply_mimic(&q);
    for (const Joint& j : r.model.joints) {
      if (!j.mimic || j.mimic->master_joint != master) continue;
      const double v = q[j.q_index];
      EXPECT_GE(v, j.lower - 1e-9) << j.name;
      EXPECT_LE(v, j.upper + 1e-9) << j.name;
      // Open: every phalanx straight (base joints spread like the master); closed: every
      // phalanx bent by at least 0.5 rad.
      if (cmd == r.spec.gripper.open_position) {
        EXPECT_NEAR(v, j.mimic->multiplier == 1.0 ? cmd : 0.0, 1e-9) << j.name;
      } else {
        EXPECT_GE(v, 0.5) << j.name;
      }
    }
  }
}

TEST(DlrRobots, OneGraspCommandDrivesEveryFinger) {
  expect_one_command_closes_the_hand(shipped("justin"), 4);  // DLR Hand II
  expect_one_command_closes_the_hand(shipped("edan"), 5);    // DLR/HIT Hand II, 15 joints
}

TEST(DlrRobots, HomeIsInsideTheLimitsAndHandsInFrontOfTheRobot) {
  for (const char* id : {"edan", "justin"}) {
    const Robot r = shipped(id);
    const Eigen::VectorXd q = r.home_q();
    const Eigen::VectorXd lo = r.model.lower_limits(), hi = r.model.upper_limits();
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      EXPECT_GE(q[i], lo[i]) << id << " q" << i;
      EXPECT_LE(q[i], hi[i]) << id << " q" << i;
    }
    const Kinematics kin(r.model);
    const Eigen::Vector3d p = kin.link_pose(q, r.tcp_link).translation();
    EXPECT_GT(p.x(), 0.3) << id;  // in front of the base, at table height
    EXPECT_GT(p.z(), 0.8) << id;
    EXPECT_LT(p.z(), 1.1) << id;
  }
}

// Justin's neck, idle (left) arm and its hand: no command reaches them, so they hold their
// start posture exactly (welded in the simulation) while the right arm, the torso and the
// base reach forward; the right hand still closes.
TEST(DlrRobots, JustinIdleArmNeckAndHandHoldTheirStartPoseExactly) {
  const RobotSpec* spec = RobotRegistry::builtin().find("justin");
  ASSERT_NE(spec, nullptr);
  const auto made = shipped_loop("justin");
  ASSERT_TRUE(made);
  ControlLoop& loop = *made;
  const RobotModel& m = loop.sim().model();
  std::vector<std::string> idle = {"justin_neck_pan", "justin_neck_tilt"};
  for (int k = 1; k <= 7; ++k) idle.push_back("justin_left_joint" + std::to_string(k));
  for (const char* f : {"thumb", "finger1", "finger2", "finger3"}) {
    for (int k = 1; k <= 3; ++k)
      idle.push_back(std::string("justin_left_") + f + "_joint" + std::to_string(k));
  }
  const Eigen::VectorXd q0 = loop.sim().q();
  const int chest = m.link_index("justin_left_arm_base");
  const int palm = m.link_index("justin_left_thumb_link3");
  ASSERT_GE(chest, 0);
  ASSERT_GE(palm, 0);
  const Eigen::Isometry3d X_CP = loop.sim().link_pose(chest).inverse() * loop.sim().link_pose(palm);
  const int tcp = m.link_index(spec->tcp_link);
  const Eigen::Vector3d p_start = loop.sim().link_pose(tcp).translation();
  Command reach;
  reach.twist_W[0] = 0.1;  // forward, 2 s
  reach.gripper = GripperCommand::kClose;
  for (int i = 0; i < 2000; ++i) loop.tick(reach);
  EXPECT_GT(loop.sim().link_pose(tcp).translation().x() - p_start.x(), 0.1);
  for (const std::string& name : idle) {
    const int q = m.joints[static_cast<std::size_t>(m.joint_index(name))].q_index;
    ASSERT_GE(q, 0) << name;
    EXPECT_EQ(loop.sim().q()[q], q0[q]) << name;
  }
  const Eigen::Isometry3d X_CP_after =
      loop.sim().link_pose(chest).inverse() * loop.sim().link_pose(palm);
  EXPECT_TRUE(X_CP_after.isApprox(X_CP, 1e-9)) << (X_CP_after.matrix() - X_CP.matrix());
  const int right_thumb =
      m.joints[static_cast<std::size_t>(m.joint_index("justin_right_thumb_joint1"))].q_index;
  EXPECT_GT(loop.sim().q()[right_thumb] - q0[right_thumb], 0.5);
}

// Whole-body reaching drives the torso across its coupled range (the hand pushed down in
// front of the robot, then up and back to where q4's bound 0 stops it): q4 = -q2 - q3 never leaves
// its URDF range, i.e. q3 stays in [max(0, -q2), 135 deg - max(0, q2)], in the command and in the
// simulation.
TEST(DlrRobots, JustinsTorsoStaysInsideItsCoupledRangeWhenTheHandAsksForMore) {
  // Without the limit push the hand's pull takes the torso to the end of its range.
  ControlLoopOptions options;
  options.limit_avoidance_rad_s = 0.0;
  const auto made = shipped_loop("justin", options);
  ASSERT_TRUE(made);
  ControlLoop& loop = *made;
  const RobotModel& m = loop.sim().model();
  const auto q_of = [&](const char* j) {
    return m.joints[static_cast<std::size_t>(m.joint_index(j))].q_index;
  };
  const int q2 = q_of("justin_torso_joint2"), q3 = q_of("justin_torso_joint3");
  const int q4 = q_of("justin_torso_joint4");
  const double deg = M_PI / 180.0;
  // How far q3 is outside [max(0, -q2), 135 deg - max(0, q2)] (0 inside).
  const auto outside = [&](const Eigen::VectorXd& q) {
    const double lo = std::max(0.0, -q[q2]), hi = 135.0 * deg - std::max(0.0, q[q2]);
    return std::max({0.0, lo - q[q3], q[q3] - hi});
  };
  double worst_cmd = 0.0, worst_sim = 0.0, bend_min = 1e9, bend_max = -1e9;
  const auto drive = [&](const Eigen::Vector3d& v_W, int ticks) {
    Command c;
    c.twist_W.head<3>() = v_W;
    for (int i = 0; i < ticks; ++i) {
      const SampleRecord r = loop.tick(c);
      worst_cmd = std::max(worst_cmd, outside(r.q_target));
      worst_sim = std::max(worst_sim, outside(r.q));
      bend_min = std::min(bend_min, r.q_target[q4]);
      bend_max = std::max(bend_max, r.q_target[q4]);
    }
  };
  drive(Eigen::Vector3d(0.05, 0.0, -0.25), 6000);  // down to the floor in front
  drive(Eigen::Vector3d(-0.1, 0.0, 0.25), 8000);   // then up and back, over the head
  std::printf(
      "q4 commanded in [%.1f, %.1f] deg; q3 outside its range by %.2e (command), "
      "%.2e rad (simulation)\n",
      bend_min / deg, bend_max / deg, worst_cmd, worst_sim);
  EXPECT_GT(bend_max, -0.5 * deg) << "the torso straightened to its range's end (q4 = 0)";
  EXPECT_LT(bend_min, -60.0 * deg) << "after bending well forward";
  EXPECT_LE(worst_cmd, 1e-12) << "rad: the commanded q3 left its coupled range";
  EXPECT_LT(worst_sim, 0.02) << "rad: the simulated torso left its coupled range";
}

// EDAN at the table (the table scene: the wheelchair's front under the top), the hand
// pushed forward beyond the arm's reach: whole-body control drives the chair on until it
// touches the table, and there it stops. The footprint rays run at 0.11, 0.59 and 1.07 m
// above the floor and miss the 0.71-0.75 m table top; the chair's backrest used to be
// driven into it with up to 86 kN (and the arm's joint 1 torn off its servo).
TEST(DlrRobots, EdansWheelchairStopsAtTheTableTopItTouches) {
  const auto made = shipped_loop("edan", {}, test::assets_dir() + "/scenes/table.yaml");
  ASSERT_TRUE(made);
  ControlLoop& loop = *made;
  const RobotModel& m = loop.sim().model();
  const int chair = m.link_index("edan_base");
  const int x = m.joints[static_cast<std::size_t>(m.joint_index("edan_base_x"))].q_index;
  const double x0 = loop.sim().q()[x];
  Command forward;
  forward.twist_W[0] = 0.3;
  double worst_N = 0.0, x_max = x0;
  int restored = 0;
  for (int i = 0; i < 8000; ++i) {
    const SampleRecord r = loop.tick(forward);
    for (const ContactPoint& c : loop.sim().contacts()) {
      if (c.link_a == chair || c.link_b == chair) worst_N = std::max(worst_N, c.normal_force_N);
    }
    for (const SimEvent& e : loop.sim().events())
      restored += e.kind == SimEvent::Kind::kStateRestored;
    x_max = std::max(x_max, r.q[x]);
  }
  std::printf("chair drove %.3f m; peak contact on the chair %.1f N; %d restores\n", x_max - x0,
              worst_N, restored);
  EXPECT_GT(x_max - x0, 0.02) << "the chair drove towards the table";
  EXPECT_LT(worst_N, 40.0) << "N on the table";
  EXPECT_EQ(restored, 0) << "the physics stayed sane";
}

// Justin at the table (the table scene: his torso 5 cm behind the edge), the hand pushed
// forward and down for 8 s: whole-body reaching bends the torso over the table and drives
// the base on. The footprint rays and the bumper see only the base; without the IK's
// collision avoidance the torso met the table's edge and the shelf with kilonewtons and
// the physics had to be restored. With it the bodies outside the hand keep clear.
struct TorsoRun {
  double peak_N = 0.0;
  double nearest_m = 1e9;
  int restored = 0;
};
TorsoRun reach_over_the_table(double avoid_influence_m) {
  ControlLoopOptions options;
  options.body_avoid_influence_m = avoid_influence_m;
  const auto made = shipped_loop("justin", options, test::assets_dir() + "/scenes/table.yaml");
  TorsoRun run;
  if (!made) return run;
  ControlLoop& loop = *made;
  loop.sim().set_body_clearance_distance(0.12);  // measured either way
  Command c;
  c.twist_W.head<3>() = Eigen::Vector3d(0.1, 0.0, -0.08);
  for (int i = 0; i < 8000; ++i) {
    loop.tick(c);
    run.peak_N = std::max(run.peak_N, loop.sim().body_contact_force_N());
    for (const BodyNear& b : loop.sim().body_clearance())
      run.nearest_m = std::min(run.nearest_m, b.distance_m);
    for (const SimEvent& e : loop.sim().events())
      run.restored += e.kind == SimEvent::Kind::kStateRestored;
  }
  return run;
}

TEST(DlrRobots, JustinsTorsoKeepsClearOfTheTableWhileTheHandReachesForwardAndDown) {
  const TorsoRun with = reach_over_the_table(0.12);
  const TorsoRun without = reach_over_the_table(0.0);
  std::printf(
      "avoidance on: peak %.1f N on the body, nearest %.4f m, %d restores; "
      "off: %.1f N, %.4f m, %d restores\n",
      with.peak_N, with.nearest_m, with.restored, without.peak_N, without.nearest_m,
      without.restored);
  EXPECT_LT(with.peak_N, 40.0) << "N on the body outside the hand";
  EXPECT_GT(with.nearest_m, 0.0) << "m: no body touched the scene";
  EXPECT_EQ(with.restored, 0) << "the physics stayed sane";
  EXPECT_GT(without.peak_N, 40.0) << "N: the same reach without the avoidance hits the table";
}

}  // namespace
}  // namespace scs
