// The automaton's robot-aware loss terms (beyond sct-integrated-autonomy, its §VI future
// work; core/sct/robot_aware_loss.h): manipulability and joint-limit distance of the
// Panda at the configuration that reaches a candidate TCP pose, and their effect on the
// automaton through SctController.
#include <gtest/gtest.h>

#include <memory>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sct/robot_aware_loss.h"
#include "core/sct/sct_controller.h"
#include "core/sct/sct_yaml.h"
#include "core/sim/scene.h"
#include "support/scenes.h"

namespace scs {
namespace {

std::unique_ptr<ControlLoop> panda_loop() {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  if (spec == nullptr) throw std::runtime_error("no panda");
  return ControlLoop::create(*spec, test::table_scene()).value();
}

// The Panda's arm joints (q indices of the IK chain), home with joint 4 (the elbow) set.
Eigen::VectorXd with_elbow(const ControlLoop& loop, double q4) {
  Eigen::VectorXd q = loop.home();
  q[loop.ik().chain_q_indices()[3]] = q4;
  return q;
}

TEST(RobotAwareLoss, ManipulabilityTermIsWorseWithTheArmStretchedOut) {
  const auto loop = panda_loop();
  const RobotAwareLoss loss(*loop);
  const double w_home = loss.manipulability(loop->home());
  EXPECT_DOUBLE_EQ(w_home, loss.nominal_manipulability());
  EXPECT_NEAR(loss.manipulability_loss(loop->home()), 0.0, 1e-6) << "M = 0 at home";
  // Elbow at -0.5 rad: with the Panda's elbow offsets the shoulder, elbow and wrist are in
  // line there, the arm stretched out (its singularity; -0.07 rad, the limit, is past it).
  const Eigen::VectorXd q_stretched = with_elbow(*loop, -0.5);
  EXPECT_LT(loss.manipulability(q_stretched), 0.2 * w_home);
  EXPECT_GT(loss.manipulability_loss(q_stretched), 1.0);
  // Monotone on the way out.
  double previous = loss.manipulability_loss(with_elbow(*loop, -1.8));
  for (const double q4 : {-1.4, -1.0, -0.8, -0.6, -0.5}) {
    const double m = loss.manipulability_loss(with_elbow(*loop, q4));
    EXPECT_GT(m, previous) << "q4 = " << q4;
    previous = m;
  }
}

TEST(RobotAwareLoss, JointLimitTermRisesTowardsALimit) {
  const auto loop = panda_loop();
  const RobotAwareLoss loss(*loop);
  EXPECT_DOUBLE_EQ(loss.joint_limit_loss(loop->home()), 0.0) << "home is inside the margins";
  const int q1 = loop->ik().chain_q_indices()[0];
  const double hi = loop->model().upper_limits()[q1];
  const double lo = loop->model().lower_limits()[q1];
  Eigen::VectorXd q = loop->home();
  double previous = 0.0;
  for (const double fraction : {0.85, 0.92, 0.96, 0.99, 1.0}) {
    q[q1] = lo + fraction * (hi - lo);
    const double b = loss.joint_limit_loss(q);
    if (fraction < 0.9) {
      EXPECT_DOUBLE_EQ(b, 0.0) << "outside the 10 % margin";
    } else {
      EXPECT_GT(b, previous) << fraction;
    }
    previous = b;
  }
  EXPECT_NEAR(previous, 1.0, 1e-9) << "1 per joint at the limit";
}

TEST(RobotAwareLoss, FirstOrderTermsFollowTheExactOnesForSmallSteps) {
  // The per-sample approximation: one DLS step from q, M linear in it.
  const auto loop = panda_loop();
  RobotAwareLoss loss(*loop);
  const Eigen::VectorXd q = with_elbow(*loop, -1.0);
  loss.prepare(q);
  EXPECT_NEAR(loss.current_manipulability_loss(), loss.manipulability_loss(q), 1e-12);
  const Eigen::Isometry3d X_WT = loop->ik().tip_pose(q);
  EXPECT_NEAR(loss.terms(X_WT).manipulability, loss.manipulability_loss(q), 1e-12);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Isometry3d X_WT_i = X_WT;
    X_WT_i.translation()[axis] += 0.002;
    // The configuration the approximation stands for: one minimum-norm (DLS) step from q.
    // (A full IK solve of the redundant arm lands elsewhere in the null space.)
    IkOptions dls;
    dls.posture_gain = 0.0;
    const Eigen::VectorXd q_i = q + loop->ik().step(X_WT_i, q, q, dls);
    const double change = loss.manipulability_loss(q_i) - loss.manipulability_loss(q);
    EXPECT_NEAR(loss.terms(X_WT_i).manipulability - loss.manipulability_loss(q), change,
                0.2 * std::abs(change) + 1e-4)
        << "axis " << axis;
  }
}

struct Rig {
  std::unique_ptr<ControlLoop> loop = panda_loop();
  std::unique_ptr<SctController> sct;
  std::int64_t tick = 0;

  Rig(const std::optional<SctControllerOptions>& options, const Eigen::VectorXd* q_start,
      const std::string& templ = "grasp") {
    if (q_start != nullptr) {
      loop->sim().set_joint_positions(*q_start);
      loop->reset_target_to_actual();
    }
    const sct::Template t = sct::resolve_template(templ).value();
    sct = options ? SctController::create(t, *loop, nullptr, *options).value()
                  : SctController::create(t, *loop, nullptr).value();
    sct->set_autonomy(true);
  }
  Command step() {
    const Command c = sct->next_command(tick++, loop->sim().time_s(), *loop);
    loop->tick(c);
    return c;
  }
};

TEST(RobotAwareLoss, OffTheAutomatonsCommandsAreBitIdentical) {
  SctControllerOptions off;
  off.robot_aware_loss = false;
  Rig with_options(off, nullptr);
  Rig without(std::nullopt, nullptr);
  EXPECT_EQ(with_options.sct->robot_aware_loss(), nullptr);
  for (int i = 0; i < 500; ++i) {
    const Command a = with_options.step();
    const Command b = without.step();
    ASSERT_TRUE(a.X_WT && b.X_WT);
    ASSERT_EQ(a.X_WT->matrix(), b.X_WT->matrix()) << "tick " << i;
    ASSERT_EQ(with_options.sct->last_x(), without.sct->last_x()) << "tick " << i;
  }
}

TEST(RobotAwareLoss, OnNearASingularityTheAutomatonKeepsManipulabilityHigher) {
  // The arm nearly stretched out (elbow 0.3 rad from its singularity), the hand far out: the
  // grasp's approach runs towards the bottle either way; with the term on, the automaton
  // picks candidates that bend the elbow more.
  const auto probe = panda_loop();
  const Eigen::VectorXd q_start = with_elbow(*probe, -0.8);
  SctControllerOptions on;
  on.robot_aware_loss = true;
  Rig with_term(on, &q_start);
  Rig without(std::nullopt, &q_start);
  ASSERT_NE(with_term.sct->robot_aware_loss(), nullptr);
  const RobotAwareLoss measure(*probe);
  const double w_start = measure.manipulability(q_start);
  bool differed = false;
  for (int i = 0; i < 4000; ++i) {
    const Command a = with_term.step();
    const Command b = without.step();
    differed = differed || with_term.sct->last_x() != without.sct->last_x();
    ASSERT_TRUE(a.X_WT && b.X_WT);
  }
  EXPECT_TRUE(differed) << "the extra loss changes the automaton's choice";
  const double w_on = measure.manipulability(with_term.loop->joint_command());
  const double w_off = measure.manipulability(without.loop->joint_command());
  EXPECT_GT(w_on, w_off) << "w start " << w_start;
  // The grasp's approach leads towards the singularity either way; the term slows that.
}

}  // namespace
}  // namespace scs
