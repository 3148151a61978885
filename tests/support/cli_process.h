#pragma once
// Runs the scstudio binary as a user would and captures what it prints.
#include <string>
#include <vector>

namespace scs::test {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// SCS_TEST_TIMEOUT_SCALE (default 1): one factor on every child's time limit, for slow
// builds (tools/dev.sh sanitize sets it).
[[nodiscard]] double child_timeout_scale();

// Runs SCSTUDIO_BINARY with `args` (no shell), waiting at most `timeout_s` times
// child_timeout_scale(), then kills it (exit code 137).
ProcessResult run_scstudio(const std::vector<std::string>& args, int timeout_s = 120);

}  // namespace scs::test
