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

constexpr const char* kEditorUsage =
    "usage: scstudio bench editor [--file FILE.yaml] [--edits N] [--json]\n"
    "\n"
    "Opens the largest shipped template (or FILE) in the Template Editor and types N edits\n"
    "(default 50: a stray letter in a key, then its Backspace), each timed from the key\n"
    "event until its diagnostics are on screen (the debounce included). Reports the median\n"
    "and p90, and the median of the validation alone. Runs offscreen:\n"
    "  QT_QPA_PLATFORM=offscreen scstudio bench editor\n";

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

// What `bench render` measures, as its command line asks.
struct RenderBenchSetup {
  long long frames = 300, warmup = 10;
  double min_fps = 0.0;
  int width = 1280, height = 720;
  render::CameraPreset preset{};
  render::RenderOptions options;
};

// The options, checked; on a bad one its message (the caller exits 2).
std::optional<std::string> render_bench_setup(const Args& args, RenderBenchSetup& s) {
  s.frames = args.integer("--frames", 300);
  s.warmup = args.integer("--warmup", 10);
  const long long msaa = args.integer("--msaa", 0);
  const long long shadow_map = args.integer("--shadow-map", 2048);
  const long long max_tris = args.integer("--max-triangles", -1);
  if (s.frames < 1 || s.warmup < 0 || msaa < 0 || msaa > 16 || shadow_map < 256 ||
      shadow_map > 8192) {
    return "need --frames >= 1, --warmup >= 0, --msaa 0..16, --shadow-map 256..8192";
  }
  const auto shadows = render::shadow_mode_from_name(args.value("--shadows").value_or("auto"));
  if (!shadows) return "bad --shadows (expected auto, off, planar, shadow-map)";
  if (const auto v = args.value("--min-fps")) {
    char* end = nullptr;
    s.min_fps = std::strtod(v->c_str(), &end);
    if (end == v->c_str() || *end != '\0' || !(s.min_fps >= 0.0)) {
      return "bad --min-fps '" + *v + "'";
    }
  }
  const std::string size_text = args.value("--size").value_or("1280x720");
  if (!parse_size(size_text, &s.width, &s.height)) {
    return "bad --size '" + size_text + "' (expected WxH, each 16..8192)";
  }
  const std::string camera_name = args.value("--camera").value_or("iso");
  const auto preset = render::camera_preset_from_name(camera_name);
  if (!preset) return "unknown camera '" + camera_name + "'";
  s.preset = *preset;
  s.options.full_detail = args.has("--full-detail");
  if (max_tris > 0) s.options.max_triangles_per_mesh = static_cast<std::size_t>(max_tris);
  s.options.msaa_samples = static_cast<int>(msaa);
  s.options.shadows = *shadows;
  s.options.shadow_map_size = static_cast<int>(shadow_map);
  return std::nullopt;
}

// The time from process start to the first frame, in its parts.
struct StartupTimes {
  double create_s = 0.0, meshes_s = 0.0, before_load_s = 0.0, startup_s = 0.0, load_s = 0.0;
};

// The timed frames: a quarter turn of the camera over the run; the arm joints sway by up
// to 0.2 rad so the shadow map and every link transform change each frame, as in a live
// session.
Expected<std::vector<double>> time_frames(Session& session, render::OffscreenRenderer& offscreen,
                                          render::Camera camera, const RenderBenchSetup& s) {
  const Robot& robot = *session.robot();
  const Eigen::VectorXd q_home = session.pose();
  const render::VisualAids aids;  // the viewer's defaults
  const std::vector<int> arm = robot.arm_q_indices();
  std::vector<double> frame_ms;
  frame_ms.reserve(static_cast<std::size_t>(s.frames));
  const long long total = s.warmup + s.frames;
  for (long long i = 0; i < total; ++i) {
    const double phase = 2.0 * std::numbers::pi * static_cast<double>(i) / 120.0;
    Eigen::VectorXd q = q_home;
    for (std::size_t k = 0; k < arm.size(); ++k) {
      q[arm[k]] += 0.2 * std::sin(phase + 0.7 * static_cast<double>(k));
    }
    if (Expected<void> posed = session.set_pose(q); !posed) return posed.error();
    const render::FrameState frame = render::still_frame(robot, session.scene(), session.pose());
    camera.orbit(0.5 * std::numbers::pi / static_cast<double>(total), 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    offscreen.render_only(frame, camera, aids);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i >= s.warmup) frame_ms.push_back(ms);
  }
  return frame_ms;
}

void report_render_bench(bool json, const Session& session, render::OffscreenRenderer& offscreen,
                         const RenderBenchSetup& s, const StartupTimes& t,
                         const std::vector<double>& frame_ms) {
  const Robot& robot = *session.robot();
  const Scene* scene = session.scene();
  const double median_ms = quantile(frame_ms, 0.5);
  const double fps = median_ms > 0.0 ? 1000.0 / median_ms : 0.0;
  double mean_ms = 0.0;
  for (double ms : frame_ms) mean_ms += ms / static_cast<double>(frame_ms.size());
  const render::RenderStats stats = offscreen.renderer().stats();
  const std::string robot_name = robot.spec.id.empty() ? robot.model.name : robot.spec.id;
  const double first_frame_s = t.load_s - t.create_s - t.meshes_s;
  if (json) {
    nlohmann::json j;
    j["benchmark"] = "render";
    j["robot"] = robot_name;
    j["scene"] = scene ? scene->name : "none";
    j["width"] = s.width;
    j["height"] = s.height;
    j["frames"] = s.frames;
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
        {"max_triangles_per_mesh", s.options.full_detail ? 0 : s.options.max_triangles_per_mesh},
        {"full_detail", s.options.full_detail}};
    j["msaa_samples"] = offscreen.msaa_samples();
    j["shadows"] = render::to_string(stats.shadows);
    j["shadow_map_size"] = s.options.shadow_map_size;
    j["startup_to_first_frame_s"] = t.startup_s;
    j["startup_breakdown_s"] = {{"process_to_renderer", t.before_load_s},
                                {"context_and_shaders", t.create_s},
                                {"meshes", t.meshes_s},
                                {"first_frame", first_frame_s}};
    j["gl"] = offscreen.gl_description();
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "render benchmark: " << robot_name << " in " << (scene ? scene->name : "no scene")
            << ", " << s.width << "x" << s.height << ", " << s.frames << " frames\n"
            << "  " << offscreen.gl_description() << "\n"
            << "  msaa " << offscreen.msaa_samples() << "x, shadows "
            << render::to_string(stats.shadows) << "\n"
            << "  fps (median): " << fps << "\n"
            << "  frame ms: median " << median_ms << ", p10 " << quantile(frame_ms, 0.1) << ", p90 "
            << quantile(frame_ms, 0.9) << "\n"
            << "  triangles drawn per frame: " << stats.triangles_drawn << " in "
            << stats.draw_calls << " draw calls\n"
            << "  meshes: " << stats.meshes_loaded << " (" << stats.meshes_simplified
            << " simplified), triangles " << stats.source_triangles << " -> "
            << stats.simplified_triangles << "\n"
            << "  startup to first frame: " << t.startup_s << " s (arguments and robot "
            << t.before_load_s << ", context " << t.create_s << ", meshes " << t.meshes_s
            << ", first frame " << first_frame_s << ")\n";
}

int bench_render(const std::vector<std::string>& argv) {
  CommandLine cmd(
      {.name = "bench render",
       .usage = with_robot_ids(kUsage),
       .values = {"--robot", "--scene", "--size", "--camera", "--shadows", "--min-fps",
                  "--package-path", "--ee"},
       .integers = {"--frames", "--warmup", "--max-triangles", "--msaa", "--shadow-map"},
       .switches = {"--full-detail"},
       .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  RenderBenchSetup s;
  if (const auto problem = render_bench_setup(cmd.args(), s)) return cmd.fail(*problem);
  const std::unique_ptr<Session> session = display_session_from(cmd.args(), cmd.name());
  if (!session) return kExitBadInput;
  const auto app = render::make_gui_application();
  if (!app) return cmd.fail(app.error().message, kExitCheckFailed);
  using Clock = std::chrono::steady_clock;
  StartupTimes t;
  const auto t_load = Clock::now();
  auto created = render::OffscreenRenderer::create(s.width, s.height, s.options);
  if (!created) return cmd.fail(created.error().message, kExitCheckFailed);
  const std::unique_ptr<render::OffscreenRenderer> offscreen = std::move(created.value());
  t.create_s = std::chrono::duration<double>(Clock::now() - t_load).count();
  (void)show_session(offscreen->renderer(), *session);
  t.meshes_s = std::chrono::duration<double>(Clock::now() - t_load).count() - t.create_s;
  t.before_load_s = seconds_since_process_start() - t.create_s - t.meshes_s;
  const render::FrameState frame =
      render::still_frame(*session->robot(), session->scene(), session->pose());
  const render::Camera camera = render::framing_camera(s.preset, frame);
  offscreen->render_only(frame, camera, render::VisualAids{});
  t.startup_s = seconds_since_process_start();
  t.load_s = std::chrono::duration<double>(Clock::now() - t_load).count();

  const Expected<std::vector<double>> frame_ms = time_frames(*session, *offscreen, camera, s);
  if (!frame_ms) return cmd.fail(frame_ms.error().str(), kExitCheckFailed);
  report_render_bench(cmd.args().json(), *session, *offscreen, s, t, *frame_ms);
  const double median_ms = quantile(*frame_ms, 0.5);
  const double fps = median_ms > 0.0 ? 1000.0 / median_ms : 0.0;
  if (fps < s.min_fps) {
    cmd.error() << "median " << fps << " fps is below --min-fps " << s.min_fps << "\n";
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
  CommandLine cmd({.name = "bench gui",
                   .usage = kGuiUsage,
                   .values = {"--seconds", "--warmup", "--template", "--control", "--robot",
                              "--scene", "--size"},
                   .switches = {"--autonomy"},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const auto fail = [&cmd](const std::string& message) { return cmd.usage_error(message); };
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
  if (!r.ok()) return cmd.fail(r.error().message, kExitCheckFailed);
  if (args.json()) {
    std::cout << gui_json(*r, o).dump(2) << "\n";
  } else {
    print_gui(*r);
  }
  return kExitOk;
}

int bench_editor(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "bench editor",
                   .usage = kEditorUsage,
                   .values = {"--file"},
                   .integers = {"--edits"},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  ui::EditorBenchOptions options;
  options.file = args.value("--file").value_or("");
  const long long edits = args.integer("--edits", 50);
  if (edits < 1 || edits > 100000) return cmd.usage_error("--edits must lie in 1..100000");
  options.edits = static_cast<int>(edits);
  const Expected<ui::EditorBenchResult> r = ui::run_editor_bench(options);
  if (!r.ok()) return cmd.fail(r.error().str());
  if (args.json()) {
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
#ifdef SCS_WITH_GUI
  const std::vector<Subcommand> benchmarks = {
      {"render", bench_render}, {"gui", bench_gui}, {"editor", bench_editor}};
#else
  const auto without_gui = [](const std::string& name) {
    return Subcommand{name, [name](const std::vector<std::string>&) {
                        error_of("bench " + name)
                            << "built without the GUI/renderer (SCS_BUILD_GUI=OFF)\n";
                        return kExitBadInput;
                      }};
  };
  const std::vector<Subcommand> benchmarks = {without_gui("render"), without_gui("gui"),
                                              without_gui("editor")};
#endif
  return dispatch_subcommand("bench", with_robot_ids(kUsage) + kGuiUsage + "\n" + kEditorUsage,
                             benchmarks, args, "benchmark");
}

}  // namespace scs::app
