// `scstudio batch`: sweeps of headless runs (`batch run`), merging shard databases
// (`batch merge`) and SLURM job arrays (`batch slurm`). The work is in core/batch/; this
// file parses and prints.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/batch/batch_jobs.h"
#include "core/batch/batch_merge.h"
#include "core/batch/batch_run.h"
#include "core/batch/batch_slurm.h"
#include "core/batch/batch_spec.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio batch run SPEC.yaml --out FILE [--shard I/N] [--jobs J] [--json]\n"
    "       scstudio batch merge OUT IN...\n"
    "       scstudio batch slurm SPEC.yaml --out DIR [--array-size N] [--partition P] [--submit]\n"
    "\n"
    "run    every run of the sweep SPEC (docs/batch.md) into the batch database FILE (a study\n"
    "       database: study summary, export, replay and the Results view read it). Runs\n"
    "       done in FILE already are skipped; a run that cannot run is a row with its reason.\n"
    "merge  the shard databases IN... of one spec into OUT (refused for different specs)\n"
    "slurm  a SLURM job array of the sweep and a merge job after it, in DIR\n";

constexpr const char* kRunUsage =
    "usage: scstudio batch run SPEC.yaml --out FILE [--shard I/N] [--jobs J] [--json]\n"
    "                          [--done-in DB]... [--no-progress]\n"
    "\n"
    "Runs the sweep SPEC (docs/batch.md) into the batch database FILE (created if absent).\n"
    "Each run is deterministic from its seed: any shard, order or machine gives the same rows.\n"
    "Runs done in FILE already are skipped, so the same command goes on after a stop.\n"
    "  --shard I/N    only the I-th of N disjoint parts (runs whose index % N == I); without\n"
    "                 it, SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when they are set\n"
    "  --jobs J       J processes on this machine, each taking the next run not yet taken\n"
    "                 into FILE.job-K-of-J.db, merged into FILE at the end\n"
    "  --done-in DB   skip the runs done in DB too (--jobs gives its children FILE)\n"
    "  --claims DIR   take a run only by creating DIR/run-<index> first (--jobs's children)\n"
    "  --no-progress  no progress output on stderr\n"
    "  --json         the report as one JSON object on stdout\n"
    "On a terminal a progress bar shows runs done, rate and ETA; elsewhere a line every 10 s.\n"
    "Exit code 0 when every run ran (some may have failed their task: see the rows), 1 when\n"
    "a run could not run or a job failed, 2 on bad input.\n";

constexpr const char* kMergeUsage =
    "usage: scstudio batch merge OUT IN...\n"
    "\n"
    "Merges the batch databases IN... (the shards of one spec) into OUT (created if absent).\n"
    "Databases of different specs (by the spec's SHA-256) are refused and nothing is merged.\n"
    "Runs are copied in the spec's order, so the merge of all shards has the rows of one\n"
    "unsharded run. A run OUT has done already is kept. Exit code 0 when every run of the\n"
    "spec is in OUT, 1 when some are missing, 2 on bad input.\n";

constexpr const char* kSlurmUsage =
    "usage: scstudio batch slurm SPEC.yaml --out DIR [--array-size N] [--partition P]\n"
    "                            [--submit] [--json]\n"
    "\n"
    "Writes a SLURM job array for the sweep SPEC into DIR: array.sbatch (task K of N runs\n"
    "shard K/N into DIR/shard-K.db), merge.sbatch (merges them into DIR/results.db),\n"
    "submit.sh (submits both, the merge after the array) and a copy of the spec.\n"
    "  --array-size N  tasks in the array (default: the runs, at most 16)\n"
    "  --partition P   the partition to run in (default: the cluster's)\n"
    "  --submit        submit them now with sbatch (SLURM_CONF and PATH as for sbatch)\n"
    "  --json          what was written (and the job ids) as JSON on stdout\n";

std::string host_name() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string();
}

std::string absolute(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("scstudio") : p.string();
}

// A bar with rate and ETA on a terminal (rewritten at most 5 times a second); elsewhere a
// plain line every 10 s and at the end.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}
  void show(const batch::BatchProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool last = p.done == p.total;
    const auto every = tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(10000);
    if (!last && shown_ && now - last_ < every) return;
    if (last && done_shown_ == p.done && shown_) return;
    last_ = now;
    shown_ = true;
    done_shown_ = p.done;
    const double rate = p.elapsed_s > 0.0 ? p.done / p.elapsed_s : 0.0;
    char eta[32] = "--";
    if (rate > 0.0) std::snprintf(eta, sizeof eta, "%.0f s", (p.total - p.done) / rate);
    char stats[160];
    std::snprintf(stats, sizeof stats, "%d/%d runs%s  %.2f runs/s  ETA %s", p.done, p.total,
                  p.failed > 0 ? (" (" + std::to_string(p.failed) + " failed)").c_str() : "", rate,
                  eta);
    if (!tty_) {
      std::fprintf(stderr, "batch: %s\n", stats);
      return;
    }
    constexpr int kWidth = 30;
    const int filled = p.total > 0 ? kWidth * p.done / p.total : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\033[K[%s] %s", bar.c_str(), stats);
    if (last) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_, tty_;
  bool shown_ = false;
  int done_shown_ = -1;
  std::chrono::steady_clock::time_point last_{};
};

nlohmann::json run_json(const batch::BatchSpec& spec, const std::string& out,
                        const batch::Shard& shard, const batch::BatchRunReport& r) {
  return {{"spec", spec.id},
          {"spec_sha256", spec.sha256},
          {"out", out},
          {"shard", shard.str()},
          {"spec_runs", r.spec_runs},
          {"shard_runs", r.shard_runs},
          {"already_done", r.already_done},
          {"ran", r.ran},
          {"failed", r.failed},
          {"successes", r.successes},
          {"wall_s", r.wall_s},
          {"runs_per_s", r.wall_s > 0.0 ? r.ran / r.wall_s : 0.0}};
}

void print_run(const batch::BatchSpec& spec, const std::string& out, const batch::Shard& shard,
               const batch::BatchRunReport& r) {
  std::printf(
      "batch %s (shard %s): %d of %d runs in this shard; %d done before, %d ran now "
      "(%d successful, %d could not run) in %.1f s (%.2f runs/s) -> %s\n",
      spec.id.c_str(), shard.str().c_str(), r.shard_runs, r.spec_runs, r.already_done, r.ran,
      r.successes, r.failed, r.wall_s, r.wall_s > 0.0 ? r.ran / r.wall_s : 0.0, out.c_str());
  if (spec.unfit_combinations > 0) {
    std::printf("(%d task x control combinations are not runs: the task is not the scheme's)\n",
                spec.unfit_combinations);
  }
}

// The shard: --shard, else SLURM's array task, else all of it.
Expected<batch::Shard> shard_of(const Args& args) {
  if (const auto s = args.value("--shard")) return batch::parse_shard(*s, "--shard");
  if (auto env = batch::shard_from_slurm_environment()) return *env;
  return batch::Shard{};
}

int cmd_batch_run(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "batch run",
                   .usage = kRunUsage,
                   .values = {"--out", "--shard", "--done-in", "--claims"},
                   .integers = {"--jobs"},
                   .switches = {"--no-progress"},
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected one SPEC",
                   .required = {{"--out", "FILE"}}});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const long long jobs = args.integer("--jobs", 1);
  const auto out = args.value("--out");
  if (jobs < 1 || jobs > 256) return cmd.usage_error("--jobs must lie in 1..256");
  const Expected<batch::Shard> shard = shard_of(args);
  if (!shard) return cmd.usage_error(shard.error().str());
  const std::string spec_path = args.positionals()[0];
  const Expected<batch::BatchSpec> spec = batch::load_batch_spec_file(spec_path);
  if (!spec) {
    std::cerr << spec.error().str() << "\n";
    return kExitBadInput;
  }
  ProgressBar bar(!args.has("--no-progress"));
  batch::BatchRunReport report;
  std::vector<std::string> failed_jobs;
  if (jobs > 1) {
    batch::JobsOptions o{self_executable(),
                         absolute(spec_path),
                         *out,
                         *shard,
                         static_cast<int>(jobs),
                         [&](const batch::BatchProgress& p) { bar.show(p); }};
    const Expected<batch::JobsReport> r = batch::run_batch_jobs(*spec, o);
    if (!r) return cmd.fail(r.error().str());
    report = r->runs;
    failed_jobs = r->failed_jobs;
  } else {
    batch::BatchRunOptions o;
    o.shard = *shard;
    o.done_in = args.values("--done-in");
    o.claims_dir = args.value("--claims").value_or("");
    o.progress = [&](const batch::BatchProgress& p) { bar.show(p); };
    o.host = host_name();
    o.app_version = SCS_VERSION;
    o.git_commit = SCS_GIT_COMMIT;
    const Expected<batch::BatchRunReport> r = batch::run_batch(*spec, *out, o);
    if (!r) return cmd.fail(r.error().str());
    report = *r;
  }
  if (args.json()) {
    nlohmann::json j = run_json(*spec, *out, *shard, report);
    j["jobs"] = jobs;
    j["failed_jobs"] = failed_jobs;
    std::cout << j.dump(2) << "\n";
  } else {
    print_run(*spec, *out, *shard, report);
  }
  for (const std::string& f : failed_jobs) {
    cmd.error() << f << "; its finished runs are merged, run the same "
                << "command again for the rest\n";
  }
  return report.failed > 0 || !failed_jobs.empty() ? kExitCheckFailed : kExitOk;
}

int cmd_batch_merge(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "batch merge",
                   .usage = kMergeUsage,
                   .json = true,
                   .min_positionals = 2,
                   .max_positionals = -1,
                   .positionals_message = "expected OUT and IN..."});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const std::vector<std::string> inputs(args.positionals().begin() + 1, args.positionals().end());
  const std::string& out = args.positionals()[0];
  const Expected<batch::MergeReport> r = batch::merge_batches(out, inputs);
  if (!r) return cmd.fail(r.error().str());
  if (args.json()) {
    std::cout << nlohmann::json{{"out", out},
                                {"spec_runs", r->spec_runs},
                                {"copied", r->copied},
                                {"already_done", r->already_done},
                                {"missing", r->missing}}
                     .dump(2)
              << "\n";
  } else {
    std::printf(
        "merged %zu databases into %s: %d runs copied, %d there before, %d of %d missing%s\n",
        inputs.size(), out.c_str(), r->copied, r->already_done, r->missing, r->spec_runs,
        r->missing > 0 ? (" (the first: " + r->first_missing + ")").c_str() : "");
  }
  return r->missing > 0 ? kExitCheckFailed : kExitOk;
}

int cmd_batch_slurm(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "batch slurm",
                   .usage = kSlurmUsage,
                   .values = {"--out", "--partition"},
                   .integers = {"--array-size"},
                   .switches = {"--submit"},
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected one SPEC",
                   .required = {{"--out", "DIR"}}});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const long long size = args.integer("--array-size", 0);
  const auto dir = args.value("--out");
  if (size < 0 || size > 100000) return cmd.usage_error("--array-size must lie in 1..100000");
  const Expected<batch::BatchSpec> spec = batch::load_batch_spec_file(args.positionals()[0]);
  if (!spec) {
    std::cerr << spec.error().str() << "\n";
    return kExitBadInput;
  }
  batch::SlurmOptions o{self_executable(), absolute(*dir), static_cast<int>(size),
                        args.value("--partition").value_or("")};
  const Expected<batch::SlurmFiles> files = batch::write_slurm_job(*spec, o);
  if (!files) return cmd.fail(files.error().str());
  nlohmann::json j{{"dir", files->dir},
                   {"array_size", files->array_size},
                   {"runs", spec->runs.size()},
                   {"array_script", files->array_script},
                   {"merge_script", files->merge_script},
                   {"submit_script", files->submit_script},
                   {"results_db", files->results_db}};
  if (!args.json()) {
    std::printf("wrote a %d-task array for %zu runs of '%s' to %s\n", files->array_size,
                spec->runs.size(), spec->id.c_str(), files->dir.c_str());
  }
  if (!args.has("--submit")) {
    if (args.json()) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf(
          "submit it on the cluster with: bash %s\n(or: sbatch %s, then sbatch "
          "--dependency=afterany:ARRAY_JOB_ID %s)\nresults: %s\n",
          files->submit_script.c_str(), files->array_script.c_str(), files->merge_script.c_str(),
          files->results_db.c_str());
    }
    return kExitOk;
  }
  const Expected<batch::SlurmSubmission> s = batch::submit_slurm_job(*files);
  if (!s) return cmd.fail(s.error().str(), kExitCheckFailed);
  if (args.json()) {
    j["array_job_id"] = s->array_job_id;
    j["merge_job_id"] = s->merge_job_id;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("submitted array job %s and merge job %s (after it); results: %s\n",
                s->array_job_id.c_str(), s->merge_job_id.c_str(), files->results_db.c_str());
  }
  return kExitOk;
}

}  // namespace

int cmd_batch(const std::vector<std::string>& args) {
  return dispatch_subcommand(
      "batch", kUsage,
      {{"run", cmd_batch_run}, {"merge", cmd_batch_merge}, {"slurm", cmd_batch_slurm}}, args);
}

}  // namespace scs::app
