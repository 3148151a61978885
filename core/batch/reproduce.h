#pragma once
// `scstudio reproduce`: the three papers' experiments as batch sweeps (docs/reproduction.md),
// run through the batch engine into one database each, then read back with the study
// readers (study summary, the Results view's query) into DIR/report.md — every table next
// to the paper's numbers — and its figures (SVG and PNG):
// - sct paper Table II: the automaton's success per task and robot (sct_trial runs, which
//   are `scstudio trials` row for row);
// - sct paper Table I: the automaton against the synthetic expert, per phase;
// - arbitration paper Figs. 5-7: completion time, steps, intervention per method and group;
// - adaptive DoF paper: mode switches and completion time, classic against adaptive.
// `quick` runs a few seeds of each (CI); the full run the papers' trial counts. A run done
// in DIR already is skipped, so the same command goes on after a stop.
#include <functional>
#include <string>
#include <vector>

#include "core/batch/batch_run.h"
#include "core/common/diagnostic.h"

namespace scs::batch {

struct ReproduceSpec {
  std::string id;    // the database's name: DIR/<id>.db
  std::string yaml;  // the batch spec, written to DIR/specs/<id>.yaml
};
// The sweeps, in the order they run.
[[nodiscard]] std::vector<ReproduceSpec> reproduce_specs(bool quick);

struct ReproduceOptions {
  std::string out_dir;
  bool quick = false;
  // Only the report, from the databases DIR has (runs there are the tables' n): for a
  // run stopped before its end.
  bool report_only = false;
  int jobs = 1;            // > 1: `batch run --jobs` children of `executable`
  std::string executable;  // scstudio itself (/proc/self/exe)
  // After each run: the sweep's id, its number (1-based) of `sweeps`, its progress.
  std::function<void(const std::string& id, int sweep, int sweeps, const BatchProgress&)> progress;
  std::string app_version, git_commit, host;
};

struct ReproduceSweep {
  std::string id, db;
  int runs = 0;    // in the spec
  int ran = 0;     // now (the others were done before)
  int failed = 0;  // of them, could not run
  double wall_s = 0.0;
};

struct ReproduceReport {
  std::string report_md;             // DIR/report.md
  std::vector<std::string> figures;  // DIR/figures/<name>.svg and .png, the stems
  std::vector<ReproduceSweep> sweeps;
  double wall_s = 0.0;
};

[[nodiscard]] Expected<ReproduceReport> reproduce(const ReproduceOptions& options);

}  // namespace scs::batch
