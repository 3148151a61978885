#pragma once
// `scstudio study summary`: per condition, the measured trials' completion time (median
// and IQR), success rate, each method metric and each questionnaire score, read from a
// study database (or a batch database with the same schema).
#include <map>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs::study {

// Median and interquartile range of a sample (linear interpolation between order
// statistics, as R's default quantile type 7 and numpy's default).
struct Spread {
  int n = 0;
  double median = 0.0;
  double q1 = 0.0;
  double q3 = 0.0;
  [[nodiscard]] double iqr() const { return q3 - q1; }
};
[[nodiscard]] Spread spread_of(std::vector<double> values);

struct ConditionSummary {
  std::string condition_id;
  int participants = 0;
  int trials = 0;                         // measured trial runs (practice excluded), any status
  int completed = 0;                      // of them, completed
  int successes = 0;                      // of the completed, successful
  Spread duration_s;                      // of the completed trials
  std::map<std::string, Spread> metrics;  // numeric metrics of the completed trials
  std::map<std::string, Spread> scores;   // "questionnaire.scale" -> spread over sessions
  [[nodiscard]] double success_rate() const {
    return completed > 0 ? static_cast<double>(successes) / completed : 0.0;
  }
};

struct StudySummary {
  std::string protocol_id;
  int participants = 0;
  int sessions = 0;
  std::vector<ConditionSummary> conditions;  // in the order they first appear
};

[[nodiscard]] Expected<StudySummary> summarize_study(const std::string& db_path);

}  // namespace scs::study
