// The tidy export: every row of the study database is in the CSV files, read back and
// compared; datapackage.json describes every column of every file; notes stay out of a
// data set meant for sharing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/study/study_export.h"
#include "core/study/study_log.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

using Row = std::vector<std::string>;

// RFC 4180 reading, as pandas and R do: quoted fields may hold commas, quotes and newlines.
std::vector<Row> read_csv(const std::string& path) {
  const std::string text = test::read_file(path);
  std::vector<Row> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(std::move(field));
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  rows.pop_back();  // after the last newline
  return rows;
}

// A small study: two participants, a completed and an aborted trial, samples with method
// channels, events, metrics, a note with a comma and quotes, questionnaire answers.
struct Study {
  std::string dir, db;
  std::int64_t trial_a = 0, trial_b = 0;
};

Study make_study() {
  Study s;
  s.dir = test::make_temp_dir("study-export");
  s.db = s.dir + "/study.db";
  auto opened = StudyLog::open(s.db, "export-test", "id: export-test\n");
  EXPECT_TRUE(opened.ok());
  StudyLog& log = *opened.value();
  EXPECT_TRUE(log.add_participant("P01", "beginner").ok());
  EXPECT_TRUE(log.add_participant("P02").ok());
  const std::int64_t session = log.begin_session({"P01", 3, "0.1.0", "abc", "lab"}).value();
  s.trial_a = log.begin_trial(session, {"adaptive", 1, 1, false}, {"beta", "e_x"}).value();
  for (int i = 0; i < 5; ++i) {
    TickSample t;
    t.step = i;
    t.t_s = 0.001 * i;
    t.joints = 2;
    t.q_rad = {0.1 * i, -0.2};
    t.p_WT_m = {0.5, 0.1, 0.3 + 0.01 * i};
    t.quat_WT_wxyz = {1, 0, 0, 0};
    t.command = {1, 0, 0, 0, 0, 0};
    t.channels = 2;
    t.channel = {0.875, 0.75};
    log.push_sample(t);
  }
  log.push_event(0.002, "autonomy_on", "the automaton drives");
  TrialResult done;
  done.duration_s = 12.5;
  done.success = true;
  done.metrics_json = R"({"steps": 31, "robot_authority": 0.25, "grasped": true, "path": [1, 2]})";
  EXPECT_TRUE(log.end_trial(s.trial_a, done).ok());
  s.trial_b = log.begin_trial(session, {"adaptive", 1, 2, false}, {}).value();
  EXPECT_TRUE(log.add_note(session, "lost the grip, \"on purpose\"\nsecond line").ok());
  TrialResult aborted;
  aborted.status = TrialStatus::kAborted;
  EXPECT_TRUE(log.end_trial(s.trial_b, aborted).ok());
  EXPECT_TRUE(log.add_answer(session, "adaptive", "nasa_tlx", "mental_demand", "55").ok());
  EXPECT_TRUE(log.add_answer(session, "", "preference", "why", "faster, fewer switches").ok());
  EXPECT_TRUE(log.add_score(session, "adaptive", "nasa_tlx", "raw_tlx", 42.5).ok());
  EXPECT_TRUE(log.end_session(session, SessionStatus::kCompleted).ok());
  return s;
}

std::map<std::string, std::size_t> columns(const Row& header) {
  std::map<std::string, std::size_t> c;
  for (std::size_t i = 0; i < header.size(); ++i) c[header[i]] = i;
  return c;
}

TEST(StudyExport, EveryDatabaseRowIsInTheCsvFiles) {
  const Study s = make_study();
  const std::string out = s.dir + "/export";
  const Expected<ExportSummary> r = export_study(s.db, out);
  ASSERT_TRUE(r.ok()) << r.error().str();

  const auto participants = read_csv(out + "/participants.csv");
  ASSERT_EQ(participants.size(), 3u);  // header + 2
  EXPECT_THAT(participants[0], ::testing::ElementsAre("participant_id", "participant_number",
                                                      "group", "registered_utc"));
  EXPECT_EQ(participants[1][0], "P01");
  EXPECT_EQ(participants[1][2], "beginner");
  EXPECT_EQ(participants[2][1], "2");

  const auto trials = read_csv(out + "/trials.csv");
  ASSERT_EQ(trials.size(), 3u);
  const auto tc = columns(trials[0]);
  EXPECT_EQ(trials[1][tc.at("participant_id")], "P01");
  EXPECT_EQ(trials[1][tc.at("condition_id")], "adaptive");
  EXPECT_EQ(trials[1][tc.at("trial_index")], "1");
  EXPECT_EQ(trials[1][tc.at("status")], "completed");
  EXPECT_EQ(trials[1][tc.at("duration_s")], "12.5");
  EXPECT_EQ(trials[1][tc.at("success")], "1");
  EXPECT_EQ(trials[1][tc.at("samples_logged")], "5");
  EXPECT_EQ(trials[2][tc.at("status")], "aborted");
  EXPECT_EQ(trials[2][tc.at("success")], "");

  // Samples in long format: 5 ticks x (2 joints + 3 + 4 + 6 + 2 channels) = 85 rows.
  const auto samples = read_csv(out + "/samples.csv");
  ASSERT_EQ(samples.size(), 1u + 85u);
  std::map<std::string, std::string> tick4;
  for (const Row& row : samples) {
    if (row[0] == std::to_string(s.trial_a) && row[1] == "4") tick4[row[3]] = row[4];
  }
  EXPECT_EQ(tick4.size(), 17u);
  EXPECT_EQ(std::stod(tick4.at("q_1_rad")), 0.4);
  EXPECT_EQ(std::stod(tick4.at("p_WT_z_m")), 0.3 + 0.01 * 4);
  EXPECT_EQ(tick4.at("beta"), "0.875");
  EXPECT_EQ(tick4.at("e_x"), "0.75");
  EXPECT_EQ(tick4.at("command_1"), "1");

  const auto metrics = read_csv(out + "/trial_metrics.csv");
  ASSERT_EQ(metrics.size(), 4u);  // steps, robot_authority, grasped (the list stays in the db)
  std::map<std::string, std::string> m;
  for (std::size_t i = 1; i < metrics.size(); ++i) m[metrics[i][1]] = metrics[i][2];
  EXPECT_EQ(m.at("steps"), "31");
  EXPECT_EQ(m.at("robot_authority"), "0.25");
  EXPECT_EQ(m.at("grasped"), "1");

  const auto events = read_csv(out + "/events.csv");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1][4], "autonomy_on");
  const auto notes = read_csv(out + "/notes.csv");
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[1][4], "lost the grip, \"on purpose\"\nsecond line");
  const auto items = read_csv(out + "/questionnaire_items.csv");
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[2][5], "faster, fewer switches");
  const auto scores = read_csv(out + "/questionnaire_scores.csv");
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_EQ(scores[1][5], "42.5");
  const auto sessions = read_csv(out + "/sessions.csv");
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[1][columns(sessions[0]).at("status")], "completed");
  // Every data row counted once: 2 + 1 + 2 + 1 + 2 + 1 + 3 + 85 + 1.
  EXPECT_EQ(r->rows, 98);
}

TEST(StudyExport, TheDataPackageDescribesEveryColumnOfEveryFile) {
  const Study s = make_study();
  const std::string out = s.dir + "/export";
  ASSERT_TRUE(export_study(s.db, out).ok());
  const nlohmann::json pkg = nlohmann::json::parse(test::read_file(out + "/datapackage.json"));
  std::set<std::string> listed;
  for (const auto& res : pkg["resources"]) {
    const std::string path = res["path"];
    listed.insert(path);
    const Row header = read_csv(out + "/" + path).at(0);
    std::vector<std::string> fields;
    for (const auto& f : res["schema"]["fields"]) {
      fields.push_back(f["name"]);
      EXPECT_FALSE(f["description"].get<std::string>().empty()) << path << " " << f["name"];
      EXPECT_THAT(f["type"].get<std::string>(),
                  ::testing::AnyOf("string", "integer", "number", "boolean", "datetime"));
    }
    EXPECT_EQ(fields, header) << path;
  }
  std::set<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    if (e.path().extension() == ".csv") files.insert(e.path().filename().string());
  }
  EXPECT_EQ(listed, files);
  EXPECT_EQ(pkg["name"], "export-test");
}

TEST(StudyExport, WithoutNotesNoFreeTextOfTheExperimenterLeaves) {
  const Study s = make_study();
  const std::string out = s.dir + "/shared";
  ASSERT_TRUE(export_study(s.db, out, {/*notes=*/false}).ok());
  EXPECT_FALSE(std::filesystem::exists(out + "/notes.csv"));
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    EXPECT_EQ(test::read_file(e.path().string()).find("on purpose"), std::string::npos) << e.path();
  }
}

TEST(StudyExport, AMissingDatabaseOrAnotherFileIsReported) {
  const std::string dir = test::make_temp_dir("study-export-bad");
  EXPECT_EQ(export_study(dir + "/none.db", dir + "/out").error().str(),
            dir + "/none.db: no such study database");
  test::write_file(dir + "/text.db", "hello\n");
  EXPECT_EQ(export_study(dir + "/text.db", dir + "/out").error().str(),
            dir + "/text.db: not a study database");
}

TEST(StudyExport, CsvFieldsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

}  // namespace
}  // namespace scs::study
