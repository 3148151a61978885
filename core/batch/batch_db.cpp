#include "core/batch/batch_db.h"

#include <sqlite3.h>

#include <cstdio>
#include <filesystem>

#include "core/study/study_log_schema.h"

namespace scs::batch {
namespace {

Diagnostic fail(const std::string& path, const std::string& message) {
  return Diagnostic{path, 0, 0, message, ""};
}

// A read-only connection; null when the file cannot be opened.
class ReadOnly {
 public:
  explicit ReadOnly(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
    }
  }
  ~ReadOnly() { sqlite3_close(db_); }
  ReadOnly(const ReadOnly&) = delete;
  ReadOnly& operator=(const ReadOnly&) = delete;
  [[nodiscard]] sqlite3* db() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// Every column as exact text: reals with 17 digits (they read back to the same bits),
// blobs in hex, NULL as "NULL".
std::vector<std::vector<std::string>> exact_rows(sqlite3* db, const char* sql, std::int64_t arg) {
  std::vector<std::vector<std::string>> out;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) {
    sqlite3_finalize(s);
    return out;
  }
  if (sqlite3_bind_parameter_count(s) > 0) sqlite3_bind_int64(s, 1, arg);
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      char buf[40];
      switch (sqlite3_column_type(s, i)) {
        case SQLITE_NULL:
          row.emplace_back("NULL");
          break;
        case SQLITE_INTEGER:
          row.push_back(std::to_string(sqlite3_column_int64(s, i)));
          break;
        case SQLITE_FLOAT:
          std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(s, i));
          row.emplace_back(buf);
          break;
        case SQLITE_BLOB: {
          const auto* b = static_cast<const unsigned char*>(sqlite3_column_blob(s, i));
          std::string hex;
          for (int k = 0; k < sqlite3_column_bytes(s, i); ++k) {
            std::snprintf(buf, sizeof buf, "%02x", b[k]);
            hex += buf;
          }
          row.push_back(std::move(hex));
          break;
        }
        default:
          row.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, i)));
      }
    }
    out.push_back(std::move(row));
  }
  sqlite3_finalize(s);
  return out;
}

std::string joined(const std::vector<std::string>& row) {
  std::string s;
  for (const std::string& v : row) s += (s.empty() ? "" : " ") + v;
  return s;
}

std::string short_sha(const std::string& sha) { return sha.substr(0, 12); }

}  // namespace

Expected<BatchDbInfo> batch_db_info(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fail(path, "no such batch database");
  const ReadOnly r(path);
  if (r.db() == nullptr || study::study_value(r.db(), "kind") != "scstudio-study") {
    return fail(path, "not a batch database (not a study database at all)");
  }
  BatchDbInfo info;
  info.spec_sha256 = study::study_value(r.db(), "batch_spec_sha256");
  if (info.spec_sha256.empty()) {
    return fail(path, "not a batch database (a study database of protocol '" +
                          study::study_value(r.db(), "protocol_id") + "')");
  }
  info.spec_id = study::study_value(r.db(), "protocol_id");
  info.spec_yaml = study::study_value(r.db(), "batch_spec_yaml");
  info.participant_files =
      participant_files_from_json(study::study_value(r.db(), "batch_participants_json"));
  return info;
}

Expected<std::unique_ptr<study::StudyLog>> open_batch_log(const std::string& path,
                                                          const BatchSpec& spec) {
  // A run that a power loss took is not done, and runs again: no disk wait per row.
  study::StudyLogOptions options;
  options.sync_each_row = false;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    Expected<BatchDbInfo> info = batch_db_info(path);
    if (!info) return info.error();
    if (info->spec_sha256 != spec.sha256) {
      return fail(path, "written by another batch spec ('" + info->spec_id + "', sha256 " +
                            short_sha(info->spec_sha256) + "...), not by " + spec.source + " ('" +
                            spec.id + "', sha256 " + short_sha(spec.sha256) +
                            "...): give a new --out, or run the spec it was written with");
    }
  }
  Expected<std::unique_ptr<study::StudyLog>> log =
      study::StudyLog::open(path, spec.id, spec.protocol_yaml, options);
  if (!log) return log.error();
  // The spec beside the protocol (INSERT OR IGNORE: a database reopened keeps its own).
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  sqlite3_busy_timeout(db, 5000);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "INSERT OR IGNORE INTO study (key, value) VALUES (?, ?)", -1, &s, nullptr);
  bool ok = s != nullptr;
  // The participant files with the spec (none: no key, as before they existed).
  const std::string participants =
      spec.participant_files.empty() ? "" : participant_files_json(spec.participant_files);
  for (const auto& [k, v] :
       {std::pair<const char*, const std::string&>{"batch_spec_sha256", spec.sha256},
        {"batch_spec_yaml", spec.text},
        {"batch_participants_json", participants}}) {
    if (v.empty()) continue;
    sqlite3_bind_text(s, 1, k, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, v.data(), static_cast<int>(v.size()), SQLITE_STATIC);
    ok = ok && sqlite3_step(s) == SQLITE_DONE;
    sqlite3_reset(s);
  }
  sqlite3_finalize(s);
  const std::string error = sqlite3_errmsg(db);
  sqlite3_close(db);
  if (!ok) return fail(path, "cannot write the batch database: " + error);
  return log;
}

std::set<std::string> done_runs(const std::string& path) {
  std::set<std::string> out;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return out;
  const ReadOnly r(path);
  for (const auto& row : study::text_rows(
           r.db(),
           "SELECT p.participant_id FROM participants p WHERE (SELECT status FROM sessions s "
           "WHERE s.participant_id = p.participant_id ORDER BY session_id DESC LIMIT 1) IN "
           "('completed', 'aborted')")) {
    out.insert(row[0]);
  }
  return out;
}

Expected<std::vector<RunRecord>> read_run_records(const std::string& path) {
  Expected<BatchDbInfo> info = batch_db_info(path);
  if (!info) return info.error();
  const ReadOnly r(path);
  std::vector<RunRecord> out;
  // The last session of each participant: the run's result.
  for (const auto& p : exact_rows(r.db(),
                                  "SELECT p.participant_id, p.group_name, s.seed, s.status, "
                                  "s.session_id FROM participants p JOIN sessions s ON "
                                  "s.session_id = (SELECT MAX(session_id) FROM sessions WHERE "
                                  "participant_id = p.participant_id) ORDER BY p.number",
                                  0)) {
    RunRecord run{p[0], p[1], p[2], p[3], {}, {}, {}};
    const std::int64_t session = std::stoll(p[4]);
    const auto trials = exact_rows(r.db(),
                                   "SELECT trial_id, condition_id, condition_position, "
                                   "trial_index, practice, attempt, status, duration_s, success, "
                                   "metrics_json, final_state_json, input_recording, "
                                   "samples_logged, samples_dropped FROM trials WHERE "
                                   "session_id = ? ORDER BY trial_id",
                                   session);
    for (const auto& t : trials) {
      const std::int64_t trial = std::stoll(t[0]);
      run.trial.insert(run.trial.end(), t.begin() + 1, t.end());
      for (const auto& e : exact_rows(r.db(),
                                      "SELECT t_s, kind, detail FROM events WHERE trial_id = ? "
                                      "ORDER BY event_id",
                                      trial)) {
        run.events.push_back(joined(e));
      }
      for (const auto& c :
           exact_rows(r.db(), "SELECT channel_index, name FROM sample_channels WHERE trial_id = ?",
                      trial)) {
        run.events.push_back("channel " + joined(c));
      }
      for (const auto& s : exact_rows(r.db(),
                                      "SELECT step, t_s, q_rad, p_WT_m, quat_WT_wxyz, command, "
                                      "channels FROM samples WHERE trial_id = ? ORDER BY step",
                                      trial)) {
        run.samples.push_back(joined(s));
      }
    }
    out.push_back(std::move(run));
  }
  return out;
}

}  // namespace scs::batch
