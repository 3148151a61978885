#pragma once
// Entry point of the GUI, called by app/main.cpp when no subcommand is given.
#include <string>
#include <vector>

namespace scs::ui {

struct GuiOptions {
  std::string robot = "panda";  // id in RobotRegistry::builtin(), or a path to a .urdf file
  std::string scene = "table";  // scene id; shown only until the simulation issue loads scenes
  std::vector<std::string> package_paths;  // "NAME=DIR", as given to --package-path
};

// Creates the QApplication and the MainWindow, loads options.robot, runs the event loop.
// Returns the exit code of QApplication::exec().
int run_gui(int argc, char** argv, const GuiOptions& options);

}  // namespace scs::ui
