// `scstudio replay`: runs a logged trial again and compares the final state bit for bit
// (core/study/trial_replay.h does the work).
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/study/trial_replay.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio replay FILE --participant ID --trial N [--json]\n"
    "\n"
    "Runs trial N (1-based, the participant's completed trials in the session's order) of\n"
    "the participant's last session in the study database FILE again, from the protocol\n"
    "stored in FILE and the trial's input recording (the only user input), and compares\n"
    "the final state (joints, hand, objects) with the logged one bit for bit.\n"
    "Exit code 0 when they match, 1 when not, 2 on bad input.\n"
    "  --json  {\"trial_id\", \"condition_id\", \"trial_index\", \"match\", ...} on stdout\n";

}  // namespace

int cmd_replay(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "replay",
                   .usage = kUsage,
                   .values = {"--participant"},
                   .integers = {"--trial"},
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected one study database FILE",
                   .required = {{"--participant", "ID"}}});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const long long n = args.integer("--trial", 0);
  if (n < 1) return cmd.usage_error("--trial N (from 1) is required");
  const Expected<study::ReplayResult> r =
      study::replay_trial(args.positionals()[0], *args.value("--participant"), static_cast<int>(n));
  if (!r) return cmd.fail(r.error().str());
  if (args.json()) {
    std::cout
        << nlohmann::json{{"trial_id", r->trial_id},
                          {"condition_id", r->key.condition_id},
                          {"condition_position", r->key.condition_position},
                          {"trial_index", r->key.trial_index},
                          {"user", r->user},
                          {"seed", r->seed},
                          {"recorded_ticks", r->recorded_ticks},
                          {"recording_bytes", r->recording_bytes},
                          {"match", r->match()},
                          {"logged_final_state", nlohmann::json::parse(r->logged_final_state)},
                          {"replayed_final_state", nlohmann::json::parse(r->replayed_final_state)}}
               .dump(2)
        << "\n";
  } else {
    std::cout << "trial " << n << " (" << r->key.condition_id << " trial " << r->key.trial_index
              << ", " << r->recorded_ticks << " recorded ticks, " << r->recording_bytes
              << " bytes): final state "
              << (r->match() ? "matches the log bit for bit" : "differs from the log") << "\n";
    if (!r->match()) {
      std::cout << "logged:   " << r->logged_final_state
                << "\nreplayed: " << r->replayed_final_state << "\n";
    }
  }
  return r->match() ? kExitOk : kExitCheckFailed;
}

}  // namespace scs::app
