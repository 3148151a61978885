#include "core/study/headless_run.h"

#include <chrono>
#include <optional>

#include "core/sct/sct_controller.h"
#include "core/study/task_judge.h"

namespace scs::study {

Expected<HeadlessRunStats> run_headless(Session& session, InputPipeline& pipeline, long long steps,
                                        std::size_t template_count) {
  HeadlessRunStats s;
  ControlLoop& loop = *session.loop();  // never rebuilt: the run does not reset
  const Eigen::Isometry3d X_WT_start = loop.tcp_pose();
  const SctController* sct = nullptr;  // the session's running template
  std::optional<Eigen::Isometry3d> last_target;
  auto start_template = [&]() -> Expected<void> {
    Expected<bool> started = session.next_template();
    if (!started) return started.error();
    sct = session.trial().sct.get();
    // Where the template starts: not a motion (the engine's H is the grasp point's pose).
    last_target = sct->engine().pose() * loop.X_TG().inverse();
    s.states_visited.push_back(sct->engine().templ().states[sct->engine().state()].name);
    return {};
  };
  if (template_count > 0) {
    if (Expected<void> ok = start_template(); !ok) return ok.error();
  }
  // Peak force on the hand, over 10 ms windows: a single-tick contact spike is not the force
  // the task applies.
  study::PeakForce hand, contact, grip;
  Eigen::VectorXd last_q_command = loop.joint_command();
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    // The session's scheme: the running template, else direct teleoperation.
    Command command;
    const SampleRecord last = session.tick(&command);
    s.motion_ticks += command.X_WT
                          ? !(last_target && command.X_WT->matrix() == last_target->matrix())
                          : !command.is_zero();
    last_target = command.X_WT;
    if (sct && sct->last().entered) {
      s.states_visited.push_back(sct->engine().templ().states[sct->last().state].name);
    }
    for (InputNotice& n : pipeline.take_notices()) s.input_warnings.push_back(std::move(n.text));
    if (sct && sct->engine().state() == sct->engine().goal() &&
        session.trial_template() < static_cast<int>(template_count)) {
      // The next template takes over from here, at the pose the last one reached.
      s.templates_completed.push_back(sct->engine().templ().name);
      if (Expected<void> ok = start_template(); !ok) return ok.error();
    }
    for (const SimEvent& e : last.events) {
      s.states_restored += e.kind == SimEvent::Kind::kStateRestored;
    }
    s.max_tcp_drift_m =
        std::max(s.max_tcp_drift_m, (last.X_WT.translation() - X_WT_start.translation()).norm());
    hand.add(loop.sim().flange_wrench().head<3>().norm());
    contact.add(loop.sim().contact_force_W().norm());
    grip.add(loop.sim().grip_force_N());
    // The joint command's speed against the joints' limits (1 = at the limit).
    const Eigen::VectorXd& v_limit = loop.joint_speed_limit();
    for (Eigen::Index k = 0; k < v_limit.size(); ++k) {
      if (v_limit[k] > 0.0 && last_q_command.size() == v_limit.size()) {
        const double v = std::abs(loop.joint_command()[k] - last_q_command[k]) / loop.sim().dt_s();
        s.max_joint_command_speed_ratio = std::max(s.max_joint_command_speed_ratio, v / v_limit[k]);
      }
    }
    last_q_command = loop.joint_command();
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.max_hand_force_N = hand.peak_N();
  s.max_contact_force_N = contact.peak_N();
  s.max_grip_force_N = grip.peak_N();
  return s;
}

}  // namespace scs::study
