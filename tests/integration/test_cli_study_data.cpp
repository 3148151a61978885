// `scstudio study summary` and `scstudio export` as an experimenter runs them on a study
// database: the summary's exact lines and JSON, the export's files, and a clear exit 2 for
// a file that is missing or is not a study database.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/study/study_log.h"
#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

using ::testing::HasSubstr;

// A study of one participant: condition a's measured trials took 10, 20 and 40 s (the
// last one failed), a practice trial before them 99 s; a NASA-TLX raw score of 30; a note.
std::string make_study(const std::string& dir) {
  const std::string db = dir + "/study.db";
  auto log = study::StudyLog::open(db, "p", "id: p\n");
  EXPECT_TRUE(log.ok());
  study::StudyLog& l = *log.value();
  EXPECT_TRUE(l.add_participant("P01").ok());
  const std::int64_t s = l.begin_session({"P01", 1, "0.1", "abc", "host"}).value();
  const auto trial = [&](int index, bool practice, double duration_s, bool success) {
    const std::int64_t t = l.begin_trial(s, {"a", 1, index, practice}, {"beta"}).value();
    study::TickSample sample;
    sample.t_s = 0.01;
    sample.channels = 1;
    l.push_sample(sample);
    l.push_event(0.5, "grasp", "cube");
    study::TrialResult r;
    r.duration_s = duration_s;
    r.success = success;
    r.metrics_json = "{\"steps\": " + std::to_string(static_cast<int>(duration_s)) + "}";
    EXPECT_TRUE(l.end_trial(t, r).ok());
  };
  trial(1, true, 99.0, true);
  trial(2, false, 10.0, true);
  trial(3, false, 20.0, true);
  trial(4, false, 40.0, false);
  EXPECT_TRUE(l.add_answer(s, "a", "nasa_tlx", "mental_demand", "30").ok());
  EXPECT_TRUE(l.add_score(s, "a", "nasa_tlx", "raw", 30.0).ok());
  EXPECT_TRUE(l.add_note(s, "participant sneezed").ok());
  EXPECT_TRUE(l.end_session(s, study::SessionStatus::kCompleted).ok());
  return db;
}

TEST(CliStudyData, TheSummaryGivesEachConditionsMedianIqrAndSuccessRate) {
  const std::string db = make_study(test::make_temp_dir("cli-study-summary"));
  const auto r = test::run_scstudio({"study", "summary", db});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out,
            "study p: 1 participant, 1 session\n"
            "condition a: 1 participant, 3 measured trials, 3 completed, 2 successful (success "
            "rate 66.67 %)\n"
            "  completion_time_s: median 20, IQR 15 (15..30), n 3\n"
            "  steps: median 20, IQR 15 (15..30), n 3\n"
            "  nasa_tlx.raw: median 30, IQR 0 (30..30), n 1\n");

  const auto j = test::run_scstudio({"study", "summary", db, "--json"});
  EXPECT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json s = nlohmann::json::parse(j.out);
  EXPECT_EQ(s["protocol_id"], "p");
  ASSERT_EQ(s["conditions"].size(), 1u);
  EXPECT_EQ(s["conditions"][0]["successes"], 2);
  EXPECT_DOUBLE_EQ(s["conditions"][0]["duration_s"]["median"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(s["conditions"][0]["duration_s"]["iqr"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(s["conditions"][0]["scores"]["nasa_tlx.raw"]["median"].get<double>(), 30.0);
}

TEST(CliStudyData, ExportWritesEveryFileAndLeavesNotesOutOnRequest) {
  const std::string dir = test::make_temp_dir("cli-study-export");
  const std::string db = make_study(dir);
  const auto r = test::run_scstudio({"export", db, "--out", dir + "/out"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"participants.csv", "trials.csv", "events.csv", "samples.csv", "questionnaire_items.csv",
        "questionnaire_scores.csv", "notes.csv", "datapackage.json"}) {
    EXPECT_THAT(r.out, HasSubstr(dir + "/out/" + f + "\n"));
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  }
  EXPECT_THAT(test::read_file(dir + "/out/notes.csv"), HasSubstr("participant sneezed"));

  const auto shared = test::run_scstudio({"export", db, "--out", dir + "/shared", "--no-notes"});
  EXPECT_EQ(shared.exit_code, 0) << shared.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/shared/notes.csv"));
  EXPECT_THAT(test::read_file(dir + "/shared/datapackage.json"),
              ::testing::Not(HasSubstr("notes.csv")));
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/shared")) {
    EXPECT_THAT(test::read_file(entry.path().string()),
                ::testing::Not(HasSubstr("participant sneezed")))
        << entry.path();
  }
}

TEST(CliStudyData, AMissingFileOrOneThatIsNoStudyIsBadInput) {
  const std::string dir = test::make_temp_dir("cli-study-bad");
  test::write_file(dir + "/notes.txt", "not a database\n");
  for (const std::string& file : {dir + "/none.db", dir + "/notes.txt"}) {
    const std::string why =
        file == dir + "/none.db" ? "no such study database" : "not a study database";
    const auto summary = test::run_scstudio({"study", "summary", file});
    EXPECT_EQ(summary.exit_code, 2);
    EXPECT_EQ(summary.out, "");
    EXPECT_EQ(summary.err, "scstudio study summary: " + file + ": " + why + "\n");
    const auto exported = test::run_scstudio({"export", file, "--out", dir + "/out"});
    EXPECT_EQ(exported.exit_code, 2);
    EXPECT_EQ(exported.out, "");
    EXPECT_EQ(exported.err, "scstudio export: " + file + ": " + why + "\n");
  }
  const auto no_out = test::run_scstudio({"export", dir + "/none.db"});
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_THAT(no_out.err, HasSubstr("scstudio export: --out DIR is required"));
  const auto no_file = test::run_scstudio({"study", "summary"});
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_THAT(no_file.err, HasSubstr("expected one study database FILE"));
}

}  // namespace
}  // namespace scs::study
