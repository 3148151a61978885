#include "core/study/study_export.h"

#include <sqlite3.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/study/study_log.h"

namespace scs::study {
namespace {

namespace fs = std::filesystem;

struct Field {
  const char* name;
  const char* type;  // Frictionless Table Schema: string, integer, number, boolean, datetime
  const char* unit;  // "" when it has none
  const char* description;
};

struct Table {
  const char* file;
  const char* description;
  const char* sql;  // the columns in the order of `fields`
  std::vector<Field> fields;
};

const std::vector<Table>& tables() {
  static const std::vector<Table> t = {
      {"participants.csv",
       "One row per participant (pseudonymous IDs only).",
       "SELECT participant_id, number, group_name, created_utc FROM participants ORDER BY number",
       {{"participant_id", "string", "", "the participant's pseudonym"},
        {"participant_number", "integer", "", "order of registration; the counterbalancing row"},
        {"group", "string", "", "the participant's group (e.g. beginner), may be empty"},
        {"registered_utc", "datetime", "", "when the participant was added (UTC)"}}},
      {"sessions.csv",
       "One row per session: a participant run through the protocol.",
       "SELECT session_id, participant_id, seed, app_version, git_commit, host, started_utc, "
       "ended_utc, status FROM sessions ORDER BY session_id",
       {{"session_id", "integer", "", "the session"},
        {"participant_id", "string", "", "the participant"},
        {"seed", "integer", "", "seed of everything random in the session"},
        {"app_version", "string", "", "scstudio version"},
        {"git_commit", "string", "", "source commit of the scstudio build"},
        {"host", "string", "", "computer the session ran on"},
        {"started_utc", "datetime", "", "start (UTC)"},
        {"ended_utc", "datetime", "", "end (UTC); empty while running or interrupted"},
        {"status", "string", "", "running, completed, interrupted or aborted"}}},
      {"trials.csv",
       "One row per trial run; a repeated trial is a new row (attempt + 1).",
       "SELECT t.trial_id, t.session_id, s.participant_id, t.condition_id, t.condition_position, "
       "t.trial_index, t.practice, t.attempt, t.status, t.started_utc, t.ended_utc, "
       "t.duration_s, t.success, t.samples_logged, t.samples_dropped FROM trials t JOIN "
       "sessions s USING (session_id) ORDER BY t.trial_id",
       {{"trial_id", "integer", "", "the trial run"},
        {"session_id", "integer", "", "its session"},
        {"participant_id", "string", "", "the participant"},
        {"condition_id", "string", "", "the protocol's condition"},
        {"condition_position", "integer", "", "1-based position of the condition in the order"},
        {"trial_index", "integer", "", "1-based index within the condition, practice included"},
        {"practice", "boolean", "", "a practice trial (not measured)"},
        {"attempt", "integer", "", "1 for the first run of this trial, 2 for its repetition..."},
        {"status", "string", "", "completed, interrupted, aborted, skipped or running"},
        {"started_utc", "datetime", "", "start (UTC)"},
        {"ended_utc", "datetime", "", "end (UTC)"},
        {"duration_s", "number", "s", "completion time"},
        {"success", "boolean", "", "the task's success criterion held"},
        {"samples_logged", "integer", "", "tick samples in samples.csv"},
        {"samples_dropped", "integer", "", "samples the log's full queue dropped"}}},
      {"events.csv",
       "One row per event of a trial (or of the session when trial_id is empty).",
       "SELECT event_id, trial_id, t_s, wall_utc, kind, detail FROM events ORDER BY event_id",
       {{"event_id", "integer", "", "the event"},
        {"trial_id", "integer", "", "its trial"},
        {"t_s", "number", "s", "simulated time in the trial"},
        {"wall_utc", "datetime", "", "wall-clock time (UTC)"},
        {"kind", "string", "", "state_transition, mode_switch, autonomy_on, grasp, ..."},
        {"detail", "string", "", "what happened"}}},
      {"questionnaire_items.csv",
       "One row per answered questionnaire item.",
       "SELECT q.session_id, s.participant_id, q.condition_id, q.questionnaire, q.item, q.value, "
       "q.wall_utc FROM questionnaire_items q JOIN sessions s USING (session_id) ORDER BY "
       "q.rowid",
       {{"session_id", "integer", "", "the session"},
        {"participant_id", "string", "", "the participant"},
        {"condition_id", "string", "", "the condition it followed; empty at the end"},
        {"questionnaire", "string", "", "nasa_tlx, sus, ueq_s or the protocol's own id"},
        {"item", "string", "", "the item (a scale or question id)"},
        {"value", "string", "", "the answer as given (a number or text)"},
        {"answered_utc", "datetime", "", "when it was answered (UTC)"}}},
      {"questionnaire_scores.csv",
       "One row per computed score of a questionnaire.",
       "SELECT q.session_id, s.participant_id, q.condition_id, q.questionnaire, q.scale, q.score "
       "FROM questionnaire_scores q JOIN sessions s USING (session_id) ORDER BY q.rowid",
       {{"session_id", "integer", "", "the session"},
        {"participant_id", "string", "", "the participant"},
        {"condition_id", "string", "", "the condition it followed; empty at the end"},
        {"questionnaire", "string", "", "the questionnaire"},
        {"scale", "string", "", "raw_tlx, weighted_tlx, sus, pragmatic, hedonic, overall..."},
        {"score", "number", "", "the score on the questionnaire's own scale"}}},
  };
  return t;
}

const Table kNotes = {"notes.csv",
                      "The experimenter's notes, with when they were taken.",
                      "SELECT note_id, session_id, trial_id, wall_utc, text FROM notes ORDER BY "
                      "note_id",
                      {{"note_id", "integer", "", "the note"},
                       {"session_id", "integer", "", "its session"},
                       {"trial_id", "integer", "", "the trial running when it was taken"},
                       {"wall_utc", "datetime", "", "when (UTC)"},
                       {"text", "string", "", "the note as typed"}}};

const Table kMetrics = {"trial_metrics.csv",
                        "One row per metric of a trial (the method's counters and measures).",
                        "",
                        {{"trial_id", "integer", "", "the trial run"},
                         {"metric", "string", "", "the metric, with its unit in the name"},
                         {"value", "number", "", "its value (booleans as 0 or 1)"}}};

const Table kSamples = {
    "samples.csv",
    "Tick samples in long format: one row per trial, tick and variable.",
    "",
    {{"trial_id", "integer", "", "the trial run"},
     {"step", "integer", "", "control tick (1 ms) in the trial"},
     {"t_s", "number", "s", "simulated time"},
     {"variable", "string", "",
      "q_<i>_rad (joint i), p_WT_<x|y|z>_m (TCP position), quat_WT_<w|x|y|z>, command_<i>, "
      "or a method variable named in the trial (beta, e_x, ...)"},
     {"value", "number", "", "the value, in the unit its variable's name gives"}}};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string column_text(sqlite3_stmt* s, int col) {
  switch (sqlite3_column_type(s, col)) {
    case SQLITE_NULL:
      return "";
    case SQLITE_INTEGER:
      return std::to_string(sqlite3_column_int64(s, col));
    case SQLITE_FLOAT:
      return number(sqlite3_column_double(s, col));
    default:
      return csv_field(reinterpret_cast<const char*>(sqlite3_column_text(s, col)));
  }
}

std::string header(const Table& t) {
  std::string h;
  for (const Field& f : t.fields) h += (h.empty() ? "" : ",") + std::string(f.name);
  return h + "\n";
}

class Exporter {
 public:
  Exporter(sqlite3* db, std::string db_path, std::string out)
      : db_(db), db_path_(std::move(db_path)), out_(std::move(out)) {}

  Expected<void> table(const Table& t) {
    std::ofstream f;
    if (auto r = create(t, f); !r) return r;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, t.sql, -1, &s, nullptr) != SQLITE_OK) return error(t.file);
    while (sqlite3_step(s) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(s); ++c) f << (c ? "," : "") << column_text(s, c);
      f << "\n";
      ++summary_.rows;
    }
    sqlite3_finalize(s);
    return close(t, f);
  }

  Expected<void> metrics() {
    std::ofstream f;
    if (auto r = create(kMetrics, f); !r) return r;
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "SELECT trial_id, metrics_json FROM trials ORDER BY trial_id", -1, &s,
                       nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) {
      const std::string trial = std::to_string(sqlite3_column_int64(s, 0));
      const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
      const nlohmann::json j = nlohmann::json::parse(text == nullptr ? "{}" : text, nullptr,
                                                     /*allow_exceptions=*/false);
      if (!j.is_object()) continue;
      for (const auto& [key, v] : j.items()) {  // numbers and booleans; nested data stays in the db
        if (!v.is_number() && !v.is_boolean()) continue;
        f << trial << "," << csv_field(key) << ","
          << (v.is_boolean() ? std::string(v.get<bool>() ? "1" : "0") : number(v.get<double>()))
          << "\n";
        ++summary_.rows;
      }
    }
    sqlite3_finalize(s);
    return close(kMetrics, f);
  }

  Expected<void> samples() {
    std::ofstream f;
    if (auto r = create(kSamples, f); !r) return r;
    const std::map<std::int64_t, std::vector<std::string>> channels = channel_names();
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_,
                       "SELECT trial_id, step, t_s, q_rad, p_WT_m, quat_WT_wxyz, command, channels "
                       "FROM samples ORDER BY trial_id, step",
                       -1, &s, nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) {
      const std::int64_t trial = sqlite3_column_int64(s, 0);
      const std::string prefix = std::to_string(trial) + "," +
                                 std::to_string(sqlite3_column_int64(s, 1)) + "," +
                                 number(sqlite3_column_double(s, 2)) + ",";
      auto emit = [&](int col, auto name_of) {
        const auto* v = static_cast<const double*>(sqlite3_column_blob(s, col));
        const int n = sqlite3_column_bytes(s, col) / static_cast<int>(sizeof(double));
        for (int i = 0; i < n; ++i) {
          f << prefix << name_of(i) << "," << number(v[i]) << "\n";
          ++summary_.rows;
        }
      };
      emit(3, [](int i) { return "q_" + std::to_string(i + 1) + "_rad"; });
      emit(4, [](int i) { return std::string("p_WT_") + "xyz"[i] + "_m"; });
      emit(5, [](int i) { return std::string("quat_WT_") + "wxyz"[i]; });
      emit(6, [](int i) { return "command_" + std::to_string(i + 1); });
      const auto it = channels.find(trial);
      emit(7, [&](int i) {
        return it != channels.end() && i < static_cast<int>(it->second.size())
                   ? csv_field(it->second[static_cast<std::size_t>(i)])
                   : "channel_" + std::to_string(i + 1);
      });
    }
    sqlite3_finalize(s);
    return close(kSamples, f);
  }

  Expected<void> datapackage(const std::string& study_id, const std::vector<const Table*>& all) {
    nlohmann::json pkg;
    pkg["profile"] = "tabular-data-package";
    pkg["name"] = study_id.empty() ? std::string("scstudio-study") : study_id;
    pkg["description"] = "Shared Control Studio study export (docs/study-data.md)";
    for (const Table* t : all) {
      nlohmann::json fields = nlohmann::json::array();
      for (const Field& field : t->fields) {
        nlohmann::json jf = {
            {"name", field.name}, {"type", field.type}, {"description", field.description}};
        if (*field.unit != '\0') jf["unit"] = field.unit;
        fields.push_back(std::move(jf));
      }
      pkg["resources"].push_back({{"name", fs::path(t->file).stem().string()},
                                  {"path", t->file},
                                  {"profile", "tabular-data-resource"},
                                  {"format", "csv"},
                                  {"mediatype", "text/csv"},
                                  {"encoding", "utf-8"},
                                  {"description", t->description},
                                  {"schema", {{"fields", fields}}}});
    }
    std::ofstream f(out_ + "/datapackage.json");
    f << pkg.dump(2) << "\n";
    if (!f) return Diagnostic{out_ + "/datapackage.json", 0, 0, "cannot write", ""};
    summary_.files.push_back("datapackage.json");
    return {};
  }

  [[nodiscard]] ExportSummary summary() const { return summary_; }

 private:
  Expected<void> create(const Table& t, std::ofstream& f) {
    f.open(out_ + "/" + t.file, std::ios::binary | std::ios::trunc);
    if (!f) return Diagnostic{out_ + "/" + t.file, 0, 0, "cannot write the export file", ""};
    f << header(t);
    return {};
  }
  Expected<void> close(const Table& t, std::ofstream& f) {
    f.close();
    if (!f) return Diagnostic{out_ + "/" + t.file, 0, 0, "cannot write the export file", ""};
    summary_.files.emplace_back(t.file);
    return {};
  }
  Diagnostic error(const std::string& what) const {
    return Diagnostic{db_path_, 0, 0, "cannot export " + what + ": " + sqlite3_errmsg(db_), ""};
  }
  std::map<std::int64_t, std::vector<std::string>> channel_names() const {
    std::map<std::int64_t, std::vector<std::string>> names;
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(
        db_, "SELECT trial_id, name FROM sample_channels ORDER BY trial_id, channel_index", -1, &s,
        nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) {
      names[sqlite3_column_int64(s, 0)].emplace_back(
          reinterpret_cast<const char*>(sqlite3_column_text(s, 1)));
    }
    sqlite3_finalize(s);
    return names;
  }

  sqlite3* db_;
  std::string db_path_;
  std::string out_;
  ExportSummary summary_;
};

std::string study_id(sqlite3* db) {
  sqlite3_stmt* s = nullptr;
  std::string id;
  sqlite3_prepare_v2(db, "SELECT value FROM study WHERE key = 'protocol_id'", -1, &s, nullptr);
  if (sqlite3_step(s) == SQLITE_ROW) id = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  return id;
}

}  // namespace

std::string csv_field(const std::string& value) {
  if (value.find_first_of(",\"\r\n") == std::string::npos) return value;
  std::string out = "\"";
  for (char c : value) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

Expected<ExportSummary> export_study(const std::string& db_path, const std::string& out_dir,
                                     const ExportOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(db_path, ec)) {
    return Diagnostic{db_path, 0, 0, "no such study database", ""};
  }
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    Diagnostic d{db_path, 0, 0, std::string("cannot open: ") + sqlite3_errmsg(db), ""};
    sqlite3_close(db);
    return d;
  }
  struct Closer {
    sqlite3* db;
    ~Closer() { sqlite3_close(db); }
  } closer{db};
  const std::string id = study_id(db);
  if (id.empty()) return Diagnostic{db_path, 0, 0, "not a study database", ""};
  fs::create_directories(out_dir, ec);
  if (ec) return Diagnostic{out_dir, 0, 0, "cannot create the export folder: " + ec.message(), ""};

  Exporter e(db, db_path, out_dir);
  std::vector<const Table*> written;
  for (const Table& t : tables()) {
    if (auto r = e.table(t); !r) return r.error();
    written.push_back(&t);
  }
  if (auto r = e.metrics(); !r) return r.error();
  written.push_back(&kMetrics);
  if (auto r = e.samples(); !r) return r.error();
  written.push_back(&kSamples);
  if (options.notes) {
    if (auto r = e.table(kNotes); !r) return r.error();
    written.push_back(&kNotes);
  }
  if (auto r = e.datapackage(id, written); !r) return r.error();
  return e.summary();
}

}  // namespace scs::study
