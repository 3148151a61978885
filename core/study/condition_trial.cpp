#include "core/study/condition_trial.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "core/arbitration/agent_factory.h"
#include "core/control/teleop.h"
#include "core/sct/sct_controller.h"
#include "core/sct/sct_yaml.h"
#include "core/study/arbitration_study.h"
#include "core/study/direct_scripted_user.h"
#include "core/study/dof_study.h"
#include "core/study/sct_trials.h"
#include "core/study/task_judge.h"
#include "core/study/template_hand_user.h"
#include "core/study/trial_recording.h"

namespace scs::study {
namespace {

Expected<TrialOutcome> run_dof(const Condition& c, const ParticipantModel& user, std::uint64_t seed,
                               Session& session, TrialSink& sink, TrialRecorder& recorder) {
  DofStudyOptions options;
  options.scheme = c.control.scheme == ControlScheme::kAdaptiveDof ? adof::DofScheme::kAdaptive
                                                                   : adof::DofScheme::kClassic;
  if (!c.task.objects.empty()) options.objects = c.task.objects;
  options.user_seed = seed;
  options.participant = user.shelf;
  options.timeout_s = c.task.time_limit_s;
  options.on_user_command = [&](const adof::DofCommand* u) { recorder.dof(u); };
  options.on_arm_reset = [&] { recorder.arm_reset(); };
  options.stop = [&sink] { return sink.stop_requested(); };
  int switches = 0;
  FinalState final_state;
  options.on_tick = [&](const SampleRecord& s, const ControlLoop& loop,
                        const AdaptiveDofController& controller) {
    const adof::DofModeController& modes = controller.modes();
    if (modes.counters().mode_switches != switches) {
      switches = modes.counters().mode_switches;
      sink.event(s.t_s, "mode_switch", std::to_string(modes.cardinal_index()));
    }
    log_sim_events(s, sink);
    sink.tick(s, loop,
              {static_cast<double>(modes.cardinal_index()), modes.adaptive_active() ? 1.0 : 0.0,
               static_cast<double>(modes.counters().selection_gestures)});
    final_state.capture(loop);
  };
  const Expected<DofStudyResult> r = run_dof_study(session, options);
  if (!r) return r.error();
  TrialOutcome out;
  out.success = r->success;
  out.failure = r->failure;
  out.duration_s = r->time_s;
  out.metrics_json = shelf_metrics_json(*r);
  out.final_state_json = final_state.json();
  return out;
}

Expected<TrialOutcome> run_arbitration(const Condition& c, const ParticipantModel& user,
                                       std::uint64_t seed, Session& session, TrialSink& sink,
                                       TrialRecorder& recorder) {
  ArbitrationStudyOptions options;  // method, settings and goal order: the session's trial
  options.user = user;
  options.user_seed = seed;
  options.timeout_s = c.task.time_limit_s;
  options.on_user_input = [&](const InputCommand& input) { recorder.arbitration(input); };
  options.run_timeout_s = c.task.time_limit_s;  // per trial: every goal within it
  options.stop = [&sink] { return sink.stop_requested(); };
  FinalState final_state;
  double last_t_s = 0.0;
  options.on_tick = [&](const SampleRecord& s, const ControlLoop& loop,
                        const ArbitrationController& controller) {
    double beta = 1.0, alpha = 1.0, e_x = 1.0;
    if (!controller.steps().empty()) {
      const arb::ArbitrationStep& st = controller.steps().back().result;
      beta = st.beta;
      alpha = st.alpha;
      e_x = st.e_x;
    }
    // Each goal has its own control loop whose clock starts at 0; the trial's goes on.
    if (s.t_s < last_t_s) sink.t_offset_s += last_t_s;
    last_t_s = s.t_s;
    log_sim_events(s, sink);
    sink.tick(s, loop, {beta, alpha, e_x});
    final_state.capture(loop);
  };
  const Expected<ArbitrationStudyResult> r = run_arbitration_study(session, options);
  if (!r) return r.error();
  TrialOutcome out;
  out.success = r->success;
  out.failure = r->failure;
  out.duration_s = r->time_s;
  out.metrics_json = reach_metrics_json(*r);
  out.final_state_json = final_state.json();
  return out;
}

// How long after a template starts the participant presses the autonomy button: uniform
// in the model's autonomy_press_delay_s (the presets: the slow range of their reaction
// times, a decision rather than a key held in a stream; docs/synthetic-participants.md).
double autonomy_press_delay_s(const ParticipantModel& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0xa5a5a5a5a5a5a5a5ULL);  // not the automaton's stream
  return std::uniform_real_distribution<double>(p.autonomy_press_delay_s.min,
                                                p.autonomy_press_delay_s.max)(rng);
}

// One template to its goal (or the end of the trial); the hand user or the automaton
// drives. The session's next template (Session::next_template() has started it); `ticks`
// counts the trial's ticks.
Expected<void> run_one_template(const Condition& c, const ParticipantModel& user,
                                std::uint64_t seed, Session& session, TrialSink& sink,
                                TrialRecorder& recorder, TemplateJudge& judge, long long& ticks) {
  const ControlLoop& loop = *session.loop();
  SctController& sct = *session.trial().sct;
  const sct::Template& t = sct.engine().templ();
  std::optional<TemplateHandUser> hand;
  double press_at_s = -1.0;  // when the participant presses the autonomy button
  if (c.control.automaton) {
    press_at_s = loop.sim().time_s() + autonomy_press_delay_s(user, seed);
  } else {
    hand.emplace(user, seed);
  }
  recorder.template_start();
  const int stage = judge.stage();
  while (!judge.verdict() && judge.stage() == stage) {
    const double t_s = loop.sim().time_s();
    std::optional<Eigen::Vector3d> x;
    if (hand) x = hand->x(t_s, sct.ghost_x());
    if (press_at_s >= 0.0 && t_s >= press_at_s) {
      sct.hand_over();  // the participant presses the autonomy button
      sink.event(t_s, "autonomy_on", t.name);
      recorder.autonomy_press();
      press_at_s = -1.0;
    } else if (press_at_s >= 0.0) {
      x = Eigen::Vector3d::Zero();  // before the press: hands off the stick
    }
    recorder.template_x(x);
    if (x) sct.set_x_override(x);
    const bool on = sct.autonomy_on();
    const Command command = sct.next_command(ticks, t_s, loop);
    if (on && !sct.autonomy_on()) sink.event(t_s, "autonomy_off", "goal reached");
    const SampleRecord sample = session.tick_with(command);
    ++ticks;
    const std::string state = t.name + "/" + sct.engine().templ().states[sct.engine().state()].name;
    if (sct.last().entered) sink.event(sample.t_s, "state_transition", state);
    log_sim_events(sample, sink);
    const sct::SciaStep& a = sct.automaton_step();
    sink.tick(sample, loop,
              {static_cast<double>(sct.engine().state()), on ? 1.0 : 0.0, a.kappa, a.best_loss,
               sct.last_x().x(), sct.last_x().y(), sct.last_x().z()});
    judge.observe({sample, loop, command, t_s, sink.stop_requested()},
                  {state, sct.last().entered, sct.last().goal_reached, on, ""});
  }
  return {};
}

Expected<TrialOutcome> run_template(const Condition& c, const ParticipantModel& user,
                                    std::uint64_t seed, Session& session, TrialSink& sink,
                                    TrialRecorder& recorder) {
  const ControlLoop& loop = *session.loop();
  TemplateJudge judge(c.task.time_limit_s, loop,
                      static_cast<int>(template_sequence(c.control.template_name).size()));
  long long ticks = 0;
  for (int k = 0; !judge.verdict(); ++k) {
    Expected<bool> started = session.next_template();
    if (!started) return started.error();
    if (!*started) break;
    // Template k's press delay and hand user draw from seed + k, as its automaton does.
    Expected<void> ok = run_one_template(c, user, seed + static_cast<std::uint64_t>(k), session,
                                         sink, recorder, judge, ticks);
    if (!ok) return ok.error();
  }
  TrialOutcome out;
  out.success = judge.verdict() && judge.verdict()->success;
  out.failure = judge.verdict() ? judge.verdict()->failure : "goal not reached";
  out.duration_s = loop.sim().time_s();
  out.metrics_json = judge.metrics_json();
  out.final_state_json = final_state_json(loop);
  return out;
}

// The direct scheme on the reach-and-grasp task: the goal cubes in the trial's order (as
// an arbitration trial shuffles them), each on a fresh scene, the scripted user steering
// the TCP (core/study/direct_scripted_user.h) within the trial's time limit.
Expected<TrialOutcome> run_direct(const Condition& c, const ParticipantModel& user,
                                  std::uint64_t seed, Session& session, TrialSink& sink,
                                  TrialRecorder& recorder) {
  const std::vector<std::string> goals = reach_goal_order(ArbitrationControllerOptions{}, seed);
  DirectScriptedUser hand(user, seed);
  PeakForce peak;  // as the judges of the other schemes measure it
  double t_offset_s = 0.0;
  int grasped = 0;
  std::string failure;
  const long long max_ticks = std::llround(c.task.time_limit_s / session.loop()->sim().dt_s());
  long long ticks = 0;
  for (std::size_t g = 0; g < goals.size() && failure.empty(); ++g) {
    if (g > 0) {
      t_offset_s += session.loop()->sim().time_s();
      sink.t_offset_s = t_offset_s;
      session.reset();  // the next goal on a fresh scene, the hand at home
      recorder.next_goal();
      hand.next_goal();
    }
    const ControlLoop& loop = *session.loop();
    const int goal = loop.sim().object_index(goals[g]);
    if (goal < 0) {
      return Diagnostic{
          "", c.line, 0,
          "condition '" + c.id + "': scene '" + c.scene + "' has no goal '" + goals[g] + "'",
          "conditions"};
    }
    sink.event(loop.sim().time_s(), "goal", goals[g]);
    for (;;) {
      const Eigen::Vector3d p_WG = loop.sim().object_pose(goal).translation();
      const Eigen::Vector3d p_WT = loop.tcp_pose().translation();
      const InputCommand input = hand.act(loop.sim().time_s(), p_WT, p_WG);
      recorder.direct(input);
      const SampleRecord s =
          session.tick_with(teleop_command(input, TeleopOptions{}, loop.target_pose()));
      ++ticks;
      log_sim_events(s, sink);
      peak.add(loop.sim().contact_force_W().norm());
      sink.tick(s, loop, {(loop.tcp_pose().translation() - p_WG).norm()});
      for (const SimEvent& e : s.events) {
        if (e.kind == SimEvent::Kind::kStateRestored) failure = "physics blew up";
      }
      if (!failure.empty()) break;
      if (loop.sim().grasped_object() == goal) {
        ++grasped;
        break;
      }
      if (sink.stop_requested()) {
        failure = "stopped reaching '" + goals[g] + "'";
        break;
      }
      if (ticks >= max_ticks) {
        failure = "time limit reached at '" + goals[g] + "'";
        break;
      }
    }
  }
  TrialOutcome out;
  out.success = failure.empty();
  out.failure = failure;
  out.duration_s = t_offset_s + session.loop()->sim().time_s();
  out.metrics_json = nlohmann::json{
      {"goals_grasped", grasped},
      {"looks", hand.looks()},
      {"peak_contact_force_10ms_N",
       peak.peak_N()}}.dump();
  out.final_state_json = final_state_json(*session.loop());
  return out;
}

Diagnostic no_scripted_user(const Condition& c) {
  return Diagnostic{"", c.line, 0,
                    std::string("condition '") + c.id + "': no scripted user drives the " +
                        scheme_name(c.control.scheme) + " scheme" +
                        (c.control.scheme == ControlScheme::kDirect
                             ? std::string(" on the ") + task_name(c.task.kind) + " task"
                             : "") +
                        " yet",
                    "conditions"};
}

}  // namespace

void log_sim_events(const SampleRecord& sample, TrialSink& sink) {
  for (const SimEvent& e : sample.events) {
    if (e.kind == SimEvent::Kind::kGrasped) sink.event(sample.t_s, "grasp", e.what);
    if (e.kind == SimEvent::Kind::kReleased) sink.event(sample.t_s, "release", e.what);
    if (e.kind == SimEvent::Kind::kStateRestored)
      sink.event(sample.t_s, "physics_restored", e.what);
  }
}

// The templates a template condition runs in turn: pouring starts with the bottle in the
// hand, so the grasp template runs first (as the paper's trials and sct_trials do).
std::vector<std::string> template_sequence(const std::string& name) {
  if (name == "pour") return {"grasp", "pour"};
  return {name};
}

const char* user_name(SyntheticUser u) {
  return u == SyntheticUser::kBeginner ? "beginner" : "expert";
}

std::optional<SyntheticUser> synthetic_user_from_name(const std::string& name) {
  if (name == "beginner") return SyntheticUser::kBeginner;
  if (name == "expert") return SyntheticUser::kExpert;
  return std::nullopt;
}

std::vector<std::string> trial_channels(const Condition& c) {
  switch (c.control.scheme) {
    case ControlScheme::kClassicModes:
    case ControlScheme::kAdaptiveDof:
      return {"cardinal_mode", "adaptive_dof_active", "selection_gestures"};
    case ControlScheme::kArbitration:
      return {"beta", "alpha", "e_x"};
    case ControlScheme::kTemplate:
      return {"sct_state", "autonomy_on", "kappa", "loss", "x_1", "x_2", "x_3"};
    case ControlScheme::kDirect:
      return {"goal_distance_m"};
  }
  return {};
}

ControlLoopOptions trial_loop_options(const Condition& c, std::uint64_t seed) {
  ControlLoopOptions loop;
  if (c.control.scheme == ControlScheme::kTemplate) loop.ik.seed = seed;
  return loop;
}

Expected<std::shared_ptr<const Robot>> TrialResources::robot(const std::string& id) {
  auto it = robots_.find(id);
  if (it == robots_.end()) {
    Expected<Robot> r = resolve_robot(id);
    if (!r) return r.error();
    it = robots_.emplace(id, std::make_shared<const Robot>(std::move(r.value()))).first;
  }
  return it->second;
}

Expected<std::shared_ptr<const Scene>> TrialResources::scene(const std::string& name) {
  auto it = scenes_.find(name);
  if (it == scenes_.end()) {
    Expected<Scene> s = load_scene_by_name(name);
    if (!s) return s.error();
    it = scenes_.emplace(name, std::make_shared<const Scene>(std::move(s.value()))).first;
  }
  return it->second;
}

Expected<std::unique_ptr<Session>> TrialResources::trial_session(const Condition& c,
                                                                 std::uint64_t seed) {
  Expected<std::shared_ptr<const Robot>> robot = this->robot(c.robot);
  if (!robot) return robot.error();
  Expected<std::shared_ptr<const Scene>> scene = this->scene(c.scene);
  if (!scene) return scene.error();
  SessionOptions headless;
  headless.driving = SessionOptions::Driving::kHeadless;
  auto session = std::make_unique<Session>(std::make_shared<InputPipeline>(), headless);
  SchemeSpec spec;
  SchemeSettings settings;
  switch (c.control.scheme) {
    case ControlScheme::kDirect:
      spec.kind = SchemeKind::kDirect;
      break;
    case ControlScheme::kClassicModes:
      spec.kind = SchemeKind::kClassicModes;
      break;
    case ControlScheme::kAdaptiveDof:
      spec.kind = SchemeKind::kAdaptiveDof;
      break;
    case ControlScheme::kArbitration: {
      spec.kind = SchemeKind::kArbitration;
      spec.method = arb::arbitration_method_from_name(c.control.arbitration_method)
                        .value_or(arb::ArbitrationMethod::kAdaptive);
      Expected<std::shared_ptr<const arb::ReachAgent>> agent = reach_agent();
      if (!agent) return agent.error();
      session->set_reach_agent(*agent);
      settings.goal_order_seed = seed;  // the goal order of this trial
      break;
    }
    case ControlScheme::kTemplate: {
      spec.kind = SchemeKind::kTemplate;
      spec.template_name = c.control.template_name;
      for (const std::string& name : template_sequence(c.control.template_name)) {
        Expected<sct::Template> t = sct::resolve_template(name);
        if (!t) return t.error();
        settings.templates.push_back(std::move(t.value()));
      }
      // The automaton samples its candidates from its own RNG: each trial its own stream,
      // so repeated trials are repetitions, not copies.
      settings.automaton_seed = seed;
      break;
    }
  }
  session->set_loop_options(trial_loop_options(c, seed));
  if (Expected<void> ok = session->set_scene(*scene, c.scene); !ok) return ok.error();
  if (Expected<void> ok = session->set_robot(*robot, c.robot); !ok) return ok.error();
  if (Expected<void> ok = session->start_trial(spec, settings); !ok) return ok.error();
  return session;
}

Expected<std::shared_ptr<const arb::ReachAgent>> TrialResources::reach_agent() {
  if (!agent_) {
    Expected<arb::ArbitrationSettings> settings = arb::load_shipped_arbitration_settings();
    if (!settings) return settings.error();
    Expected<std::shared_ptr<const arb::ReachAgent>> a =
        arb::make_reach_agent("dqn", settings->task);
    if (!a) return a.error();
    agent_ = *a;
  }
  return agent_;
}

namespace {

// The sct_trial task: trial `seed - 1` of `scstudio trials --seed 1` (its default), so a
// sweep over seeds 1..K is `trials --trials K` row for row. The automaton drives from the
// start: there is no participant, and no input to record.
Expected<TrialOutcome> run_sct_trial(const Condition& c, std::uint64_t seed,
                                     TrialResources& resources, TrialSink& sink) {
  const std::optional<TrialTask> task = trial_task_for_template(c.control.template_name, c.scene);
  if (!task)
    return Diagnostic{"", c.line, 0, "no trials task runs '" + c.control.template_name + "'", ""};
  if (seed < 1)
    return Diagnostic{"", c.line, 0,
                      "an sct_trial run's seed is its trial number + 1: seeds start at 1", ""};
  Expected<std::shared_ptr<const Robot>> robot = resources.robot(c.robot);
  if (!robot) return robot.error();
  Expected<std::shared_ptr<const Scene>> scene = resources.scene(c.scene);
  if (!scene) return scene.error();
  SctTrialOptions options;
  options.task = *task;
  options.trials = 1;
  options.first_trial = static_cast<int>(seed - 1);
  options.seed = 1;
  options.timeout_s = c.task.time_limit_s;
  const TrialTickObserver observer = [&](int, const ControlLoop&, const SampleRecord& sample) {
    log_sim_events(sample, sink);
  };
  Expected<SctTrialsReport> report = run_trials(**robot, **scene, options, {}, observer);
  if (!report) return report.error();
  const SctTrialResult& row = report->rows.front();
  TrialOutcome out;
  out.success = row.success;
  out.failure = row.failure;
  out.duration_s = row.time_s;
  out.metrics_json = trial_row_json(row).dump();
  return out;
}

}  // namespace

ParticipantModel participant_of(SyntheticUser u) {
  return builtin_participant(u == SyntheticUser::kBeginner);
}

Expected<TrialOutcome> run_condition_trial(const Condition& c, SyntheticUser user,
                                           std::uint64_t trial_seed, TrialResources& resources,
                                           TrialSink& sink) {
  return run_condition_trial(c, participant_of(user), trial_seed, resources, sink);
}

Expected<TrialOutcome> run_condition_trial(const Condition& c, const ParticipantModel& user,
                                           std::uint64_t trial_seed, TrialResources& resources,
                                           TrialSink& sink) {
  if (c.task.kind == TaskKind::kSctTrial) return run_sct_trial(c, trial_seed, resources, sink);
  if (c.control.scheme == ControlScheme::kDirect && c.task.kind != TaskKind::kReachGrasp) {
    return no_scripted_user(c);
  }
  Expected<std::unique_ptr<Session>> session = resources.trial_session(c, trial_seed);
  if (!session) return session.error();
  TrialRecorder recorder(c, trial_seed);
  Expected<TrialOutcome> out = no_scripted_user(c);
  switch (c.control.scheme) {
    case ControlScheme::kClassicModes:
    case ControlScheme::kAdaptiveDof:
      out = run_dof(c, user, trial_seed, **session, sink, recorder);
      break;
    case ControlScheme::kArbitration:
      out = run_arbitration(c, user, trial_seed, **session, sink, recorder);
      break;
    case ControlScheme::kTemplate:
      out = run_template(c, user, trial_seed, **session, sink, recorder);
      break;
    case ControlScheme::kDirect:
      out = run_direct(c, user, trial_seed, **session, sink, recorder);
      break;
  }
  if (out) out->input_recording = recorder.finish();
  return out;
}

std::string disturbed_object(const Simulation& sim, const std::vector<bool>& held) {
  for (int i = 0; i < sim.object_count(); ++i) {
    if (held[static_cast<std::size_t>(i)]) continue;
    const SceneObject& o = sim.scene().objects[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d X_WO = sim.object_pose(i);
    if ((X_WO.translation() - o.X_WO.translation()).norm() > 0.01) return o.name + " pushed";
    if (Eigen::AngleAxisd(X_WO.linear() * o.X_WO.linear().transpose()).angle() > 0.1) {
      return o.name + " tipped";
    }
  }
  return "";
}

void FinalState::capture(const ControlLoop& loop) {
  const Simulation& sim = loop.sim();
  t_s = sim.time_s();
  q_rad.assign(sim.q().data(), sim.q().data() + sim.q().size());
  X_WT = loop.tcp_pose();
  grasped_object = sim.grasped_object_name();
  X_WO.resize(static_cast<std::size_t>(sim.object_count()));
  names.resize(X_WO.size());
  for (int i = 0; i < sim.object_count(); ++i) {
    X_WO[static_cast<std::size_t>(i)] = sim.object_pose(i);
    names[static_cast<std::size_t>(i)] = sim.scene().objects[static_cast<std::size_t>(i)].name;
  }
}

std::string FinalState::json() const {
  // nlohmann writes doubles with max_digits10: they read back to the same bits.
  const auto pose = [](const Eigen::Isometry3d& X) {
    const Eigen::Quaterniond q(X.linear());
    return nlohmann::json::array({X.translation().x(), X.translation().y(), X.translation().z(),
                                  q.w(), q.x(), q.y(), q.z()});
  };
  nlohmann::json j{{"t_s", t_s},
                   {"q_rad", q_rad},
                   {"X_WT_xyz_wxyz", pose(X_WT)},
                   {"grasped_object", grasped_object}};
  nlohmann::json objects = nlohmann::json::object();
  for (std::size_t i = 0; i < X_WO.size(); ++i) objects[names[i]] = pose(X_WO[i]);
  j["objects_xyz_wxyz"] = std::move(objects);
  return j.dump();
}

std::string final_state_json(const ControlLoop& loop) {
  FinalState f;
  f.capture(loop);
  return f.json();
}

}  // namespace scs::study
