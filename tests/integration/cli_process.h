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

// Runs SCSTUDIO_BINARY with `args` (no shell), waiting at most `timeout_s`.
ProcessResult run_scstudio(const std::vector<std::string>& args, int timeout_s = 120);

}  // namespace scs::test
