// The experimenter's actions on a running session (core/study/session_control.h), through
// the Qt-free engine: each action's effect in the study log (trial statuses, attempts,
// events, notes, questionnaires), a pause that stops simulated time, a control driven
// from another thread as the GUI will, and resume after a crash between a condition's
// last trial and its questionnaires.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "core/study/session_control.h"
#include "core/study/session_engine.h"
#include "core/study/study_log.h"
#include "support/db_rows.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

using test::db_exec;
using test::db_rows;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Two arbitration conditions in a fixed order, two short trials each (8 s of simulated
// time: the reach task's time limit ends them).
constexpr const char* kQuick = R"(id: quick
title: Quick
design: within
order: fixed
trials_per_condition: 2
conditions:
  - id: direct
    robot: panda
    scene: table
    control: {scheme: arbitration, method: direct}
    task: {kind: reach_grasp, time_limit_s: 8}
    questionnaires: [nasa_tlx]
  - id: adaptive
    robot: panda
    scene: table
    control: {scheme: arbitration, method: adaptive}
    task: {kind: reach_grasp, time_limit_s: 8}
    questionnaires: [nasa_tlx]
end_questionnaires: [nasa_tlx]
)";

constexpr const char* kAnswers = R"(direct:
  nasa_tlx: {mental_demand: 40, physical_demand: 20, temporal_demand: 35, performance: 25, effort: 45, frustration: 30}
adaptive:
  nasa_tlx: {mental_demand: 20, physical_demand: 10, temporal_demand: 15, performance: 10, effort: 25, frustration: 10}
end:
  nasa_tlx: {mental_demand: 30, physical_demand: 15, temporal_demand: 25, performance: 20, effort: 35, frustration: 20}
)";

struct Logged {
  std::string db;
  Expected<SessionReport> report = Diagnostic{};
};

// One session of P01 into a fresh database, with the scripted experimenter `actions`
// (YAML) and/or a control of another thread.
Logged run(const std::string& actions, SessionControl* control = nullptr,
           const std::string& name = "study",
           std::function<void(const SessionProgress&)> progress = nullptr) {
  Logged r;
  r.db = test::make_temp_dir("session-actions") + "/" + name + ".db";
  const Expected<Protocol> protocol = load_protocol_string(kQuick, "quick.yaml");
  EXPECT_TRUE(protocol) << protocol.error().str();
  Expected<std::unique_ptr<StudyLog>> log = StudyLog::open(r.db, protocol->id, protocol->text);
  EXPECT_TRUE(log) << log.error().str();
  std::optional<ExperimenterScript> script;
  SessionOptions options;
  options.participant_id = "P01";
  options.seed = 5;
  options.control = control;
  options.progress = std::move(progress);
  const Expected<Answers> answers = load_answers_string(kAnswers, "answers.yaml", *protocol);
  EXPECT_TRUE(answers) << answers.error().str();
  options.answers = *answers;
  if (!actions.empty()) {
    Expected<ExperimenterScript> s = load_experimenter_script_string(actions, "actions.yaml");
    EXPECT_TRUE(s) << s.error().str();
    script.emplace(std::move(s.value()));
    options.script = &*script;
  }
  r.report = run_session(*protocol, **log, options);
  return r;
}

const char* kTrials =
    "SELECT condition_position, trial_index, attempt, status FROM trials ORDER BY trial_id";

TEST(SessionActions, AbortEndsTheTrialThereAsAbortedAndTheSessionGoesOn) {
  const Logged r = run("actions:\n  - {condition: 1, trial: 1, t_s: 2.5, action: abort}\n");
  ASSERT_TRUE(r.report) << r.report.error().str();
  EXPECT_THAT(db_rows(r.db, kTrials), ElementsAre("1|1|1|aborted", "1|2|1|completed",
                                                  "2|1|1|completed", "2|2|1|completed"));
  // It ended at the tick it was asked for (1 ms ticks), unjudged; the event says why.
  const auto aborted =
      db_rows(r.db,
              "SELECT duration_s < 2.51, duration_s >= 2.5, success FROM trials WHERE "
              "status = 'aborted'");
  EXPECT_THAT(aborted, ElementsAre("1|1|NULL"));
  EXPECT_THAT(db_rows(r.db,
                      "SELECT e.t_s >= 2.5 AND e.t_s < 2.51 FROM events e JOIN trials t "
                      "USING (trial_id) WHERE kind = 'abort' AND t.status = 'aborted'"),
              ElementsAre("1"));
  EXPECT_THAT(db_rows(r.db, "SELECT status FROM sessions"), ElementsAre("completed"));
}

TEST(SessionActions, RepeatRunsTheTrialAgainAndKeepsTheFirstAttempt) {
  const Logged r =
      run("actions:\n"
          "  - {condition: 1, trial: 2, t_s: 1.0, action: repeat}\n"
          "  - {condition: 2, trial: 1, t_s: end, action: repeat}\n");
  ASSERT_TRUE(r.report) << r.report.error().str();
  EXPECT_THAT(db_rows(r.db, kTrials),
              ElementsAre("1|1|1|completed", "1|2|1|aborted", "1|2|2|completed", "2|1|1|completed",
                          "2|1|2|completed", "2|2|1|completed"));
  EXPECT_THAT(db_rows(r.db,
                      "SELECT t.condition_position, t.trial_index, t.attempt FROM events "
                      "JOIN trials t USING (trial_id) WHERE kind = 'repeat' ORDER BY event_id"),
              ElementsAre("1|2|1", "2|1|1"));
  // The same trial seed: the repeat after a completed attempt ends where the first did.
  EXPECT_THAT(db_rows(r.db,
                      "SELECT COUNT(DISTINCT final_state_json) FROM trials WHERE "
                      "condition_position = 2 AND trial_index = 1"),
              ElementsAre("1"));
}

TEST(SessionActions, SkipMarksTheRestOfTheConditionSkippedAndStillGivesItsQuestionnaire) {
  const Logged r = run("actions:\n  - {condition: 1, trial: 1, t_s: 1.5, action: skip}\n");
  ASSERT_TRUE(r.report) << r.report.error().str();
  EXPECT_THAT(db_rows(r.db, kTrials),
              ElementsAre("1|1|1|aborted", "1|2|1|skipped", "2|1|1|completed", "2|2|1|completed"));
  EXPECT_THAT(db_rows(r.db,
                      "SELECT COUNT(*) FROM samples JOIN trials USING (trial_id) WHERE "
                      "status = 'skipped'"),
              ElementsAre("0"));
  EXPECT_THAT(db_rows(r.db, "SELECT condition_id, score FROM questionnaire_scores ORDER BY rowid"),
              ElementsAre("direct|32.5", "adaptive|15.0", "end|24.1666666666667"));
  EXPECT_THAT(db_rows(r.db, "SELECT COUNT(*) FROM events WHERE kind = 'skip_condition'"),
              ElementsAre("1"));
}

TEST(SessionActions, APauseStopsSimulatedTimeAndIsLoggedAsPauseAndResume) {
  const Logged paused =
      run("actions:\n  - {condition: 1, trial: 1, t_s: 1.0, action: pause, duration_s: 0.3}\n");
  ASSERT_TRUE(paused.report) << paused.report.error().str();
  const auto events =
      db_rows(paused.db,
              "SELECT kind, t_s, detail FROM events WHERE kind IN ('pause', 'resume') "
              "ORDER BY event_id");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_THAT(events[0], HasSubstr("pause|1.0"));
  EXPECT_THAT(events[0], HasSubstr("|for 0.300 s"));
  EXPECT_THAT(events[1], HasSubstr("resume|1.0"));
  EXPECT_THAT(events[1], HasSubstr("|after 0.3"));
  // Simulated time stood still: the samples go on at the simulation's rate across the
  // pause, and the trial ends exactly as an unpaused one does.
  EXPECT_THAT(db_rows(paused.db,
                      "SELECT MAX(dt) < 0.0105 FROM (SELECT t_s - LAG(t_s) OVER "
                      "(ORDER BY step) AS dt FROM samples WHERE trial_id = 1)"),
              ElementsAre("1"));
  const Logged plain = run("", nullptr, "plain");
  ASSERT_TRUE(plain.report);
  const std::string final_states = "SELECT final_state_json FROM trials ORDER BY trial_id";
  EXPECT_EQ(db_rows(paused.db, final_states), db_rows(plain.db, final_states));
  // ... and the wall clock ran on: the resume's wall time is 0.3 s after the pause's.
  EXPECT_THAT(db_rows(paused.db,
                      "SELECT (julianday(MAX(wall_utc)) - julianday(MIN(wall_utc))) * "
                      "86400 >= 0.29 FROM events WHERE kind IN ('pause', 'resume')"),
              ElementsAre("1"));
}

TEST(SessionActions, ANoteGoesIntoTheNotesWithItsTrialAndAnEventMarksItsTime) {
  const Logged r =
      run("actions:\n"
          "  - {condition: 2, trial: 1, t_s: 0.5, action: note, text: participant sneezed}\n"
          "  - {condition: 2, trial: 2, t_s: end, action: note, text: asked for a break}\n");
  ASSERT_TRUE(r.report) << r.report.error().str();
  EXPECT_THAT(db_rows(r.db,
                      "SELECT t.condition_position, t.trial_index, n.text FROM notes n JOIN "
                      "trials t USING (trial_id) ORDER BY note_id"),
              ElementsAre("2|1|participant sneezed", "2|2|asked for a break"));
  // The event has the trial time, not the text (export --no-notes leaves the text out).
  EXPECT_THAT(db_rows(r.db,
                      "SELECT t.trial_index, e.t_s >= 0.5 AND e.t_s < 0.51, e.detail FROM "
                      "events e JOIN trials t USING (trial_id) WHERE kind = 'note' ORDER BY "
                      "event_id"),
              ElementsAre("1|1|", "2|0|"));
}

TEST(SessionActions, AnActionWhoseTrialEndsBeforeItsTimeIsReportedNotTaken) {
  const Logged r = run("actions:\n  - {condition: 1, trial: 1, t_s: 500, action: abort}\n");
  ASSERT_TRUE(r.report) << r.report.error().str();
  ASSERT_EQ(r.report->actions_not_taken.size(), 1u);
  EXPECT_EQ(r.report->actions_not_taken[0].line, 2);
  EXPECT_THAT(db_rows(r.db, "SELECT COUNT(*) FROM trials WHERE status = 'completed'"),
              ElementsAre("4"));
}

// The GUI's way: another thread pauses the running session, sees it paused, aborts the
// trial and resumes; the engine applies both at tick boundaries.
TEST(SessionActions, AControlFromAnotherThreadPausesAndAbortsTheRunningTrial) {
  SessionControl control;
  std::atomic<bool> mid_trial{false};
  std::thread gui([&] {
    for (int i = 0; i < 60000 && !mid_trial; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    control.pause();
    for (int i = 0; i < 2000 && !control.paused(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(control.paused());
    control.abort_trial();
    control.resume();
  });
  const Logged r = run("", &control, "study", [&](const SessionProgress& p) {
    if (p.trial_time_s > 0.5) mid_trial = true;
  });
  gui.join();
  ASSERT_TRUE(r.report) << r.report.error().str();
  const auto statuses = db_rows(r.db, "SELECT status FROM trials ORDER BY trial_id");
  EXPECT_EQ(std::count(statuses.begin(), statuses.end(), "aborted"), 1);
  EXPECT_EQ(std::count(statuses.begin(), statuses.end(), "completed"), 3);
  // Paused, resumed, then aborted, all at the one tick where it stood still.
  const auto events =
      db_rows(r.db,
              "SELECT kind, t_s FROM events WHERE kind IN ('pause', 'resume', 'abort') "
              "ORDER BY event_id");
  ASSERT_EQ(events.size(), 3u);
  const auto time = [](const std::string& row) { return row.substr(row.find('|') + 1); };
  EXPECT_EQ(events[0].substr(0, 6), "pause|");
  EXPECT_EQ(events[1].substr(0, 7), "resume|");
  EXPECT_EQ(events[2].substr(0, 6), "abort|");
  EXPECT_EQ(time(events[0]), time(events[1]));
  EXPECT_EQ(time(events[1]), time(events[2]));
}

// The process died after the last trial of a condition, before its questionnaire: the
// log then holds the trial, no answers and no `questionnaires` marker, and the session
// is interrupted. Resume gives the questionnaire (and the end one) without running a trial.
TEST(SessionActions, ResumeAfterACrashBeforeAQuestionnaireStillGivesIt) {
  const Logged first = run("");
  ASSERT_TRUE(first.report) << first.report.error().str();
  // The state such a crash leaves: what the engine writes after the last trial's end.
  db_exec(first.db, "DELETE FROM questionnaire_items WHERE condition_id IN ('adaptive', 'end')");
  db_exec(first.db, "DELETE FROM questionnaire_scores WHERE condition_id IN ('adaptive', 'end')");
  db_exec(first.db,
          "DELETE FROM events WHERE kind = 'questionnaires' AND detail IN ('adaptive', "
          "'end')");
  db_exec(first.db, "UPDATE sessions SET status = 'interrupted', ended_utc = NULL");
  ASSERT_THAT(db_rows(first.db, "SELECT COUNT(*) FROM questionnaire_scores"), ElementsAre("1"));

  const Expected<Protocol> protocol = load_protocol_string(kQuick, "quick.yaml");
  ASSERT_TRUE(protocol);
  Expected<std::unique_ptr<StudyLog>> log = StudyLog::open(first.db, protocol->id, protocol->text);
  ASSERT_TRUE(log) << log.error().str();
  SessionOptions options;
  options.participant_id = "P01";
  options.seed = 5;
  options.resume = true;
  options.answers = *load_answers_string(kAnswers, "answers.yaml", *protocol);
  const Expected<SessionReport> resumed = run_session(*protocol, **log, options);
  ASSERT_TRUE(resumed) << resumed.error().str();
  for (const SessionTrial& t : resumed->trials) EXPECT_FALSE(t.this_run);
  EXPECT_EQ(resumed->scores, 2);
  log.value().reset();
  EXPECT_THAT(db_rows(first.db,
                      "SELECT condition_id, score FROM questionnaire_scores ORDER BY "
                      "rowid"),
              ElementsAre("direct|32.5", "adaptive|15.0", "end|24.1666666666667"));
  EXPECT_THAT(db_rows(first.db, "SELECT COUNT(*) FROM trials"), ElementsAre("4"));
  EXPECT_THAT(db_rows(first.db, "SELECT status FROM sessions"), ElementsAre("completed"));
}

TEST(SessionActions, ACompletedParticipantIsRefusedANewSession) {
  const Logged first = run("");
  ASSERT_TRUE(first.report) << first.report.error().str();
  const Expected<Protocol> protocol = load_protocol_string(kQuick, "quick.yaml");
  ASSERT_TRUE(protocol);
  Expected<std::unique_ptr<StudyLog>> log = StudyLog::open(first.db, protocol->id, protocol->text);
  ASSERT_TRUE(log);
  SessionOptions options;
  options.participant_id = "P01";
  for (const bool resume : {false, true}) {
    options.resume = resume;
    const Expected<SessionReport> again = run_session(*protocol, **log, options);
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error().str(),
              first.db +
                  ": participant 'P01' has completed study 'quick' already (session 1): a new "
                  "session needs a new participant ID");
  }
  log.value().reset();
  EXPECT_THAT(db_rows(first.db, "SELECT COUNT(*) FROM sessions"), ElementsAre("1"));
}

TEST(ExperimenterScript, MistakesNameTheFileLineColumnAndKey) {
  const auto error = [](const std::string& yaml) {
    const Expected<ExperimenterScript> s = load_experimenter_script_string(yaml, "a.yaml");
    return s ? std::string("ok") : s.error().str();
  };
  EXPECT_EQ(error("actions:\n  - {condition: 1, trial: 1, t_s: 2, action: abrot}\n"),
            "a.yaml:2:46: unknown action 'abrot' (pause, abort, repeat, skip, note); did you "
            "mean 'abort'? (actions[0].action)");
  EXPECT_EQ(error("actions:\n  - {condition: 1, trial: 1, t_s: 2, action: pause}\n"),
            "a.yaml:2:5: missing required key 'duration_s' (actions[0].duration_s)");
  EXPECT_EQ(error("actions:\n  - {condition: 0, trial: 1, t_s: 2, action: abort}\n"),
            "a.yaml:2:17: expected a whole number >= 1 (actions[0].condition)");
  EXPECT_EQ(error("actions:\n  - {condition: 1, trial: 1, t_s: end, action: abort}\n"),
            "a.yaml:2:35: a trial that has ended cannot be aborted (t_s: end) (actions[0].t_s)");
  EXPECT_EQ(error("actions:\n  - {condition: 1, trial: 1, t_s: 2, action: abort, text: x}\n"),
            "a.yaml:2:59: only a note has a text (actions[0].text)");
  EXPECT_EQ(error("actions:\n  - {condition: 1, trail: 1, t_s: 2, action: abort}\n"),
            "a.yaml:2:20: unknown key 'trail'; did you mean 'trial'? (actions[0].trail)");
  EXPECT_EQ(error("actions:\n  - {condition: 1, trial: 1, t_s: 2, action: note, text: ok}\n"),
            "ok");
}

}  // namespace
}  // namespace scs::study
