#include "core/batch/reproduce_report.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>

#include "core/batch/report_figure.h"
#include "core/study/results_query.h"
#include "core/study/study_log_schema.h"
#include "core/study/study_summary.h"

namespace scs::batch {
namespace {

using Figures = std::vector<std::pair<std::string, Figure>>;  // file name, figure

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct MeanSd {
  int n = 0;
  double mean = 0.0, sd = 0.0;  // sd: the sample's (n - 1)
};
MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / m.n;
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.sd = m.n > 1 ? std::sqrt(ss / (m.n - 1)) : 0.0;
  return m;
}
std::string str(const MeanSd& m) {
  if (m.n == 0) return "—";
  return fmt("%.2f", m.mean) + " ± " + fmt("%.2f", m.sd);
}

std::vector<std::vector<std::string>> rows(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::vector<std::vector<std::string>> out;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    out = study::text_rows(db, sql);
  }
  sqlite3_close(db);
  return out;
}

const ReproduceSweep* sweep(const ReproduceReport& r, const std::string& id) {
  for (const ReproduceSweep& s : r.sweeps) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

// --- Table II -------------------------------------------------------------------------

struct PaperRate {
  const char* task;
  const char* robot;
  int n, successes;
};
// sct paper Table II (EDAN unless said otherwise).
constexpr PaperRate kTableII[] = {{"pour", "edan", 45, 44},
                                  {"pour", "justin", 15, 14},
                                  {"grasp and release", "edan", 15, 14},
                                  {"drawer opening", "edan", 15, 15}};

// The failures' reasons of a condition, most frequent first: "timeout in grasp/approach x3".
std::string failure_reasons(const std::string& db, const std::string& condition) {
  std::map<std::string, int> count;
  for (const auto& r : rows(db,
                            "SELECT t.condition_id, e.detail FROM events e JOIN trials t "
                            "USING (trial_id) WHERE e.kind IN ('failure', 'error')")) {
    if (r[0] != condition) continue;
    std::string reason = r[1];
    // "physics blew up: joint 5 at 123.4 rad/s": the joint and speed vary from run to run.
    if (const auto colon = reason.find(": "); colon != std::string::npos && reason.size() > 60) {
      reason = reason.substr(0, colon);
    }
    ++count[reason];
  }
  std::vector<std::pair<int, std::string>> sorted;
  for (const auto& [reason, n] : count) sorted.emplace_back(-n, reason);
  std::sort(sorted.begin(), sorted.end());
  std::string out;
  for (std::size_t i = 0; i < sorted.size() && i < 3; ++i) {
    out += (i > 0 ? "; " : "") + sorted[i].second + " ×" + std::to_string(-sorted[i].first);
  }
  return out.empty() ? "—" : out;
}

struct RateRow {
  std::string task, robot;
  int n = 0, completed = 0, successes = 0;
  std::string failures;
};

std::vector<RateRow> table_ii_rows(const ReproduceReport& r) {
  const std::map<std::string, std::string> task_of = {
      {"pour.automaton", "pour"},
      {"adl.automaton-pick-and-place", "grasp and release"},
      {"adl.automaton-drawer-open", "drawer opening"}};
  std::vector<RateRow> out;
  for (const char* id : {"table-ii-pour", "table-ii-justin", "table-ii-adl"}) {
    const ReproduceSweep* s = sweep(r, id);
    if (s == nullptr) continue;
    const Expected<study::StudySummary> sum = study::summarize_study(s->db);
    if (!sum) continue;
    for (const study::ConditionSummary& c : sum->conditions) {
      const std::size_t dot = c.condition_id.find('.');
      const auto task = task_of.find(c.condition_id.substr(dot + 1));
      out.push_back({task != task_of.end() ? task->second : c.condition_id,
                     c.condition_id.substr(0, dot), c.trials, c.completed, c.successes,
                     failure_reasons(s->db, c.condition_id)});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const RateRow& a, const RateRow& b) { return a.task > b.task; });
  return out;
}

std::string percent(int k, int n) { return n > 0 ? fmt("%.0f %%", 100.0 * k / n) : "—"; }

// The paper's row of the task on this robot, else its EDAN row (the robot named).
const PaperRate* paper_row(const std::string& task, const std::string& robot) {
  for (const PaperRate& p : kTableII) {
    if (task == p.task && robot == p.robot) return &p;
  }
  for (const PaperRate& p : kTableII) {
    if (task == p.task && std::string(p.robot) == "edan") return &p;
  }
  return nullptr;
}

std::string paper_rate(const std::string& task, const std::string& robot) {
  const PaperRate* p = paper_row(task, robot);
  if (p == nullptr) return "—";
  return std::string(p->robot == robot ? "" : std::string(p->robot) + ": ") +
         std::to_string(p->successes) + "/" + std::to_string(p->n) + " (" +
         percent(p->successes, p->n) + ")";
}

std::string table_ii(const ReproduceReport& r, Figures& figures) {
  std::ostringstream md;
  md << "## Table II: automaton success per task and robot\n\n"
     << "Each run is one `scstudio trials` trial (batch task `sct_trial`, seed N = trial N − 1 "
        "of `trials --seed 1`): the automaton on from the start, the hand at random in the "
        "box around the robot's home, the mug (pour) or bottle (grasp and release) at "
        "random. The paper ran EDAN (and Justin for one pour row); `--quick` leaves EDAN "
        "out (its trials run to the 60 s timeout, about 20 s wall each).\n\n"
     << "| task | robot | n | successes | paper (its robot) | failures |\n"
     << "|---|---|---|---|---|---|\n";
  Figure f{
      "Table II: automaton success rate", "success (%)", {}, {{"ours", {}}, {"paper", {}}}, 100.0};
  for (const RateRow& row : table_ii_rows(r)) {
    md << "| " << row.task << " | " << row.robot << " | " << row.n << " | " << row.successes << "/"
       << row.n << " (" << percent(row.successes, row.n) << ")"
       << (row.completed < row.n ? ", " + std::to_string(row.n - row.completed) + " could not run"
                                 : "")
       << " | " << paper_rate(row.task, row.robot) << " | " << row.failures << " |\n";
    f.categories.push_back(row.task.substr(0, row.task.find(' ')) + " " + row.robot);
    f.series[0].cells.push_back({std::nullopt, row.n > 0 ? 100.0 * row.successes / row.n : 0.0});
    FigureCell paper;
    if (const PaperRate* p = paper_row(row.task, row.robot)) {
      paper.bar = 100.0 * p->successes / p->n;
    }
    f.series[1].cells.push_back(paper);
  }
  figures.emplace_back("table-ii-success", f);
  md << "\n![Table II](figures/table-ii-success.svg)\n\n";
  return md.str();
}

// --- Table I --------------------------------------------------------------------------

struct Phases {
  std::vector<double> grasp, approach, retreat;
};

// Per successful trial, the three phases' times from its events. The wait before the
// autonomy button is pressed is left out, as the paper leaves out the states where the
// experimenter pressed it: the automaton's phase starts at its press, the hand user's at
// the template's start (the trial's start, or the grasp's goal for the pour). The pour
// template has no state that moves the robot by itself; the grasp's `close` has.
std::map<std::string, Phases> table_i_phases(const std::string& db) {
  std::map<std::string, Phases> out;
  std::map<std::string, std::map<std::string, double>> at;  // trial -> mark -> t_s
  std::map<std::string, std::string> condition_of;
  for (const auto& r : rows(db,
                            "SELECT t.trial_id, t.condition_id, e.kind, e.detail, e.t_s "
                            "FROM trials t JOIN events e USING (trial_id) "
                            "WHERE t.status = 'completed' AND t.success = 1 "
                            "ORDER BY e.event_id")) {
    condition_of[r[0]] = r[1];
    std::map<std::string, double>& m = at[r[0]];
    const std::string mark = r[2] + ":" + r[3];
    if (m.count(mark) == 0) m[mark] = std::stod(r[4]);
  }
  for (auto& [trial, m] : at) {
    const bool automaton = condition_of[trial].find("-auto") != std::string::npos;
    const auto has = [&](const char* k) { return m.count(k) != 0; };
    if (!has("state_transition:grasp/lifted") || !has("state_transition:pour/retreat") ||
        !has("state_transition:pour/done")) {
      continue;
    }
    const double lifted = m["state_transition:grasp/lifted"];
    const double grasp_start = automaton ? m["autonomy_on:grasp"] : 0.0;
    const double pour_start = automaton ? m["autonomy_on:pour"] : lifted;
    // The grasp's `close` state silences the user while the hand closes and moves by
    // itself (auto_motion): left out, as the paper leaves out such states.
    const double closing =
        has("state_transition:grasp/close") && has("state_transition:grasp/lift")
            ? m["state_transition:grasp/lift"] - m["state_transition:grasp/close"]
            : 0.0;
    Phases& p = out[automaton ? "automaton" : "expert"];
    p.grasp.push_back(lifted - grasp_start - closing);
    p.approach.push_back(m["state_transition:pour/retreat"] - pour_start);
    p.retreat.push_back(m["state_transition:pour/done"] - m["state_transition:pour/retreat"]);
  }
  return out;
}

struct PaperPhase {
  const char* phase;
  double expert_mean, expert_sd, automaton_mean, automaton_sd;
  const char* p;
};
// sct paper Table I, mu +- sigma over 10 trials each, EDAN.
constexpr PaperPhase kTableI[] = {{"grasp", 1.87, 0.25, 2.06, 0.12, "> 0.05"},
                                  {"pour, approach", 7.10, 1.08, 5.71, 0.08, "< 0.001"},
                                  {"pour, retreat", 8.22, 1.26, 8.70, 1.01, "> 0.05"}};

std::string table_i(const ReproduceReport& r, Figures& figures) {
  std::ostringstream md;
  md << "## Table I: automaton against the synthetic expert, per phase (s)\n\n"
     << "Grasp and pour on the Panda, hand, mug and bottle in fixed positions (batch task "
        "`template_goal`); the automaton pressed on at each template's start, the expert "
        "the template hand user's expert preset. μ ± σ over the successful trials; p: "
        "two-sided Mann–Whitney U (normal approximation), as the paper's.\n\n";
  const ReproduceSweep* s = sweep(r, "table-i");
  std::map<std::string, Phases> ph;
  int trials = 0;
  if (s != nullptr) {
    ph = table_i_phases(s->db);
    const auto n = rows(s->db, "SELECT COUNT(*), SUM(success) FROM trials");
    trials = n.empty() ? 0 : std::stoi(n[0][0]);
    md << "Runs: " << trials << ", successful: " << (n.empty() ? "0" : n[0][1]) << ".\n\n";
  }
  md << "| phase | ours: expert (n) | ours: automaton (n) | ours: p | paper: expert | paper: "
        "automaton | paper: p |\n|---|---|---|---|---|---|---|\n";
  Figure f{
      "Table I: phase times",
      "time (s)",
      {},
      {{"paper expert", {}}, {"paper automaton", {}}, {"ours expert", {}}, {"ours automaton", {}}},
      std::nullopt};
  for (const PaperPhase& p : kTableI) {
    const std::string phase = p.phase;
    const auto pick = [&](const Phases& x) {
      return phase == "grasp" ? x.grasp : phase == "pour, approach" ? x.approach : x.retreat;
    };
    const std::vector<double> e = pick(ph["expert"]), a = pick(ph["automaton"]);
    const MeanSd me = mean_sd(e), ma = mean_sd(a);
    const double pv = mann_whitney_p(e, a);
    md << "| " << phase << " | " << str(me) << " (" << me.n << ") | " << str(ma) << " (" << ma.n
       << ") | " << (std::isnan(pv) ? "—" : fmt("%.3g", pv)) << " | " << fmt("%.2f", p.expert_mean)
       << " ± " << fmt("%.2f", p.expert_sd) << " | " << fmt("%.2f", p.automaton_mean) << " ± "
       << fmt("%.2f", p.automaton_sd) << " | " << p.p << " |\n";
    f.categories.push_back(phase);
    f.series[0].cells.push_back({std::nullopt, p.expert_mean, p.expert_sd});
    f.series[1].cells.push_back({std::nullopt, p.automaton_mean, p.automaton_sd});
    f.series[2].cells.push_back(me.n > 0 ? FigureCell{std::nullopt, me.mean, me.sd} : FigureCell{});
    f.series[3].cells.push_back(ma.n > 0 ? FigureCell{std::nullopt, ma.mean, ma.sd} : FigureCell{});
  }
  figures.emplace_back("table-i-phases", f);
  md << "\n![Table I](figures/table-i-phases.svg)\n\n";
  return md.str();
}

// --- grouped metrics (arbitration, adaptive DoF) --------------------------------------

std::string median_iqr(const study::BoxStats& b) {
  if (b.n == 0) return "—";
  return fmt("%.1f", b.median) + " [" + fmt("%.1f", b.q1) + ", " + fmt("%.1f", b.q3) + "]";
}

struct Column {
  const char* key;    // the Results view's metric
  const char* title;  // the table's column
};

// One row per condition and group: n and each metric's median [IQR] and mean ± sd; the
// figures: one box plot per metric, the conditions along x, the groups side by side.
std::string grouped_table(const study::StudyResults& res,
                          const std::vector<std::pair<std::string, std::string>>& conditions,
                          const std::vector<Column>& columns,
                          const std::map<std::string, std::string>& paper) {
  std::ostringstream md;
  md << "| condition | group | n |";
  for (const Column& c : columns) md << " " << c.title << ": median [IQR] | mean ± σ |";
  md << " paper |\n|---|---|---|";
  for (std::size_t i = 0; i < columns.size(); ++i) md << "---|---|";
  md << "---|\n";
  for (const auto& [id, label] : conditions) {
    for (const std::string& g : res.groups) {
      const study::ResultsMetric* t = res.metric("duration_s");
      const study::ResultsCell* cell = t != nullptr ? t->cell(id, g) : nullptr;
      md << "| " << label << " | " << (g.empty() ? "—" : g) << " | "
         << (cell != nullptr ? cell->box.n : 0) << " |";
      for (const Column& c : columns) {
        const study::ResultsMetric* m = res.metric(c.key);
        const study::ResultsCell* v = m != nullptr ? m->cell(id, g) : nullptr;
        md << " " << (v != nullptr ? median_iqr(v->box) : "—") << " | "
           << (v != nullptr ? str(mean_sd(v->values)) : "—") << " |";
      }
      const auto p = paper.find(label + "/" + g);
      md << " " << (p != paper.end() ? p->second : "—") << " |\n";
    }
  }
  return md.str();
}

Figure grouped_figure(const study::StudyResults& res, const std::string& key,
                      const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& conditions,
                      bool bars) {
  const study::ResultsMetric* m = res.metric(key);
  Figure f{title, m != nullptr ? m->title : key, {}, {}, std::nullopt};
  if (key == "intervention_share") f.y_max = 100.0;  // a percentage
  for (const std::string& g : res.groups) f.series.push_back({g.empty() ? "all" : g, {}});
  for (const auto& [id, label] : conditions) {
    f.categories.push_back(label);
    for (std::size_t gi = 0; gi < res.groups.size(); ++gi) {
      const study::ResultsCell* c = m != nullptr ? m->cell(id, res.groups[gi]) : nullptr;
      FigureCell cell;
      if (c != nullptr && c->box.n > 0) {
        if (bars) {
          const MeanSd ms = mean_sd(c->values);
          cell.bar = ms.mean;
          cell.err = ms.sd;
        } else {
          cell.box = c->box;
        }
      }
      f.series[gi].cells.push_back(cell);
    }
  }
  return f;
}

std::string arbitration(const ReproduceReport& r, Figures& figures) {
  std::ostringstream md;
  md << "## Arbitration paper, Figs. 5–7: completion time, steps, intervention\n\n"
     << "Reach and grasp on the Panda, the scripted beginner and expert (the study "
        "subcommands' profiles) with each method; intervention: the share of steps with "
        "β ≠ 1. The paper gives numbers in its text only for some medians (Fig. 5); the rest "
        "are figures.\n\n";
  const ReproduceSweep* s = sweep(r, "arbitration");
  const Expected<study::StudyResults> res =
      s != nullptr ? study::query_results(s->db) : Expected<study::StudyResults>(Diagnostic{});
  if (!res) return md.str() + "(no results: " + res.error().str() + ")\n\n";
  const std::vector<std::pair<std::string, std::string>> conditions = {
      {"panda.reach.arbitration-direct", "direct"},
      {"panda.reach.arbitration-sa", "SA"},
      {"panda.reach.arbitration-discretized", "discretized"},
      {"panda.reach.arbitration-adaptive", "ours (adaptive)"}};
  const std::map<std::string, std::string> paper = {
      {"direct/beginner", "time median 500 s"},
      {"direct/expert", "time median 260 s"},
      {"ours (adaptive)/beginner", "time median 240 s"},
      {"ours (adaptive)/expert", "time median 170 s"}};
  md << grouped_table(
      *res, conditions,
      {{"duration_s", "time (s)"}, {"steps", "steps"}, {"intervention_share", "intervention (%)"}},
      paper);
  figures.emplace_back(
      "fig5-completion-time",
      grouped_figure(*res, "duration_s", "Fig. 5: completion time", conditions, false));
  figures.emplace_back("fig6-steps",
                       grouped_figure(*res, "steps", "Fig. 6: total steps", conditions, false));
  figures.emplace_back(
      "fig7-intervention",
      grouped_figure(*res, "intervention_share", "Fig. 7: intervention", conditions, true));
  md << "\n![Fig. 5](figures/fig5-completion-time.svg)\n![Fig. 6](figures/fig6-steps.svg)\n"
     << "![Fig. 7](figures/fig7-intervention.svg)\n\n";
  return md.str();
}

// A metrics_json key the Results view does not plot, per condition and group of the
// measured, completed trials (the Results view's trials).
study::ResultsMetric extra_metric(const std::string& db, const std::string& key,
                                  const std::string& title) {
  std::map<std::pair<std::string, std::string>, std::vector<double>> values;
  for (const auto& r : rows(db,
                            "SELECT t.condition_id, p.group_name, t.metrics_json FROM trials t "
                            "JOIN sessions s USING (session_id) JOIN participants p USING "
                            "(participant_id) WHERE t.practice = 0 AND t.status = "
                            "'completed' ORDER BY t.trial_id")) {
    const nlohmann::json j = nlohmann::json::parse(r[2], nullptr, false);
    if (j.is_object() && j.contains(key) && j[key].is_number()) {
      values[{r[0], r[1]}].push_back(j[key].get<double>());
    }
  }
  study::ResultsMetric m{key, title, true, {}};
  for (const auto& [cell, v] : values) {
    m.cells.push_back({cell.first, cell.second, v, study::box_stats(v)});
  }
  return m;
}

std::string dof(const ReproduceReport& r, Figures& figures) {
  std::ostringstream md;
  md << "## Adaptive DoF paper: mode switches and completion time, classic against adaptive\n\n"
     << "The shelf task on the Jaco (both objects to the basket), the DoF scripted user. The "
        "paper (18 participants, Figs. 5–7 per object) gives no numbers in its text: it "
        "reports a clear reduction of mode switches with adaptive DoF and similar times.\n\n";
  const ReproduceSweep* s = sweep(r, "dof");
  Expected<study::StudyResults> res =
      s != nullptr ? study::query_results(s->db) : Expected<study::StudyResults>(Diagnostic{});
  if (!res) return md.str() + "(no results: " + res.error().str() + ")\n\n";
  // The paper's completion time (its Fig. 5): first motion to the release at the basket,
  // summed over the two objects; duration_s is the whole trial, resets included.
  res->metrics.push_back(
      extra_metric(s->db, "fig5_time_s", "Completion time, first motion to release (s)"));
  const std::vector<std::pair<std::string, std::string>> conditions = {
      {"jaco.shelf.classic", "classic"}, {"jaco.shelf.adaptive", "adaptive"}};
  md << grouped_table(*res, conditions,
                      {{"mode_switches", "mode switches"},
                       {"fig5_time_s", "time (s)"},
                       {"selection_gestures", "selection gestures"}},
                      {});
  figures.emplace_back(
      "dof-mode-switches",
      grouped_figure(*res, "mode_switches", "Adaptive DoF: mode switches", conditions, false));
  figures.emplace_back(
      "dof-completion-time",
      grouped_figure(*res, "fig5_time_s", "Adaptive DoF: completion time", conditions, false));
  md << "\n![mode switches](figures/dof-mode-switches.svg)\n"
     << "![completion time](figures/dof-completion-time.svg)\n\n";
  return md.str();
}

std::string runs_table(const ReproduceOptions& o, const ReproduceReport& r) {
  std::ostringstream md;
  md << "## Runs\n\n| sweep | runs in the spec | done in its database | ran now | could not "
        "run (now) | wall now (s) |\n|---|---|---|---|---|---|\n";
  for (const ReproduceSweep& s : r.sweeps) {
    const auto done =
        rows(s.db, "SELECT COUNT(*) FROM trials WHERE status IN ('completed', 'aborted')");
    md << "| " << s.id << " | " << s.runs << " | " << (done.empty() ? "0" : done[0][0]) << " | "
       << s.ran << " | " << s.failed << " | " << fmt("%.1f", s.wall_s) << " |\n";
  }
  md << "\nTotal wall time now " << fmt("%.1f", r.wall_s) << " s with --jobs " << o.jobs
     << " (runs done before were skipped). Specs: `specs/`, databases: `<sweep>.db` (`scstudio "
        "study summary`, `export` and the Results view read them).\n";
  return md.str();
}

}  // namespace

double mann_whitney_p(const std::vector<double>& a, const std::vector<double>& b) {
  const double n1 = static_cast<double>(a.size()), n2 = static_cast<double>(b.size());
  if (a.empty() || b.empty()) return std::nan("");
  std::vector<std::pair<double, int>> all;
  for (double x : a) all.emplace_back(x, 0);
  for (double x : b) all.emplace_back(x, 1);
  std::sort(all.begin(), all.end());
  double rank_a = 0.0, ties = 0.0;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double rank = (static_cast<double>(i + j) + 1.0) / 2.0;  // mean of ranks i+1..j
    for (std::size_t k = i; k < j; ++k) rank_a += all[k].second == 0 ? rank : 0.0;
    const double t = static_cast<double>(j - i);
    ties += t * t * t - t;
    i = j;
  }
  const double u = rank_a - n1 * (n1 + 1) / 2;
  const double n = n1 + n2;
  const double var = n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1)));
  if (var <= 0.0) return 1.0;
  const double z = (std::abs(u - n1 * n2 / 2) - 0.5) / std::sqrt(var);
  return std::min(1.0, std::erfc(std::max(0.0, z) / std::sqrt(2.0)));
}

Expected<std::vector<std::string>> write_reproduction_report(const ReproduceOptions& o,
                                                             const ReproduceReport& r) {
  Figures figures;
  std::ostringstream md;
  md << "# Reproduction of the papers' results\n\n"
     << "`scstudio reproduce" << (o.quick ? " --quick" : "")
     << (o.report_only ? " --report-only" : "") << " --out DIR --jobs " << o.jobs << "` ("
     << (o.quick ? "quick: a few seeds each, not the papers' counts" : "the papers' trial counts")
     << "), scstudio " << o.app_version << " " << o.git_commit << ". Simulated robots and "
     << "scripted users, not the papers' people and hardware: docs/reproduction.md says "
        "where and why the numbers differ.\n\n";
  md << table_ii(r, figures) << table_i(r, figures) << arbitration(r, figures) << dof(r, figures)
     << runs_table(o, r);
  std::vector<std::string> stems;
  for (const auto& [name, figure] : figures) {
    stems.push_back(o.out_dir + "/figures/" + name);
    if (Expected<void> w = write_figure(figure, stems.back()); !w) return w.error();
  }
  const std::string path = o.out_dir + "/report.md";
  std::ofstream f(path, std::ios::binary);
  f << md.str();
  if (!f.flush()) return Diagnostic{path, 0, 0, "cannot write the report", ""};
  return stems;
}

}  // namespace scs::batch
