// `scstudio replay` runs a logged trial from its input recording: a trial of each control
// scheme replays bit for bit (short ones ending at their time limit, and full ones with
// several control loops, arm resets and automaton hand-overs); one changed axis value in
// the recording is caught (exit 1); a trial without a recording is refused with a reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

constexpr const char* kEveryScheme = R"(id: every-scheme
title: One short trial of each control scheme
order: fixed
conditions:
  - id: classic
    robot: jaco
    scene: shelf
    control: {scheme: classic_modes}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 3}
  - id: adaptive_dof
    robot: jaco
    scene: shelf
    control: {scheme: adaptive_dof}
    task: {kind: shelf, objects: [shelf_can], time_limit_s: 3}
  - id: template
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: false}
    task: {kind: template_goal, time_limit_s: 3}
  - id: template_automaton
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: true}
    task: {kind: template_goal, time_limit_s: 3}
  - id: arbitration
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 3}
)";

// The input recording of trial `trial_id` (empty when there is none).
std::string recording_of(const std::string& db, int trial_id) {
  sqlite3* raw = nullptr;
  std::string text;
  if (sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    const std::string sql =
        "SELECT input_recording FROM trials WHERE trial_id = " + std::to_string(trial_id);
    if (sqlite3_prepare_v2(raw, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(s, 0);
      if (t != nullptr) text = reinterpret_cast<const char*>(t);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(raw);
  return text;
}

void set_recording(const std::string& db, int trial_id, const std::string& text) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(raw, "UPDATE trials SET input_recording = ? WHERE trial_id = ?", -1,
                               &s, nullptr),
            SQLITE_OK);
  sqlite3_bind_text(s, 1, text.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s, 2, trial_id);
  EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
  sqlite3_finalize(s);
  sqlite3_close(raw);
}

// How many event lines named `event` the recording has.
int events_in(const std::string& recording, const std::string& event) {
  const std::string needle = "\"event\":\"" + event + "\"";
  int n = 0;
  for (std::size_t at = recording.find(needle); at != std::string::npos;
       at = recording.find(needle, at + 1)) {
    ++n;
  }
  return n;
}

// The recording with the first non-zero value of the first axis halved (the first after
// the last `after` event, when given: each goal's scene is a fresh one, so only the last
// goal's input shows in the final state).
std::string with_one_axis_changed(const std::string& recording, const std::string& after = "") {
  std::size_t from = 0;
  if (!after.empty()) from = recording.rfind("\"event\":\"" + after + "\"");
  EXPECT_NE(from, std::string::npos);
  std::istringstream in(recording);
  std::string line, out;
  bool changed = false;
  for (std::size_t at = 0; std::getline(in, line); at += line.size() + 1) {
    nlohmann::json j = nlohmann::json::parse(line);
    if (!changed && at > from && j.contains("tick") && j.contains("axes") && j["axes"][0] != 0.0) {
      j["axes"][0] = j["axes"][0].get<double>() * 0.5;
      line = j.dump();
      changed = true;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(changed);
  return out;
}

TEST(CliReplay, ATrialOfEachControlSchemeReplaysBitForBit) {
  const std::string dir = test::make_temp_dir("cli-replay");
  test::write_file(dir + "/every.yaml", kEveryScheme);
  const std::string db = dir + "/study.db";
  const auto run = test::run_scstudio({"study", "run", dir + "/every.yaml", "--participant", "P7",
                                       "--db", db, "--user", "beginner", "--seed", "5"},
                                      600);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const char* conditions[] = {"classic", "adaptive_dof", "template", "template_automaton",
                              "arbitration"};
  for (int n = 1; n <= 5; ++n) {
    const auto r = test::run_scstudio(
        {"replay", db, "--participant", "P7", "--trial", std::to_string(n), "--json"}, 600);
    EXPECT_EQ(r.exit_code, 0) << n << "\n" << r.out << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["condition_id"], conditions[n - 1]);
    EXPECT_EQ(j["match"], true);
    EXPECT_EQ(j["user"], "beginner");
    // The state compared is the robot's and the objects' at the trial's end.
    EXPECT_GT(j["logged_final_state"]["t_s"].get<double>(), 0.0);
    EXPECT_FALSE(j["logged_final_state"]["q_rad"].empty());
    EXPECT_FALSE(j["logged_final_state"]["objects_xyz_wxyz"].empty());
    // From its recording: every tick of the trial is in it.
    EXPECT_EQ(j["recorded_ticks"].get<double>(),
              std::round(j["logged_final_state"]["t_s"].get<double>() / 0.001));
    EXPECT_GT(j["recording_bytes"].get<int>(), 0);
  }
  const auto out_of_range =
      test::run_scstudio({"replay", db, "--participant", "P7", "--trial", "6"});
  EXPECT_EQ(out_of_range.exit_code, 2);
  EXPECT_THAT(out_of_range.err,
              HasSubstr("participant 'P7' has 5 completed trials; --trial must be 1..5"));
  const auto nobody = test::run_scstudio({"replay", db, "--participant", "P8", "--trial", "1"});
  EXPECT_EQ(nobody.exit_code, 2);
  EXPECT_THAT(nobody.err, HasSubstr("participant 'P8' has no session in this study"));

  // One axis value of the classic trial's recording changed: the replay ends elsewhere.
  const std::string tampered = dir + "/tampered.db";
  std::filesystem::copy_file(db, tampered);
  set_recording(tampered, 1, with_one_axis_changed(recording_of(db, 1)));
  const auto changed =
      test::run_scstudio({"replay", tampered, "--participant", "P7", "--trial", "1"}, 600);
  EXPECT_EQ(changed.exit_code, 1) << changed.out << changed.err;
  EXPECT_THAT(changed.out, HasSubstr("final state differs from the log"));

  // A trial logged before recordings were stored cannot be replayed, and says why.
  set_recording(tampered, 1, "");
  const auto none = test::run_scstudio({"replay", tampered, "--participant", "P7", "--trial", "1"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, "scstudio replay: " + tampered +
                          ": trial 1 (classic trial 1) has no input recording (it was logged "
                          "before the study log stored them), so it cannot be replayed\n");
}

constexpr const char* kFullTrials = R"(id: full-trials
title: Full-length trials with every recorded event
order: fixed
conditions:
  - id: arbitration
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 60}
  - id: adaptive_dof
    robot: jaco
    scene: shelf
    control: {scheme: adaptive_dof}
    task: {kind: shelf, objects: [shelf_can, shelf_box], time_limit_s: 240}
  - id: template_automaton
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: true}
    task: {kind: template_goal, time_limit_s: 120}
)";

TEST(CliReplay, FullTrialsWithSeveralLoopsArmResetsAndAutomatonPressesReplayBitForBit) {
  const std::string dir = test::make_temp_dir("cli-replay-full");
  test::write_file(dir + "/full.yaml", kFullTrials);
  const std::string db = dir + "/study.db";
  const auto run = test::run_scstudio({"study", "run", dir + "/full.yaml", "--participant", "P1",
                                       "--db", db, "--user", "expert", "--seed", "2"},
                                      900);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  // The recordings hold what made these trials more than one straight run.
  const std::string arbitration = recording_of(db, 1), dof = recording_of(db, 2),
                    automaton = recording_of(db, 3);
  EXPECT_GE(events_in(arbitration, "next_goal"), 1) << arbitration.substr(0, 400);
  EXPECT_EQ(events_in(dof, "reset_arm"), 1);
  EXPECT_EQ(events_in(dof, "settle"), 1);
  EXPECT_EQ(events_in(automaton, "template"), 2);
  EXPECT_EQ(events_in(automaton, "autonomy_on"), 2);
  for (int n = 1; n <= 3; ++n) {
    const auto r = test::run_scstudio(
        {"replay", db, "--participant", "P1", "--trial", std::to_string(n), "--json"}, 900);
    EXPECT_EQ(r.exit_code, 0) << n << "\n" << r.out << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["match"], true) << n;
  }
}

constexpr const char* kDirect = R"(id: direct-scheme
title: Direct teleoperation on the reach-and-grasp task
order: fixed
conditions:
  - id: direct
    robot: panda
    scene: table
    control: {scheme: direct}
    task: {kind: reach_grasp, time_limit_s: 60}
)";

// The direct scheme's scripted user steers the TCP to every goal cube, each on a fresh
// scene; its trial replays bit for bit, and one changed stick value is caught.
TEST(CliReplay, ADirectTrialWithAGoalPerSceneReplaysBitForBit) {
  const std::string dir = test::make_temp_dir("cli-replay-direct");
  test::write_file(dir + "/direct.yaml", kDirect);
  const std::string db = dir + "/study.db";
  const auto run = test::run_scstudio({"study", "run", dir + "/direct.yaml", "--participant", "P3",
                                       "--db", db, "--user", "beginner", "--seed", "3", "--json"},
                                      600);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::string recording = recording_of(db, 1);
  EXPECT_EQ(events_in(recording, "next_goal"), 3) << recording.substr(0, 400);
  const auto r =
      test::run_scstudio({"replay", db, "--participant", "P3", "--trial", "1", "--json"}, 600);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["condition_id"], "direct");
  EXPECT_EQ(j["match"], true);
  EXPECT_EQ(j["user"], "beginner");
  EXPECT_FALSE(j["logged_final_state"]["grasped_object"].get<std::string>().empty())
      << "the last goal is in the hand";

  const std::string tampered = dir + "/tampered.db";
  std::filesystem::copy_file(db, tampered);
  set_recording(tampered, 1, with_one_axis_changed(recording, "next_goal"));
  const auto changed =
      test::run_scstudio({"replay", tampered, "--participant", "P3", "--trial", "1"}, 600);
  EXPECT_EQ(changed.exit_code, 1) << changed.out << changed.err;
  EXPECT_THAT(changed.out, HasSubstr("final state differs from the log"));
}

}  // namespace
}  // namespace scs
