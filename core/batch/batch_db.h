#pragma once
// A batch database: a study database (core/study/study_log.h, docs/study-data.md) whose
// protocol is the spec's (BatchSpec::protocol_yaml), with the spec itself in the study
// table (`batch_spec_yaml`, `batch_spec_sha256`). One run is one participant with one
// session and one trial: participant id = the run's key, group = its user preset, session
// seed = its seed. A run is done when its last session ended completed (the runner
// finished, successful or not) or aborted (the runner could not run it; the reason is its
// `error` event and metrics); a run whose process died is interrupted and runs again.
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/batch/batch_spec.h"
#include "core/common/diagnostic.h"
#include "core/study/study_log.h"

namespace scs::batch {

// Opens (creating) the batch database at `path` for `spec`; refuses a study database, or a
// batch database of another spec, with a message naming both.
[[nodiscard]] Expected<std::unique_ptr<study::StudyLog>> open_batch_log(const std::string& path,
                                                                        const BatchSpec& spec);

struct BatchDbInfo {
  std::string spec_id;
  std::string spec_sha256;
  std::string spec_yaml;
  ParticipantFiles participant_files;  // the spec's participant files, as they were
};
// What a batch database says about its spec (read-only). Errors: "PATH: no such batch
// database", "PATH: not a batch database (...)".
[[nodiscard]] Expected<BatchDbInfo> batch_db_info(const std::string& path);

// The runs (participant ids) that are done in the database at `path`; none when it does
// not exist. Read-only.
[[nodiscard]] std::set<std::string> done_runs(const std::string& path);

// One run as a batch database holds it, everything but wall-clock times and row ids: what
// two databases of the same spec must agree on, run by run.
struct RunRecord {
  std::string participant_id;
  std::string group;
  std::string seed;
  std::string session_status;
  std::vector<std::string> trial;    // condition, status, duration, success, metrics, ...
  std::vector<std::string> events;   // "t_s kind detail", in order
  std::vector<std::string> samples;  // one text row per sample, in order
  bool operator==(const RunRecord&) const = default;
};
// Every run of the database, in participant order (read-only).
[[nodiscard]] Expected<std::vector<RunRecord>> read_run_records(const std::string& path);

}  // namespace scs::batch
