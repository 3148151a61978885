#pragma once
// `scstudio bench gui`: the real main window at a fixed size, driven as in a session (by
// default the table scene, the grasp template and the automaton driving), with every dock
// shown; measures what a participant sees: the frames the viewport presented each second,
// whether the simulation kept real time, and the GUI thread's busiest frame.
//
// The camera turns a quarter orbit over the run (as `bench render` does), so every frame
// has something new to draw: the rate measured is what the window can present, not how
// often the scene happened to change.
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs::ui {

struct GuiBenchOptions {
  double seconds = 10.0;  // measured, after the warm-up
  double warmup_s = 2.0;  // loading, the first frames, shader compilation
  std::string robot = "panda";
  std::string scene = "table";
  // A template to run ("" = none), and whether its automaton drives; when it does not,
  // a scripted user holds motion keys in turn.
  std::string template_name = "grasp";
  bool autonomy = true;
  // Instead of a template: "direct", "classic", "adaptive-dof" or "arbitration", driven
  // by the scripted user's keys. "" = the template.
  std::string control;
  int width_px = 1280;  // the main window
  int height_px = 720;
};

struct GuiBenchResult {
  double fps = 0.0;      // median over the measured seconds of the frames presented in each
  double fps_p10 = 0.0;  // 10th percentile of the same
  std::vector<int> frames_per_second;
  int frames = 0;
  double real_time_factor = 0.0;  // simulated / wall time over the measurement
  double dropped_s = 0.0;         // simulated time the runner dropped to keep up
  // Where the CPU went, in cores (CPU seconds per wall second) over the measurement: the
  // whole process, the GUI thread, the sim thread, and the rest (the rasteriser's worker
  // threads on llvmpipe). A 2-core machine has 2.
  double process_cores = 0.0;
  double gui_thread_cores = 0.0;
  double sim_thread_cores = 0.0;
  double other_threads_cores = 0.0;
  // GUI thread: its CPU time between two presented frames (the most, the median).
  double busiest_frame_ms = 0.0;
  double median_frame_busy_ms = 0.0;
  double median_paint_ms = 0.0;  // the viewport's paintGL (the renderer's frame)
  int viewport_width_px = 0;
  int viewport_height_px = 0;
  int window_width_px = 0;
  int window_height_px = 0;
  int msaa_samples = 0;
  std::string shadows;
  std::string gl;
  std::vector<std::string> docks_shown;    // not closed (tabbed ones included)
  std::vector<std::string> docks_visible;  // on screen (the raised tab of each stack)
  std::string status_fps;                  // the status bar's texts at the end
  std::string status_rtf;
  std::string control;              // what drove: "grasp + automaton", "adaptive-dof", ...
  int new_trials = 0;               // goals the automaton reached (each a reset, warm-up included)
  std::vector<std::string> errors;  // what the window would have shown in error dialogs
};

// Needs an X display with OpenGL (xvfb-run -a with a 24-bit screen at least as large as
// the window). Creates the QApplication if none exists. Settings are read from and
// written to a temporary directory: the user's saved layout does not change the result.
[[nodiscard]] Expected<GuiBenchResult> run_gui_bench(const GuiBenchOptions& options);

}  // namespace scs::ui
