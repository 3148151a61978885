// The study log: what an experimenter relies on. Trials, samples and events land in the
// database; an overflowing queue says so; a killed process loses at most a fraction of a
// second and never a finished trial; what cannot be written is refused with the reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include "core/study/study_log.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

using ::testing::HasSubstr;

const std::string kProtocol = "id: test\ntitle: A test protocol\n";

std::unique_ptr<StudyLog> open_ok(const std::string& path, StudyLogOptions o = {},
                                  const std::string& protocol = kProtocol) {
  auto log = StudyLog::open(path, "test", protocol, o);
  if (!log) ADD_FAILURE() << log.error().str();
  return log ? std::move(log.value()) : nullptr;
}

// Reads one integer from the database with a second connection, as an analyst would.
std::int64_t query_int(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  std::int64_t v = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW) {
    v = sqlite3_column_int64(s, 0);
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

std::string query_text(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  std::string v;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0) != nullptr) {
    v = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

TickSample sample(std::int64_t step) {
  TickSample s;
  s.step = step;
  s.t_s = 0.001 * static_cast<double>(step);
  s.joints = 7;
  for (int j = 0; j < 7; ++j) s.q_rad[static_cast<std::size_t>(j)] = 0.01 * j + 1e-6 * step;
  s.p_WT_m = {0.5, 0.0, 0.3};
  s.quat_WT_wxyz = {1.0, 0.0, 0.0, 0.0};
  s.channels = 2;
  s.channel = {0.75, 0.5};
  return s;
}

SessionInfo session_of(const std::string& participant) {
  return {participant, 7, "0.1.0", "abc123", "lab-pc"};
}

TEST(StudyLog, ATrialsSamplesEventsAndResultLandInTheDatabase) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  auto log = open_ok(path);
  ASSERT_TRUE(log);
  const auto added = log->add_participant("P01");
  ASSERT_TRUE(added.ok()) << added.error().str();
  const auto session = log->begin_session(session_of("P01"));
  ASSERT_TRUE(session.ok()) << session.error().str();
  const auto trial = log->begin_trial(*session, {"adaptive", 1, 1, false}, {"beta", "e_x"});
  ASSERT_TRUE(trial.ok()) << trial.error().str();
  for (int i = 0; i < 1000; ++i) {
    log->push_sample(sample(i));
    if (i == 500) log->push_event(0.5, "mode_switch", "to mode 2");
  }
  TrialResult result;
  result.duration_s = 1.0;
  result.success = true;
  result.metrics_json = R"({"mode_switches": 1})";
  ASSERT_TRUE(log->end_trial(*trial, result).ok());

  const auto rows = log->trials(*session);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, TrialStatus::kCompleted);
  EXPECT_EQ(rows[0].samples_logged, 1000);
  EXPECT_EQ(rows[0].samples_dropped, 0);
  EXPECT_EQ(rows[0].success, true);
  EXPECT_EQ(query_int(path, "SELECT COUNT(*) FROM events WHERE kind = 'mode_switch'"), 1);
  EXPECT_EQ(query_text(path, "SELECT name FROM sample_channels WHERE channel_index = 1"), "e_x");
  // The joint vector of step 999 as written.
  EXPECT_EQ(query_int(path, "SELECT length(q_rad) FROM samples WHERE step = 999"), 7 * 8);
  EXPECT_EQ(query_text(path, "SELECT value FROM study WHERE key = 'protocol_yaml'"), kProtocol);
  EXPECT_EQ(query_int(path, "PRAGMA user_version"), kStudyLogSchema);
  EXPECT_EQ(query_text(path, "PRAGMA journal_mode"), "wal");
}

TEST(StudyLog, TheDatabaseIsReadableAndWritableByItsOwnerOnly) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  auto log = open_ok(path);
  ASSERT_TRUE(log);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST(StudyLog, AFullQueueDropsSamplesAndSaysSoInTheTrialRowAndAnEvent) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  StudyLogOptions o;
  o.queue_capacity = 8;
  o.flush_interval_s = 60.0;  // the writer never drains during the test
  auto log = open_ok(path, o);
  ASSERT_TRUE(log);
  ASSERT_TRUE(log->add_participant("P01").ok());
  const auto session = log->begin_session(session_of("P01"));
  const auto trial = log->begin_trial(*session, {"classic", 1, 1, false}, {});
  for (int i = 0; i < 100; ++i) log->push_sample(sample(i));
  EXPECT_EQ(log->samples_dropped(), 92);
  ASSERT_TRUE(log->end_trial(*trial, {}).ok());
  const auto rows = log->trials(*session);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].samples_logged, 8);
  EXPECT_EQ(rows[0].samples_dropped, 92);
  EXPECT_EQ(query_text(path, "SELECT detail FROM events WHERE kind = 'samples_dropped'"),
            "92 samples dropped: the log's queue was full");
}

TEST(StudyLog, SamplesOutsideATrialAreNotLogged) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  auto log = open_ok(path);
  ASSERT_TRUE(log);
  log->push_sample(sample(1));
  log->flush();
  EXPECT_EQ(query_int(path, "SELECT COUNT(*) FROM samples"), 0);
}

TEST(StudyLog, ParticipantsAreNumberedInOrderAndADuplicateIdIsRefused) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  auto log = open_ok(path);
  ASSERT_TRUE(log);
  EXPECT_EQ(log->add_participant("P07").value(), 1);
  EXPECT_EQ(log->add_participant("P03").value(), 2);
  const auto again = log->add_participant("P07");
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().str(), path + ": participant 'P07' is already in this study (P1)");
  EXPECT_EQ(log->participant_number("P03"), 2);
  EXPECT_FALSE(log->participant_number("P99"));
}

TEST(StudyLog, RepeatingATrialCountsItsAttempts) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  auto log = open_ok(path);
  ASSERT_TRUE(log);
  ASSERT_TRUE(log->add_participant("P01").ok());
  const auto session = log->begin_session(session_of("P01"));
  const auto first = log->begin_trial(*session, {"direct", 1, 2, false}, {});
  TrialResult aborted;
  aborted.status = TrialStatus::kAborted;
  ASSERT_TRUE(log->end_trial(*first, aborted).ok());
  const auto second = log->begin_trial(*session, {"direct", 1, 2, false}, {});
  ASSERT_TRUE(log->end_trial(*second, {}).ok());
  const auto rows = log->trials(*session);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].attempt, 1);
  EXPECT_EQ(rows[0].status, TrialStatus::kAborted);
  EXPECT_EQ(rows[1].attempt, 2);
  EXPECT_EQ(rows[1].status, TrialStatus::kCompleted);
}

TEST(StudyLog, WhatCannotBeAStudyDatabaseIsRefusedWithTheReason) {
  const std::string dir = test::make_temp_dir("study-log");
  test::write_file(dir + "/notes.txt", "not a database, just notes\n");
  auto r = StudyLog::open(dir + "/notes.txt", "test", kProtocol);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(), dir + "/notes.txt: not a study database (file is not a database)");

  // Another program's SQLite database.
  sqlite3* db = nullptr;
  sqlite3_open((dir + "/other.db").c_str(), &db);
  sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  r = StudyLog::open(dir + "/other.db", "test", kProtocol);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(), dir + "/other.db: not a study database (it has other tables)");

  // A study of a newer scstudio.
  ASSERT_TRUE(open_ok(dir + "/newer.db"));
  sqlite3_open((dir + "/newer.db").c_str(), &db);
  sqlite3_exec(db, "PRAGMA user_version = 99", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  r = StudyLog::open(dir + "/newer.db", "test", kProtocol);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(), dir +
                                 "/newer.db: written by a newer scstudio (schema 99; this one "
                                 "reads up to " +
                                 std::to_string(kStudyLogSchema) + ")");
}

TEST(StudyLog, AProtocolChangedSinceTheStudyBeganIsRefused) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  ASSERT_TRUE(open_ok(path));
  auto r = StudyLog::open(path, "test", kProtocol + "trials: 3\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(), path +
                                 ": the protocol changed since this study began (study 'test'): "
                                 "start a new study database for the changed protocol");
  EXPECT_TRUE(open_ok(path)) << "the unchanged protocol still opens it";
}

TEST(StudyLog, ASecondProcessCannotWriteTheSameStudy) {
  const std::string path = test::make_temp_dir("study-log") + "/study.db";
  auto first = open_ok(path);
  ASSERT_TRUE(first);
  auto second = StudyLog::open(path, "test", kProtocol);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().str(), path + ": the study database is open in another scstudio");
}

// Runs `f` as an unprivileged user (as root, in a child that drops to nobody), so that file
// permissions are enforced as they are for an experimenter.
int as_unprivileged(const std::function<int()>& f) {
  if (::geteuid() != 0) return f();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(90);
    ::_exit(f());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 91;
}

TEST(StudyLog, AReadOnlyFolderOrFileIsRefusedBeforeTheSessionStarts) {
  const std::string dir = test::make_temp_dir("study-log-ro");
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all |
                                        std::filesystem::perms::group_all |
                                        std::filesystem::perms::others_all);
  ASSERT_TRUE(open_ok(dir + "/existing.db"));
  ::chmod((dir + "/existing.db").c_str(), 0444);
  ::chmod(dir.c_str(), 0555);
  const int code = as_unprivileged([&] {
    auto created = StudyLog::open(dir + "/new.db", "test", kProtocol);
    if (created.ok() || created.error().str() != dir +
                                                     "/new.db: cannot create the study database: "
                                                     "Permission denied") {
      return 1;
    }
    auto existing = StudyLog::open(dir + "/existing.db", "test", kProtocol);
    if (existing.ok() || existing.error().str() != dir +
                                                       "/existing.db: the study database is "
                                                       "read-only: Permission denied") {
      return 2;
    }
    return 0;
  });
  ::chmod(dir.c_str(), 0755);
  EXPECT_EQ(code, 0) << "1: the read-only folder was not refused as expected; 2: the read-only "
                        "file was not";
}

// A real SIGKILL mid-trial: the child logs three whole trials and part of a fourth, one
// sample per millisecond, and kills itself. Nothing committed may be lost, the loss of
// samples is bounded by the commit interval, and the next open finds the session
// interrupted with the fourth trial kept and marked.
TEST(StudyLog, ASigkillMidTrialLosesAtMostAQuarterSecondAndNoFinishedTrial) {
  const std::string path = test::make_temp_dir("study-log-kill") + "/study.db";
  constexpr int kSamplesBeforeKill = 600;  // 0.6 s of the fourth trial at 1 kHz
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto log = StudyLog::open(path, "test", kProtocol);
    if (!log || !log.value()->add_participant("P01").ok()) ::_exit(2);
    StudyLog& l = *log.value();
    const auto session = l.begin_session(session_of("P01"));
    for (int t = 1; t <= 4; ++t) {
      const auto trial = l.begin_trial(*session, {"pour", 1, t, false}, {"kappa"});
      const int n = t < 4 ? 200 : kSamplesBeforeKill;
      for (int i = 0; i < n; ++i) {
        l.push_sample(sample(i));
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (t < 4 && !l.end_trial(*trial, {}).ok()) ::_exit(3);
    }
    ::kill(::getpid(), SIGKILL);
    ::_exit(4);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;

  EXPECT_EQ(query_text(path, "PRAGMA integrity_check"), "ok");
  auto log = open_ok(path);
  ASSERT_TRUE(log);
  const auto interrupted = log->interrupted_sessions();
  ASSERT_EQ(interrupted.size(), 1u);
  EXPECT_EQ(interrupted[0].participant_id, "P01");
  const auto& trials = interrupted[0].trials;
  ASSERT_EQ(trials.size(), 4u);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(trials[static_cast<std::size_t>(t)].status, TrialStatus::kCompleted);
    EXPECT_EQ(trials[static_cast<std::size_t>(t)].samples_logged, 200);
  }
  EXPECT_EQ(trials[3].status, TrialStatus::kInterrupted);
  const std::int64_t kept = query_int(
      path, "SELECT COUNT(*) FROM samples WHERE trial_id = " + std::to_string(trials[3].trial_id));
  // At 1 kHz, 250 ms are 250 samples; the writer commits every 50 ms.
  EXPECT_GE(kept, kSamplesBeforeKill - 250);
  EXPECT_LE(kept, kSamplesBeforeKill);
  ASSERT_TRUE(log->resume_session(interrupted[0].session_id).ok());
  EXPECT_TRUE(log->interrupted_sessions().empty());
}

}  // namespace
}  // namespace scs::study
