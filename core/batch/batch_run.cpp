#include "core/batch/batch_run.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>

#include "core/batch/batch_db.h"
#include "core/study/condition_trial.h"
#include "core/study/study_log.h"

namespace scs::batch {
namespace {

using study::StudyLog;

// The run's ticks and events into the study log, as the record spec says. A batch has no
// real-time thread to protect: when the log's queue fills up halfway, this thread writes it
// out, so no sample is ever dropped and every database of a spec holds the same samples.
class BatchSink final : public study::TrialSink {
 public:
  BatchSink(StudyLog& log, const RecordSpec& record, std::size_t queue_capacity)
      : log_(log),
        record_(record),
        capacity_(static_cast<std::int64_t>(queue_capacity)),
        written_before_(log.samples_written()) {}

  void tick(const SampleRecord& s, const ControlLoop& loop,
            const std::vector<double>& channel) override {
    if (record_.samples_hz <= 0.0) return;
    if (every_ == 0) {
      every_ =
          std::max<std::int64_t>(1, std::llround(1.0 / (record_.samples_hz * loop.sim().dt_s())));
    }
    if (ticks_++ % every_ != 0) return;
    study::TickSample t;
    t.step = ticks_;
    t.t_s = s.t_s + t_offset_s;
    t.joints = static_cast<int>(std::min<Eigen::Index>(s.q.size(), study::kMaxSampleJoints));
    for (int i = 0; i < t.joints; ++i) t.q_rad[static_cast<std::size_t>(i)] = s.q[i];
    for (int i = 0; i < 3; ++i) t.p_WT_m[static_cast<std::size_t>(i)] = s.X_WT.translation()[i];
    const Eigen::Quaterniond q(s.X_WT.linear());
    t.quat_WT_wxyz = {q.w(), q.x(), q.y(), q.z()};
    for (int i = 0; i < 6; ++i) t.command[static_cast<std::size_t>(i)] = s.command.twist_W[i];
    t.channels = static_cast<int>(std::min<std::size_t>(channel.size(), study::kMaxSampleChannels));
    for (int i = 0; i < t.channels; ++i) {
      t.channel[static_cast<std::size_t>(i)] = channel[static_cast<std::size_t>(i)];
    }
    if (++pushed_ - (log_.samples_written() - written_before_) >= capacity_ / 2) log_.flush();
    log_.push_sample(t);
  }

  void event(double t_s, const std::string& kind, const std::string& detail) override {
    if (record_.events) log_.push_event(t_s + t_offset_s, kind, detail);
  }

 private:
  StudyLog& log_;
  const RecordSpec& record_;
  std::int64_t capacity_;
  std::int64_t written_before_;  // samples of earlier runs
  std::int64_t every_ = 0, ticks_ = 0, pushed_ = 0;
};

// The runner's outcome, or the reason it could not run (an exception is one too).
Expected<study::TrialOutcome> run_one(const BatchSpec& spec, const BatchRun& run,
                                      study::TrialResources& resources, study::TrialSink& sink) {
  Expected<study::TrialOutcome> out =
      Diagnostic{"", 0, 0, "the runner threw an unknown exception", ""};
  try {
    out = study::run_condition_trial(spec.conditions[static_cast<std::size_t>(run.condition)],
                                     spec.users[static_cast<std::size_t>(run.user)], run.seed,
                                     resources, sink);
  } catch (const std::exception& e) {
    out = Diagnostic{"", 0, 0, std::string("the runner threw: ") + e.what(), ""};
  } catch (...) {
  }
  if (!out && out.error().file.empty()) {
    Diagnostic d = out.error();
    // The runner's line is the spec's control. Named by the spec's id, not its path: the
    // reason is the same wherever the spec file lies (a shard's copy, a job's path).
    d.file = "spec '" + spec.id + "'";
    return d;
  }
  return out;
}

// One run: its participant (again, when an earlier attempt was interrupted), session and
// trial, then the result. True when the runner could run it.
Expected<bool> record_run(const BatchSpec& spec, const BatchRun& run, StudyLog& log,
                          study::TrialResources& resources, const BatchRunOptions& options,
                          BatchRunReport& report) {
  const study::Condition& c = spec.conditions[static_cast<std::size_t>(run.condition)];
  const std::string& user = spec.users[static_cast<std::size_t>(run.user)].name;
  if (!log.participant_number(run.participant_id)) {
    if (auto p = log.add_participant(run.participant_id, user); !p) {
      return p.error();
    }
  }
  Expected<std::int64_t> session = log.begin_session(
      {run.participant_id, run.seed, options.app_version, options.git_commit, options.host});
  if (!session) return session.error();
  Expected<std::int64_t> trial =
      log.begin_trial(*session, {c.id, 1, 1, false}, study::trial_channels(c));
  if (!trial) return trial.error();
  // Who ran, with which seed (as a study's trial says it; `replay` reads it).
  log.push_event(0.0, "synthetic_user", user + " seed " + std::to_string(run.seed));
  constexpr std::size_t kQueue = 16384;  // StudyLogOptions' default
  BatchSink sink(log, spec.record, kQueue);
  const Expected<study::TrialOutcome> outcome = run_one(spec, run, resources, sink);
  study::TrialResult result;
  if (!outcome) {
    const std::string reason = outcome.error().str();
    log.push_event(0.0, "error", reason);
    result.status = study::TrialStatus::kAborted;
    result.metrics_json = nlohmann::json{{"error", reason}}.dump();
  } else {
    result.duration_s = outcome->duration_s;
    result.success = outcome->success;
    result.metrics_json = outcome->metrics_json;
    result.final_state_json = outcome->final_state_json;
    if (spec.record.input_recording) result.input_recording = outcome->input_recording;
    if (!outcome->failure.empty()) log.push_event(outcome->duration_s, "failure", outcome->failure);
    report.successes += outcome->success ? 1 : 0;
  }
  if (auto r = log.end_trial(*trial, result); !r) return r.error();
  const auto status = outcome ? study::SessionStatus::kCompleted : study::SessionStatus::kAborted;
  if (auto r = log.end_session(*session, status); !r) return r.error();
  return outcome.ok();
}

// Whether this process takes run `index` (always, without a claims directory).
Expected<bool> claim(const std::string& dir, int index) {
  if (dir.empty()) return true;
  const std::string path = dir + "/run-" + std::to_string(index);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd >= 0) {
    ::close(fd);
    return true;
  }
  if (errno == EEXIST) return false;
  return Diagnostic{path, 0, 0, std::string("cannot claim the run: ") + std::strerror(errno), ""};
}

}  // namespace

Expected<BatchRunReport> run_batch(const BatchSpec& spec, const std::string& out_db,
                                   const BatchRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Expected<std::unique_ptr<StudyLog>> log = open_batch_log(out_db, spec);
  if (!log) return log.error();
  std::set<std::string> done = done_runs(out_db);
  for (const std::string& other : options.done_in) {
    const std::set<std::string> d = done_runs(other);
    done.insert(d.begin(), d.end());
  }
  BatchRunReport report;
  report.spec_runs = static_cast<int>(spec.runs.size());
  std::vector<const BatchRun*> todo;
  for (const BatchRun& run : spec.runs) {
    if (!options.shard.has(run.index)) continue;
    ++report.shard_runs;
    if (done.count(run.participant_id) != 0) {
      ++report.already_done;
    } else {
      todo.push_back(&run);
    }
  }
  BatchProgress progress{static_cast<int>(todo.size()), 0, 0, 0.0};
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (options.progress) options.progress(progress);
  study::TrialResources resources;  // robots, scenes and the agent, shared read-only
  for (const BatchRun* run : todo) {
    Expected<bool> mine = claim(options.claims_dir, run->index);
    if (!mine) return mine.error();
    if (!*mine) continue;  // another job took it
    Expected<bool> ran = record_run(spec, *run, **log, resources, options, report);
    if (!ran) return ran.error();  // the database could not be written: stop
    ++report.ran;
    ++progress.done;
    if (!*ran) {
      ++report.failed;
      ++progress.failed;
    }
    progress.elapsed_s = elapsed();
    if (options.progress) options.progress(progress);
  }
  report.wall_s = elapsed();
  return report;
}

}  // namespace scs::batch
