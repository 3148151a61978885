#include "app/args.h"

#include <cerrno>
#include <cstdlib>

namespace scs::app {

Args::Args(std::vector<std::string> argv, std::set<std::string> with_value,
           std::set<std::string> switches) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positionals_.push_back(a);
      continue;
    }
    std::optional<std::string> inline_value;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      inline_value = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    if (switches.count(a)) {
      if (inline_value) {
        error_ = a + " takes no value";
        return;
      }
      switches_seen_.insert(a);
    } else if (with_value.count(a)) {
      if (inline_value) {
        values_.emplace(a, *inline_value);
      } else if (i + 1 < argv.size()) {
        values_.emplace(a, argv[++i]);
      } else {
        error_ = a + " needs a value";
        return;
      }
    } else {
      error_ = "unknown option " + a;
      return;
    }
  }
}

bool Args::has(const std::string& flag) const {
  return switches_seen_.count(flag) || values_.count(flag);
}

std::optional<std::string> Args::value(const std::string& flag) const {
  auto [b, e] = values_.equal_range(flag);
  if (b == e) return std::nullopt;
  return std::prev(e)->second;
}

std::vector<std::string> Args::values(const std::string& flag) const {
  std::vector<std::string> out;
  auto [b, e] = values_.equal_range(flag);
  for (auto it = b; it != e; ++it) out.push_back(it->second);
  return out;
}

long long Args::integer(const std::string& flag, long long fallback) {
  const auto v = value(flag);
  if (!v) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v->c_str(), &end, 10);
  if (end == v->c_str() || *end != '\0' || errno != 0) {
    error_ = flag + " expects an integer, got '" + *v + "'";
    return fallback;
  }
  return n;
}

}  // namespace scs::app
