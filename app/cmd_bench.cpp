// scstudio bench render: the renderer's frame rate on this machine, real frames of the
// real scene with the camera orbiting and the arm moving.
// scstudio bench gui: the same for the real main window, with the simulation running
// (ui/gui_bench.h does the driving and measuring).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "app/args.h"
#include "app/commands.h"
#include "app/render_cli.h"
#include "app/robot_options.h"
#include "core/common/quantile.h"
#include "core/robot/robot_registry.h"

#ifdef SCS_WITH_GUI
#include "render/gui_application.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#include "ui/editor_bench.h"
#include "ui/gui_bench.h"
#endif

namespace scs::app {

namespace {

constexpr const char* kGuiUsage =
    "usage: scstudio bench gui [--seconds S] [--warmup S] [--template T [--autonomy]]\n"
    "                          [--control direct|classic|adaptive-dof|arbitration]\n"
    "                          [--robot ID] [--scene NAME] [--size WxH] [--json]\n"
    "\n"
    "Opens the real main window (default 1280x720, every dock open, the docks of the running\n"
    "control raised) and drives it: by default the table scene with the grasp template and\n"
    "its automaton driving (a new trial when the goal is reached); with --template T and no\n"
    "--autonomy, or with --control, a scripted user holds W, A, S, D in turn. The camera\n"
    "turns a quarter orbit over the run. After the warm-up (default 2 s) it measures for S\n"
    "seconds (default 10) and reports `fps` (median over the seconds of the frames the\n"
    "viewport presented in each), `fps_p10`, the simulation's `real_time_factor`, and\n"
    "`busiest_frame_ms` (the most CPU time the GUI thread spent between two presented\n"
    "frames). Needs an X display with a 24-bit screen larger than the window, e.g.\n"
    "  xvfb-run -a --server-args='-screen 0 1600x1000x24' scstudio bench gui --json\n";

constexpr const char* kUsage =
    "usage: scstudio bench render [--robot ROBOTS|FILE.urdf] [--scene NAME|FILE|none]\n"
    "                             [--size WxH] [--frames N] [--warmup N] [--camera PRESET]\n"
    "                             [--max-triangles N] [--full-detail] [--msaa N]\n"
    "                             [--shadows MODE] [--shadow-map N] [--min-fps F]\n"
    "                             [--package-path NAME=DIR]... [--ee LINK] [--json]\n"
    "\n"
    "Renders N frames offscreen (after a warm-up) while the camera orbits slowly and the\n"
    "arm sways about its home posture, timing each frame to glFinish, and reports the\n"
    "median frame rate (`fps`), the 10th/90th percentile frame times, the triangles drawn,\n"
    "the mesh simplification and the time from process start to the first finished frame.\n"
    "Needs an X display (xvfb-run -a on a headless machine).\n"
    "  --size WxH         default 1280x720\n"
    "  --frames N         timed frames (default 300); --warmup N untimed first (default 10)\n"
    "  --max-triangles N  level-of-detail budget per mesh file (default: the renderer's)\n"
    "  --msaa N           anti-aliasing samples; 0 (default) = the viewer's choice: 4 on a\n"
    "                     GPU, 1 on a software rasteriser\n"
    "  --shadows MODE     auto (default: shadow-map on a GPU, planar in software), off,\n"
    "                     planar, shadow-map; --shadow-map N: its size in texels (2048)\n"
    "  --min-fps F        exit 1 if the median frame rate is below F\n"
    "\n";

}  // namespace

#ifdef SCS_WITH_GUI

namespace {

// Seconds since this process started (kernel start time, so dynamic loading and static
// initialisation count too); falls back to 0 if /proc is unavailable.
double seconds_since_process_start() {
  std::FILE* f = std::fopen("/proc/self/stat", "r");
  if (f == nullptr) return 0.0;
  char buf[1024] = {};
  const std::size_t n = std::fread(buf, 1, sizeof(buf) - 1, f);
  std::fclose(f);
  const std::string text(buf, n);
  const auto paren = text.rfind(')');  // the command name may contain spaces
  if (paren == std::string::npos) return 0.0;
  // paren + 1 is the space before field 3 (state); field 22 (starttime, clock ticks
  // after boot) follows 19 spaces later.
  std::size_t pos = paren + 1;
  for (int i = 0; i < 19 && pos != std::string::npos; ++i) pos = text.find(' ', pos + 1);
  if (pos == std::string::npos) return 0.0;
  const double start_ticks = std::strtod(text.c_str() + pos + 1, nullptr);
  timespec now{};
  clock_gettime(CLOCK_BOOTTIME, &now);
  const double ticks_per_s = static_cast<double>(sysconf(_SC_CLK_TCK));
  const double since_boot =
      static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
  return std::max(0.0, since_boot - start_ticks / ticks_per_s);
}

int bench_render(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--robot", "--scene", "--size", "--frames", "--warmup", "--camera", "--max-triangles",
             "--msaa", "--shadows", "--shadow-map", "--min-fps", "--package-path", "--ee"},
            {"--full-detail", "--json", "--help"});
  if (args.has("--help")) {
    std::cout << with_robot_ids(kUsage);
    return kExitOk;
  }
  const long long frames = args.integer("--frames", 300);
  const long long warmup = args.integer("--warmup", 10);
  const long long msaa = args.integer("--msaa", 0);
  const long long shadow_map = args.integer("--shadow-map", 2048);
  const long long max_tris = args.integer("--max-triangles", -1);
  if (!args.ok() || !args.positionals().empty()) {
    std::cerr << "scstudio bench render: "
              << (args.ok() ? "unexpected argument '" + args.positionals()[0] + "'" : args.error())
              << "\n"
              << with_robot_ids(kUsage);
    return kExitBadInput;
  }
  if (frames < 1 || warmup < 0 || msaa < 0 || msaa > 16 || shadow_map < 256 || shadow_map > 8192) {
    std::cerr << "scstudio bench render: need --frames >= 1, --warmup >= 0, --msaa 0..16, "
                 "--shadow-map 256..8192\n";
    return kExitBadInput;
  }
  const auto shadows = render::shadow_mode_from_name(args.value("--shadows").value_or("auto"));
  if (!shadows) {
    std::cerr << "scstudio bench render: bad --shadows (expected auto, off, planar, shadow-map)\n";
    return kExitBadInput;
  }
  double min_fps = 0.0;
  if (const auto v = args.value("--min-fps")) {
    char* end = nullptr;
    min_fps = std::strtod(v->c_str(), &end);
    if (end == v->c_str() || *end != '\0' || !(min_fps >= 0.0)) {
      std::cerr << "scstudio bench render: bad --min-fps '" << *v << "'\n";
      return kExitBadInput;
    }
  }
  int width = 1280, height = 720;
  const std::string size_text = args.value("--size").value_or("1280x720");
  if (!parse_size(size_text, &width, &height)) {
    std::cerr << "scstudio bench render: bad --size '" << size_text
              << "' (expected WxH, each 16..8192)\n";
    return kExitBadInput;
  }
  const std::string camera_name = args.value("--camera").value_or("iso");
  const auto preset = render::camera_preset_from_name(camera_name);
  if (!preset) {
    std::cerr << "scstudio bench render: unknown camera '" << camera_name << "'\n";
    return kExitBadInput;
  }
  const std::unique_ptr<Session> session = display_session_from(args, "bench render");
  if (!session) return kExitBadInput;
  const Robot& robot = *session->robot();
  const Scene* scene = session->scene();  // null: --scene none
  const Scene kNoScene;                   // what the renderer draws then: the floor

  std::string error;
  const auto app = render::make_gui_application(&error);
  if (!error.empty()) {
    std::cerr << "scstudio bench render: " << error << "\n";
    return kExitCheckFailed;
  }
  render::RenderOptions options;
  options.full_detail = args.has("--full-detail");
  if (max_tris > 0) options.max_triangles_per_mesh = static_cast<std::size_t>(max_tris);
  options.msaa_samples = static_cast<int>(msaa);
  options.shadows = *shadows;
  options.shadow_map_size = static_cast<int>(shadow_map);

  using Clock = std::chrono::steady_clock;
  const auto t_load = Clock::now();
  auto offscreen = render::OffscreenRenderer::create(width, height, options, &error);
  if (!offscreen) {
    std::cerr << "scstudio bench render: " << error << "\n";
    return kExitCheckFailed;
  }
  const double create_s = std::chrono::duration<double>(Clock::now() - t_load).count();
  std::vector<std::string> warnings = offscreen->renderer().set_robot(robot.model, robot.tcp_link);
  for (std::string& w : offscreen->renderer().set_scene(scene != nullptr ? *scene : kNoScene)) {
    warnings.push_back(std::move(w));
  }
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  const double meshes_s = std::chrono::duration<double>(Clock::now() - t_load).count() - create_s;
  const double before_load_s = seconds_since_process_start() - create_s - meshes_s;
  const Eigen::VectorXd q_home = session->pose();
  render::FrameState frame = render::still_frame(robot, scene, q_home);
  render::Camera camera = render::framing_camera(*preset, frame);
  render::VisualAids aids;  // the viewer's defaults
  offscreen->render_only(frame, camera, aids);
  const double startup_s = seconds_since_process_start();
  const double load_s = std::chrono::duration<double>(Clock::now() - t_load).count();

  // A quarter turn of the camera over the run; the arm joints sway by up to 0.2 rad so
  // the shadow map and every link transform change each frame, as in a live session.
  const std::vector<int> arm = robot.arm_q_indices();
  std::vector<double> frame_ms;
  frame_ms.reserve(static_cast<std::size_t>(frames));
  const long long total = warmup + frames;
  for (long long i = 0; i < total; ++i) {
    const double phase = 2.0 * std::numbers::pi * static_cast<double>(i) / 120.0;
    Eigen::VectorXd q = q_home;
    for (std::size_t k = 0; k < arm.size(); ++k) {
      q[arm[k]] += 0.2 * std::sin(phase + 0.7 * static_cast<double>(k));
    }
    if (Expected<void> posed = session->set_pose(q); !posed) {
      std::cerr << "scstudio bench render: " << posed.error().str() << "\n";
      return kExitCheckFailed;
    }
    frame = render::still_frame(robot, scene, session->pose());
    camera.orbit(0.5 * std::numbers::pi / static_cast<double>(total), 0.0);
    const auto t0 = Clock::now();
    offscreen->render_only(frame, camera, aids);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (i >= warmup) frame_ms.push_back(ms);
  }
  const double median_ms = quantile(frame_ms, 0.5);
  const double fps = median_ms > 0.0 ? 1000.0 / median_ms : 0.0;
  double mean_ms = 0.0;
  for (double ms : frame_ms) mean_ms += ms / static_cast<double>(frame_ms.size());
  const render::RenderStats stats = offscreen->renderer().stats();

  if (args.has("--json")) {
    nlohmann::json j;
    j["benchmark"] = "render";
    j["robot"] = robot.spec.id.empty() ? robot.model.name : robot.spec.id;
    j["scene"] = scene ? scene->name : "none";
    j["width"] = width;
    j["height"] = height;
    j["frames"] = frames;
    j["fps"] = fps;
    j["frame_ms"] = {{"median", median_ms},
                     {"p10", quantile(frame_ms, 0.1)},
                     {"p90", quantile(frame_ms, 0.9)},
                     {"mean", mean_ms}};
    j["triangles_drawn"] = stats.triangles_drawn;
    j["draw_calls"] = stats.draw_calls;
    j["simplification"] = {
        {"meshes", stats.meshes_loaded},
        {"meshes_simplified", stats.meshes_simplified},
        {"source_triangles", stats.source_triangles},
        {"simplified_triangles", stats.simplified_triangles},
        {"max_triangles_per_mesh", options.full_detail ? 0 : options.max_triangles_per_mesh},
        {"full_detail", options.full_detail}};
    j["msaa_samples"] = offscreen->msaa_samples();
    j["shadows"] = render::to_string(stats.shadows);
    j["shadow_map_size"] = options.shadow_map_size;
    j["startup_to_first_frame_s"] = startup_s;
    j["startup_breakdown_s"] = {{"process_to_renderer", before_load_s},
                                {"context_and_shaders", create_s},
                                {"meshes", meshes_s},
                                {"first_frame", load_s - create_s - meshes_s}};
    j["gl"] = offscreen->gl_description();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "render benchmark: " << (robot.spec.id.empty() ? robot.model.name : robot.spec.id)
              << " in " << (scene ? scene->name : "no scene") << ", " << width << "x" << height
              << ", " << frames << " frames\n"
              << "  " << offscreen->gl_description() << "\n"
              << "  msaa " << offscreen->msaa_samples() << "x, shadows "
              << render::to_string(stats.shadows) << "\n"
              << "  fps (median): " << fps << "\n"
              << "  frame ms: median " << median_ms << ", p10 " << quantile(frame_ms, 0.1)
              << ", p90 " << quantile(frame_ms, 0.9) << "\n"
              << "  triangles drawn per frame: " << stats.triangles_drawn << " in "
              << stats.draw_calls << " draw calls\n"
              << "  meshes: " << stats.meshes_loaded << " (" << stats.meshes_simplified
              << " simplified), triangles " << stats.source_triangles << " -> "
              << stats.simplified_triangles << "\n"
              << "  startup to first frame: " << startup_s << " s (arguments and robot "
              << before_load_s << ", context " << create_s << ", meshes " << meshes_s
              << ", first frame " << load_s - create_s - meshes_s << ")\n";
  }
  if (fps < min_fps) {
    std::cerr << "scstudio bench render: median " << fps << " fps is below --min-fps " << min_fps
              << "\n";
    return kExitCheckFailed;
  }
  return kExitOk;
}

std::optional<double> seconds_arg(const Args& args, const std::string& flag, double fallback) {
  const auto v = args.value(flag);
  if (!v) return fallback;
  char* end = nullptr;
  const double s = std::strtod(v->c_str(), &end);
  if (end == v->c_str() || *end != '\0' || !std::isfinite(s)) return std::nullopt;
  return s;
}

nlohmann::json gui_json(const ui::GuiBenchResult& r, const ui::GuiBenchOptions& o) {
  nlohmann::json j;
  j["benchmark"] = "gui";
  j["control"] = r.control;
  j["robot"] = o.robot;
  j["scene"] = o.scene;
  j["seconds"] = o.seconds;
  j["fps"] = r.fps;
  j["fps_p10"] = r.fps_p10;
  j["frames_per_second"] = r.frames_per_second;
  j["frames"] = r.frames;
  j["real_time_factor"] = r.real_time_factor;
  j["dropped_s"] = r.dropped_s;
  j["cpu_cores"] = {{"process", r.process_cores},
                    {"gui_thread", r.gui_thread_cores},
                    {"sim_thread", r.sim_thread_cores},
                    {"other_threads", r.other_threads_cores}};
  j["busiest_frame_ms"] = r.busiest_frame_ms;
  j["median_frame_busy_ms"] = r.median_frame_busy_ms;
  j["median_paint_ms"] = r.median_paint_ms;
  j["window"] = {{"width", r.window_width_px}, {"height", r.window_height_px}};
  j["viewport"] = {{"width", r.viewport_width_px}, {"height", r.viewport_height_px}};
  j["msaa_samples"] = r.msaa_samples;
  j["shadows"] = r.shadows;
  j["gl"] = r.gl;
  j["docks_shown"] = r.docks_shown;
  j["docks_visible"] = r.docks_visible;
  j["status_bar"] = {{"fps", r.status_fps}, {"rtf", r.status_rtf}};
  j["new_trials"] = r.new_trials;
  j["errors"] = r.errors;
  double load[3] = {0.0, 0.0, 0.0};
  if (getloadavg(load, 3) == 3) j["load_average"] = {load[0], load[1], load[2]};
  return j;
}

void print_gui(const ui::GuiBenchResult& r) {
  std::cout << "gui benchmark: " << r.control << ", window " << r.window_width_px << "x"
            << r.window_height_px << " (viewport " << r.viewport_width_px << "x"
            << r.viewport_height_px << ")\n"
            << "  " << r.gl << "\n"
            << "  msaa " << r.msaa_samples << "x, shadows " << r.shadows << "\n"
            << "  fps (median of per-second counts): " << r.fps << ", p10 " << r.fps_p10 << " ("
            << r.frames << " frames)\n"
            << "  real-time factor: " << r.real_time_factor << " (dropped " << r.dropped_s
            << " s)\n"
            << "  CPU cores used: " << r.process_cores << " (GUI thread " << r.gui_thread_cores
            << ", sim thread " << r.sim_thread_cores << ", other threads " << r.other_threads_cores
            << ")\n"
            << "  GUI thread per frame: busiest " << r.busiest_frame_ms << " ms, median "
            << r.median_frame_busy_ms << " ms CPU; paintGL median " << r.median_paint_ms << " ms\n"
            << "  status bar: " << r.status_fps << " | " << r.status_rtf << "\n";
  for (const std::string& e : r.errors) std::cout << "  error: " << e << "\n";
}

int bench_gui(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--seconds", "--warmup", "--template", "--control", "--robot", "--scene", "--size"},
            {"--autonomy", "--json", "--help"});
  if (args.has("--help")) {
    std::cout << kGuiUsage;
    return kExitOk;
  }
  const auto fail = [](const std::string& message) {
    std::cerr << "scstudio bench gui: " << message << "\n" << kGuiUsage;
    return kExitBadInput;
  };
  if (!args.ok()) return fail(args.error());
  if (!args.positionals().empty())
    return fail("unexpected argument '" + args.positionals()[0] + "'");
  ui::GuiBenchOptions o;
  const auto seconds = seconds_arg(args, "--seconds", o.seconds);
  const auto warmup = seconds_arg(args, "--warmup", o.warmup_s);
  if (!seconds || *seconds < 1.0 || *seconds > 3600.0) return fail("need --seconds in [1, 3600]");
  if (!warmup || *warmup < 0.0 || *warmup > 600.0) return fail("need --warmup in [0, 600]");
  o.seconds = *seconds;
  o.warmup_s = *warmup;
  o.robot = args.value("--robot").value_or(o.robot);
  o.scene = args.value("--scene").value_or(o.scene);
  if (const auto c = args.value("--control")) {
    if (args.has("--template") || args.has("--autonomy")) {
      return fail("--control runs instead of a template: no --template or --autonomy with it");
    }
    if (*c != "direct" && *c != "classic" && *c != "adaptive-dof" && *c != "arbitration") {
      return fail("unknown --control '" + *c +
                  "' (expected direct, classic, adaptive-dof or arbitration)");
    }
    o.control = *c;
    o.template_name.clear();
    o.autonomy = false;
  } else if (const auto t = args.value("--template")) {
    o.template_name = *t;
    o.autonomy = args.has("--autonomy");
  }
  const std::string size_text = args.value("--size").value_or("1280x720");
  if (!parse_size(size_text, &o.width_px, &o.height_px)) {
    return fail("bad --size '" + size_text + "' (expected WxH, each 16..8192)");
  }
  Expected<ui::GuiBenchResult> r = ui::run_gui_bench(o);
  if (!r.ok()) {
    std::cerr << "scstudio bench gui: " << r.error().message << "\n";
    return kExitCheckFailed;
  }
  if (args.has("--json")) {
    std::cout << gui_json(*r, o).dump(2) << "\n";
  } else {
    print_gui(*r);
  }
  return kExitOk;
}

constexpr const char* kEditorUsage =
    "usage: scstudio bench editor [--file FILE.yaml] [--edits N] [--json]\n"
    "\n"
    "Opens the largest shipped template (or FILE) in the Template Editor and types N edits\n"
    "(default 50: a stray letter in a key, then its Backspace), each timed from the key\n"
    "event until its diagnostics are on screen (the debounce included). Reports the median\n"
    "and p90, and the median of the validation alone. Runs offscreen:\n"
    "  QT_QPA_PLATFORM=offscreen scstudio bench editor\n";

int bench_editor(const std::vector<std::string>& argv) {
  Args args(argv, {"--file", "--edits"}, {"--json", "--help"});
  if (args.has("--help")) {
    std::cout << kEditorUsage;
    return kExitOk;
  }
  ui::EditorBenchOptions options;
  options.file = args.value("--file").value_or("");
  options.edits = static_cast<int>(args.integer("--edits", 50));
  if (!args.ok() || !args.positionals().empty() || options.edits < 1) {
    std::cerr << "scstudio bench editor: "
              << (args.ok() ? std::string("bad arguments") : args.error()) << "\n"
              << kEditorUsage;
    return kExitBadInput;
  }
  const Expected<ui::EditorBenchResult> r = ui::run_editor_bench(options);
  if (!r.ok()) {
    std::cerr << "scstudio bench editor: " << r.error().str() << "\n";
    return kExitBadInput;
  }
  if (args.has("--json")) {
    nlohmann::json j;
    j["benchmark"] = "editor";
    j["file"] = r->file;
    j["lines"] = r->lines;
    j["edits"] = r->edits;
    j["debounce_ms"] = r->debounce_ms;
    j["median_keystroke_to_shown_ms"] = r->median_keystroke_to_shown_ms;
    j["p90_keystroke_to_shown_ms"] = r->p90_keystroke_to_shown_ms;
    j["median_validate_ms"] = r->median_validate_ms;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "editor benchmark: " << r->file << " (" << r->lines << " lines), " << r->edits
              << " edits\n"
              << "  keystroke to diagnostics shown: median " << r->median_keystroke_to_shown_ms
              << " ms, p90 " << r->p90_keystroke_to_shown_ms << " ms (debounce " << r->debounce_ms
              << " ms)\n"
              << "  validation alone: median " << r->median_validate_ms << " ms\n";
  }
  return kExitOk;
}

}  // namespace

#endif

int cmd_bench(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << with_robot_ids(kUsage) << kGuiUsage;
    return args.empty() ? kExitBadInput : kExitOk;
  }
  if (args[0] != "render" && args[0] != "gui" && args[0] != "editor") {
    std::cerr << "scstudio bench: unknown benchmark '" << args[0]
              << "' (expected: render, gui, editor)\n";
    return kExitBadInput;
  }
#ifdef SCS_WITH_GUI
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "editor") return bench_editor(rest);
  return args[0] == "gui" ? bench_gui(rest) : bench_render(rest);
#else
  std::cerr << "scstudio bench " << args[0]
            << ": built without the GUI/renderer (SCS_BUILD_GUI=OFF)\n";
  return kExitBadInput;
#endif
}

}  // namespace scs::app
