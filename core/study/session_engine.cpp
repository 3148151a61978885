#include "core/study/session_engine.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace scs::study {
namespace {

// Pushes the trial's ticks into the study log at the protocol's sample rate.
class LogSink final : public TrialSink {
 public:
  LogSink(StudyLog& log, double sample_rate_hz, SessionProgress progress,
          const std::function<void(const SessionProgress&)>& report)
      : log_(log), rate_hz_(sample_rate_hz), progress_(std::move(progress)), report_(report) {}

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
    if ((ticks_ - 1) % every_ != 0) return;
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
  }

  void event(double t_s, const std::string& kind, const std::string& detail) override {
    log_.push_event(t_s + t_offset_s, kind, detail);
  }

 private:
  StudyLog& log_;
  double rate_hz_;
  SessionProgress progress_;
  const std::function<void(const SessionProgress&)>& report_;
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
    if (options.answers) {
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

bool same_slot(const TrialKey& a, const TrialKey& b) {
  return a.condition_position == b.condition_position && a.trial_index == b.trial_index;
}

// The session to run in: a new one, or the participant's interrupted one on resume.
Expected<std::int64_t> open_session(StudyLog& log, const SessionOptions& options,
                                    SessionReport& report, std::vector<TrialKey>& done) {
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
  for (const TrialRow& t : interrupted->trials) {
    if (t.status == TrialStatus::kCompleted) done.push_back(t.key);
  }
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

Expected<SessionReport> run_session(const Protocol& protocol, StudyLog& log,
                                    const SessionOptions& options) {
  SessionReport report;
  std::optional<int> number = log.participant_number(options.participant_id);
  if (!number) {
    if (options.resume) {
      return Diagnostic{log.path(), 0, 0,
                        "participant '" + options.participant_id + "' is not in this study", ""};
    }
    Expected<int> added = log.add_participant(options.participant_id);
    if (!added) return added.error();
    number = *added;
  }
  report.participant_number = *number;
  std::vector<TrialKey> done;
  Expected<std::int64_t> session = open_session(log, options, report, done);
  if (!session) return session.error();
  report.session_id = *session;
  for (const int c : participant_conditions(protocol, *number)) {
    report.order.push_back(protocol.conditions[static_cast<std::size_t>(c)].id);
  }

  const std::vector<TrialKey> plan = session_plan(protocol, *number);
  const int per_condition = protocol.practice_trials + protocol.trials_per_condition;
  TrialResources resources;
  std::set<int> ran_in_condition;  // positions with a trial run by this call
  for (std::size_t n = 0; n < plan.size(); ++n) {
    const TrialKey& key = plan[n];
    const Condition& c = *protocol.condition(key.condition_id);
    const bool already =
        std::any_of(done.begin(), done.end(), [&](const TrialKey& d) { return same_slot(d, key); });
    if (already) {
      report.trials.push_back({key, TrialStatus::kCompleted, false, "", 0.0, false});
    } else {
      const SessionProgress progress{options.participant_id, key.condition_id,
                                     key.condition_position, static_cast<int>(report.order.size()),
                                     key.trial_index,        per_condition,
                                     key.practice,           0.0};
      if (options.progress) options.progress(progress);
      Expected<std::int64_t> trial = log.begin_trial(*session, key, trial_channels(c));
      if (!trial) return trial.error();
      // Who stands in for the participant, and with which seed: a replay runs it again.
      const std::uint64_t seed = trial_seed(options.seed, *number, key);
      log.push_event(0.0, "synthetic_user",
                     std::string(user_name(options.user)) + " seed " + std::to_string(seed));
      LogSink sink(log, protocol.sample_rate_hz, progress, options.progress);
      const Expected<TrialOutcome> outcome =
          run_condition_trial(c, options.user, seed, resources, sink);
      if (!outcome) {
        TrialResult aborted;
        aborted.status = TrialStatus::kAborted;
        (void)log.end_trial(*trial, aborted);
        (void)log.end_session(*session, SessionStatus::kAborted);
        return outcome.error();
      }
      TrialResult result;
      result.status = TrialStatus::kCompleted;
      result.duration_s = outcome->duration_s;
      result.success = outcome->success;
      result.metrics_json = outcome->metrics_json;
      result.final_state_json = outcome->final_state_json;
      result.input_recording = outcome->input_recording;
      if (!outcome->failure.empty())
        log.push_event(outcome->duration_s, "failure", outcome->failure);
      if (auto r = log.end_trial(*trial, result); !r) return r.error();
      report.trials.push_back({key, TrialStatus::kCompleted, outcome->success, outcome->failure,
                               outcome->duration_s, true});
      ran_in_condition.insert(key.condition_position);
    }
    const bool last_of_condition =
        n + 1 == plan.size() || plan[n + 1].condition_id != key.condition_id;
    if (last_of_condition && ran_in_condition.count(key.condition_position) != 0) {
      if (auto r = give_questionnaires(protocol, log, *session, key.condition_id, c.questionnaires,
                                       options, report);
          !r) {
        return r.error();
      }
    }
  }
  if (auto r = give_questionnaires(protocol, log, *session, kEndOfSession,
                                   protocol.end_questionnaires, options, report);
      !r) {
    return r.error();
  }
  if (auto r = log.end_session(*session, SessionStatus::kCompleted); !r) return r.error();
  return report;
}

}  // namespace scs::study
