#pragma once
// `scstudio replay`: runs a logged trial again and compares its final state with the
// logged one, bit for bit. The synthetic participants produce commands, not device
// frames, so a trial is replayed from what determines it: the protocol stored in the
// database (verbatim), the condition, the synthetic user and the trial's seed (its
// `synthetic_user` event). Equal final-state texts mean equal bits: every double is
// written with max_digits10 (condition_trial.h's FinalState).
#include <string>

#include "core/common/diagnostic.h"
#include "core/study/study_log.h"

namespace scs::study {

struct ReplayResult {
  TrialKey key;
  std::int64_t trial_id = 0;
  std::string user;
  std::uint64_t seed = 0;
  std::string logged_final_state;
  std::string replayed_final_state;
  [[nodiscard]] bool match() const { return logged_final_state == replayed_final_state; }
};

// Trial `n` (1-based, in the session's order of completed trials) of the participant's
// last session in the study database at `db_path`.
[[nodiscard]] Expected<ReplayResult> replay_trial(const std::string& db_path,
                                                  const std::string& participant_id, int n);

}  // namespace scs::study
