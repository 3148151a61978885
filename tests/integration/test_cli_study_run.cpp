// `scstudio study run` as an experimenter uses it: a whole session headless into a study
// database; refusals of what cannot be written; and a real SIGKILL in the middle of a
// trial, after which the database is intact, keeps every completed trial once, and
// `--resume` finishes the session so that the export has every planned trial exactly once
// as completed.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "core/study/study_log.h"
#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

// Two arbitration conditions with short trials: 2 conditions x (1 practice + 2 measured).
constexpr const char* kQuick = R"(id: quick
title: A quick two-condition study for the crash test
design: within
order: latin_square
practice_trials: 1
trials_per_condition: 2
sample_rate_hz: 100
conditions:
  - id: direct
    robot: panda
    scene: table
    control: {scheme: arbitration, method: direct}
    task: {kind: reach_grasp, time_limit_s: 30}
    questionnaires: [nasa_tlx]
  - id: adaptive
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 30}
    questionnaires: [nasa_tlx]
)";
constexpr int kPlanned = 6;

class Db {
 public:
  explicit Db(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
    }
  }
  ~Db() { sqlite3_close(db_); }
  [[nodiscard]] bool ok() const { return db_ != nullptr; }
  // Every row of a query, its columns joined by '|'.
  [[nodiscard]] std::vector<std::string> rows(const std::string& sql) const {
    std::vector<std::string> out;
    sqlite3_stmt* s = nullptr;
    if (db_ == nullptr || sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      sqlite3_finalize(s);
      return out;
    }
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const unsigned char* t = sqlite3_column_text(s, i);
        row +=
            (i > 0 ? "|" : "") + std::string(t != nullptr ? reinterpret_cast<const char*>(t) : "");
      }
      out.push_back(row);
    }
    sqlite3_finalize(s);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

pid_t spawn_scstudio(const std::vector<std::string>& args, const std::string& log_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<std::string> copy = args;
    std::string bin = SCSTUDIO_BINARY;
    std::vector<char*> argv{bin.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// trials.csv's rows as maps by column (the export writes no field with a comma here).
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::istringstream in(test::read_file(path));
  std::string line;
  std::getline(in, line);
  const auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream s(l);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.emplace_back();
    return f;
  };
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// A logged trial runs again to the same final state, bit for bit; a logged state that
// differs is caught (exit 1).
void replay_checks(const std::string& db, const std::string& dir) {
  const auto r = test::run_scstudio({"replay", db, "--participant", "P01", "--trial", "1"}, 600);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("final state matches the log bit for bit"));

  const std::string copy = dir + "/tampered.db";
  std::filesystem::copy_file(db, copy);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(copy.c_str(), &raw), SQLITE_OK);
  // The logged end time gets a leading digit: a state that is not the replayed one.
  ASSERT_EQ(sqlite3_exec(raw,
                         "UPDATE trials SET final_state_json = replace(final_state_json, "
                         "'\"t_s\":', '\"t_s\":1') WHERE trial_id = (SELECT MIN(trial_id) "
                         "FROM trials WHERE status = 'completed')",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  const auto tampered =
      test::run_scstudio({"replay", copy, "--participant", "P01", "--trial", "1"}, 600);
  EXPECT_EQ(tampered.exit_code, 1) << tampered.out << tampered.err;
  EXPECT_THAT(tampered.out, HasSubstr("final state differs from the log"));
}

TEST(CliStudyRun, ASessionKilledMidTrialResumesAndEveryPlannedTrialEndsUpCompletedOnce) {
  const std::string dir = test::make_temp_dir("cli-study-kill");
  const std::string protocol = dir + "/quick.yaml";
  const std::string db = dir + "/study.db";
  test::write_file(protocol, kQuick);
  test::write_file(dir + "/answers.yaml",
                   "direct:\n  nasa_tlx: {mental_demand: 40, physical_demand: 20, "
                   "temporal_demand: 35, performance: 25, effort: 45, frustration: 30}\n"
                   "adaptive:\n  nasa_tlx: {mental_demand: 20, physical_demand: 10, "
                   "temporal_demand: 15, performance: 10, effort: 25, frustration: 10}\n");
  const std::vector<std::string> run = {
      "study",  "run", protocol,    "--participant",      "P01", "--db", db, "--user", "expert",
      "--seed", "3",   "--answers", dir + "/answers.yaml"};
  const pid_t pid = spawn_scstudio(run, dir + "/first.log");

  // Wait until two trials are completed and the third is running with samples committed,
  // then kill the process without warning.
  std::set<std::string> completed_before;
  bool killed = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (!killed && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const Db d(db);
    if (!d.ok()) continue;
    const auto done =
        d.rows("SELECT trial_id FROM trials WHERE status = 'completed' ORDER BY trial_id");
    const auto running = d.rows(
        "SELECT COUNT(*) FROM samples WHERE trial_id = (SELECT trial_id FROM trials WHERE "
        "status = 'running')");
    if (done.size() >= 2 && !running.empty() && running[0] != "0") {
      ASSERT_EQ(kill(pid, SIGKILL), 0);
      killed = true;
      completed_before.insert(done.begin(), done.end());
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(killed) << test::read_file(dir + "/first.log");
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the session ended before it could be killed mid-trial\n"
      << test::read_file(dir + "/first.log");

  {
    const Db d(db);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.rows("PRAGMA integrity_check"), std::vector<std::string>{"ok"});
    // Every trial that was completed at the kill is there, once; the killed one still runs.
    const auto completed =
        d.rows("SELECT trial_id FROM trials WHERE status = 'completed' ORDER BY trial_id");
    EXPECT_EQ(std::set<std::string>(completed.begin(), completed.end()), completed_before);
    EXPECT_EQ(d.rows("SELECT COUNT(*) FROM (SELECT DISTINCT condition_position, trial_index "
                     "FROM trials WHERE status = 'completed')"),
              std::vector<std::string>{std::to_string(completed.size())});
    EXPECT_EQ(d.rows("SELECT COUNT(*) FROM trials WHERE status = 'running'"),
              std::vector<std::string>{"1"});
  }

  // A second start without --resume is refused: the session is interrupted, not new.
  std::vector<std::string> again = run;
  const auto refused = test::run_scstudio(again, 120);
  EXPECT_EQ(refused.exit_code, 2) << refused.out << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("participant 'P01' has an interrupted session (session 1): "
                                     "resume it with --resume"));

  std::vector<std::string> resume = run;
  resume.push_back("--resume");
  const auto resumed = test::run_scstudio(resume, 900);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr("participant P01 (P1), session 1 resumed"));

  {
    const Db d(db);
    EXPECT_EQ(d.rows("PRAGMA integrity_check"), std::vector<std::string>{"ok"});
    EXPECT_EQ(d.rows("SELECT status FROM sessions"), std::vector<std::string>{"completed"});
    // The killed trial is kept, marked interrupted; its slot ran again as attempt 2.
    const auto interrupted = d.rows(
        "SELECT condition_position, trial_index, attempt FROM trials WHERE status = "
        "'interrupted'");
    ASSERT_EQ(interrupted.size(), 1u);
    EXPECT_THAT(interrupted[0], ::testing::EndsWith("|1"));
    const std::string slot = interrupted[0].substr(0, interrupted[0].rfind('|'));
    EXPECT_EQ(d.rows("SELECT attempt FROM trials WHERE status = 'completed' AND "
                     "condition_position || '|' || trial_index = '" +
                     slot + "'"),
              std::vector<std::string>{"2"});
    // Every trial's samples have one clock, going forwards (the arbitration trial runs a
    // control loop per goal, each from 0).
    EXPECT_EQ(d.rows("SELECT COUNT(*) FROM (SELECT t_s - LAG(t_s) OVER (PARTITION BY trial_id "
                     "ORDER BY step) AS dt FROM samples) WHERE dt <= 0"),
              std::vector<std::string>{"0"});
    EXPECT_EQ(d.rows("SELECT COUNT(*) > 1000 FROM samples"), std::vector<std::string>{"1"});
    // Each condition's questionnaire once, item by item, with its score.
    EXPECT_EQ(d.rows("SELECT COUNT(*) FROM questionnaire_items"), std::vector<std::string>{"12"});
    EXPECT_EQ(d.rows("SELECT condition_id, scale, score FROM questionnaire_scores ORDER BY "
                     "condition_id"),
              (std::vector<std::string>{"adaptive|raw|15.0", "direct|raw|32.5"}));
    // The trials completed before the kill were not run again.
    for (const std::string& id : completed_before) {
      EXPECT_EQ(d.rows("SELECT status FROM trials WHERE trial_id = " + id),
                std::vector<std::string>{"completed"});
    }
  }

  const auto exported = test::run_scstudio({"export", db, "--out", dir + "/export"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::map<std::string, int> completed_slots;
  int interrupted_rows = 0;
  for (const auto& row : read_csv(dir + "/export/trials.csv")) {
    EXPECT_EQ(row.at("participant_id"), "P01");
    if (row.at("status") == "completed") {
      ++completed_slots[row.at("condition_id") + "#" + row.at("trial_index")];
    } else {
      EXPECT_EQ(row.at("status"), "interrupted");
      ++interrupted_rows;
    }
  }
  EXPECT_EQ(interrupted_rows, 1);
  replay_checks(db, dir);
  ASSERT_EQ(completed_slots.size(), static_cast<std::size_t>(kPlanned));
  for (const char* c : {"direct", "adaptive"}) {
    for (int i = 1; i <= 3; ++i) {
      EXPECT_EQ(completed_slots[std::string(c) + "#" + std::to_string(i)], 1) << c << " " << i;
    }
  }
}

TEST(CliStudyRun, ADatabaseThatCannotBeWrittenOrAChangedProtocolIsRefused) {
  const std::string dir = test::make_temp_dir("cli-study-refuse");
  const std::string protocol = dir + "/quick.yaml";
  test::write_file(protocol, kQuick);
  const auto no_dir = test::run_scstudio(
      {"study", "run", protocol, "--participant", "P01", "--db", dir + "/missing/study.db"});
  EXPECT_EQ(no_dir.exit_code, 2);
  EXPECT_EQ(no_dir.err, "scstudio study run: " + dir +
                            "/missing/study.db: cannot create the study database: No such file "
                            "or directory\n");

  test::write_file(dir + "/notes.db", "not a database at all, just some text\n");
  const auto not_db = test::run_scstudio(
      {"study", "run", protocol, "--participant", "P01", "--db", dir + "/notes.db"});
  EXPECT_EQ(not_db.exit_code, 2);
  EXPECT_THAT(not_db.err, HasSubstr(dir + "/notes.db: not a study database"));

  // A study begun with this protocol; the protocol is then edited.
  {
    auto log = study::StudyLog::open(dir + "/study.db", "quick", kQuick);
    ASSERT_TRUE(log.ok()) << log.error().str();
  }
  std::string changed = kQuick;
  changed.replace(changed.find("trials_per_condition: 2"), 23, "trials_per_condition: 3");
  test::write_file(protocol, changed);
  const auto r = test::run_scstudio(
      {"study", "run", protocol, "--participant", "P01", "--db", dir + "/study.db"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "scstudio study run: " + dir +
                       "/study.db: the protocol changed since this study began (study 'quick'): "
                       "start a new study database for the changed protocol\n");

  const auto bad_user = test::run_scstudio({"study", "run", protocol, "--participant", "P01",
                                            "--db", dir + "/x.db", "--user", "novice"});
  EXPECT_EQ(bad_user.exit_code, 2);
  EXPECT_THAT(bad_user.err, HasSubstr("--user must be beginner or expert, not 'novice'"));
}

}  // namespace
}  // namespace scs
