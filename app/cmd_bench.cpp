// scstudio bench render: the renderer's frame rate on this machine, real frames of the
// real scene with the camera orbiting and the arm moving.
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

#include "app/args.h"
#include "app/commands.h"
#include "app/render_cli.h"
#include "app/robot_options.h"
#include "core/robot/robot_registry.h"

#ifdef SCS_WITH_GUI
#include "render/gui_application.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#endif

namespace scs::app {

namespace {

constexpr const char* kUsage =
    "usage: scstudio bench render [--robot panda|jaco|FILE.urdf] [--scene NAME|FILE|none]\n"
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
    "  --min-fps F        exit 1 if the median frame rate is below F\n";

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

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

int bench_render(const std::vector<std::string>& argv) {
  Args args(argv,
            {"--robot", "--scene", "--size", "--frames", "--warmup", "--camera", "--max-triangles",
             "--msaa", "--shadows", "--shadow-map", "--min-fps", "--package-path", "--ee"},
            {"--full-detail", "--json", "--help"});
  if (args.has("--help")) {
    std::cout << kUsage;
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
              << kUsage;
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
  const auto urdf_options = urdf_options_from(args, "bench render");
  if (!urdf_options) return kExitBadInput;
  auto robot = resolve_robot(args.value("--robot").value_or("panda"), *urdf_options,
                             args.value("--ee").value_or(""));
  if (!robot) {
    std::cerr << "scstudio bench render: " << robot.error().str() << "\n";
    return kExitBadInput;
  }
  bool no_scene = false;
  const auto scene =
      resolve_scene_arg(args.value("--scene").value_or("table"), "bench render", &no_scene);
  if (!scene) return kExitBadInput;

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
  std::vector<std::string> warnings =
      offscreen->renderer().set_robot(robot->model, robot->tcp_link);
  for (std::string& w : offscreen->renderer().set_scene(*scene)) warnings.push_back(std::move(w));
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  const double meshes_s = std::chrono::duration<double>(Clock::now() - t_load).count() - create_s;
  const double before_load_s = seconds_since_process_start() - create_s - meshes_s;
  const Scene* scene_ptr = no_scene ? nullptr : &*scene;
  const Eigen::VectorXd q_home = robot->home_q();
  render::FrameState frame = render::still_frame(*robot, scene_ptr, q_home);
  render::Camera camera = render::framing_camera(*preset, frame);
  render::VisualAids aids;  // the viewer's defaults
  offscreen->render_only(frame, camera, aids);
  const double startup_s = seconds_since_process_start();
  const double load_s = std::chrono::duration<double>(Clock::now() - t_load).count();

  // A quarter turn of the camera over the run; the arm joints sway by up to 0.2 rad so
  // the shadow map and every link transform change each frame, as in a live session.
  const std::vector<int> arm = robot->arm_q_indices();
  std::vector<double> frame_ms;
  frame_ms.reserve(static_cast<std::size_t>(frames));
  const long long total = warmup + frames;
  for (long long i = 0; i < total; ++i) {
    const double phase = 2.0 * std::numbers::pi * static_cast<double>(i) / 120.0;
    Eigen::VectorXd q = q_home;
    for (std::size_t k = 0; k < arm.size(); ++k) {
      q[arm[k]] += 0.2 * std::sin(phase + 0.7 * static_cast<double>(k));
    }
    frame = render::still_frame(*robot, scene_ptr, q);
    camera.orbit(0.5 * std::numbers::pi / static_cast<double>(total), 0.0);
    const auto t0 = Clock::now();
    offscreen->render_only(frame, camera, aids);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (i >= warmup) frame_ms.push_back(ms);
  }
  const double median_ms = percentile(frame_ms, 0.5);
  const double fps = median_ms > 0.0 ? 1000.0 / median_ms : 0.0;
  double mean_ms = 0.0;
  for (double ms : frame_ms) mean_ms += ms / static_cast<double>(frame_ms.size());
  const render::RenderStats stats = offscreen->renderer().stats();

  if (args.has("--json")) {
    nlohmann::json j;
    j["benchmark"] = "render";
    j["robot"] = robot->spec.id.empty() ? robot->model.name : robot->spec.id;
    j["scene"] = no_scene ? "none" : scene->name;
    j["width"] = width;
    j["height"] = height;
    j["frames"] = frames;
    j["fps"] = fps;
    j["frame_ms"] = {{"median", median_ms},
                     {"p10", percentile(frame_ms, 0.1)},
                     {"p90", percentile(frame_ms, 0.9)},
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
    std::cout << "render benchmark: "
              << (robot->spec.id.empty() ? robot->model.name : robot->spec.id) << " in "
              << (no_scene ? "no scene" : scene->name) << ", " << width << "x" << height << ", "
              << frames << " frames\n"
              << "  " << offscreen->gl_description() << "\n"
              << "  msaa " << offscreen->msaa_samples() << "x, shadows "
              << render::to_string(stats.shadows) << "\n"
              << "  fps (median): " << fps << "\n"
              << "  frame ms: median " << median_ms << ", p10 " << percentile(frame_ms, 0.1)
              << ", p90 " << percentile(frame_ms, 0.9) << "\n"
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

}  // namespace

#endif

int cmd_bench(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? kExitBadInput : kExitOk;
  }
  if (args[0] != "render") {
    std::cerr << "scstudio bench: unknown benchmark '" << args[0] << "' (expected: render)\n";
    return kExitBadInput;
  }
#ifdef SCS_WITH_GUI
  return bench_render(std::vector<std::string>(args.begin() + 1, args.end()));
#else
  std::cerr << "scstudio bench render: built without the GUI/renderer (SCS_BUILD_GUI=OFF)\n";
  return kExitBadInput;
#endif
}

}  // namespace scs::app
