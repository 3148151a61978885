// `scstudio study run --actions FILE`: a scripted experimenter aborts, repeats, skips,
// pauses and takes notes during a headless session, and the export shows each trial run
// with its status; a participant whose session is complete is refused a new one (exit 2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kQuick = R"(id: quick
title: Quick
design: within
order: fixed
trials_per_condition: 3
conditions:
  - id: direct
    robot: panda
    scene: table
    control: {scheme: arbitration, method: direct}
    task: {kind: reach_grasp, time_limit_s: 5}
  - id: adaptive
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 5}
)";

constexpr const char* kActions = R"(actions:
  - {condition: 1, trial: 1, t_s: 1.0, action: pause, duration_s: 0.2}
  - {condition: 1, trial: 1, t_s: 2.0, action: abort}
  - {condition: 1, trial: 2, t_s: 1.0, action: repeat}
  - {condition: 1, trial: 3, t_s: 0.5, action: note, text: participant sneezed}
  - {condition: 2, trial: 1, t_s: 1.0, action: skip}
  - {condition: 2, trial: 3, t_s: 1.0, action: abort}
)";

// A CSV file's rows as maps by column (no field here holds a comma).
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

TEST(CliStudyActions, TheScriptedExperimentersActionsShowInTheExportsTrialStatusesAndEvents) {
  const std::string dir = test::make_temp_dir("cli-study-actions");
  test::write_file(dir + "/quick.yaml", kQuick);
  test::write_file(dir + "/actions.yaml", kActions);
  const std::string db = dir + "/study.db";
  const auto r = test::run_scstudio({"study", "run", dir + "/quick.yaml", "--participant", "P01",
                                     "--db", db, "--actions", dir + "/actions.yaml"},
                                    600);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("direct trial 1: aborted (attempt 1) at 2 s"));
  EXPECT_THAT(r.out, HasSubstr("adaptive trial 2: skipped (attempt 1)"));

  const auto exported = test::run_scstudio({"export", db, "--out", dir + "/export"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::vector<std::string> runs;
  for (const auto& row : read_csv(dir + "/export/trials.csv")) {
    runs.push_back(row.at("condition_id") + " " + row.at("trial_index") + "." + row.at("attempt") +
                   " " + row.at("status"));
  }
  EXPECT_THAT(runs, ElementsAre("direct 1.1 aborted", "direct 2.1 aborted", "direct 2.2 completed",
                                "direct 3.1 completed", "adaptive 1.1 aborted",
                                "adaptive 2.1 skipped", "adaptive 3.1 skipped"));
  std::vector<std::string> kinds;
  for (const auto& row : read_csv(dir + "/export/events.csv")) {
    const std::string& k = row.at("kind");
    if (k == "pause" || k == "resume" || k == "abort" || k == "repeat" || k == "note" ||
        k == "skip_condition") {
      char t[32];
      std::snprintf(t, sizeof t, "%.1f", std::stod(row.at("t_s")));
      kinds.push_back(k + "@" + t);
    }
  }
  EXPECT_THAT(kinds, ElementsAre("pause@1.0", "resume@1.0", "abort@2.0", "repeat@1.0", "note@0.5",
                                 "skip_condition@1.0"));
  const auto notes = read_csv(dir + "/export/notes.csv");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].at("text"), "participant sneezed");
  // The last abort was for a trial that was skipped: it never came, and a warning says so.
  EXPECT_THAT(r.err, HasSubstr(dir + "/actions.yaml:7: warning: abort at condition 2 trial 3 "
                                     "attempt 1 was not taken: the session never got there"));
}

TEST(CliStudyActions, AParticipantWhoseSessionIsCompleteIsRefusedWithExit2) {
  const std::string dir = test::make_temp_dir("cli-study-complete");
  test::write_file(dir + "/quick.yaml", kQuick);
  const std::string db = dir + "/study.db";
  const std::vector<std::string> run = {
      "study", "run", dir + "/quick.yaml", "--participant",   "P07",
      "--db",  db,    "--actions",         dir + "/skip.yaml"};
  test::write_file(dir + "/skip.yaml",
                   "actions:\n  - {condition: 1, trial: 1, t_s: 0.5, action: skip}\n"
                   "  - {condition: 2, trial: 1, t_s: 0.5, action: skip}\n");
  const auto first = test::run_scstudio(run, 600);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  for (const bool resume : {false, true}) {
    std::vector<std::string> again = run;
    if (resume) again.push_back("--resume");
    const auto refused = test::run_scstudio(again, 120);
    EXPECT_EQ(refused.exit_code, 2) << refused.out << refused.err;
    EXPECT_EQ(refused.err, "scstudio study run: " + db +
                               ": participant 'P07' has completed study 'quick' already (session "
                               "1): a new session needs a new participant ID\n");
    EXPECT_EQ(refused.out, "");
  }
}

TEST(CliStudyActions, AMistakeInTheActionsFileIsBadInputNamingItsLineColumnAndKey) {
  const std::string dir = test::make_temp_dir("cli-study-actions-bad");
  test::write_file(dir + "/quick.yaml", kQuick);
  test::write_file(dir + "/actions.yaml",
                   "actions:\n  - {condition: 1, trial: 1, t_s: 2, action: abrot}\n");
  const auto r =
      test::run_scstudio({"study", "run", dir + "/quick.yaml", "--participant", "P01", "--db",
                          dir + "/study.db", "--actions", dir + "/actions.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "scstudio study run: " + dir +
                       "/actions.yaml:2:46: unknown action 'abrot' (pause, abort, repeat, skip, "
                       "note); did you mean 'abort'? (actions[0].action)\n");
}

}  // namespace
}  // namespace scs
