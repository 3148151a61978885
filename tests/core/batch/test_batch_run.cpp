// Batch runs as a lab runs a sweep: every run of the spec leaves a row (a run that cannot
// run says why), running the same spec again skips what is done, the study readers
// (summary, Results view, replay) read a batch database as a study's, and databases of
// different specs are never mixed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "core/batch/batch_db.h"
#include "core/batch/batch_merge.h"
#include "core/batch/batch_run.h"
#include "core/batch/batch_slurm.h"
#include "core/batch/batch_spec.h"
#include "core/study/results_query.h"
#include "core/study/study_summary.h"
#include "core/study/trial_replay.h"
#include "support/test_paths.h"

namespace scs::batch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Six short runs: the direct scheme reaching (0.3 s, the time limit ends it) and on the
// shelf task, which no scripted user drives yet (the runner refuses it).
const std::string kSpec =
    "id: small\n"
    "robots: [panda]\n"
    "tasks:\n"
    "  reach: {scene: table, kind: reach_grasp, time_limit_s: 0.3}\n"
    "  shelf: {scene: shelf, kind: shelf, objects: [shelf_can], time_limit_s: 0.3}\n"
    "controls:\n"
    "  direct: {scheme: direct}\n"
    "users: [beginner, expert]\n"
    "seeds: [1, 2]\n"
    "record: {samples_hz: 20}\n";

BatchSpec spec_of(const std::string& text) {
  Expected<BatchSpec> s = load_batch_spec_string(text, "small.yaml");
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().str());
  return s.ok() ? std::move(s.value()) : BatchSpec{};
}

std::vector<std::vector<std::string>> rows(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  std::vector<std::vector<std::string>> out;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const unsigned char* t = sqlite3_column_text(s, i);
      row.emplace_back(t != nullptr ? reinterpret_cast<const char*>(t) : "NULL");
    }
    out.push_back(std::move(row));
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

TEST(BatchRun, EveryRunIsARowAndOneThatCannotRunSaysWhy) {
  const BatchSpec spec = spec_of(kSpec);
  ASSERT_EQ(spec.runs.size(), 8u);
  const std::string db = test::make_temp_dir("batch-rows") + "/b.db";
  const Expected<BatchRunReport> r = run_batch(spec, db, {});
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_EQ(r->ran, 8);
  EXPECT_EQ(r->failed, 4);  // the shelf task's four
  const auto trials = rows(db,
                           "SELECT p.participant_id, p.group_name, s.seed, s.status, t.status, "
                           "t.metrics_json FROM trials t JOIN sessions s USING (session_id) JOIN "
                           "participants p USING (participant_id) ORDER BY t.trial_id");
  ASSERT_EQ(trials.size(), 8u);
  EXPECT_THAT(trials[0], ElementsAre("panda.reach.direct/beginner/seed-1", "beginner", "1",
                                     "completed", "completed", HasSubstr("\"goals_grasped\":0")));
  EXPECT_THAT(trials[7],
              ElementsAre("panda.shelf.direct/expert/seed-2", "expert", "2", "aborted", "aborted",
                          "{\"error\":\"spec 'small':7: condition 'panda.shelf.direct': "
                          "no scripted user drives the direct scheme on the shelf task "
                          "yet (conditions)\"}"));
  EXPECT_THAT(rows(db, "SELECT kind, detail FROM events WHERE trial_id = 8 ORDER BY event_id"),
              ElementsAre(ElementsAre("synthetic_user", "expert seed 2"),
                          ElementsAre("error", HasSubstr("no scripted user drives"))));
  // 0.3 s at 20 Hz: 6 samples per goal reached for, none dropped.
  EXPECT_THAT(rows(db, "SELECT samples_logged, samples_dropped FROM trials WHERE trial_id = 1"),
              ElementsAre(ElementsAre("6", "0")));
}

TEST(BatchRun, RunningTheSameSpecAgainSkipsWhatIsDone) {
  const BatchSpec spec = spec_of(kSpec);
  const std::string db = test::make_temp_dir("batch-skip") + "/b.db";
  BatchRunOptions first;
  first.shard = {0, 2};
  ASSERT_TRUE(run_batch(spec, db, first).ok());
  const Expected<BatchRunReport> again = run_batch(spec, db, {});
  ASSERT_TRUE(again.ok()) << again.error().str();
  EXPECT_EQ(again->already_done, 4);  // shard 0/2 ran those
  EXPECT_EQ(again->ran, 4);
  const Expected<BatchRunReport> third = run_batch(spec, db, {});
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->already_done, 8);
  EXPECT_EQ(third->ran, 0);
  EXPECT_EQ(rows(db, "SELECT COUNT(*) FROM trials")[0][0], "8");
}

TEST(BatchRun, StudySummaryResultsAndReplayReadABatchDatabase) {
  const BatchSpec spec = spec_of(kSpec);
  const std::string db = test::make_temp_dir("batch-readers") + "/b.db";
  ASSERT_TRUE(run_batch(spec, db, {}).ok());
  const Expected<study::StudySummary> summary = study::summarize_study(db);
  ASSERT_TRUE(summary.ok()) << summary.error().str();
  EXPECT_EQ(summary->protocol_id, "small");
  ASSERT_EQ(summary->conditions.size(), 2u);
  EXPECT_EQ(summary->conditions[0].condition_id, "panda.reach.direct");
  EXPECT_EQ(summary->conditions[0].completed, 4);
  EXPECT_EQ(summary->conditions[1].completed, 0);  // could not run
  EXPECT_EQ(summary->conditions[1].trials, 4);

  Expected<std::unique_ptr<study::ResultsReader>> reader = study::ResultsReader::open(db);
  ASSERT_TRUE(reader.ok()) << reader.error().str();
  const Expected<study::StudyResults> results = (*reader)->read();
  ASSERT_TRUE(results.ok()) << results.error().str();
  EXPECT_THAT(results->conditions, ElementsAre("panda.reach.direct", "panda.shelf.direct"));
  EXPECT_THAT(results->groups, ElementsAre("beginner", "expert"));  // the user presets

  const Expected<study::ReplayResult> replay =
      study::replay_trial(db, "panda.reach.direct/expert/seed-2", 1);
  ASSERT_TRUE(replay.ok()) << replay.error().str();
  EXPECT_EQ(replay->seed, 2u);
  EXPECT_EQ(replay->replayed_final_state, replay->logged_final_state);
}

TEST(BatchRun, ADatabaseOfAnotherSpecIsRefused) {
  const std::string dir = test::make_temp_dir("batch-other");
  const BatchSpec spec = spec_of(kSpec);
  const BatchSpec other = spec_of(kSpec + "# changed\n");
  BatchRunOptions one;
  one.shard = {0, 8};  // a single run
  ASSERT_TRUE(run_batch(spec, dir + "/a.db", one).ok());
  ASSERT_TRUE(run_batch(other, dir + "/b.db", one).ok());
  const Expected<BatchRunReport> r = run_batch(other, dir + "/a.db", one);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(), dir + "/a.db: written by another batch spec ('small', sha256 " +
                                 spec.sha256.substr(0, 12) +
                                 "...), not by small.yaml ('small', sha256 " +
                                 other.sha256.substr(0, 12) +
                                 "...): give a new --out, or run the spec it was written with");

  const Expected<MergeReport> m = merge_batches(dir + "/out.db", {dir + "/a.db", dir + "/b.db"});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().str(), dir + "/b.db: a batch of another spec ('small', sha256 " +
                                 other.sha256.substr(0, 12) + "...) than " + dir +
                                 "/a.db ('small', sha256 " + spec.sha256.substr(0, 12) +
                                 "...): only shards of one spec merge; nothing was merged");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.db"));
}

TEST(BatchRun, AMergeOfTheShardsHoldsTheRowsOfOneUnshardedRun) {
  const BatchSpec spec = spec_of(kSpec);
  const std::string dir = test::make_temp_dir("batch-merge");
  ASSERT_TRUE(run_batch(spec, dir + "/all.db", {}).ok());
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    BatchRunOptions o;
    o.shard = {i, 3};
    shards.push_back(dir + "/shard-" + std::to_string(i) + ".db");
    ASSERT_TRUE(run_batch(spec, shards.back(), o).ok());
  }
  // Two merges into one database: the second adds the last shard.
  const Expected<MergeReport> first = merge_batches(dir + "/m.db", {shards[0], shards[1]});
  ASSERT_TRUE(first.ok()) << first.error().str();
  EXPECT_EQ(first->copied, 6);
  EXPECT_EQ(first->missing, 2);
  const Expected<MergeReport> second = merge_batches(dir + "/m.db", shards);
  ASSERT_TRUE(second.ok()) << second.error().str();
  EXPECT_EQ(second->already_done, 6);
  EXPECT_EQ(second->copied, 2);
  EXPECT_EQ(second->missing, 0);
  const Expected<std::vector<RunRecord>> all = read_run_records(dir + "/all.db");
  const Expected<std::vector<RunRecord>> merged = read_run_records(dir + "/m.db");
  ASSERT_TRUE(all.ok() && merged.ok());
  ASSERT_EQ(all->size(), 8u);
  ASSERT_EQ(merged->size(), 8u);
  // Same runs, same numbers (the merge's order is the shards' arrival, not the spec's,
  // when they come in two merges).
  std::vector<RunRecord> a = *all, b = *merged;
  const auto by_id = [](const RunRecord& x, const RunRecord& y) {
    return x.participant_id < y.participant_id;
  };
  std::sort(a.begin(), a.end(), by_id);
  std::sort(b.begin(), b.end(), by_id);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << a[i].participant_id;
  EXPECT_FALSE(a[0].samples.empty());
  EXPECT_FALSE(a[0].events.empty());
}

// A spec with a participant file: its shards, written anywhere, merge without the file
// (the databases hold it), and `batch slurm`'s copy of the spec finds it beside the copy.
TEST(BatchRun, AParticipantFileTravelsWithTheSpecToShardsMergesAndSlurm) {
  const std::string dir = test::make_temp_dir("batch-participant");
  std::string sloppy = test::read_file(test::assets_dir() + "/participants/beginner.yaml");
  sloppy.replace(sloppy.find("name: beginner"), 14, "name: sloppy");
  test::write_file(dir + "/spec/people/sloppy.yaml", sloppy);
  std::string text = kSpec;
  text.replace(text.find("users: [beginner, expert]"), 25, "users: [expert, people/sloppy.yaml]");
  test::write_file(dir + "/spec/small.yaml", text);
  const Expected<BatchSpec> spec = load_batch_spec_file(dir + "/spec/small.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().str();
  ASSERT_TRUE(run_batch(*spec, dir + "/all.db", {}).ok());
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    BatchRunOptions o;
    o.shard = {i, 2};
    shards.push_back(dir + "/out/shard-" + std::to_string(i) + ".db");
    std::filesystem::create_directories(dir + "/out");
    ASSERT_TRUE(run_batch(*spec, shards.back(), o).ok());
  }
  const Expected<MergeReport> m = merge_batches(dir + "/out/merged.db", shards);
  ASSERT_TRUE(m.ok()) << m.error().str();
  EXPECT_EQ(m->copied, 8);
  const Expected<std::vector<RunRecord>> all = read_run_records(dir + "/all.db");
  const Expected<std::vector<RunRecord>> merged = read_run_records(dir + "/out/merged.db");
  ASSERT_TRUE(all.ok() && merged.ok());
  ASSERT_EQ(all->size(), 8u);
  std::vector<RunRecord> a = *all, b = *merged;
  const auto by_id = [](const RunRecord& x, const RunRecord& y) {
    return x.participant_id < y.participant_id;
  };
  std::sort(a.begin(), a.end(), by_id);
  std::sort(b.begin(), b.end(), by_id);
  EXPECT_EQ(a, b);
  EXPECT_EQ(rows(dir + "/all.db",
                 "SELECT COUNT(*) FROM participants WHERE group_name = 'sloppy' AND "
                 "participant_id LIKE '%/sloppy/seed-%'")[0][0],
            "4");

  const Expected<SlurmFiles> job = write_slurm_job(*spec, {"/usr/bin/true", dir + "/job", 2, ""});
  ASSERT_TRUE(job.ok()) << job.error().str();
  EXPECT_EQ(test::read_file(dir + "/job/people/sloppy.yaml"), sloppy);
  const Expected<BatchSpec> copy = load_batch_spec_file(job->spec);
  ASSERT_TRUE(copy.ok()) << copy.error().str();
  EXPECT_EQ(copy->sha256, spec->sha256);
}

// `--jobs` children share one claims folder: a run another child claimed is not run again,
// and a runner whose claims folder is gone stops saying where.
TEST(BatchRun, RunnersSharingAClaimsFolderRunEachRunOnce) {
  const BatchSpec spec = spec_of(kSpec);
  const std::string dir = test::make_temp_dir("batch-claims");
  const std::string claims = dir + "/claims";
  std::filesystem::create_directories(claims);
  for (const char* taken : {"/run-1", "/run-5"}) test::write_file(claims + taken, "");
  BatchRunOptions o;
  o.claims_dir = claims;
  const Expected<BatchRunReport> a = run_batch(spec, dir + "/a.db", o);
  ASSERT_TRUE(a.ok()) << a.error().str();
  EXPECT_EQ(a->ran, 6);
  const std::vector<std::vector<std::string>> ids =
      rows(dir + "/a.db", "SELECT participant_id FROM sessions ORDER BY participant_id");
  ASSERT_EQ(ids.size(), 6u);
  for (const auto& id : ids) {
    EXPECT_NE(id[0], spec.runs[1].participant_id);
    EXPECT_NE(id[0], spec.runs[5].participant_id);
  }
  const Expected<BatchRunReport> b = run_batch(spec, dir + "/b.db", o);
  ASSERT_TRUE(b.ok()) << b.error().str();
  EXPECT_EQ(b->ran, 0);  // everything is claimed

  o.claims_dir = dir + "/gone";
  const Expected<BatchRunReport> c = run_batch(spec, dir + "/c.db", o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().file, dir + "/gone/run-0");
  EXPECT_EQ(c.error().message, "cannot claim the run: No such file or directory");
}

}  // namespace
}  // namespace scs::batch
