// scstudio: no subcommand opens the GUI; subcommands run headless.
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#ifdef SCS_WITH_GUI
#include "ui/gui_main.h"
#endif

namespace {

constexpr const char* kUsage =
    "usage: scstudio [--robot ID|FILE] [--scene NAME|FILE] [--template NAME]\n"
    "                [--package-path NAME=DIR]... [--results STUDY.db]\n"
    "                [--study DB|PROTOCOL [--participant ID]]   (the Study dock opens it)\n"
    "       scstudio SUBCOMMAND [options]   (each subcommand has --help)\n"
    "\n"
    "Without a subcommand, opens the Shared Control Studio window on the default scene\n"
    "(--results: and the Results window on a study database).\n"
    "Subcommands:\n"
    "  urdf-info   describe a robot (URDF file or shipped robot id)\n"
    "  run         run the simulation headless and print a summary\n"
    "  screenshot  render one frame offscreen to an image (needs X: xvfb-run -a)\n"
    "  bench       benchmarks: `bench render` the renderer's frame rate, `bench gui` the window's\n"
    "              (needs X: xvfb-run -a)\n"
    "  validate    check template and study protocol files (every error of every file)\n"
    "  trials      the automaton's experiments (Table II): random starts, success rates\n"
    "  dof-study   the Shelf task with a scripted user, classic vs adaptive DoF control\n"
    "  train-agent train the reach task's deep Q-network (arbitration study) and save it\n"
    "  arbitration-study  reach and grasp with scripted users, arbitration methods compared\n"
    "  study       run a study session headless (study run), summarise a study (study summary)\n"
    "  export      a study database as tidy CSV files with a datapackage.json\n"
    "  replay      run a logged study trial again and compare its final state bit for bit\n"
    "  batch       sweeps of headless runs (batch run), shard merges, SLURM job arrays\n"
    "  reproduce   the papers' experiments as batch sweeps, into a report with figures\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
    std::cout << kUsage;
    return 0;
  }
  if (!args.empty() && args[0].rfind("-", 0) != 0) {
    const std::string cmd = args[0];
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (cmd == "urdf-info") return scs::app::cmd_urdf_info(rest);
    if (cmd == "run") return scs::app::cmd_run(rest);
    if (cmd == "screenshot") return scs::app::cmd_screenshot(rest);
    if (cmd == "bench") return scs::app::cmd_bench(rest);
    if (cmd == "validate") return scs::app::cmd_validate(rest);
    if (cmd == "trials") return scs::app::cmd_trials(rest);
    if (cmd == "dof-study") return scs::app::cmd_dof_study(rest);
    if (cmd == "train-agent") return scs::app::cmd_train_agent(rest);
    if (cmd == "arbitration-study") return scs::app::cmd_arbitration_study(rest);
    if (cmd == "study") return scs::app::cmd_study(rest);
    if (cmd == "export") return scs::app::cmd_export(rest);
    if (cmd == "replay") return scs::app::cmd_replay(rest);
    if (cmd == "batch") return scs::app::cmd_batch(rest);
    if (cmd == "reproduce") return scs::app::cmd_reproduce(rest);
    std::cerr << "scstudio: unknown subcommand '" << cmd << "'\n" << kUsage;
    return scs::app::kExitBadInput;
  }
#ifdef SCS_WITH_GUI
  scs::ui::GuiOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--robot" && has_value) {
      options.robot = args[++i];
    } else if (args[i] == "--scene" && has_value) {
      options.scene = args[++i];
    } else if (args[i] == "--template" && has_value) {
      options.template_name = args[++i];
    } else if (args[i] == "--package-path" && has_value) {
      options.package_paths.push_back(args[++i]);
    } else if (args[i] == "--results" && has_value) {
      options.results_db = args[++i];  // opens the Results window on it
    } else if (args[i] == "--study" && has_value) {
      options.study = args[++i];
    } else if (args[i] == "--participant" && has_value) {
      options.participant = args[++i];
    }
    // Anything else is left to Qt (e.g. -platform, -style).
  }
  return scs::ui::run_gui(argc, argv, options);
#else
  std::cerr << "scstudio was built without the GUI (SCS_BUILD_GUI=OFF)\n" << kUsage;
  return scs::app::kExitBadInput;
#endif
}
