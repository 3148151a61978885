// `scstudio validate`: checks Shared Control Template files and study protocols the way
// their loaders read them, printing every error of every file.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "core/sct/sct_yaml.h"
#include "core/study/protocol.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio validate FILE.yaml|NAME... [--json]\n"
    "\n"
    "Checks Shared Control Template files (docs/sct-yaml.md): YAML syntax, keys, units,\n"
    "frame references, transitions, and that the goal state is reachable from the initial\n"
    "state. A NAME that is not a file is a shipped template (templates/NAME.yaml), else a\n"
    "shipped study protocol (studies/NAME.yaml).\n"
    "A file whose top-level keys have `conditions` (and no `states`) is a study protocol\n"
    "(docs/study-protocol.md), checked by the protocol loader: keys, robots, scenes,\n"
    "templates, objects, questionnaires.\n"
    "Prints every error as `file:line:col: message (key path)` on stderr and, for each\n"
    "valid file, `FILE: ok (N states, goal G reachable in K transitions)` or\n"
    "`FILE: ok (protocol ID: N conditions, DESIGN, ORDER order, T trials + P practice per\n"
    "condition)` on stdout.\n"
    "Exit code 0 if every file is valid, 2 if any is not.\n"
    "  --json  machine-readable output on stdout:\n"
    "          [{\"file\", \"kind\", \"ok\", \"errors\": [{\"line\", \"column\", \"message\",\n"
    "          \"key\"}]}] (kind: template or protocol)\n";

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// A file, else the shipped template of that name, else the shipped protocol.
std::string file_path(const std::string& arg) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(arg, ec)) return arg;
  if (arg.find('/') == std::string::npos) {
    for (const std::string& dir : {sct::templates_dir(), study::studies_dir()}) {
      const std::string shipped = dir + "/" + arg + ".yaml";
      if (std::filesystem::is_regular_file(shipped, ec)) return shipped;
    }
  }
  return {};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string protocol_line(const study::Protocol& p) {
  const char* order = p.order == study::OrderDesign::kLatinSquare ? "latin_square"
                      : p.order == study::OrderDesign::kFixed     ? "fixed"
                                                                  : "random";
  return "protocol " + p.id + ": " + plural(p.conditions.size(), "condition") + ", " +
         (p.design == study::Design::kWithin ? "within-subject" : "between-subject") + ", " +
         order + " order, " + std::to_string(p.trials_per_condition) + " trials + " +
         std::to_string(p.practice_trials) + " practice per condition";
}

// A protocol file: the loader's one diagnostic, or its summary line.
void validate_protocol(const std::string& arg, const std::string& path, bool json,
                       nlohmann::json& report, bool& all_ok) {
  const Expected<study::Protocol> p = study::load_protocol_file(path);
  all_ok = all_ok && p.ok();
  if (json) {
    nlohmann::json entry{
        {"file", arg}, {"kind", "protocol"}, {"ok", p.ok()}, {"errors", nlohmann::json::array()}};
    if (p) {
      entry["id"] = p->id;
      entry["conditions"] = p->conditions.size();
    } else {
      const Diagnostic& d = p.error();
      entry["errors"].push_back(
          {{"line", d.line}, {"column", d.column}, {"message", d.message}, {"key", d.element}});
    }
    report.push_back(std::move(entry));
  } else if (p) {
    std::cout << arg << ": ok (" << protocol_line(*p) << ")\n";
  } else {
    std::cerr << p.error().str() << "\n";
  }
}

}  // namespace

int cmd_validate(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "validate",
                   .usage = kUsage,
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = -1,
                   .positionals_message = "expected at least one FILE"});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const bool json = args.json();
  nlohmann::json report = nlohmann::json::array();
  bool all_ok = true;
  for (const std::string& arg : args.positionals()) {
    std::vector<Diagnostic> errors;
    Expected<sct::Template> t = Diagnostic{};
    if (const std::string path = file_path(arg); !path.empty()) {
      if (study::looks_like_protocol(read_text(path), path)) {
        validate_protocol(arg, path, json, report, all_ok);
        continue;
      }
      t = sct::load_template_file(path, &errors);
    } else {
      const std::vector<std::string> names = sct::shipped_template_names();
      std::string shipped;
      for (const std::string& n : names) shipped += (shipped.empty() ? "" : ", ") + n;
      std::string protocols;
      for (const std::string& n : study::shipped_protocol_names()) {
        protocols += (protocols.empty() ? "" : ", ") + n;
      }
      errors.push_back(Diagnostic{
          arg, 0, 0,
          "no such file, and no shipped template of that name (shipped: " +
              (shipped.empty() ? std::string("none") : shipped) +
              "; protocols: " + (protocols.empty() ? std::string("none") : protocols) + ")",
          ""});
    }
    const bool ok = errors.empty() && t.ok();
    all_ok = all_ok && ok;
    if (!ok && errors.empty()) errors.push_back(t.error());
    if (json) {
      nlohmann::json entry{
          {"file", arg}, {"kind", "template"}, {"ok", ok}, {"errors", nlohmann::json::array()}};
      for (const Diagnostic& d : errors) {
        entry["errors"].push_back(
            {{"line", d.line}, {"column", d.column}, {"message", d.message}, {"key", d.element}});
      }
      if (ok) {
        entry["name"] = t->name;
        entry["states"] = t->states.size();
        entry["goal"] = t->goal;
        entry["transitions_to_goal"] = t->transitions_to_goal();
      }
      report.push_back(std::move(entry));
      continue;
    }
    if (ok) {
      const int k = t->transitions_to_goal();
      std::cout << arg << ": ok (" << plural(t->states.size(), "state") << ", goal " << t->goal
                << " reachable in " << plural(static_cast<std::size_t>(k), "transition") << ")\n";
    } else {
      for (const Diagnostic& d : errors) std::cerr << d.str() << "\n";
    }
  }
  if (json) std::cout << report.dump(2) << "\n";
  return all_ok ? kExitOk : kExitBadInput;
}

}  // namespace scs::app
