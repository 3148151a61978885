#include "core/batch/reproduce.h"

#include <chrono>
#include <filesystem>
#include <fstream>

#include "core/batch/batch_jobs.h"
#include "core/batch/batch_spec.h"
#include "core/batch/reproduce_report.h"

namespace scs::batch {
namespace {

std::string seeds(int count) { return "seeds: {first: 1, count: " + std::to_string(count) + "}\n"; }

// sct paper §V-B, Table II: EDAN's pour 45 trials, Justin's 15, grasp-and-release and
// drawer 15 each. Each run is one `scstudio trials` trial (task sct_trial, 60 s as
// `trials` gives one), the automaton on from a random start in the box. The Panda and the
// Jaco run every row; Justin runs the pour, as in the paper.
ReproduceSpec table_ii_pour(bool quick) {
  return {"table-ii-pour",
          "id: table-ii-pour\n"
          "title: \"Table II: the automaton's pour, random hand start and mug\"\n"
          "robots: " +
              std::string(quick ? "[panda, jaco]" : "[panda, jaco, edan]") +
              "\n"
              "tasks:\n"
              "  pour: {scene: table, kind: sct_trial, time_limit_s: 60}\n"
              "controls:\n"
              "  automaton: {scheme: template, template: pour, automaton: true}\n"
              "users: [expert]\n" +
              seeds(quick ? 2 : 45) +
              "record: {samples_hz: 0, events: true, input_recording: false}\n"};
}

ReproduceSpec table_ii_justin(bool quick) {
  return {"table-ii-justin",
          "id: table-ii-justin\n"
          "title: \"Table II: Justin's pour, random hand start\"\n"
          "robots: [justin]\n"
          "tasks:\n"
          "  pour: {scene: table, kind: sct_trial, time_limit_s: 60}\n"
          "controls:\n"
          "  automaton: {scheme: template, template: pour, automaton: true}\n"
          "users: [expert]\n" +
              seeds(quick ? 1 : 15) +
              "record: {samples_hz: 0, events: true, input_recording: false}\n"};
}

ReproduceSpec table_ii_adl(bool quick) {
  return {"table-ii-adl",
          "id: table-ii-adl\n"
          "title: \"Table II: grasp and release, drawer opening\"\n"
          "robots: " +
              std::string(quick ? "[panda, jaco]" : "[panda, jaco, edan]") +
              "\n"
              "tasks:\n"
              "  adl: {scene: table, kind: sct_trial, time_limit_s: 60}\n"
              "controls:\n"
              "  automaton: {scheme: template, template: [pick-and-place, drawer-open], "
              "automaton: true}\n"
              "users: [expert]\n" +
              seeds(quick ? 2 : 15) +
              "record: {samples_hz: 0, events: true, input_recording: false}\n"};
}

// sct paper §V-A, Table I: grasp and pour with hand, mug and bottle in fixed positions, the
// automaton (pressed on at each template's start) against an expert, 10 trials each. Our
// expert is the template hand user's expert preset.
ReproduceSpec table_i(bool quick) {
  return {"table-i",
          "id: table-i\n"
          "title: \"Table I: automaton against the synthetic expert, grasp and pour\"\n"
          "robots: [panda]\n"
          "tasks:\n"
          "  pour: {scene: table, kind: template_goal, time_limit_s: 120}\n"
          "controls:\n"
          "  sct: {scheme: template, template: pour, automaton: [true, false]}\n"
          "users: [expert]\n" +
              seeds(quick ? 2 : 10) +
              "record: {samples_hz: 0, events: true, input_recording: false}\n"};
}

// Arbitration paper §V: the four methods, beginners and experts, 6 runs per method and
// group (3 participants x 2 runs).
ReproduceSpec arbitration(bool quick) {
  return {"arbitration",
          "id: arbitration\n"
          "title: \"Arbitration Figs. 5-7: methods by user group, reach and grasp\"\n"
          "robots: [panda]\n"
          "tasks:\n"
          "  reach: {scene: table, kind: reach_grasp, time_limit_s: 900}\n"
          "controls:\n"
          "  arbitration: {scheme: arbitration, method: [direct, sa, discretized, adaptive]}\n"
          "users: [beginner, expert]\n" +
              seeds(quick ? 1 : 6) +
              "record: {samples_hz: 0, events: true, input_recording: false}\n"};
}

// Adaptive DoF paper §5: the shelf task on the Jaco, classic modes against adaptive DoF,
// 18 participants each; ours: 9 beginners and 9 experts per control (quick: one expert,
// a shelf run takes ~40 s on this machine).
ReproduceSpec dof(bool quick) {
  return {"dof",
          "id: dof\n"
          "title: \"Adaptive DoF: classic modes against adaptive DoF, shelf task\"\n"
          "robots: [jaco]\n"
          "tasks:\n"
          "  shelf: {scene: shelf, kind: shelf, objects: [shelf_can, shelf_box], time_limit_s: "
          "240}\n"
          "controls:\n"
          "  classic: {scheme: classic_modes}\n"
          "  adaptive: {scheme: adaptive_dof}\n"
          "users: " +
              std::string(quick ? "[expert]" : "[beginner, expert]") + "\n" + seeds(quick ? 1 : 9) +
              "record: {samples_hz: 0, events: true, input_recording: false}\n"};
}

Expected<void> write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f.flush()) return Diagnostic{path, 0, 0, "cannot write", ""};
  return {};
}

Expected<ReproduceSweep> run_sweep(const ReproduceSpec& s, int number, int count,
                                   const ReproduceOptions& o) {
  const std::string spec_path = o.out_dir + "/specs/" + s.id + ".yaml";
  if (!o.report_only) {
    if (Expected<void> w = write_text(spec_path, s.yaml); !w) return w.error();
  }
  Expected<BatchSpec> spec = load_batch_spec_string(s.yaml, spec_path);
  if (!spec) return spec.error();
  ReproduceSweep sweep{s.id, o.out_dir + "/" + s.id + ".db", static_cast<int>(spec->runs.size())};
  if (o.report_only) return sweep;
  const auto progress = [&](const BatchProgress& p) {
    if (o.progress) o.progress(s.id, number, count, p);
  };
  BatchRunReport r;
  if (o.jobs > 1) {
    Expected<JobsReport> j =
        run_batch_jobs(*spec, {o.executable, spec_path, sweep.db, Shard{}, o.jobs, progress});
    if (!j) return j.error();
    if (!j->failed_jobs.empty()) {
      return Diagnostic{sweep.db, 0, 0, j->failed_jobs.front() + ": run the same command again",
                        ""};
    }
    r = j->runs;
  } else {
    BatchRunOptions ro;
    ro.progress = progress;
    ro.app_version = o.app_version;
    ro.git_commit = o.git_commit;
    ro.host = o.host;
    Expected<BatchRunReport> one = run_batch(*spec, sweep.db, ro);
    if (!one) return one.error();
    r = *one;
  }
  sweep.ran = r.ran;
  sweep.failed = r.failed;
  sweep.wall_s = r.wall_s;
  return sweep;
}

}  // namespace

std::vector<ReproduceSpec> reproduce_specs(bool quick) {
  return {table_ii_pour(quick), table_ii_justin(quick), table_ii_adl(quick),
          table_i(quick),       arbitration(quick),     dof(quick)};
}

Expected<ReproduceReport> reproduce(const ReproduceOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  for (const char* sub : {"/specs", "/figures"}) {
    std::filesystem::create_directories(o.out_dir + sub, ec);
    if (ec) return Diagnostic{o.out_dir + sub, 0, 0, "cannot create: " + ec.message(), ""};
  }
  ReproduceReport report;
  const std::vector<ReproduceSpec> specs = reproduce_specs(o.quick);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    Expected<ReproduceSweep> s =
        run_sweep(specs[i], static_cast<int>(i) + 1, static_cast<int>(specs.size()), o);
    if (!s) return s.error();
    std::error_code exists;
    if (o.report_only && !std::filesystem::exists(s->db, exists)) continue;
    report.sweeps.push_back(*s);
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Expected<std::vector<std::string>> figures = write_reproduction_report(o, report);
  if (!figures) return figures.error();
  report.figures = *figures;
  report.report_md = o.out_dir + "/report.md";
  return report;
}

}  // namespace scs::batch
