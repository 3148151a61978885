#include "core/study/arbitration_study.h"

#include <algorithm>
#include <cmath>

#include "core/control/control_loop.h"
#include "core/study/task_judge.h"

namespace scs::study {

ParticipantModel beginner_profile() { return builtin_participant(true); }

ParticipantModel expert_profile() { return builtin_participant(false); }

ScriptedUser::ScriptedUser(ParticipantModel profile, const arb::ReachTask& task, std::uint64_t seed)
    : profile_(std::move(profile)), task_(task), best_(task), rng_(seed) {}

ScriptedUser::Press ScriptedUser::next(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& p_WG) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Press press;
  press.delay_s = profile_.reaction_time_s.draw(rng_);
  const bool wrong = unit(rng_) < profile_.error_rate;
  std::vector<DiscreteAction> pool;
  for (DiscreteAction a : arb::kAllDiscreteActions) {
    if (task_.is_correct(p_WS, p_WG, a) != wrong) pool.push_back(a);
  }
  if (!wrong && profile_.axis_preference == AxisPreference::kBest) {
    press.action = best_.act(p_WS, p_WG);
  } else if (!pool.empty()) {
    press.action = pool[static_cast<std::size_t>(rng_() % pool.size())];
  } else {
    press.action = best_.act(p_WS, p_WG);
  }
  return press;
}

int ArbitrationStudyResult::total_steps() const {
  int n = 0;
  for (const ArbitrationTrial& t : trials) n += t.steps;
  return n;
}

int ArbitrationStudyResult::total_intervened() const {
  int n = 0;
  for (const ArbitrationTrial& t : trials) n += t.intervened;
  return n;
}

double ArbitrationStudyResult::robot_authority() const {
  double sum = 0.0;
  for (const ArbitrationTrial& t : trials) sum += t.robot_authority_sum;
  const int n = total_steps();
  return n > 0 ? sum / n : 0.0;
}

double ArbitrationStudyResult::intervention_share() const {
  const int n = total_steps();
  return n > 0 ? static_cast<double>(total_intervened()) / n : 0.0;
}

double ArbitrationStudyResult::assisted_fraction() const {
  int n = 0;
  for (const ArbitrationTrial& t : trials) n += t.assisted;
  const int total = total_steps();
  return total > 0 ? static_cast<double>(n) / total : 0.0;
}

double ArbitrationStudyResult::completion_time_s() const {
  double s = 0.0;
  for (const ArbitrationTrial& t : trials) s += std::max(0.0, t.completion_time_s());
  return s;
}

void add_by_expertise(const std::vector<ArbitrationStepRecord>& steps,
                      std::vector<ExpertiseLevelStats>& levels) {
  for (const ArbitrationStepRecord& r : steps) {
    auto it = std::find_if(levels.begin(), levels.end(),
                           [&](const ExpertiseLevelStats& l) { return l.e_x == r.result.e_x; });
    if (it == levels.end()) {
      it = levels.insert(
          std::upper_bound(levels.begin(), levels.end(), r.result.e_x,
                           [](double e_x, const ExpertiseLevelStats& l) { return e_x > l.e_x; }),
          ExpertiseLevelStats{r.result.e_x});
    }
    ++it->steps;
    if (r.result.intervened()) ++it->intervened;
    it->robot_authority_sum += r.result.robot_authority();
  }
}

Expected<ArbitrationStudyResult> run_arbitration_study(
    const Robot& robot, const Scene& scene, const ArbitrationStudyOptions& options,
    std::shared_ptr<const arb::ReachAgent> agent) {
  SessionOptions headless;
  headless.driving = SessionOptions::Driving::kHeadless;
  Session session(std::make_shared<InputPipeline>(), headless);
  session.set_reach_agent(std::move(agent));
  if (Expected<void> ok = session.set_scene(scene, scene.name); !ok) return ok.error();
  if (Expected<void> ok = session.set_robot(robot, robot.spec.id); !ok) return ok.error();
  SchemeSettings settings;
  settings.arbitration = options.settings;
  settings.arbitration_controller = options.controller;
  if (Expected<void> ok =
          session.start_trial({SchemeKind::kArbitration, "", options.method}, settings);
      !ok) {
    return ok.error();
  }
  return run_arbitration_study(session, options);
}

Expected<ArbitrationStudyResult> run_arbitration_study(Session& session,
                                                       const ArbitrationStudyOptions& options) {
  if (!session.trial().arbitration) {
    return Diagnostic{"", 0, 0, "the session runs no arbitration trial", ""};
  }
  study::ReachJudge judge(options.timeout_s, options.run_timeout_s, options.max_steps_per_trial);
  std::optional<ScriptedUser> user;
  for (int k = 0;; ++k) {
    // A fresh scene per trial (the controller's header says why).
    if (k > 0) session.reset();
    if (!session.trial().arbitration) {
      return Diagnostic{"", 0, 0, "no controller for goal " + std::to_string(k + 1), ""};
    }
    ControlLoop& loop = *session.loop();
    ArbitrationController& controller = *session.trial().arbitration;
    if (!user) user.emplace(options.user, controller.arbitrator().task(), options.user_seed);
    judge.start_goal(controller, loop);
    const Simulation& sim = loop.sim();
    double press_at_s = -1.0;  // the planned press, -1 while none is planned
    ScriptedUser::Press press;
    double closing_since_s = -1.0;
    using Phase = ArbitrationController::Phase;
    for (long long tick = 0; !judge.verdict() && !judge.goal_done(); ++tick) {
      const double t = sim.time_s();
      const Phase phase = controller.phase();
      InputCommand input;
      input.tick = tick;
      input.device_connected = true;
      const Eigen::Vector3d p_WS = controller.state_W();
      const Eigen::Vector3d p_WG = controller.goal_W(loop);
      if (phase == Phase::kWaiting && controller.arbitrator().task().reached(p_WS, p_WG)) {
        // There: close the hand until the grasp registers; after a while without one,
        // open again and get closer.
        if (closing_since_s < 0.0) closing_since_s = t;
        if (t - closing_since_s < options.grasp_wait_s) {
          input.held.set(static_cast<std::size_t>(Action::kGripperClose));
          press_at_s = -1.0;
        } else {
          input.held.set(static_cast<std::size_t>(Action::kGripperOpen));
          if (t - closing_since_s > options.grasp_wait_s + 0.5) closing_since_s = -1.0;
        }
      } else if (phase == Phase::kWaiting) {
        closing_since_s = -1.0;
        if (press_at_s < 0.0) {
          press = user->next(p_WS, p_WG);
          press_at_s = t + press.delay_s;
        }
        if (t >= press_at_s) {
          input.discrete_pressed = press.action;
          input.discrete_held.set(static_cast<std::size_t>(press.action));
          press_at_s = -1.0;
        }
      }
      if (options.on_user_input) options.on_user_input(input);
      const Command cmd = controller.next_command(input, loop);
      const SampleRecord sample = session.tick_with(cmd);
      if (options.on_tick) options.on_tick(sample, loop, controller);
      const bool stop = options.stop && options.stop();
      judge.observe({sample, loop, cmd, t, stop}, controller);
    }
    if (judge.verdict()) break;
  }
  ArbitrationStudyResult result = judge.result();
  result.user = options.user.name;
  result.peak_contact_force_10ms_N = judge.peak_N();
  return result;
}

Expected<KinematicReachSetup> kinematic_reach_setup(const Robot& robot, const Scene& scene,
                                                    const ArbitrationStudyOptions& options) {
  Expected<std::unique_ptr<ControlLoop>> created =
      ControlLoop::create(robot.model, robot.spec, scene, ControlLoopOptions{});
  if (!created) return created.error();
  const ControlLoop& loop = *created.value();
  ArbitrationControllerOptions controller_options = options.controller;
  controller_options.first_trial = 0;
  Expected<std::unique_ptr<ArbitrationController>> made =
      ArbitrationController::create(loop, options.settings, controller_options, nullptr);
  if (!made) return made.error();
  KinematicReachSetup setup;
  setup.p_WS0 = made.value()->state_W();
  setup.goal_names = made.value()->goal_order();
  for (const std::string& name : setup.goal_names) {
    setup.goals_W.push_back(loop.sim().object_pose(loop.sim().object_index(name)).translation());
  }
  return setup;
}

ArbitrationStudyResult run_kinematic_arbitration_study(const std::vector<Eigen::Vector3d>& goals_W,
                                                       const Eigen::Vector3d& p_WS0,
                                                       const ArbitrationStudyOptions& options,
                                                       const arb::ReachAgent& agent) {
  arb::Arbitrator arbitrator(options.settings, options.method);
  const arb::ReachTask& task = arbitrator.task();
  ScriptedUser user(options.user, task, options.user_seed);
  ArbitrationStudyResult result;
  result.method = arb::arbitration_method_name(options.method);
  result.user = options.user.name;
  result.agent = agent.name();
  const double step_time_s = task.settings().step_m / task.settings().step_speed_m_s;
  double t = 0.0;
  for (std::size_t g = 0; g < goals_W.size(); ++g) {
    Eigen::Vector3d p_WS = task.clip(p_WS0);  // each trial from home, as in the simulation
    ArbitrationTrial trial;
    trial.goal = "goal " + std::to_string(g + 1);
    trial.method = options.method;
    trial.start_s = t;
    trial.trajectory_W.push_back(p_WS);
    const Eigen::Vector3d& p_WG = goals_W[g];
    while (!task.reached(p_WS, p_WG) && trial.steps < options.max_steps_per_trial) {
      const ScriptedUser::Press press = user.next(p_WS, p_WG);
      t += press.delay_s;
      ArbitrationStepRecord record;
      record.trial = static_cast<int>(g);
      record.step = ++trial.steps;
      record.t_s = t;
      record.tau_s = press.delay_s;
      record.a_H = press.action;
      record.a_R = agent.act(p_WS, p_WG);
      record.method = options.method;
      record.p_WS = p_WS;
      record.result = arbitrator.step({p_WS, p_WG, record.a_H, record.a_R, record.tau_s});
      if (record.result.intervened()) ++trial.intervened;
      trial.robot_authority_sum += record.result.robot_authority();
      if (record.result.assisted) ++trial.assisted;
      p_WS = record.result.p_WS_next;
      trial.trajectory_W.push_back(p_WS);
      result.steps.push_back(record);
      t += step_time_s;
    }
    if (task.reached(p_WS, p_WG)) {
      trial.reached_s = t;
      trial.end_s = t;
    } else if (result.failure.empty()) {
      result.failure =
          "more than " + std::to_string(options.max_steps_per_trial) + " steps for " + trial.goal;
    }
    result.trials.push_back(std::move(trial));
  }
  result.time_s = t;
  result.success = result.failure.empty();
  return result;
}

}  // namespace scs::study
