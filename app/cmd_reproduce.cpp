// `scstudio reproduce`: the papers' experiments through the batch engine, into a report
// with tables and figures. The work is in core/batch/reproduce.h; this file parses and
// prints.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "core/batch/reproduce.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio reproduce [--quick] --out DIR [--jobs J] [--report-only] [--no-progress]\n"
    "\n"
    "Runs the experiments behind the papers' results as batch sweeps (docs/reproduction.md):\n"
    "the sct paper's Table II (automaton success per task and robot) and Table I (automaton\n"
    "against a synthetic expert, per phase), the arbitration paper's Figs. 5-7 and the\n"
    "adaptive DoF paper's mode switches and completion time. Writes DIR/report.md (each\n"
    "table next to the paper's numbers), DIR/figures/*.svg and *.png, and one batch database\n"
    "per sweep (DIR/<sweep>.db). Runs done in DIR already are skipped.\n"
    "  --quick        a few seeds of each experiment (CI), not the papers' trial counts\n"
    "  --jobs J       J processes on this machine (batch run --jobs)\n"
    "  --report-only  run nothing: the report from the runs DIR has (a run stopped early)\n"
    "  --no-progress  no progress line on stderr\n"
    "Exit code 0 when every run ran (some may fail their task: see the report), 1 when\n"
    "a run could not run, 2 on bad input.\n";

std::string host_name() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string();
}

std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("scstudio") : p.string();
}

}  // namespace

int cmd_reproduce(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "reproduce",
                   .usage = kUsage,
                   .values = {"--out"},
                   .integers = {"--jobs"},
                   .switches = {"--quick", "--report-only", "--no-progress"},
                   .required = {{"--out", "DIR"}}});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const long long jobs = args.integer("--jobs", 1);
  const auto out = args.value("--out");
  if (jobs < 1 || jobs > 256) return cmd.usage_error("--jobs must lie in 1..256");
  batch::ReproduceOptions o;
  o.out_dir = *out;
  o.quick = args.has("--quick");
  o.report_only = args.has("--report-only");
  o.jobs = static_cast<int>(jobs);
  o.executable = self_executable();
  o.app_version = SCS_VERSION;
  o.git_commit = SCS_GIT_COMMIT;
  o.host = host_name();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (!args.has("--no-progress")) {
    // One line per sweep, rewritten in place on a terminal; elsewhere at each sweep's end.
    auto last_line = std::make_shared<int>(0);  // elsewhere: the last sweep given its line
    o.progress = [tty, last_line](const std::string& id, int sweep, int sweeps,
                                  const batch::BatchProgress& p) {
      if (!tty && (p.done != p.total || sweep <= *last_line)) return;
      *last_line = sweep;
      std::fprintf(
          stderr, "%sreproduce: sweep %d/%d %s: %d/%d runs%s  %.0f s%s", tty ? "\r\033[K" : "",
          sweep, sweeps, id.c_str(), p.done, p.total,
          p.failed > 0 ? (" (" + std::to_string(p.failed) + " could not run)").c_str() : "",
          p.elapsed_s, tty && p.done != p.total ? "" : "\n");
    };
  }
  const Expected<batch::ReproduceReport> r = batch::reproduce(o);
  if (!r) return cmd.fail(r.error().str());
  int failed = 0;
  for (const batch::ReproduceSweep& s : r->sweeps) failed += s.failed;
  std::printf("reproduce%s: %zu sweeps in %.1f s (%d runs could not run) -> %s, %zu figures\n",
              o.quick ? " --quick" : "", r->sweeps.size(), r->wall_s, failed, r->report_md.c_str(),
              r->figures.size());
  return failed > 0 ? kExitCheckFailed : kExitOk;
}

}  // namespace scs::app
