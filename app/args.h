#pragma once
// A small command-line parser for the subcommands: flags with values, repeatable
// flags, switches and positionals. Unknown flags are errors (exit code 2).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace scs::app {

class Args {
 public:
  // `with_value` flags take the next argument (or --flag=value); `switches` take none.
  Args(std::vector<std::string> argv, std::set<std::string> with_value,
       std::set<std::string> switches);

  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] bool has(const std::string& flag) const;
  [[nodiscard]] std::optional<std::string> value(const std::string& flag) const;  // last given
  [[nodiscard]] std::vector<std::string> values(const std::string& flag) const;   // all given
  [[nodiscard]] const std::vector<std::string>& positionals() const { return positionals_; }
  // Parses an integer flag; sets error() on a bad value.
  [[nodiscard]] long long integer(const std::string& flag, long long fallback);

 private:
  std::multimap<std::string, std::string> values_;
  std::set<std::string> switches_seen_;
  std::vector<std::string> positionals_;
  std::string error_;
};

}  // namespace scs::app
