#pragma once
// The one command-line parser of every subcommand. A subcommand declares its name, usage
// text, flags and positionals (CommandSpec); the parser alone prints --help (stdout, exit
// 0) and the errors of a bad command line ("scstudio NAME: message" and the usage on
// stderr, exit 2), and gives the "scstudio NAME: " prefix of every later error.
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace scs::app {

constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;

struct CommandSpec {
  std::string name{};   // "batch run": messages start "scstudio batch run: " ("": "scstudio: ")
  std::string usage{};  // what --help prints; a bad command line prints it after the message
  std::vector<std::string> values{};    // flags with a value (--flag V or --flag=V), repeatable
  std::vector<std::string> integers{};  // flags whose value must be an integer (also values)
  std::vector<std::string> switches{};  // flags without a value
  bool json = false;                    // the --json switch: machine-readable output
  int min_positionals = 0;
  int max_positionals = 0;  // -1: any number
  // The message for a wrong positional count; default: "unexpected argument 'X'".
  std::string positionals_message{};
  // Flags that must be given, with the word of their value: {"--out", "DIR"} gives
  // "--out DIR is required".
  std::vector<std::pair<std::string, std::string>> required{};
  // Unknown options are left alone instead of refused (the window's: Qt reads its own).
  bool pass_unknown = false;
};

struct ParseResult;

// A parsed command line; every flag in it was declared, every integer flag is an integer.
class Args {
 public:
  [[nodiscard]] bool has(const std::string& flag) const;
  [[nodiscard]] std::optional<std::string> value(const std::string& flag) const;  // last given
  [[nodiscard]] std::vector<std::string> values(const std::string& flag) const;   // all given
  [[nodiscard]] const std::vector<std::string>& positionals() const { return positionals_; }
  // An integer flag's (last) value, else `fallback`.
  [[nodiscard]] long long integer(const std::string& flag, long long fallback) const;
  [[nodiscard]] bool json() const { return has("--json"); }

 private:
  friend ParseResult parse_command_line(const CommandSpec&, const std::vector<std::string>&);
  std::multimap<std::string, std::string> values_;
  std::set<std::string> switches_seen_;
  std::vector<std::string> positionals_;
};

struct ParseResult {
  enum class Kind { kOk, kHelp, kError } kind = Kind::kOk;
  std::string error;  // kError: the message, without the "scstudio NAME: " prefix
  Args args;          // kOk
};

// No output: what the command line asks for. --help (or -h) anywhere wins over errors.
[[nodiscard]] ParseResult parse_command_line(const CommandSpec& spec,
                                             const std::vector<std::string>& argv);

// "scstudio NAME: " ("scstudio: " for no name) on std::cerr, for a message that follows.
std::ostream& error_of(const std::string& name);

// A subcommand's command line, parsed and answered as the spec says.
class CommandLine {
 public:
  explicit CommandLine(CommandSpec spec) : spec_(std::move(spec)) {}

  // Parses argv. Returns the exit code when the command is done already (--help printed
  // to `out`: 0; a bad command line printed to `err`: 2), else nullopt and args() is set.
  [[nodiscard]] std::optional<int> parse(const std::vector<std::string>& argv);
  [[nodiscard]] std::optional<int> parse(const std::vector<std::string>& argv, std::ostream& out,
                                         std::ostream& err);
  [[nodiscard]] const Args& args() const { return args_; }
  [[nodiscard]] const std::string& name() const { return spec_.name; }
  [[nodiscard]] const std::string& usage() const { return spec_.usage; }

  // "scstudio NAME: " on std::cerr.
  [[nodiscard]] std::ostream& error() const { return error_of(spec_.name); }
  // "scstudio NAME: message" on std::cerr; returns `exit_code`.
  int fail(const std::string& message, int exit_code = kExitBadInput) const;
  // The same followed by the usage, as for a bad command line; returns 2.
  int usage_error(const std::string& message) const;

 private:
  CommandSpec spec_;
  Args args_;
};

// A command with subcommands ("batch run", "batch merge"): `GROUP --help` prints the
// group's usage; no subcommand, an unknown one or an option before it is a bad command line.
struct Subcommand {
  std::string name;
  std::function<int(const std::vector<std::string>&)> run;
};
int dispatch_subcommand(const std::string& group, const std::string& usage,
                        const std::vector<Subcommand>& subcommands,
                        const std::vector<std::string>& argv,
                        const std::string& noun = "subcommand");

}  // namespace scs::app
