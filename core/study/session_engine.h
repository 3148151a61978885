#pragma once
// A study session run headless: one participant through one protocol, with a scripted
// user as the synthetic participant (core/study/condition_trial.h). The order of the
// conditions comes from the counterbalancing design by the participant's number in the
// study; each condition runs its practice and then its measured trials, then its
// questionnaires; the end questionnaires close the session. Every trial goes into the
// study log with its samples (at the protocol's rate), events and metrics; questionnaire
// answers (from an answers file, else missing) item by item with their scores.
//
// The experimenter acts through a SessionControl (core/study/session_control.h: pause,
// abort, repeat, skip, note, start), from another thread or an ExperimenterScript; the
// engine takes the requests at tick boundaries and between trials.
//
// A TrialDriver (core/study/trial_driver.h) puts a person in the scripted user's place:
// the same plan, log, sink and actions, the trials driven live, the answers from the form.
//
// Resume: a session whose process died is found in the log (its running trial was marked
// interrupted when the log was opened); resuming runs every planned trial whose last
// attempt was interrupted or that never ran, the interrupted one again (its attempt stays
// in the log, marked interrupted); a trial the experimenter aborted or skipped stays so.
// A condition whose trials all ended but whose questionnaires were not given (the process
// died in between: the `questionnaires` event marks them given) gets them on resume.
// Each trial's seed depends only on (session seed, participant number, condition, trial
// index), so a trial run again (resumed or repeated) runs the same.
//
// A participant who has completed a session of the study is refused a new one.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/study/condition_trial.h"
#include "core/study/protocol.h"
#include "core/study/session_answers.h"
#include "core/study/session_control.h"
#include "core/study/study_log.h"
#include "core/study/trial_driver.h"

namespace scs::study {

struct SessionProgress {
  std::string participant_id;
  std::string condition_id;
  int condition_position = 1;  // k of n
  int conditions = 1;
  int trial_index = 1;  // i of m within the condition (practice included)
  int trials = 1;
  bool practice = false;
  double trial_time_s = 0.0;  // simulated, in the running trial
};

struct SessionOptions {
  std::string participant_id;
  std::string group;                                   // recorded with a new participant
  ParticipantModel user = builtin_participant(false);  // the synthetic participant
  std::uint64_t seed = 1;
  bool resume = false;
  std::optional<Answers> answers;
  SessionInfo info;  // app version, commit, host (participant and seed are set from above)
  std::function<void(const SessionProgress&)> progress;  // at trial starts and every 1 s sim
  SessionControl* control = nullptr;     // the experimenter's requests (another thread's)
  ExperimenterScript* script = nullptr;  // a scripted experimenter (headless)
  // A person drives the trials and answers the questionnaires (the GUI's); null: the
  // scripted user of `user` drives and `answers` answers.
  TrialDriver* driver = nullptr;
};

struct SessionTrial {
  TrialKey key;
  int attempt = 1;
  TrialStatus status = TrialStatus::kCompleted;
  bool success = false;
  std::string failure;
  double duration_s = 0.0;
  bool this_run = true;  // run by this call (false: completed before a resume)
};

struct SessionReport {
  std::int64_t session_id = 0;
  int participant_number = 0;
  bool resumed = false;
  std::vector<std::string> order;  // condition ids
  std::vector<SessionTrial> trials;
  int answers = 0;  // questionnaire items written
  int scores = 0;
  std::vector<ScriptedAction> actions_not_taken;  // of the script: their trial never got there
};

// The planned trials of participant `number`, in the session's order.
[[nodiscard]] std::vector<TrialKey> session_plan(const Protocol& p, int number);

// The seed of one planned trial.
[[nodiscard]] std::uint64_t trial_seed(std::uint64_t session_seed, int participant_number,
                                       const TrialKey& key);

[[nodiscard]] Expected<SessionReport> run_session(const Protocol& protocol, StudyLog& log,
                                                  const SessionOptions& options);

}  // namespace scs::study
