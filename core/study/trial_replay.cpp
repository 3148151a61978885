#include "core/study/trial_replay.h"

#include <sqlite3.h>

#include <filesystem>
#include <sstream>

#include "core/study/condition_trial.h"
#include "core/study/protocol.h"

namespace scs::study {
namespace {

// A read-only query's rows, every column as text.
class ReadOnlyDb {
 public:
  explicit ReadOnlyDb(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
    }
  }
  ~ReadOnlyDb() { sqlite3_close(db_); }
  ReadOnlyDb(const ReadOnlyDb&) = delete;
  ReadOnlyDb& operator=(const ReadOnlyDb&) = delete;
  [[nodiscard]] std::vector<std::vector<std::string>> rows(const std::string& sql,
                                                           const std::string& arg = "") const {
    std::vector<std::vector<std::string>> out;
    sqlite3_stmt* s = nullptr;
    if (db_ == nullptr || sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      sqlite3_finalize(s);
      return out;
    }
    if (sqlite3_bind_parameter_count(s) > 0) {
      sqlite3_bind_text(s, 1, arg.c_str(), -1, SQLITE_TRANSIENT);
    }
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const unsigned char* t = sqlite3_column_text(s, i);
        row.emplace_back(t != nullptr ? reinterpret_cast<const char*>(t) : "");
      }
      out.push_back(std::move(row));
    }
    sqlite3_finalize(s);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

// Sees nothing: a replay only wants the final state.
class NullSink final : public TrialSink {
 public:
  void tick(const SampleRecord&, const ControlLoop&, const std::vector<double>&) override {}
  void event(double, const std::string&, const std::string&) override {}
};

}  // namespace

Expected<ReplayResult> replay_trial(const std::string& db_path, const std::string& participant_id,
                                    int n) {
  const auto fail = [&](const std::string& m) { return Diagnostic{db_path, 0, 0, m, ""}; };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db_path, ec)) return fail("no such study database");
  const ReadOnlyDb db(db_path);
  const auto yaml = db.rows("SELECT value FROM study WHERE key = 'protocol_yaml'");
  if (yaml.empty()) return fail("not a study database");
  Expected<Protocol> protocol = load_protocol_string(yaml[0][0], db_path + " (its protocol)");
  if (!protocol) return protocol.error();
  const auto session =
      db.rows("SELECT MAX(session_id) FROM sessions WHERE participant_id = ?", participant_id);
  if (session.empty() || session[0][0].empty()) {
    return fail("participant '" + participant_id + "' has no session in this study");
  }
  const auto trials = db.rows(
      "SELECT trial_id, condition_id, condition_position, trial_index, practice, "
      "final_state_json FROM trials WHERE status = 'completed' AND session_id = " +
      session[0][0] + " ORDER BY condition_position, trial_index");
  if (n < 1 || n > static_cast<int>(trials.size())) {
    return fail("participant '" + participant_id + "' has " + std::to_string(trials.size()) +
                " completed trials; --trial must be 1.." + std::to_string(trials.size()));
  }
  const std::vector<std::string>& t = trials[static_cast<std::size_t>(n - 1)];
  ReplayResult r;
  r.trial_id = std::stoll(t[0]);
  r.key = {t[1], std::stoi(t[2]), std::stoi(t[3]), t[4] == "1"};
  r.logged_final_state = t[5];
  const auto who =
      db.rows("SELECT detail FROM events WHERE kind = 'synthetic_user' AND trial_id = " + t[0]);
  std::istringstream detail(who.empty() ? "" : who[0][0]);
  std::string word;
  detail >> r.user >> word >> r.seed;
  const std::optional<SyntheticUser> user = synthetic_user_from_name(r.user);
  if (!user || word != "seed") return fail("trial " + t[0] + " has no synthetic user to replay");
  const Condition* c = protocol->condition(r.key.condition_id);
  if (c == nullptr) return fail("trial " + t[0] + ": no condition '" + r.key.condition_id + "'");
  TrialResources resources;
  NullSink sink;
  const Expected<TrialOutcome> outcome = run_condition_trial(*c, *user, r.seed, resources, sink);
  if (!outcome) return outcome.error();
  r.replayed_final_state = outcome->final_state_json;
  return r;
}

}  // namespace scs::study
