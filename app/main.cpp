// scstudio: no subcommand opens the GUI; subcommands run headless.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#ifdef SCS_WITH_GUI
#include "ui/gui_main.h"
#endif

namespace {

struct TopLevel {
  const char* name;
  int (*run)(const std::vector<std::string>&);
  const char* summary;  // its line in `scstudio --help`
};

// Every subcommand, in the order `scstudio --help` lists them.
const std::vector<TopLevel>& subcommands() {
  using namespace scs::app;
  static const std::vector<TopLevel> all = {
      {"urdf-info", cmd_urdf_info, "describe a robot (URDF file or shipped robot id)"},
      {"run", cmd_run, "run the simulation headless and print a summary"},
      {"screenshot", cmd_screenshot,
       "render one frame offscreen to an image (needs X: xvfb-run -a)"},
      {"bench", cmd_bench,
       "benchmarks: `bench render` the renderer's frame rate, `bench gui` the window's,\n"
       "              `bench editor` the Template Editor's (needs X: xvfb-run -a)"},
      {"validate", cmd_validate,
       "check template and study protocol files (every error of every file)"},
      {"trials", cmd_trials,
       "the automaton's experiments (Table II): random starts, success rates"},
      {"dof-study", cmd_dof_study,
       "the Shelf task with a scripted user, classic vs adaptive DoF control"},
      {"train-agent", cmd_train_agent,
       "train the reach task's deep Q-network (arbitration study) and save it"},
      {"arbitration-study", cmd_arbitration_study,
       "reach and grasp with scripted users, arbitration methods compared"},
      {"study", cmd_study,
       "run a study session headless (study run), summarise a study (study summary)"},
      {"export", cmd_export, "a study database as tidy CSV files with a datapackage.json"},
      {"replay", cmd_replay,
       "run a logged study trial again and compare its final state bit for bit"},
      {"batch", cmd_batch, "sweeps of headless runs (batch run), shard merges, SLURM job arrays"},
      {"reproduce", cmd_reproduce,
       "the papers' experiments as batch sweeps, into a report with figures"},
  };
  return all;
}

std::string usage() {
  std::string text =
      "usage: scstudio [--robot ID|FILE] [--scene NAME|FILE] [--template NAME]\n"
      "                [--package-path NAME=DIR]... [--results STUDY.db]\n"
      "                [--study DB|PROTOCOL [--participant ID]]   (the Study dock opens it)\n"
      "       scstudio SUBCOMMAND [options]   (each subcommand has --help)\n"
      "\n"
      "Without a subcommand, opens the Shared Control Studio window on the default scene\n"
      "(--results: and the Results window on a study database). Qt's own options\n"
      "(-platform, -style, ...) pass through to it.\n"
      "Subcommands:\n";
  for (const TopLevel& s : subcommands()) {
    std::string name = s.name;
    // One column for the summaries; a longer name pushes its summary along.
    name.resize(std::max<std::size_t>(name.size() + 1, 12), ' ');
    text += "  " + name + s.summary + "\n";
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0].rfind("-", 0) != 0 && args[0] != "help") {
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    for (const TopLevel& s : subcommands()) {
      if (args[0] == s.name) return s.run(rest);
    }
    scs::app::error_of("") << "unknown subcommand '" << args[0] << "'\n" << usage();
    return scs::app::kExitBadInput;
  }
  // The window's options; Qt reads its own (-platform, -style) from argv after us.
  scs::app::CommandLine cmd({.name = "",
                             .usage = usage(),
                             .values = {"--robot", "--scene", "--template", "--package-path",
                                        "--results", "--study", "--participant"},
                             .max_positionals = -1,
                             .pass_unknown = true});
  if (!args.empty() && args[0] == "help") return *cmd.parse({"--help"});
  if (const auto done = cmd.parse(args)) return *done;
#ifdef SCS_WITH_GUI
  const scs::app::Args& a = cmd.args();
  scs::ui::GuiOptions options;
  options.robot = a.value("--robot").value_or(options.robot);
  options.scene = a.value("--scene").value_or(options.scene);
  options.template_name = a.value("--template").value_or(options.template_name);
  options.package_paths = a.values("--package-path");
  options.results_db = a.value("--results").value_or(options.results_db);  // the Results window
  options.study = a.value("--study").value_or(options.study);
  options.participant = a.value("--participant").value_or(options.participant);
  return scs::ui::run_gui(argc, argv, options);
#else
  scs::app::error_of("") << "built without the GUI (SCS_BUILD_GUI=OFF)\n" << usage();
  return scs::app::kExitBadInput;
#endif
}
