#pragma once
// Runs a batch sweep's runs (core/batch/batch_spec.h), one after another on this thread,
// each through the study engine's headless runner (run_condition_trial: its own Session,
// robots and scenes shared read-only), into a batch database (core/batch/batch_db.h).
// A run that cannot run (the runner's error, an exception) is a row too: an aborted trial
// with the reason in its `error` event and metrics. Runs already done in the database, or
// in `done_in`, are skipped.
#include <functional>
#include <string>
#include <vector>

#include "core/batch/batch_spec.h"
#include "core/common/diagnostic.h"

namespace scs::batch {

struct BatchProgress {
  int total = 0;   // runs of this invocation (its shard, less what was done before)
  int done = 0;    // of them, finished (run or failed)
  int failed = 0;  // of the finished, could not run
  double elapsed_s = 0.0;
};

struct BatchRunOptions {
  Shard shard;
  std::vector<std::string> done_in;  // other databases of the spec whose done runs to skip
  // `--jobs` children: a run is taken by creating claims_dir/run-<index> first (O_EXCL);
  // one another child created is skipped, so the children share the runs as they go.
  std::string claims_dir;
  std::function<void(const BatchProgress&)> progress;  // after each run
  std::string app_version, git_commit, host;           // into each run's session row
};

struct BatchRunReport {
  int spec_runs = 0;     // in the whole spec
  int shard_runs = 0;    // in this shard
  int already_done = 0;  // of the shard's, skipped
  int ran = 0;           // run now (including failed)
  int failed = 0;        // of them, could not run
  int successes = 0;     // of them, task succeeded
  double wall_s = 0.0;
};

[[nodiscard]] Expected<BatchRunReport> run_batch(const BatchSpec& spec, const std::string& out_db,
                                                 const BatchRunOptions& options);

}  // namespace scs::batch
