#include "core/study/session_engine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace scs::study {
namespace {

// What the experimenter asked for, where the engine stands: requests from the control
// (another thread's) and the script's actions that are due.
struct Experimenter {
  SessionControl& control;
  ExperimenterScript* script = nullptr;
  StudyLog& log;
  std::int64_t session = 0;
  std::string error;  // the first note that could not be saved

  std::vector<ExperimenterRequest> take(const TrialKey& key, int attempt, double t_s, bool at_end) {
    std::vector<ExperimenterRequest> out;
    if (script != nullptr) {
      out = script->due(key.condition_position, key.trial_index, attempt, t_s, at_end);
    }
    for (ExperimenterRequest& r : control.take()) out.push_back(std::move(r));
    return out;
  }
  // A pause: the simulation (and its time) stands still until resume (or the pause's
  // wall time); `event` logs at the trial time t_s.
  template <typename Event>
  void pause(const ExperimenterRequest& r, double t_s, Event&& event) {
    event(t_s, "pause", r.pause_s > 0.0 ? "for " + seconds(r.pause_s) : std::string());
    const double waited_s = control.wait_for_resume(r.pause_s);
    event(t_s, "resume", "after " + seconds(waited_s));
  }
  // A note on the running trial, or (trial_id) on one that has ended.
  void note(const ExperimenterRequest& r, std::int64_t trial_id = 0) {
    Expected<void> ok = trial_id != 0 ? log.add_trial_note(session, trial_id, r.text)
                                      : log.add_note(session, r.text);
    if (!ok && error.empty()) error = ok.error().str();
  }
  static std::string seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f s", s);
    return text;
  }
};

enum class TrialStop { kNone, kAbort, kRepeat, kSkip };

// Pushes the trial's ticks into the study log at the protocol's sample rate, and applies
// the experimenter's requests at each tick boundary.
class LogSink final : public TrialSink {
 public:
  LogSink(StudyLog& log, double sample_rate_hz, SessionProgress progress,
          const std::function<void(const SessionProgress&)>& report, Experimenter& experimenter,
          TrialKey key, int attempt)
      : log_(log),
        rate_hz_(sample_rate_hz),
        progress_(std::move(progress)),
        report_(report),
        experimenter_(experimenter),
        key_(std::move(key)),
        attempt_(attempt) {}

  [[nodiscard]] bool stop_requested() override { return stop_ != TrialStop::kNone; }
  [[nodiscard]] TrialStop stop() const { return stop_; }

  void tick(const SampleRecord& s, const ControlLoop& loop,
            const std::vector<double>& channel) override {
    if (every_ == 0) {
      every_ = std::max<std::int64_t>(1, std::llround(1.0 / (rate_hz_ * loop.sim().dt_s())));
      ticks_per_s_ = std::max<std::int64_t>(1, std::llround(1.0 / loop.sim().dt_s()));
    }
    ++ticks_;
    const double t_s = s.t_s + t_offset_s;
    if (report_ && ticks_ % ticks_per_s_ == 0) {
      progress_.trial_time_s = t_s;
      report_(progress_);
    }
    if ((ticks_ - 1) % every_ != 0) {
      if (stop_ == TrialStop::kNone) act(t_s);
      return;
    }
    TickSample t;
    t.step = ticks_;
    t.t_s = t_s;
    t.joints = static_cast<int>(std::min<Eigen::Index>(s.q.size(), kMaxSampleJoints));
    for (int i = 0; i < t.joints; ++i) t.q_rad[static_cast<std::size_t>(i)] = s.q[i];
    for (int i = 0; i < 3; ++i) t.p_WT_m[static_cast<std::size_t>(i)] = s.X_WT.translation()[i];
    const Eigen::Quaterniond q(s.X_WT.linear());
    t.quat_WT_wxyz = {q.w(), q.x(), q.y(), q.z()};
    for (int i = 0; i < 6; ++i) t.command[static_cast<std::size_t>(i)] = s.command.twist_W[i];
    t.channels = static_cast<int>(std::min<std::size_t>(channel.size(), kMaxSampleChannels));
    for (int i = 0; i < t.channels; ++i) {
      t.channel[static_cast<std::size_t>(i)] = channel[static_cast<std::size_t>(i)];
    }
    log_.push_sample(t);
    if (stop_ == TrialStop::kNone) act(t_s);
  }

  void event(double t_s, const std::string& kind, const std::string& detail) override {
    log_.push_event(t_s + t_offset_s, kind, detail);
  }

 private:
  // The experimenter's requests at this tick boundary (the tick's time t_s).
  void act(double t_s) {
    // Until none is left: what was posted during a pause applies at the tick it paused.
    std::vector<ExperimenterRequest> requests = experimenter_.take(key_, attempt_, t_s, false);
    for (; !requests.empty() && stop_ == TrialStop::kNone;
         requests = experimenter_.take(key_, attempt_, t_s, false)) {
      apply(requests, t_s);
    }
  }

  void apply(const std::vector<ExperimenterRequest>& requests, double t_s) {
    for (const ExperimenterRequest& r : requests) {
      const auto event = [this](double t, const char* kind, const std::string& detail) {
        log_.push_event(t, kind, detail);
      };
      switch (r.action) {
        case ExperimenterAction::kPause:
          experimenter_.pause(r, t_s, event);
          break;
        case ExperimenterAction::kNote:
          experimenter_.note(r);
          event(t_s, "note", "");
          break;
        case ExperimenterAction::kAbortTrial:
        case ExperimenterAction::kRepeatTrial:
        case ExperimenterAction::kSkipCondition:
          if (stop_ != TrialStop::kNone) break;  // the first one ends the trial
          stop_ = r.action == ExperimenterAction::kAbortTrial    ? TrialStop::kAbort
                  : r.action == ExperimenterAction::kRepeatTrial ? TrialStop::kRepeat
                                                                 : TrialStop::kSkip;
          event(t_s,
                stop_ == TrialStop::kAbort    ? "abort"
                : stop_ == TrialStop::kRepeat ? "repeat"
                                              : "skip_condition",
                "");
          break;
        case ExperimenterAction::kStart:
        case ExperimenterAction::kResume:
          break;
      }
    }
  }

  StudyLog& log_;
  double rate_hz_;
  SessionProgress progress_;
  const std::function<void(const SessionProgress&)>& report_;
  Experimenter& experimenter_;
  TrialKey key_;
  int attempt_ = 1;
  TrialStop stop_ = TrialStop::kNone;
  std::int64_t every_ = 0, ticks_per_s_ = 1000, ticks_ = 0;
};

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The questionnaires given at `where` (a condition id or "end"), written item by item
// with their scores; what the answers leave out stays missing.
Expected<void> give_questionnaires(const Protocol& p, StudyLog& log, std::int64_t session,
                                   const std::string& where, const std::vector<std::string>& ids,
                                   const SessionOptions& options, SessionReport& report) {
  for (const std::string& qid : ids) {
    const Questionnaire* q = p.questionnaire(qid);
    if (q == nullptr) continue;
    std::map<std::string, std::string> answers;
    if (options.driver != nullptr) {
      std::optional<std::map<std::string, std::string>> given = options.driver->answers(where, *q);
      if (!given) {
        return Diagnostic{log.path(), 0, 0,
                          "questionnaire '" + qid + "' at '" + where + "' was not answered", ""};
      }
      answers = std::move(*given);
    } else if (options.answers) {
      const auto w = options.answers->find(where);
      if (w != options.answers->end()) {
        const auto a = w->second.find(qid);
        if (a != w->second.end()) answers = a->second;
      }
    }
    for (const auto& [item, value] : answers) {
      if (auto r = log.add_answer(session, where, qid, item, value); !r) return r;
      ++report.answers;
    }
    for (const auto& [scale, score] : score_questionnaire(*q, answers)) {
      if (auto r = log.add_score(session, where, qid, scale, score); !r) return r;
      ++report.scores;
    }
  }
  return {};
}

using Slot = std::pair<int, int>;  // condition position, trial index
Slot slot_of(const TrialKey& k) { return {k.condition_position, k.trial_index}; }

// Where the session stands: what ran before (a resumed session's rows) and in this call.
struct SessionState {
  std::map<Slot, TrialStatus> last_status;  // of each slot's last attempt
  std::map<Slot, int> attempts;
  std::map<int, std::int64_t> last_trial;  // per condition position: its last trial row
  std::map<int, double> last_t_s;          // and that row's end (trial time)
  std::int64_t last_trial_id = 0;          // of the session
  double last_trial_t_s = 0.0;             // its end
  int skip_position = 0;                   // a condition being skipped
  void add(const TrialKey& key, std::int64_t trial_id, TrialStatus status, double t_s) {
    last_status[slot_of(key)] = status;
    ++attempts[slot_of(key)];
    last_trial[key.condition_position] = trial_id;
    last_t_s[key.condition_position] = t_s;
    last_trial_id = trial_id;
    last_trial_t_s = t_s;
  }
  // A slot is done when its last attempt ended (completed, aborted or skipped); an
  // interrupted one runs again.
  [[nodiscard]] bool done(const TrialKey& key) const {
    const auto it = last_status.find(slot_of(key));
    return it != last_status.end() && it->second != TrialStatus::kInterrupted &&
           it->second != TrialStatus::kRunning;
  }
};

// The session to run in: a new one, or the participant's interrupted one on resume.
Expected<std::int64_t> open_session(StudyLog& log, const SessionOptions& options,
                                    SessionReport& report, std::vector<TrialRow>& before) {
  std::optional<InterruptedSession> interrupted;
  for (const InterruptedSession& s : log.interrupted_sessions()) {
    if (s.participant_id == options.participant_id) interrupted = s;
  }
  if (!options.resume) {
    if (interrupted) {
      return Diagnostic{log.path(), 0, 0,
                        "participant '" + options.participant_id +
                            "' has an interrupted session (session " +
                            std::to_string(interrupted->session_id) + "): resume it with --resume",
                        ""};
    }
    SessionInfo info = options.info;
    info.participant_id = options.participant_id;
    info.seed = options.seed;
    return log.begin_session(info);
  }
  if (!interrupted) {
    return Diagnostic{
        log.path(), 0, 0,
        "participant '" + options.participant_id + "' has no interrupted session to resume", ""};
  }
  if (auto r = log.resume_session(interrupted->session_id); !r) return r.error();
  report.resumed = true;
  before = interrupted->trials;
  return interrupted->session_id;
}

}  // namespace

std::vector<TrialKey> session_plan(const Protocol& p, int number) {
  std::vector<TrialKey> plan;
  const std::vector<int> order = participant_conditions(p, number);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Condition& c = p.conditions[static_cast<std::size_t>(order[k])];
    for (int i = 1; i <= p.practice_trials + p.trials_per_condition; ++i) {
      plan.push_back({c.id, static_cast<int>(k) + 1, i, i <= p.practice_trials});
    }
  }
  return plan;
}

std::uint64_t trial_seed(std::uint64_t session_seed, int participant_number, const TrialKey& key) {
  std::uint64_t h = splitmix(session_seed);
  h = splitmix(h ^ static_cast<std::uint64_t>(participant_number));
  for (const char ch : key.condition_id) h = splitmix(h ^ static_cast<unsigned char>(ch));
  h = splitmix(h ^ static_cast<std::uint64_t>(key.trial_index));
  return h % 1000000007ULL + 1;  // small enough for every runner's seed arithmetic
}

namespace {

// One call of run_session: the plan from where the session stands to its end.
class SessionRun {
 public:
  SessionRun(const Protocol& protocol, StudyLog& log, const SessionOptions& options,
             SessionReport& report, Experimenter& experimenter)
      : p_(protocol), log_(log), o_(options), report_(report), experimenter_(experimenter) {}

  Expected<void> run(const std::vector<TrialRow>& before) {
    for (const TrialRow& t : before)
      state_.add(t.key, t.trial_id, t.status, t.duration_s.value_or(0.0));
    const std::vector<TrialKey> plan = session_plan(p_, report_.participant_number);
    for (std::size_t n = 0; n < plan.size(); ++n) {
      const TrialKey& key = plan[n];
      if (state_.done(key)) {
        const Slot slot = slot_of(key);
        report_.trials.push_back(
            {key, state_.attempts[slot], state_.last_status[slot], false, "", 0.0, false});
      } else {
        if (n == 0 || plan[n - 1].condition_position != key.condition_position) {
          if (o_.driver != nullptr)
            o_.driver->condition_starts(*p_.condition(key.condition_id), key);
          experimenter_.control.wait_for_start();  // the condition's instructions
        }
        if (state_.skip_position != key.condition_position &&
            between(key, 0, state_.last_trial_id, state_.last_trial_t_s, false) ==
                TrialStop::kSkip) {
          state_.skip_position = key.condition_position;
        }
        Expected<void> ran =
            state_.skip_position == key.condition_position ? skip(key) : run_slot(key);
        if (!ran) return ran;
      }
      const bool last_of_condition =
          n + 1 == plan.size() || plan[n + 1].condition_position != key.condition_position;
      if (last_of_condition) {
        const Condition& c = *p_.condition(key.condition_id);
        if (auto r = questionnaires(key.condition_id, c.questionnaires,
                                    state_.last_trial[key.condition_position],
                                    state_.last_t_s[key.condition_position]);
            !r) {
          return r;
        }
      }
    }
    return questionnaires(kEndOfSession, p_.end_questionnaires, state_.last_trial_id, 0.0);
  }

 private:
  // The trial's attempts until one ends for good (completed, aborted, or skipping).
  Expected<void> run_slot(const TrialKey& key) {
    for (;;) {
      const Expected<TrialStop> stop = run_attempt(key, state_.attempts[slot_of(key)] + 1);
      if (!stop) return stop.error();
      if (*stop == TrialStop::kRepeat) continue;
      if (*stop == TrialStop::kSkip) state_.skip_position = key.condition_position;
      return {};
    }
  }

  Expected<TrialStop> run_attempt(const TrialKey& key, int attempt) {
    const Condition& c = *p_.condition(key.condition_id);
    const SessionProgress progress{
        o_.participant_id,      key.condition_id,
        key.condition_position, static_cast<int>(report_.order.size()),
        key.trial_index,        p_.practice_trials + p_.trials_per_condition,
        key.practice,           0.0};
    if (o_.progress) o_.progress(progress);
    Expected<std::int64_t> trial = log_.begin_trial(report_.session_id, key, trial_channels(c));
    if (!trial) return trial.error();
    // Who stands in for the participant, and with which seed: a replay runs it again.
    const std::uint64_t seed = trial_seed(o_.seed, report_.participant_number, key);
    if (o_.driver != nullptr) {
      log_.push_event(0.0, "participant", o_.driver->who() + " seed " + std::to_string(seed));
    } else {
      log_.push_event(0.0, "synthetic_user", o_.user.name + " seed " + std::to_string(seed));
    }
    LogSink sink(log_, p_.sample_rate_hz, progress, o_.progress, experimenter_, key, attempt);
    const Expected<TrialOutcome> outcome =
        o_.driver != nullptr ? o_.driver->run_trial(c, key, seed, sink)
                             : run_condition_trial(c, o_.user, seed, resources_, sink);
    if (!outcome) {
      TrialResult aborted;
      aborted.status = TrialStatus::kAborted;
      (void)log_.end_trial(*trial, aborted);
      (void)log_.end_session(report_.session_id, SessionStatus::kAborted);
      return outcome.error();
    }
    const bool completed = sink.stop() == TrialStop::kNone;
    TrialResult result;
    result.status = completed ? TrialStatus::kCompleted : TrialStatus::kAborted;
    result.duration_s = outcome->duration_s;
    if (completed) result.success = outcome->success;  // an aborted trial is not judged
    result.metrics_json = outcome->metrics_json;
    result.final_state_json = outcome->final_state_json;
    if (completed) result.input_recording = outcome->input_recording;  // replays need it whole
    if (completed && !outcome->failure.empty()) {
      log_.push_event(outcome->duration_s, "failure", outcome->failure);
    }
    if (auto r = log_.end_trial(*trial, result); !r) return r.error();
    state_.add(key, *trial, result.status, outcome->duration_s);
    report_.trials.push_back({key, attempt, result.status, completed && outcome->success,
                              completed ? outcome->failure : "", outcome->duration_s, true});
    // What the experimenter asks for now the attempt has ended: an abort followed by a
    // repeat runs the trial again.
    TrialStop stop = sink.stop();
    const TrialStop after = between(key, attempt, *trial, outcome->duration_s, true);
    if (stop == TrialStop::kNone || (stop == TrialStop::kAbort && after != TrialStop::kNone)) {
      stop = after;
    }
    if (!experimenter_.error.empty()) {
      return Diagnostic{log_.path(), 0, 0, "cannot save a note: " + experimenter_.error, ""};
    }
    return stop;
  }

  // The experimenter's requests between trials: after the attempt `attempt` of `key` ended
  // (`after`; its events go with that trial, at its end t_s), or before `key` starts (they
  // go with the trial that ended last). Repeat only after a trial; abort has nothing to end.
  TrialStop between(const TrialKey& key, int attempt, std::int64_t trial_id, double t_s,
                    bool after) {
    const std::vector<ExperimenterRequest> requests =
        after ? experimenter_.take(key, attempt, t_s, true) : experimenter_.control.take();
    const auto event = [&](double t, const char* kind, const std::string& detail) {
      if (trial_id != 0) (void)log_.add_trial_event(trial_id, t, kind, detail);
    };
    TrialStop out = TrialStop::kNone;
    for (const ExperimenterRequest& r : requests) {
      if (r.action == ExperimenterAction::kPause) experimenter_.pause(r, t_s, event);
      if (r.action == ExperimenterAction::kNote) {
        experimenter_.note(r, trial_id);
        event(t_s, "note", "");
      }
      if (r.action == ExperimenterAction::kRepeatTrial && after && out == TrialStop::kNone) {
        out = TrialStop::kRepeat;
        event(t_s, "repeat", "");
      }
      if (r.action == ExperimenterAction::kSkipCondition && out == TrialStop::kNone) {
        out = TrialStop::kSkip;
        event(t_s, "skip_condition", "");
      }
    }
    return out;
  }

  // A trial of a condition the experimenter skipped: a row marked skipped, nothing run.
  Expected<void> skip(const TrialKey& key) {
    const Condition& c = *p_.condition(key.condition_id);
    Expected<std::int64_t> trial = log_.begin_trial(report_.session_id, key, trial_channels(c));
    if (!trial) return trial.error();
    TrialResult result;
    result.status = TrialStatus::kSkipped;
    if (auto r = log_.end_trial(*trial, result); !r) return r;
    state_.add(key, *trial, TrialStatus::kSkipped, 0.0);
    report_.trials.push_back(
        {key, state_.attempts[slot_of(key)], TrialStatus::kSkipped, false, "", 0.0, true});
    return {};
  }

  // The questionnaires at `where` unless the session gave them already (the marker event
  // `questionnaires` on the trial before them says so): a resume after a crash between a
  // condition's last trial and its questionnaires still gives them.
  Expected<void> questionnaires(const std::string& where, const std::vector<std::string>& ids,
                                std::int64_t trial_id, double t_s) {
    if (log_.has_event(report_.session_id, "questionnaires", where)) return {};
    if (auto r = give_questionnaires(p_, log_, report_.session_id, where, ids, o_, report_); !r) {
      return r;
    }
    if (trial_id == 0) return {};
    return log_.add_trial_event(trial_id, t_s, "questionnaires", where);
  }

  const Protocol& p_;
  StudyLog& log_;
  const SessionOptions& o_;
  SessionReport& report_;
  Experimenter& experimenter_;
  SessionState state_;
  TrialResources resources_;
};

}  // namespace

Expected<SessionReport> run_session(const Protocol& protocol, StudyLog& log,
                                    const SessionOptions& options) {
  SessionReport report;
  if (const std::optional<std::int64_t> done = log.completed_session(options.participant_id)) {
    return Diagnostic{log.path(), 0, 0,
                      "participant '" + options.participant_id + "' has completed study '" +
                          protocol.id + "' already (session " + std::to_string(*done) +
                          "): a new session needs a new participant ID",
                      ""};
  }
  std::optional<int> number = log.participant_number(options.participant_id);
  if (!number) {
    if (options.resume) {
      return Diagnostic{log.path(), 0, 0,
                        "participant '" + options.participant_id + "' is not in this study", ""};
    }
    Expected<int> added = log.add_participant(options.participant_id, options.group);
    if (!added) return added.error();
    number = *added;
  }
  report.participant_number = *number;
  std::vector<TrialRow> before;
  Expected<std::int64_t> session = open_session(log, options, report, before);
  if (!session) return session.error();
  report.session_id = *session;
  for (const int c : participant_conditions(protocol, *number)) {
    report.order.push_back(protocol.conditions[static_cast<std::size_t>(c)].id);
  }
  SessionControl own_control;  // the script's pauses wait on it when no one else's is given
  Experimenter experimenter{options.control != nullptr ? *options.control : own_control,
                            options.script, log, *session, ""};
  if (auto r = SessionRun(protocol, log, options, report, experimenter).run(before); !r) {
    return r.error();
  }
  if (options.script != nullptr) report.actions_not_taken = options.script->not_done();
  if (auto r = log.end_session(*session, SessionStatus::kCompleted); !r) return r.error();
  return report;
}

}  // namespace scs::study
