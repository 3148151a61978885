#include "core/batch/batch_jobs.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/batch/batch_db.h"

namespace scs::batch {
namespace {

struct Child {
  Shard shard;
  std::string db, report;
  pid_t pid = -1;
  int status = 0;
  bool running = false;
  int done_before = 0;  // runs its database had done when it started
};

// Starts `argv` with stdout into `stdout_path`; -1 when it cannot.
pid_t spawn(const std::vector<std::string>& argv, const std::string& stdout_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    close(fd);
  }
  execv(args[0], args.data());
  _exit(127);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The child's `--json` report into the sum.
void add_report(const std::string& path, BatchRunReport& sum) {
  const nlohmann::json j = nlohmann::json::parse(read_text(path), nullptr, false);
  if (!j.is_object()) return;
  sum.ran += j.value("ran", 0);
  sum.failed += j.value("failed", 0);
  sum.successes += j.value("successes", 0);
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "ended abnormally";
}

// The runs done in `db` that OUT did not have done at the start.
int new_done(const std::string& db, const std::set<std::string>& out_done) {
  int n = 0;
  for (const std::string& id : done_runs(db)) n += out_done.count(id) == 0 ? 1 : 0;
  return n;
}

}  // namespace

Shard child_shard(const Shard& parent, int k, int jobs) {
  return {parent.index + parent.count * k, parent.count * jobs};
}

Expected<JobsReport> run_batch_jobs(const BatchSpec& spec, const JobsOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  // OUT first: it must be of this spec, and what it has done the children skip.
  {
    Expected<std::unique_ptr<study::StudyLog>> log = open_batch_log(o.out_db, spec);
    if (!log) return log.error();
  }
  const std::set<std::string> out_done = done_runs(o.out_db);
  BatchProgress progress;
  JobsReport report;
  report.runs.spec_runs = static_cast<int>(spec.runs.size());
  for (const BatchRun& r : spec.runs) {
    if (!o.shard.has(r.index)) continue;
    ++report.runs.shard_runs;
    if (out_done.count(r.participant_id) != 0) ++report.runs.already_done;
  }
  // Every child walks the whole shard and takes the next run no other child has claimed:
  // runs differ in length (a fixed split of 12 pour runs left one core idle for 3 of 24 s).
  const std::string claims = o.out_db + ".claims";
  std::error_code claims_ec;
  std::filesystem::remove_all(claims, claims_ec);  // a killed run's stale claims
  std::filesystem::create_directories(claims, claims_ec);
  if (claims_ec) {
    return Diagnostic{claims, 0, 0, "cannot create the jobs' claims folder: " + claims_ec.message(),
                      ""};
  }
  std::vector<Child> children(static_cast<std::size_t>(o.jobs));
  for (int k = 0; k < o.jobs; ++k) {
    Child& c = children[static_cast<std::size_t>(k)];
    c.shard = o.shard;
    const std::string stem =
        o.out_db + ".job-" + std::to_string(k + 1) + "-of-" + std::to_string(o.jobs);
    c.db = stem + ".db";
    c.report = stem + ".json";
    c.done_before = new_done(c.db, out_done);
    c.pid =
        spawn({o.executable, "batch", "run", o.spec_path, "--out", c.db, "--shard", c.shard.str(),
               "--done-in", o.out_db, "--claims", claims, "--no-progress", "--json"},
              c.report);
    if (c.pid < 0)
      return Diagnostic{o.out_db, 0, 0, "cannot start job " + std::to_string(k + 1), ""};
    c.running = true;
  }
  progress.total = report.runs.shard_runs - report.runs.already_done;
  for (bool any = true; any;) {
    any = false;
    progress.done = 0;
    for (Child& c : children) {
      if (c.running && waitpid(c.pid, &c.status, WNOHANG) == c.pid) c.running = false;
      any = any || c.running;
      progress.done += new_done(c.db, out_done) - c.done_before;
    }
    progress.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.progress) o.progress(progress);
    if (any) std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < children.size(); ++k) {
    const Child& c = children[k];
    // Exit status 1: every run ran, some could not (their rows say why).
    if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) <= 1)) {
      report.failed_jobs.push_back("job " + std::to_string(k + 1) + " (shard " + c.shard.str() +
                                   "): " + describe_exit(c.status));
    }
    add_report(c.report, report.runs);
    std::error_code ec;
    if (std::filesystem::exists(c.db, ec)) parts.push_back(c.db);
  }
  if (!parts.empty()) {
    Expected<MergeReport> merged = merge_batches(o.out_db, parts);
    if (!merged) return merged.error();
    report.merge = *merged;
  }
  std::error_code ec_claims;
  std::filesystem::remove_all(claims, ec_claims);
  // The parts are kept when a job failed (its runs are in OUT; the next run goes on).
  for (const Child& c : children) {
    std::error_code ec;
    std::filesystem::remove(c.report, ec);
    if (!report.failed_jobs.empty()) continue;
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(c.db + suffix, ec);
  }
  report.runs.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace scs::batch
