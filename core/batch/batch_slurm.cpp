#include "core/batch/batch_slurm.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace scs::batch {
namespace {

namespace fs = std::filesystem;

// A word for bash: single-quoted.
std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool write_text(const std::string& path, const std::string& text, bool executable) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return false;
  return ::chmod(path.c_str(), executable ? 0755 : 0644) == 0;
}

// #SBATCH lines must come before the first command: `extra` holds the script's own.
std::string header(const BatchSpec& spec, const SlurmOptions& o, const std::string& name,
                   const std::string& log, const std::string& extra = "") {
  std::string h = "#!/bin/bash\n#SBATCH --job-name=" + name + "\n#SBATCH --ntasks=1\n" +
                  "#SBATCH --cpus-per-task=1\n#SBATCH --output=" + o.dir + "/logs/" + log + "\n";
  if (!o.partition.empty()) h += "#SBATCH --partition=" + o.partition + "\n";
  return h + extra + "# Batch spec '" + spec.id + "' (sha256 " + spec.sha256 +
         "), written by scstudio batch slurm.\nset -eu\n";
}

// `argv`'s stdout and stderr, and whether it exited 0.
struct Output {
  bool ok = false;
  std::string text;
};
Output capture(const std::vector<std::string>& argv) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipe_fd[1], STDOUT_FILENO);
    dup2(pipe_fd[1], STDERR_FILENO);
    close(pipe_fd[0]);
    close(pipe_fd[1]);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(pipe_fd[1]);
  Output out;
  char buf[4096];
  for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) > 0;) {
    out.text.append(buf, static_cast<std::size_t>(n));
  }
  close(pipe_fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  out.ok = pid > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return out;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

// `sbatch --parsable` prints "ID" or "ID;CLUSTER".
std::string job_id(const std::string& text) {
  std::string id = text.substr(0, text.find_first_of(";\n"));
  return std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; }) ? id : "";
}

}  // namespace

Expected<SlurmFiles> write_slurm_job(const BatchSpec& spec, const SlurmOptions& o) {
  const auto fail = [&](const std::string& m) { return Diagnostic{o.dir, 0, 0, m, ""}; };
  if (o.dir.find_first_of(" \t\n'\"\\") != std::string::npos) {
    return fail("the folder's path has a space or a quote, which #SBATCH lines cannot carry");
  }
  std::error_code ec;
  fs::create_directories(o.dir + "/logs", ec);
  if (ec) return fail("cannot create the folder: " + ec.message());
  SlurmFiles f;
  f.dir = o.dir;
  f.array_size = o.array_size > 0
                     ? o.array_size
                     : std::min<int>(16, std::max<int>(1, static_cast<int>(spec.runs.size())));
  f.spec = o.dir + "/spec.yaml";
  f.array_script = o.dir + "/array.sbatch";
  f.merge_script = o.dir + "/merge.sbatch";
  f.submit_script = o.dir + "/submit.sh";
  f.results_db = o.dir + "/results.db";
  for (int k = 0; k < f.array_size; ++k) {
    f.shard_dbs.push_back(o.dir + "/shard-" + std::to_string(k) + ".db");
  }
  const std::string array =
      header(spec, o, "scs-" + spec.id, "shard-%a.out",
             "#SBATCH --array=0-" + std::to_string(f.array_size - 1) + "\n") +
      "# Task K of the array runs shard K/N (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT).\n"
      "exec " +
      shell_word(o.executable) + " batch run " + shell_word(f.spec) + " --out " +
      shell_word(o.dir + "/shard-") + "\"$SLURM_ARRAY_TASK_ID\"" + shell_word(".db") +
      " --no-progress\n";
  std::string merge = header(spec, o, "scs-" + spec.id + "-merge", "merge.out") + "exec " +
                      shell_word(o.executable) + " batch merge " + shell_word(f.results_db);
  for (const std::string& db : f.shard_dbs) merge += " " + shell_word(db);
  merge += "\n";
  const std::string submit =
      "#!/bin/bash\n# Submits the array, and the merge job to run after it.\nset -eu\n"
      "cd \"$(dirname \"$0\")\"\n"
      "array=$(sbatch --parsable array.sbatch)\narray=${array%%;*}\n"
      "merge=$(sbatch --parsable --dependency=afterany:\"$array\" merge.sbatch)\n"
      "merge=${merge%%;*}\n"
      "echo \"array job $array (" +
      std::to_string(f.array_size) + " tasks), merge job $merge after it: results in " +
      f.results_db + "\"\n";
  // The copy of the spec finds its participant files beside it, as the original did.
  for (const auto& [entry, text] : spec.participant_files) {
    const fs::path p = entry;
    if (p.is_absolute()) continue;  // the cluster reads it where it is
    const bool outside =
        std::any_of(p.begin(), p.end(), [](const fs::path& part) { return part == ".."; });
    if (outside) {
      return fail("participant file '" + entry +
                  "' lies outside the spec's folder, where the job's copy of the spec would not "
                  "find it: give a path inside the folder or an absolute one");
    }
    fs::create_directories((fs::path(o.dir) / p).parent_path(), ec);
    if (!write_text((fs::path(o.dir) / p).string(), text, false)) {
      return fail("cannot write the participant file " + entry);
    }
  }
  if (!write_text(f.spec, spec.text, false) || !write_text(f.array_script, array, true) ||
      !write_text(f.merge_script, merge, true) || !write_text(f.submit_script, submit, true)) {
    return fail("cannot write the job scripts");
  }
  return f;
}

Expected<SlurmSubmission> submit_slurm_job(const SlurmFiles& f) {
  const auto fail = [&](const std::string& m) { return Diagnostic{f.dir, 0, 0, m, ""}; };
  if (!on_path("sbatch")) {
    return fail("sbatch is not on PATH (SLURM is not installed here): run " + f.submit_script +
                " on the cluster's login node");
  }
  SlurmSubmission s;
  const Output array = capture({"sbatch", "--parsable", f.array_script});
  s.array_job_id = job_id(array.text);
  if (!array.ok || s.array_job_id.empty()) return fail("sbatch refused the array: " + array.text);
  const Output merge =
      capture({"sbatch", "--parsable", "--dependency=afterany:" + s.array_job_id, f.merge_script});
  s.merge_job_id = job_id(merge.text);
  if (!merge.ok || s.merge_job_id.empty()) {
    return fail("sbatch took the array (job " + s.array_job_id +
                ") but refused the merge job: " + merge.text);
  }
  return s;
}

std::optional<Expected<Shard>> shard_from_slurm_environment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (id == nullptr) return std::nullopt;
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (count == nullptr) {
    return Expected<Shard>(Diagnostic{
        "", 0, 0, "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not: give --shard",
        ""});
  }
  // An array 1-4 numbers its tasks from 1: the shard is ID - MIN.
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const auto number = [](const char* t) {
    const std::string s(t);
    return !s.empty() && s.size() < 9 &&
                   std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })
               ? std::stoi(s)
               : -1;
  };
  const int index = number(id) - (min != nullptr ? number(min) : 0);
  Expected<Shard> s =
      parse_shard(std::to_string(index) + "/" + count,
                  "SLURM_ARRAY_TASK_ID (" + std::string(id) + ") and SLURM_ARRAY_TASK_COUNT");
  return s;
}

}  // namespace scs::batch
