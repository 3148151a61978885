// `scstudio export`: a study database as tidy CSV files with a Frictionless Data package
// (core/study/study_export.h does the work).
#include <iostream>

#include "app/commands.h"
#include "core/study/study_export.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio export FILE --out DIR [--no-notes]\n"
    "\n"
    "Writes the study database FILE as tidy CSV files into DIR (created if needed), one per\n"
    "kind of observation (participants, sessions, trials, events, samples, trial metrics,\n"
    "questionnaire items and scores, notes), long format, snake_case columns with units in\n"
    "their names, and datapackage.json describing every column (docs/study-data.md).\n"
    "  --no-notes  leave the experimenter's free-text notes out (a data set for sharing)\n"
    "Prints one line per file written. Exit code 0 on success, 2 on bad input.\n";

}  // namespace

int cmd_export(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "export",
                   .usage = kUsage,
                   .values = {"--out"},
                   .switches = {"--no-notes"},
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected one study database FILE",
                   .required = {{"--out", "DIR"}}});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  study::ExportOptions options;
  options.notes = !args.has("--no-notes");
  const std::string out = *args.value("--out");
  const Expected<study::ExportSummary> r = study::export_study(args.positionals()[0], out, options);
  if (!r) return cmd.fail(r.error().str());
  for (const std::string& f : r->files) std::cout << out << "/" << f << "\n";
  std::cout << r->rows << " rows in " << r->files.size() << " files\n";
  return kExitOk;
}

}  // namespace scs::app
