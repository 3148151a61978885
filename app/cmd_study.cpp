// `scstudio study`: run a session headless (`study run`) and summarise a study database
// (`study summary`). The work is in core/study/; this file parses and prints.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "core/study/session_engine.h"
#include "core/study/study_summary.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio study run PROTOCOL --participant ID --db FILE [--user beginner|expert|F]\n"
    "                          [--answers FILE] [--actions FILE] [--seed K] [--resume] [--json]\n"
    "       scstudio study summary FILE [--json]\n"
    "\n"
    "run      one participant through one protocol (a file or a shipped protocol's name),\n"
    "         headless, with a scripted user as the synthetic participant; every trial,\n"
    "         event, sample and questionnaire answer goes into the study database FILE.\n"
    "summary  per condition of the study database FILE: the measured trials' completion\n"
    "         time (median, IQR), success rate, each method metric and questionnaire score.\n"
    "Exit code 0 on success, 2 on bad input (a missing file, a file that is not a study\n"
    "database, a database that cannot be written, a protocol changed since the study began).\n";

constexpr const char* kSummaryUsage =
    "usage: scstudio study summary FILE [--json]\n"
    "\n"
    "Per condition of the study database FILE, over the measured trials (practice left out):\n"
    "trial runs, how many completed and succeeded, the completion time of the completed\n"
    "trials (median and interquartile range, R's quantile type 7), and the median and IQR of\n"
    "each numeric method metric and questionnaire score.\n"
    "  --json  the same as one JSON object on stdout\n";

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

std::string spread_text(const study::Spread& s) {
  return "median " + num(s.median) + ", IQR " + num(s.iqr()) + " (" + num(s.q1) + ".." + num(s.q3) +
         "), n " + std::to_string(s.n);
}

nlohmann::json spread_json(const study::Spread& s) {
  return {{"n", s.n}, {"median", s.median}, {"q1", s.q1}, {"q3", s.q3}, {"iqr", s.iqr()}};
}

nlohmann::json summary_json(const study::StudySummary& summary) {
  nlohmann::json j{{"protocol_id", summary.protocol_id},
                   {"participants", summary.participants},
                   {"sessions", summary.sessions},
                   {"conditions", nlohmann::json::array()}};
  for (const study::ConditionSummary& c : summary.conditions) {
    nlohmann::json cj{{"condition_id", c.condition_id},
                      {"participants", c.participants},
                      {"trials", c.trials},
                      {"completed", c.completed},
                      {"successes", c.successes},
                      {"success_rate", c.success_rate()},
                      {"duration_s", spread_json(c.duration_s)},
                      {"metrics", nlohmann::json::object()},
                      {"scores", nlohmann::json::object()}};
    for (const auto& [name, s] : c.metrics) cj["metrics"][name] = spread_json(s);
    for (const auto& [name, s] : c.scores) cj["scores"][name] = spread_json(s);
    j["conditions"].push_back(std::move(cj));
  }
  return j;
}

void print_summary(const study::StudySummary& summary) {
  std::cout << "study " << summary.protocol_id << ": " << summary.participants
            << (summary.participants == 1 ? " participant, " : " participants, ")
            << summary.sessions << (summary.sessions == 1 ? " session\n" : " sessions\n");
  for (const study::ConditionSummary& c : summary.conditions) {
    std::cout << "condition " << c.condition_id << ": " << c.participants
              << (c.participants == 1 ? " participant, " : " participants, ") << c.trials
              << " measured trials, " << c.completed << " completed, " << c.successes
              << " successful (success rate " << num(100.0 * c.success_rate()) << " %)\n";
    std::cout << "  completion_time_s: " << spread_text(c.duration_s) << "\n";
    for (const auto& [name, s] : c.metrics)
      std::cout << "  " << name << ": " << spread_text(s) << "\n";
    for (const auto& [name, s] : c.scores)
      std::cout << "  " << name << ": " << spread_text(s) << "\n";
  }
}

int cmd_study_summary(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "study summary",
                   .usage = kSummaryUsage,
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected one study database FILE"});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const Expected<study::StudySummary> summary = study::summarize_study(args.positionals()[0]);
  if (!summary) return cmd.fail(summary.error().str());
  if (args.json()) {
    std::cout << summary_json(*summary).dump(2) << "\n";
  } else {
    print_summary(*summary);
  }
  return kExitOk;
}

constexpr const char* kRunUsage =
    "usage: scstudio study run PROTOCOL --participant ID --db FILE [--user beginner|expert|F]\n"
    "                          [--answers FILE] [--actions FILE] [--seed K] [--resume] [--json]\n"
    "\n"
    "Runs participant ID (a pseudonym, never a name) through PROTOCOL (a file, or a shipped\n"
    "protocol's name) headless, a scripted user standing in for the participant, and logs\n"
    "every trial, event, sample and questionnaire answer to the study database FILE\n"
    "(created if absent; docs/study-data.md). The participant's number in the study chooses\n"
    "the order of the conditions.\n"
    "  --user U     the synthetic participant: a preset (beginner or expert, default\n"
    "               expert) or a participant model file (docs/synthetic-participants.md)\n"
    "  --answers F  questionnaire answers (YAML, docs/study-protocol.md); else missing\n"
    "  --actions F  a scripted experimenter (YAML, docs/study-sessions.md): at condition k\n"
    "               trial i, t_s (or end): pause (duration_s), abort, repeat, skip, note\n"
    "  --seed K     the session's seed (default 1): same protocol, participant, seed and\n"
    "               user give the same session\n"
    "  --resume     go on with the participant's interrupted session: the interrupted trial\n"
    "               stays logged as interrupted and runs again\n"
    "  --json       the session's trials as JSON on stdout\n"
    "On a terminal a progress line shows participant, condition, trial and elapsed time.\n"
    "Exit code 0 when the session completed, 2 on bad input: a database that cannot be\n"
    "written or is not a study database, a protocol changed since the study began, a\n"
    "participant who has completed the study already.\n";

std::string host_name() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string();
}

// The progress line, rewritten in place on a terminal at most 5 times a second.
class ProgressLine {
 public:
  ProgressLine() : tty_(::isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}
  void show(const study::SessionProgress& p) {
    if (!tty_) return;
    const auto now = Clock::now();
    if (p.trial_time_s > 0.0 && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double elapsed_s = std::chrono::duration<double>(now - start_).count();
    std::fprintf(
        stderr, "\r\033[K%s  condition %d/%d %s  trial %d/%d%s  trial time %.0f s  elapsed %.0f s",
        p.participant_id.c_str(), p.condition_position, p.conditions, p.condition_id.c_str(),
        p.trial_index, p.trials, p.practice ? " (practice)" : "", p.trial_time_s, elapsed_s);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool tty_ = false;
  bool shown_ = false;
  Clock::time_point start_, last_{};
};

void print_report(const study::SessionReport& r, const study::SessionOptions& o) {
  std::cout << "participant " << o.participant_id << " (P" << r.participant_number << "), session "
            << r.session_id << (r.resumed ? " resumed" : "") << ", user " << o.user.name
            << ", seed " << o.seed << "\norder:";
  for (const std::string& c : r.order) std::cout << " " << c;
  std::cout << "\n";
  for (const study::SessionTrial& t : r.trials) {
    std::cout << "  " << t.key.condition_id << " trial " << t.key.trial_index
              << (t.key.practice ? " (practice)" : "") << ": ";
    if (!t.this_run) {
      std::cout << study::status_name(t.status) << " before\n";
      continue;
    }
    if (t.status != study::TrialStatus::kCompleted) {
      std::cout << study::status_name(t.status) << " (attempt " << t.attempt << ")";
      if (t.status == study::TrialStatus::kAborted)
        std::cout << " at " << num(t.duration_s) << " s";
      std::cout << "\n";
      continue;
    }
    std::cout << (t.success ? "success" : "failure") << " in " << num(t.duration_s) << " s"
              << (t.failure.empty() ? "" : " (" + t.failure + ")") << "\n";
  }
  std::cout << r.answers << " questionnaire answers, " << r.scores << " scores\n";
}

nlohmann::json report_json(const study::SessionReport& r, const study::SessionOptions& o) {
  nlohmann::json j{{"participant_id", o.participant_id},
                   {"participant_number", r.participant_number},
                   {"session_id", r.session_id},
                   {"resumed", r.resumed},
                   {"user", o.user.name},
                   {"seed", o.seed},
                   {"order", r.order},
                   {"answers", r.answers},
                   {"scores", r.scores},
                   {"trials", nlohmann::json::array()}};
  for (const study::SessionTrial& t : r.trials) {
    nlohmann::json tj{{"condition_id", t.key.condition_id},
                      {"condition_position", t.key.condition_position},
                      {"trial_index", t.key.trial_index},
                      {"practice", t.key.practice},
                      {"attempt", t.attempt},
                      {"status", study::status_name(t.status)},
                      {"run_now", t.this_run}};
    if (t.this_run) {
      tj["success"] = t.success;
      tj["duration_s"] = t.duration_s;
      tj["failure"] = t.failure;
    }
    j["trials"].push_back(std::move(tj));
  }
  return j;
}

}  // namespace

int cmd_study_run(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "study run",
                   .usage = kRunUsage,
                   .values = {"--participant", "--db", "--user", "--answers", "--actions"},
                   .integers = {"--seed"},
                   .switches = {"--resume"},
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected one PROTOCOL",
                   .required = {{"--participant", "ID"}, {"--db", "FILE"}}});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const long long seed = args.integer("--seed", 1);
  const std::string user_arg = args.value("--user").value_or("expert");
  Expected<study::ParticipantModel> user = study::resolve_participant(user_arg);
  if (!user && !study::names_participant_file(user_arg)) {
    return cmd.usage_error("--user must be beginner or expert, not '" + user_arg +
                           "' (or a participant model file: a path ending in .yaml)");
  }
  if (seed < 0) return cmd.usage_error("--seed must be >= 0");
  const auto fail = [&cmd](const Diagnostic& d) { return cmd.fail(d.str()); };
  if (!user) return fail(user.error());  // a participant file that does not load
  const Expected<study::Protocol> protocol = study::resolve_protocol(args.positionals()[0]);
  if (!protocol) return fail(protocol.error());
  study::SessionOptions options;
  options.participant_id = *args.value("--participant");
  options.user = *user;
  options.seed = static_cast<std::uint64_t>(seed);
  options.resume = args.has("--resume");
  options.info = {"", options.seed, SCS_VERSION, SCS_GIT_COMMIT, host_name()};
  if (const auto answers = args.value("--answers")) {
    Expected<study::Answers> a = study::load_answers_file(*answers, *protocol);
    if (!a) return fail(a.error());
    options.answers = std::move(a.value());
  }
  std::optional<study::ExperimenterScript> script;
  if (const auto actions = args.value("--actions")) {
    Expected<study::ExperimenterScript> a = study::load_experimenter_script_file(*actions);
    if (!a) return fail(a.error());
    script.emplace(std::move(a.value()));
    options.script = &*script;
  }
  Expected<std::unique_ptr<study::StudyLog>> log =
      study::StudyLog::open(*args.value("--db"), protocol->id, protocol->text);
  if (!log) return fail(log.error());
  ProgressLine line;
  options.progress = [&](const study::SessionProgress& p) { line.show(p); };
  const Expected<study::SessionReport> report = study::run_session(*protocol, **log, options);
  line.done();
  if (!report) return fail(report.error());
  for (const study::ScriptedAction& a : report->actions_not_taken) {
    cmd.error() << *args.value("--actions") << ":" << a.line
                << ": warning: " << study::action_name(a.request.action) << " at condition "
                << a.condition << " trial " << a.trial << " attempt " << a.attempt
                << " was not taken: the session never got there\n";
  }
  if (args.json()) {
    std::cout << report_json(*report, options).dump(2) << "\n";
  } else {
    print_report(*report, options);
  }
  return kExitOk;
}

int cmd_study(const std::vector<std::string>& argv) {
  return dispatch_subcommand("study", kUsage,
                             {{"run", cmd_study_run}, {"summary", cmd_study_summary}}, argv);
}

}  // namespace scs::app
