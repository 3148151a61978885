#pragma once
// Tidy CSV export of a study database (docs/study-data.md): one file per kind of
// observation, long format, snake_case columns with units in their names, and a
// Frictionless Data `datapackage.json` that describes every column (type, unit, meaning),
// so pandas and R read the files without guessing.
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs::study {

struct ExportOptions {
  bool notes = true;  // false: leave the experimenter's free-text notes out (for sharing)
};

struct ExportSummary {
  std::vector<std::string> files;  // written, relative to the output folder
  long long rows = 0;              // data rows over all files
};

// Reads the study database at `db_path` (read-only) and writes the files into `out_dir`
// (created if needed).
[[nodiscard]] Expected<ExportSummary> export_study(const std::string& db_path,
                                                   const std::string& out_dir,
                                                   const ExportOptions& options = {});

// RFC 4180 quoting: a field with a comma, quote or line break is quoted, quotes doubled.
[[nodiscard]] std::string csv_field(const std::string& value);

}  // namespace scs::study
