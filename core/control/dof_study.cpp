#include "core/control/dof_study.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/control/adaptive_dof_controller.h"
#include "core/control/control_loop.h"

namespace scs {

namespace {

using adof::DofSet;
using adof::Motion;

struct Subgoal {
  enum class Kind { kMove, kClose, kOpen } kind = Kind::kMove;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();  // kMove: where the TCP should be
  std::string what;
};

// What a DoF set can do for the wanted motion: the least-squares input (clipped), the
// motion it gives, and how well that points (cosine in the mixture's metric).
struct Fit {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double cos = -1.0;
  double amount = 0.0;  // |the motion it gives| in the metric
};

Fit fit(const DofSet& d, const Motion& u_wanted, const Motion& metric) {
  Fit f;
  if (d.empty() || !(u_wanted.norm() > 0.0)) return f;
  Eigen::Matrix<double, 7, Eigen::Dynamic> A(7, d.m);
  for (int j = 0; j < d.m; ++j)
    A.col(j) = metric.cwiseProduct(d.columns_E[static_cast<std::size_t>(j)]);
  const Motion b = metric.cwiseProduct(u_wanted);
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  for (int j = 0; j < d.m; ++j) f.c[j] = std::clamp(c[j], -1.0, 1.0);
  const Motion produced = A * f.c.head(d.m);
  f.amount = produced.norm();
  if (f.amount > 1e-12) f.cos = produced.dot(b) / (f.amount * b.norm());
  return f;
}

}  // namespace

Expected<DofStudyResult> run_dof_study(const Robot& robot, const Scene& scene,
                                       const DofStudyOptions& options) {
  for (const std::string& name : options.objects) {
    if (scene.find(name) == nullptr) {
      return Diagnostic{"", 0, 0, "scene '" + scene.name + "' has no object '" + name + "'", ""};
    }
  }
  if (scene.find(options.basket) == nullptr) {
    return Diagnostic{"", 0, 0, "scene '" + scene.name + "' has no '" + options.basket + "'", ""};
  }
  Expected<std::unique_ptr<ControlLoop>> created =
      ControlLoop::create(robot.model, robot.spec, scene, ControlLoopOptions{});
  if (!created) return created.error();
  ControlLoop& loop = *created.value();
  AdaptiveDofControllerOptions controller_options;
  controller_options.scheme = options.scheme;
  Expected<std::unique_ptr<AdaptiveDofController>> made =
      AdaptiveDofController::create(loop, nullptr, controller_options);
  if (!made) return made.error();
  AdaptiveDofController& controller = *made.value();
  const adof::AdaptiveDofSettings& settings = controller.mixture().settings();
  Motion metric;
  metric << 1, 1, 1, settings.metric.rotation_length_m, settings.metric.rotation_length_m,
      settings.metric.rotation_length_m, settings.metric.gripper_length_m;
  const double speed = controller.options().speed_m_s;

  const Simulation& sim = loop.sim();
  const Eigen::Matrix3d R_W0 = loop.tcp_pose().linear();  // the user keeps the hand like this
  const Eigen::Vector3d p_W_drop =
      sim.object_pose(sim.object_index(options.basket)).translation() + Eigen::Vector3d(0, 0, 0.22);
  std::vector<Subgoal> plan;
  for (const std::string& name : options.objects) {
    const Eigen::Vector3d p_WO = sim.object_pose(sim.object_index(name)).translation();
    plan.push_back({Subgoal::Kind::kMove, p_WO + Eigen::Vector3d(0, 0, 0.12), "above " + name});
    plan.push_back({Subgoal::Kind::kMove, p_WO, "at " + name});
    plan.push_back({Subgoal::Kind::kClose, {}, "grasp " + name});
    plan.push_back({Subgoal::Kind::kMove, p_WO + Eigen::Vector3d(0, 0, 0.15), "lift " + name});
    plan.push_back({Subgoal::Kind::kMove, p_W_drop, "above the basket"});
    plan.push_back({Subgoal::Kind::kOpen, {}, "release " + name});
  }

  DofStudyResult result;
  const double dt = sim.dt_s();
  const long long max_ticks = std::llround(options.timeout_s / dt);
  std::size_t goal = 0;
  double next_press_s = 0.0, grip_since_s = -1.0;
  for (long long tick = 0; tick < max_ticks && goal < plan.size(); ++tick) {
    const double t = sim.time_s();
    const Subgoal& g = plan[goal];
    const Eigen::Isometry3d X_WT = loop.tcp_pose();
    const Eigen::Matrix3d R_EW = X_WT.linear().transpose();

    // The wanted motion, in E and in the controller's units (u = twist / speed), and what
    // is left to do (the error, same units: metres, radians, gripper travel).
    Motion u_wanted = Motion::Zero(), left = Motion::Zero();
    bool done = false;
    if (g.kind == Subgoal::Kind::kMove) {
      const Eigen::Vector3d e_W = g.p_WT - X_WT.translation();
      done = e_W.norm() < options.reached_m;
      Eigen::Vector3d v_W = 2.0 * e_W;
      if (v_W.norm() > speed) v_W *= speed / v_W.norm();
      const Eigen::AngleAxisd tilt(R_W0 * X_WT.linear().transpose());
      const Eigen::Vector3d r_W = tilt.angle() * tilt.axis();
      u_wanted.head<3>() = R_EW * v_W / speed;
      u_wanted.segment<3>(3) = R_EW * (0.5 * r_W) / speed;
      left.head<3>() = R_EW * e_W;
      left.segment<3>(3) = R_EW * r_W;
    } else {
      const bool closing = g.kind == Subgoal::Kind::kClose;
      const bool there = closing ? sim.grasped_object() >= 0 : sim.grasped_object() < 0;
      if (there && grip_since_s < 0.0) grip_since_s = t;
      if (!there) grip_since_s = -1.0;
      done = there && t - grip_since_s > 0.5;
      u_wanted[adof::kGripper] = closing ? 1.0 : -1.0;
      left[adof::kGripper] = there ? 0.0 : (closing ? 0.05 : -0.05);
    }
    if (done) {
      std::ostringstream line;
      line << t << " s: " << g.what;
      result.log.push_back(line.str());
      ++goal;
      grip_since_s = -1.0;
      continue;
    }

    // The user's choice, from what the glasses show. A DoF "helps" while the part of what
    // is left that it can do is over 4 mm (or its metric equivalent) and it points the
    // right way; the user sticks with a DoF while it helps, as people do.
    const adof::DofModeController& modes = controller.modes();
    const auto helps = [&](const DofSet& d) {
      const Fit f = fit(d, left, metric);
      return f.cos > 0.3 && f.amount > 0.004 ? f.amount * f.cos : 0.0;
    };
    adof::DofCommand command;
    const double now = helps(modes.controlled());
    double best = 0.0;
    for (std::size_t k = 0; k < modes.modes().size(); ++k) {
      const double h = helps(DofSet::of_mode(modes.modes()[k], modes.settings().cardinal_scale));
      best = std::max(best, h);
    }
    const bool can_press = t >= next_press_s;
    const bool adaptive = options.scheme == adof::DofScheme::kAdaptive;
    const double suggested = adaptive && modes.suggestion_shown() ? helps(modes.suggestion()) : 0.0;
    const Fit suggested_fit = fit(modes.suggestion(), left, metric);
    if (suggested > 0.0 && suggested_fit.cos >= options.good_cos && suggested > 2.0 * now) {
      // The flick: a suggestion that does the job (and clearly better than what it drives).
      if (can_press) command.accept = true;
    } else if (now > 0.0) {
      command.c = fit(modes.controlled(), u_wanted, metric).c;  // drive
    } else if (can_press && best > 0.0) {
      command.next_mode = true;  // towards the mode that helps most (from adaptive: the first)
    }
    if (command.accept || command.next_mode) next_press_s = t + options.press_interval_s;
    controller.set_command_override(command);
    const Command cmd = controller.next_command(tick, t, loop);
    const SampleRecord sample = loop.tick(cmd);
    for (const SimEvent& e : sample.events) {
      if (e.kind == SimEvent::Kind::kStateRestored) result.failure = "physics blew up";
    }
    if (!result.failure.empty()) break;
  }
  result.time_s = sim.time_s();
  result.counters = controller.counters();
  const Eigen::Vector3d p_WB = sim.object_pose(sim.object_index(options.basket)).translation();
  for (const std::string& name : options.objects) {
    const Eigen::Vector3d p = sim.object_pose(sim.object_index(name)).translation();
    if ((p - p_WB).head<2>().norm() < 0.09 && p.z() < p_WB.z() + 0.12) ++result.placed;
  }
  if (result.failure.empty() && goal < plan.size()) {
    result.failure = "timeout at '" + plan[goal].what + "'";
  }
  if (result.failure.empty() && result.placed != static_cast<int>(options.objects.size())) {
    result.failure = "only " + std::to_string(result.placed) + " object(s) in the basket";
  }
  result.success = result.failure.empty();
  return result;
}

}  // namespace scs
