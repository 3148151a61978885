#pragma once
// `batch run --jobs J`: J child processes of scstudio itself on this machine, each into its
// own database (OUT.job-K-of-J.db), merged into OUT when all have ended. The children walk
// the caller's shard alike and each takes the next run none has claimed yet (a file per
// run in OUT.claims/, created O_EXCL), so the cores stay busy however long the runs are. Each child
// skips what OUT already has done. The parent watches the children's databases (read-only) for its
// progress bar.
#include <functional>
#include <string>
#include <vector>

#include "core/batch/batch_merge.h"
#include "core/batch/batch_run.h"
#include "core/batch/batch_spec.h"
#include "core/common/diagnostic.h"

namespace scs::batch {

struct JobsOptions {
  std::string executable;  // scstudio (/proc/self/exe)
  std::string spec_path;
  std::string out_db;
  Shard shard;  // the caller's part; child k of J runs shard (I + N k) / (N J)
  int jobs = 2;
  std::function<void(const BatchProgress&)> progress;  // a few times a second
};

struct JobsReport {
  BatchRunReport runs;  // summed over the children (what they ran, not what they skipped)
  MergeReport merge;
  std::vector<std::string> failed_jobs;  // "job 2 (shard 1/2): exit status 3"
};

// The child's shard: the k-th of J parts of `parent`.
[[nodiscard]] Shard child_shard(const Shard& parent, int k, int jobs);

[[nodiscard]] Expected<JobsReport> run_batch_jobs(const BatchSpec& spec,
                                                  const JobsOptions& options);

}  // namespace scs::batch
