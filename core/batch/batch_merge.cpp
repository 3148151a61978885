#include "core/batch/batch_merge.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <set>

#include "core/batch/batch_db.h"
#include "core/batch/batch_spec.h"
#include "core/study/study_log_schema.h"

namespace scs::batch {
namespace {

Diagnostic fail(const std::string& path, const std::string& message) {
  return Diagnostic{path, 0, 0, message, ""};
}

// A prepared statement with positional int64 parameters.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &s_, nullptr); }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  int step() { return sqlite3_step(s_); }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  [[nodiscard]] std::int64_t i64(int col) const { return sqlite3_column_int64(s_, col); }
  [[nodiscard]] bool ok() const { return s_ != nullptr; }

 private:
  sqlite3_stmt* s_ = nullptr;
};

// Copies one run (the participant's last session, its trials and what belongs to them)
// from the attached database `src` into main, with new ids.
class RunCopier {
 public:
  explicit RunCopier(sqlite3* db) : db_(db) {}

  bool copy(const std::string& participant_id) {
    Stmt has(db_, "SELECT 1 FROM main.participants WHERE participant_id = ?");
    has.bind(1, participant_id);
    if (has.step() != SQLITE_ROW) {
      Stmt p(db_,
             "INSERT INTO main.participants (participant_id, number, group_name, created_utc) "
             "SELECT participant_id, (SELECT COALESCE(MAX(number), 0) + 1 FROM "
             "main.participants), group_name, created_utc FROM src.participants WHERE "
             "participant_id = ?");
      if (p.bind(1, participant_id).step() != SQLITE_DONE) return false;
    }
    Stmt last(db_, "SELECT MAX(session_id) FROM src.sessions WHERE participant_id = ?");
    last.bind(1, participant_id).step();
    const std::int64_t old_session = last.i64(0);
    Stmt s(db_,
           "INSERT INTO main.sessions (participant_id, seed, app_version, git_commit, host, "
           "started_utc, ended_utc, status) SELECT participant_id, seed, app_version, "
           "git_commit, host, started_utc, ended_utc, status FROM src.sessions WHERE "
           "session_id = ?");
    if (s.bind(1, old_session).step() != SQLITE_DONE) return false;
    const std::int64_t session = sqlite3_last_insert_rowid(db_);
    Stmt trials(db_, "SELECT trial_id FROM src.trials WHERE session_id = ? ORDER BY trial_id");
    trials.bind(1, old_session);
    std::vector<std::int64_t> old_trials;
    while (trials.step() == SQLITE_ROW) old_trials.push_back(trials.i64(0));
    for (std::int64_t t : old_trials) {
      if (!copy_trial(t, session)) return false;
    }
    Stmt notes(db_,
               "INSERT INTO main.notes (session_id, trial_id, wall_utc, text) SELECT ?, NULL, "
               "wall_utc, text FROM src.notes WHERE session_id = ? AND trial_id IS NULL ORDER "
               "BY note_id");
    return notes.bind(1, session).bind(2, old_session).step() == SQLITE_DONE;
  }

 private:
  bool copy_trial(std::int64_t old_trial, std::int64_t session) {
    Stmt t(db_,
           "INSERT INTO main.trials (session_id, condition_id, condition_position, trial_index, "
           "practice, attempt, status, started_utc, ended_utc, duration_s, success, "
           "metrics_json, final_state_json, input_recording, samples_logged, samples_dropped) "
           "SELECT ?, condition_id, condition_position, trial_index, practice, attempt, status, "
           "started_utc, ended_utc, duration_s, success, metrics_json, final_state_json, "
           "input_recording, samples_logged, samples_dropped FROM src.trials WHERE trial_id = ?");
    if (t.bind(1, session).bind(2, old_trial).step() != SQLITE_DONE) return false;
    const std::int64_t trial = sqlite3_last_insert_rowid(db_);
    const char* kChildren[] = {
        "INSERT INTO main.sample_channels (trial_id, channel_index, name) SELECT ?, "
        "channel_index, name FROM src.sample_channels WHERE trial_id = ? ORDER BY channel_index",
        "INSERT INTO main.samples (trial_id, step, t_s, q_rad, p_WT_m, quat_WT_wxyz, command, "
        "channels) SELECT ?, step, t_s, q_rad, p_WT_m, quat_WT_wxyz, command, channels FROM "
        "src.samples WHERE trial_id = ? ORDER BY step",
        "INSERT INTO main.events (trial_id, t_s, wall_utc, kind, detail) SELECT ?, t_s, "
        "wall_utc, kind, detail FROM src.events WHERE trial_id = ? ORDER BY event_id",
        "INSERT INTO main.notes (session_id, trial_id, wall_utc, text) SELECT ?3, ?1, wall_utc, "
        "text FROM src.notes WHERE trial_id = ?2 ORDER BY note_id"};
    for (const char* sql : kChildren) {
      Stmt c(db_, sql);
      c.bind(1, trial).bind(2, old_trial).bind(3, session);
      if (c.step() != SQLITE_DONE) return false;
    }
    return true;
  }

  sqlite3* db_;
};

bool exec(sqlite3* db, const std::string& sql) {
  return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK;
}

// Every input is a batch database of one spec (and OUT, when it exists, of the same).
Expected<BatchDbInfo> common_spec(const std::string& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) return fail(out, "nothing to merge: give the shard databases after OUT");
  std::vector<std::string> all = inputs;
  std::error_code ec;
  if (std::filesystem::exists(out, ec)) all.insert(all.begin(), out);
  std::optional<BatchDbInfo> first;
  std::string first_path;
  for (const std::string& path : all) {
    Expected<BatchDbInfo> info = batch_db_info(path);
    if (!info) return info.error();
    if (!first) {
      first = *info;
      first_path = path;
    } else if (info->spec_sha256 != first->spec_sha256) {
      return fail(path, "a batch of another spec ('" + info->spec_id + "', sha256 " +
                            info->spec_sha256.substr(0, 12) + "...) than " + first_path + " ('" +
                            first->spec_id + "', sha256 " + first->spec_sha256.substr(0, 12) +
                            "...): only shards of one spec merge; nothing was merged");
    }
  }
  return *first;
}

// A consistent copy of the database `from` at `to` (SQLite's online backup).
bool backup(const std::string& from, const std::string& to) {
  sqlite3* src = nullptr;
  sqlite3* dst = nullptr;
  bool ok = sqlite3_open_v2(from.c_str(), &src, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK &&
            sqlite3_open_v2(to.c_str(), &dst, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                            nullptr) == SQLITE_OK;
  if (ok) {
    sqlite3_backup* b = sqlite3_backup_init(dst, "main", src, "main");
    ok = b != nullptr && sqlite3_backup_step(b, -1) == SQLITE_DONE;
    ok = sqlite3_backup_finish(b) == SQLITE_OK && ok;
  }
  sqlite3_close(src);
  sqlite3_close(dst);
  return ok;
}

// Copies the runs into the database `db` (a copy of OUT) in the spec's order.
Expected<void> copy_runs(sqlite3* db, const std::string& out, const BatchSpec& spec,
                         const std::vector<std::string>& inputs, MergeReport& report) {
  const std::set<std::string> out_done = done_runs(out);
  std::vector<std::set<std::string>> in_done;
  for (const std::string& in : inputs) in_done.push_back(done_runs(in));
  RunCopier copier(db);
  int attached = -1;
  const auto error = [&](const std::string& what) {
    return fail(out, what + ": " + sqlite3_errmsg(db) + "; nothing was merged");
  };
  for (const BatchRun& run : spec.runs) {
    if (out_done.count(run.participant_id) != 0) {
      ++report.already_done;
      continue;
    }
    int from = -1;
    for (std::size_t i = 0; i < inputs.size() && from < 0; ++i) {
      if (in_done[i].count(run.participant_id) != 0) from = static_cast<int>(i);
    }
    if (from < 0) {
      if (report.missing++ == 0) report.first_missing = run.participant_id;
      continue;
    }
    // ATTACH cannot run inside a transaction: each run is one (the copy is not OUT yet).
    if (from != attached) {
      if (attached >= 0) exec(db, "DETACH DATABASE src");
      Stmt attach(db, "ATTACH DATABASE ? AS src");
      if (attach.bind(1, inputs[static_cast<std::size_t>(from)]).step() != SQLITE_DONE) {
        return error("cannot read " + inputs[static_cast<std::size_t>(from)]);
      }
      attached = from;
    }
    if (!exec(db, "BEGIN") || !copier.copy(run.participant_id) || !exec(db, "COMMIT")) {
      return error("cannot copy run " + run.participant_id);
    }
    ++report.copied;
  }
  if (attached >= 0) exec(db, "DETACH DATABASE src");
  return {};
}

}  // namespace

// The runs are merged into a copy of OUT that is copied back at the end, so a merge that
// fails leaves OUT as it was.
Expected<MergeReport> merge_batches(const std::string& out,
                                    const std::vector<std::string>& inputs) {
  Expected<BatchDbInfo> info = common_spec(out, inputs);
  if (!info) return info.error();
  Expected<BatchSpec> spec = load_batch_spec_string(info->spec_yaml, inputs.front() + " (its spec)",
                                                    &info->participant_files);
  if (!spec) return spec.error();
  spec->source = out;
  {  // creates OUT with the schema and the spec, or checks it is the spec's
    Expected<std::unique_ptr<study::StudyLog>> log = open_batch_log(out, *spec);
    if (!log) return log.error();
  }
  const std::string temp = out + ".merging";
  std::error_code ec;
  std::filesystem::remove(temp, ec);
  // Owner-only, as the study log creates its databases.
  if (const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600); fd >= 0) ::close(fd);
  if (!backup(out, temp)) return fail(out, "cannot copy the batch database to " + temp);
  MergeReport report;
  report.spec_runs = static_cast<int>(spec->runs.size());
  sqlite3* db = nullptr;
  sqlite3_open_v2(temp.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  sqlite3_busy_timeout(db, 5000);
  // The copy is not the study's until the rename: no need to sync it run by run.
  exec(db, "PRAGMA foreign_keys=ON; PRAGMA synchronous=OFF");
  Expected<void> copied = copy_runs(db, out, *spec, inputs, report);
  const bool closed = exec(db, "PRAGMA wal_checkpoint(TRUNCATE)") && sqlite3_close(db) == SQLITE_OK;
  if (copied && !closed) copied = fail(out, "cannot save the merge");
  // Back into OUT in one transaction of SQLite's (its WAL and readers stay consistent).
  if (copied && !backup(temp, out)) copied = fail(out, "cannot write the merge into it");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(temp + suffix, ec);
  if (!copied) return copied.error();
  return report;
}

}  // namespace scs::batch
