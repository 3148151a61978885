#pragma once
// A batch sweep spec (docs/batch.md): the axes of an experiment — robots, tasks, control
// schemes with their settings, synthetic participants (presets or participant model files,
// docs/synthetic-participants.md), seeds — and what to record. Every
// combination of them is one run of the study engine's headless runner
// (run_condition_trial). Read as strictly as the study protocols: every mistake is
// `file:line:col: message (key.path)`, with a did-you-mean for names close to a known one.
//
// A run is identified by its condition (robot.task.control), its user and its seed, and is
// deterministic from them: it runs the same in any shard, order or process.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/study/condition_trial.h"
#include "core/study/participant_model.h"
#include "core/study/protocol.h"

namespace scs::batch {

struct RecordSpec {
  double samples_hz = 0.0;      // 0: no tick samples
  bool events = true;           // grasps, state transitions, mode switches, ...
  bool input_recording = true;  // what the scripted user did (a replay's input)
};

struct BatchRun {
  int index = 0;      // position in the spec's expansion (shards take index % N)
  int condition = 0;  // into BatchSpec::conditions
  int user = 0;       // into BatchSpec::users
  std::uint64_t seed = 1;
  std::string participant_id;  // "<condition>/<user>/seed-<seed>": the run's key
};

using ParticipantFiles = std::vector<std::pair<std::string, std::string>>;

struct BatchSpec {
  std::string id;
  std::string title;
  std::string source;  // the file name diagnostics carry
  std::string text;    // the file verbatim
  std::string sha256;  // of text: a batch database and its shards carry it
  RecordSpec record;
  // One per robot x task x control that fits (a task is run by its schemes' runners only),
  // in the spec's order: robots, then tasks, then controls.
  std::vector<study::Condition> conditions;
  // The participant models of `users:`, in the spec's order (names unique).
  std::vector<study::ParticipantModel> users;
  // The participant files among them, in order: (the entry as the spec has it, the file's
  // text). Part of the spec's hash, and stored with it in a batch database.
  ParticipantFiles participant_files;
  std::vector<BatchRun> runs;  // conditions x users x seeds
  int unfit_combinations = 0;  // task x control pairs that are not runs
  // A protocol with one condition per entry of `conditions`: the study log stores it, so
  // `study summary`, `export`, `replay` and the Results view read a batch database as a
  // study's.
  std::string protocol_yaml;
};

// Participant files are read relative to source_name's folder, or, with `stored`, taken
// from it (a spec read back from a batch database: its files as they were).
[[nodiscard]] Expected<BatchSpec> load_batch_spec_string(const std::string& yaml,
                                                         const std::string& source_name,
                                                         const ParticipantFiles* stored = nullptr);
// participant_files as JSON and back (a batch database's `batch_participants_json`).
[[nodiscard]] std::string participant_files_json(const ParticipantFiles& files);
[[nodiscard]] ParticipantFiles participant_files_from_json(const std::string& json);
[[nodiscard]] Expected<BatchSpec> load_batch_spec_file(const std::string& path);

// The I-th of N disjoint parts of a sweep: the runs whose index % N == I.
struct Shard {
  int index = 0;
  int count = 1;
  [[nodiscard]] bool has(int run_index) const { return run_index % count == index; }
  [[nodiscard]] std::string str() const;  // "I/N"
};
// "I/N" with 0 <= I < N; `what` names the source in the message (--shard, SLURM_...).
[[nodiscard]] Expected<Shard> parse_shard(const std::string& text, const std::string& what);

}  // namespace scs::batch
