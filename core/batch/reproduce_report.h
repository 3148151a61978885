#pragma once
// The reproduction's report (core/batch/reproduce.h): reads the sweeps' databases with the
// study readers and writes DIR/report.md, each table next to the paper's numbers, and the
// figures into DIR/figures/. Returns the figures' stems.
#include <string>
#include <vector>

#include "core/batch/reproduce.h"
#include "core/common/diagnostic.h"

namespace scs::batch {

[[nodiscard]] Expected<std::vector<std::string>> write_reproduction_report(
    const ReproduceOptions& options, const ReproduceReport& runs);

// Two-sided p of the Mann-Whitney U test (normal approximation with tie correction and
// continuity correction), as the sct paper's Table I compares automaton and expert.
[[nodiscard]] double mann_whitney_p(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace scs::batch
