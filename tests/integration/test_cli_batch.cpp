// `scstudio batch` as a lab runs a sweep: the same 48 runs unsharded, as three shards
// merged, and as two child processes give the same rows and numbers; a merge of two specs'
// databases is refused; a bad spec names its file, line, column and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/batch/batch_db.h"
#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

// 48 short runs over every scheme (0.2-0.3 s of simulated time each, the time limit ends
// them), both robots, both user presets and two seeds; the direct scheme on the shelf task
// cannot run (no scripted user drives it yet), so failed rows are compared too.
constexpr const char* kSweep =
    "id: equivalence\n"
    "robots: [panda, jaco]\n"
    "tasks:\n"
    "  reach: {scene: table, kind: reach_grasp, time_limit_s: 0.3}\n"
    "  pour: {scene: table, kind: template_goal, time_limit_s: 0.2}\n"
    "  shelf: {scene: shelf, kind: shelf, objects: [shelf_can], time_limit_s: 0.2}\n"
    "controls:\n"
    "  direct: {scheme: direct}\n"
    "  arb: {scheme: arbitration, method: [adaptive, sa]}\n"
    "  auto: {scheme: template, template: pour, automaton: true}\n"
    "  classic: {scheme: classic_modes}\n"
    "users: [beginner, expert]\n"
    "seeds: [1, 2]\n"
    "record: {samples_hz: 10}\n";

std::vector<batch::RunRecord> records(const std::string& db) {
  Expected<std::vector<batch::RunRecord>> r = batch::read_run_records(db);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().str());
  return r.ok() ? *r : std::vector<batch::RunRecord>{};
}

void expect_same_runs(const std::vector<batch::RunRecord>& a,
                      const std::vector<batch::RunRecord>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << what << ": run " << i << " (" << a[i].participant_id << ")";
  }
}

TEST(CliBatch, ShardsMergedAndTwoJobsGiveTheRowsOfOneUnshardedRun) {
  const std::string dir = test::make_temp_dir("cli-batch-shards");
  const std::string spec = dir + "/sweep.yaml";
  test::write_file(spec, kSweep);
  // Exit 1: every run ran, some could not (their rows say why).
  const auto all = test::run_scstudio({"batch", "run", spec, "--out", dir + "/all.db", "--json"});
  ASSERT_EQ(all.exit_code, 1) << all.err;
  const nlohmann::json j = nlohmann::json::parse(all.out);
  EXPECT_EQ(j["spec_runs"], 48);
  EXPECT_EQ(j["ran"], 48);
  EXPECT_EQ(j["failed"], 8);  // the direct scheme on the shelf task, 2 robots x 2 x 2
  EXPECT_THAT(all.err, HasSubstr("batch: 48/48 runs (8 failed)"));  // not a tty: plain lines

  std::vector<std::string> merge = {"batch", "merge", dir + "/merged.db"};
  for (int i = 0; i < 3; ++i) {
    const std::string shard = dir + "/shard-" + std::to_string(i) + ".db";
    const auto r = test::run_scstudio(
        {"batch", "run", spec, "--out", shard, "--shard", std::to_string(i) + "/3"});
    ASSERT_LE(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.out, HasSubstr("16 of 48 runs in this shard"));
    merge.push_back(shard);
  }
  const auto merged = test::run_scstudio(merge);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_THAT(merged.out, HasSubstr("48 runs copied, 0 there before, 0 of 48 missing"));

  const auto jobs = test::run_scstudio(
      {"batch", "run", spec, "--out", dir + "/jobs.db", "--jobs", "2", "--no-progress"});
  ASSERT_EQ(jobs.exit_code, 1) << jobs.err;
  EXPECT_EQ(jobs.err, "");
  // The children's databases are merged and gone.
  EXPECT_FALSE(std::filesystem::exists(dir + "/jobs.db.job-1-of-2.db"));

  const std::vector<batch::RunRecord> one = records(dir + "/all.db");
  ASSERT_EQ(one.size(), 48u);
  EXPECT_FALSE(one[0].samples.empty());
  expect_same_runs(one, records(dir + "/merged.db"), "--shard 0/3 + 1/3 + 2/3 merged");
  expect_same_runs(one, records(dir + "/jobs.db"), "--jobs 2");

  // The same command again finds everything done.
  const auto again = test::run_scstudio(
      {"batch", "run", spec, "--out", dir + "/jobs.db", "--jobs", "2", "--no-progress", "--json"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["ran"], 0);
  expect_same_runs(one, records(dir + "/jobs.db"), "--jobs 2 run again");
}

TEST(CliBatch, AMergeOfTwoSpecsIsRefusedAndNothingIsWritten) {
  const std::string dir = test::make_temp_dir("cli-batch-mixed");
  const std::string small =
      "id: a\nrobots: [panda]\ntasks:\n  reach: {scene: table, kind: reach_grasp, "
      "time_limit_s: 0.1}\ncontrols:\n  direct: {scheme: direct}\nusers: [expert]\nseeds: [1]\n";
  test::write_file(dir + "/a.yaml", small);
  test::write_file(dir + "/b.yaml", small + "seeds: [2]\n");  // a duplicate key: bad spec
  test::write_file(dir + "/c.yaml", small + "# another spec\n");
  ASSERT_EQ(test::run_scstudio({"batch", "run", dir + "/a.yaml", "--out", dir + "/a.db"}).exit_code,
            0);
  const auto bad = test::run_scstudio({"batch", "run", dir + "/b.yaml", "--out", dir + "/b.db"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, dir + "/b.yaml:9:1: duplicate key 'seeds' (seeds)\n");
  ASSERT_EQ(test::run_scstudio({"batch", "run", dir + "/c.yaml", "--out", dir + "/c.db"}).exit_code,
            0);
  const auto mixed =
      test::run_scstudio({"batch", "merge", dir + "/out.db", dir + "/a.db", dir + "/c.db"});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_THAT(mixed.err,
              HasSubstr("scstudio batch merge: " + dir + "/c.db: a batch of another spec"));
  EXPECT_THAT(mixed.err, HasSubstr("only shards of one spec merge; nothing was merged\n"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.db"));
  // Running one spec into the other's database is refused as well.
  const auto into = test::run_scstudio({"batch", "run", dir + "/c.yaml", "--out", dir + "/a.db"});
  EXPECT_EQ(into.exit_code, 2);
  EXPECT_THAT(into.err, HasSubstr("a.db: written by another batch spec ('a', sha256 "));
}

}  // namespace
}  // namespace scs
