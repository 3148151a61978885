#include "app/cli.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iostream>

namespace scs::app {
namespace {

bool contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

bool is_integer(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  (void)std::strtoll(text.c_str(), &end, 10);
  return end != text.c_str() && *end == '\0' && errno == 0;
}

bool is_help(const std::string& a) { return a == "--help" || a == "-h"; }

// "run, merge or slurm"
std::string alternatives(const std::vector<Subcommand>& subcommands) {
  std::string out;
  for (std::size_t i = 0; i < subcommands.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == subcommands.size() ? " or " : ", ") + subcommands[i].name;
  }
  return out;
}

}  // namespace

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

long long Args::integer(const std::string& flag, long long fallback) const {
  const auto v = value(flag);
  return v ? std::strtoll(v->c_str(), nullptr, 10) : fallback;
}

ParseResult parse_command_line(const CommandSpec& spec, const std::vector<std::string>& argv) {
  ParseResult r;
  const auto fail = [&r](std::string message) {
    if (r.error.empty()) r.error = std::move(message);  // the first problem is the one told
  };
  bool options_end = false;  // after "--" every argument is a positional
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (!options_end && is_help(a)) return {ParseResult::Kind::kHelp, "", {}};
    if (options_end || a.rfind("--", 0) != 0) {
      r.args.positionals_.push_back(a);
      continue;
    }
    if (a == "--") {
      options_end = true;
      continue;
    }
    std::optional<std::string> inline_value;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      inline_value = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    const bool integer = contains(spec.integers, a);
    if (contains(spec.switches, a) || (spec.json && a == "--json")) {
      if (inline_value) fail(a + " takes no value");
      r.args.switches_seen_.insert(a);
    } else if (integer || contains(spec.values, a)) {
      if (!inline_value && i + 1 < argv.size()) inline_value = argv[++i];
      if (!inline_value) {
        fail(a + " needs a value");
      } else if (integer && !is_integer(*inline_value)) {
        fail(a + " expects an integer, got '" + *inline_value + "'");
      } else {
        r.args.values_.emplace(a, *inline_value);
      }
    } else if (!spec.pass_unknown) {
      fail("unknown option '" + a + "'");
    }
  }
  const int n = static_cast<int>(r.args.positionals_.size());
  if (n < spec.min_positionals || (spec.max_positionals >= 0 && n > spec.max_positionals)) {
    if (!spec.positionals_message.empty()) {
      fail(spec.positionals_message);
    } else if (n < spec.min_positionals) {
      fail("expected " + std::to_string(spec.min_positionals) + " argument(s)");
    } else {
      fail("unexpected argument '" +
           r.args.positionals_[static_cast<std::size_t>(spec.max_positionals)] + "'");
    }
  }
  for (const auto& [flag, word] : spec.required) {
    if (!r.args.has(flag)) fail(flag + " " + word + " is required");
  }
  if (!r.error.empty()) r.kind = ParseResult::Kind::kError;
  return r;
}

namespace {
std::string prefix(const std::string& name) {
  return name.empty() ? "scstudio: " : "scstudio " + name + ": ";
}
}  // namespace

std::ostream& error_of(const std::string& name) { return std::cerr << prefix(name); }

std::optional<int> CommandLine::parse(const std::vector<std::string>& argv) {
  return parse(argv, std::cout, std::cerr);
}

std::optional<int> CommandLine::parse(const std::vector<std::string>& argv, std::ostream& out,
                                      std::ostream& err) {
  ParseResult r = parse_command_line(spec_, argv);
  switch (r.kind) {
    case ParseResult::Kind::kHelp:
      out << spec_.usage;
      return kExitOk;
    case ParseResult::Kind::kError:
      err << prefix(spec_.name) << r.error << "\n" << spec_.usage;
      return kExitBadInput;
    case ParseResult::Kind::kOk:
      break;
  }
  args_ = std::move(r.args);
  return std::nullopt;
}

int CommandLine::fail(const std::string& message, int exit_code) const {
  error() << message << "\n";
  return exit_code;
}

int CommandLine::usage_error(const std::string& message) const {
  error() << message << "\n" << spec_.usage;
  return kExitBadInput;
}

int dispatch_subcommand(const std::string& group, const std::string& usage,
                        const std::vector<Subcommand>& subcommands,
                        const std::vector<std::string>& argv, const std::string& noun) {
  const std::string first = argv.empty() ? "" : argv[0];
  if (is_help(first) || first == "help") {
    std::cout << usage;
    return kExitOk;
  }
  for (const Subcommand& s : subcommands) {
    if (s.name == first) return s.run({argv.begin() + 1, argv.end()});
  }
  const std::string problem =
      first.empty() ? "expected " + alternatives(subcommands)
      : first.rfind("-", 0) == 0
          ? "unknown option '" + first + "'"
          : "unknown " + noun + " '" + first + "' (expected " + alternatives(subcommands) + ")";
  error_of(group) << problem << "\n" << usage;
  return kExitBadInput;
}

}  // namespace scs::app
