// scstudio screenshot: one offscreen frame of a robot in a scene, written as an image.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/render_cli.h"
#include "app/robot_options.h"
#include "core/input/input_pipeline.h"
#include "core/session/session.h"

#ifdef SCS_WITH_GUI
#include <QImageWriter>

#include "render/gui_application.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#endif

namespace scs::app {

#ifdef SCS_WITH_GUI
namespace {

constexpr const char* kUsage =
    "usage: scstudio screenshot --out FILE.png [--robot ROBOTS|FILE.urdf] [--scene "
    "NAME|FILE|none]\n"
    "                           [--camera front|side|top|over-shoulder|iso] [--size WxH]\n"
    "                           [--full-detail] [--aids LIST] [--msaa N] [--shadows MODE]\n"
    "                           [--package-path NAME=DIR]... [--ee LINK] [--json]\n"
    "\n"
    "Renders one frame offscreen (OpenGL 3.3: needs an X display, e.g. `xvfb-run -a`) and\n"
    "writes it as PNG (or JPEG/BMP by the file's suffix). The robot stands at its home\n"
    "posture, computed by forward kinematics (a display-only session: nothing simulated,\n"
    "no physics settle); objects at their scene poses.\n"
    "  --robot       a shipped robot id or a URDF file (default: panda)\n"
    "  --scene       a shipped scene, a scene YAML file, or none (default: table)\n"
    "  --ee LINK     the end-effector link of a URDF file without robot.yaml\n"
    "  --camera      preset view (default: iso)\n"
    "  --size WxH    image size in pixels (default 1280x720)\n"
    "  --full-detail draw the meshes as loaded, without simplification\n"
    "  --aids LIST   comma-separated visual aids: frames, collision, workspace\n"
    "  --msaa N      anti-aliasing samples (default 4; 1 = off)\n"
    "  --shadows M   shadow-map (default), planar, off\n";

}  // namespace

bool parse_size(const std::string& text, int* width, int* height) {
  const auto x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return false;
  try {
    std::size_t used_w = 0, used_h = 0;
    const int w = std::stoi(text.substr(0, x), &used_w);
    const int h = std::stoi(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) return false;
    if (w < 16 || h < 16 || w > 8192 || h > 8192) return false;
    *width = w;
    *height = h;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::unique_ptr<Session> display_session_from(const Args& args, const std::string& cmd) {
  const auto urdf_options = urdf_options_from(args, cmd);
  if (!urdf_options) return nullptr;
  SessionOptions options;
  options.driving = SessionOptions::Driving::kDisplay;
  options.urdf = *urdf_options;
  options.ee_link = args.value("--ee").value_or("");
  auto session = std::make_unique<Session>(std::make_shared<InputPipeline>(), options);
  // A name the registry does not know has no file to point at: the message alone.
  const auto say = [&](const Diagnostic& d) {
    error_of(cmd) << (d.file.empty() ? d.message : d.str()) << "\n";
  };
  const std::string scene = args.value("--scene").value_or("table");
  if (scene != "none") {
    if (Expected<void> loaded = session->load_scene(scene); !loaded) {
      say(loaded.error());
      return nullptr;
    }
  }
  if (Expected<void> loaded = session->load_robot(args.value("--robot").value_or("panda"));
      !loaded) {
    say(loaded.error());
    return nullptr;
  }
  print_robot_warnings(*session->robot());
  return session;
}

std::vector<std::string> show_session(render::Renderer& renderer, const Session& session) {
  const Robot& robot = *session.robot();
  const Scene kNoScene;  // what the renderer draws without a scene: the floor
  std::vector<std::string> warnings = renderer.set_robot(robot.model, robot.tcp_link);
  for (std::string& w : renderer.set_scene(session.scene() ? *session.scene() : kNoScene)) {
    warnings.push_back(std::move(w));
  }
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  return warnings;
}

int cmd_screenshot(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "screenshot",
                   .usage = with_robot_ids(kUsage),
                   .values = {"--robot", "--scene", "--camera", "--size", "--out", "--package-path",
                              "--ee", "--aids", "--shadows"},
                   .integers = {"--msaa"},
                   .switches = {"--full-detail"},
                   .json = true});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  const std::string camera_name = args.value("--camera").value_or("iso");
  const auto preset = render::camera_preset_from_name(camera_name);
  if (!preset) {
    std::string names;
    for (const std::string& n : render::camera_preset_names()) names += " " + n;
    return cmd.fail("unknown camera '" + camera_name + "' (expected one of:" + names + ")");
  }
  int width = 1280, height = 720;
  const std::string size_text = args.value("--size").value_or("1280x720");
  if (!parse_size(size_text, &width, &height)) {
    return cmd.fail("bad --size '" + size_text + "' (expected WxH, each 16..8192, e.g. 1280x720)");
  }
  render::VisualAids aids;
  aids.target_ghost = false;
  if (const auto list = args.value("--aids")) {
    std::stringstream ss(*list);
    for (std::string item; std::getline(ss, item, ',');) {
      if (item == "frames") {
        aids.link_frames = true;
      } else if (item == "collision") {
        aids.collision_geometry = true;
      } else if (item == "workspace") {
        aids.workspace_bounds = true;
      } else if (!item.empty()) {
        return cmd.fail("unknown aid '" + item + "' (expected frames, collision, workspace)");
      }
    }
  }
  const long long msaa = args.integer("--msaa", 4);
  if (msaa < 1 || msaa > 16) return cmd.fail("bad --msaa (expected 1..16)");
  const auto shadows =
      render::shadow_mode_from_name(args.value("--shadows").value_or("shadow-map"));
  if (!shadows) return cmd.fail("bad --shadows (expected shadow-map, planar, off, auto)");
  const auto out = args.value("--out");
  if (!out || out->empty()) return cmd.usage_error("--out FILE.png is required");
  const std::string suffix = std::filesystem::path(*out).extension().string();
  const QByteArray format =
      QByteArray::fromStdString(suffix.empty() ? "" : suffix.substr(1)).toLower();
  if (format.isEmpty() || !QImageWriter::supportedImageFormats().contains(format)) {
    return cmd.fail("cannot write images of type '" + suffix + "' (" + *out + "); use .png");
  }
  {
    // Fail before rendering, not after: can the file be created?
    std::error_code ec;
    const bool existed = std::filesystem::exists(*out, ec);
    std::ofstream probe(*out, std::ios::app);
    if (!probe) return cmd.fail("cannot write '" + *out + "'");
    probe.close();
    if (!existed) std::filesystem::remove(*out, ec);
  }
  const std::unique_ptr<Session> session = display_session_from(args, "screenshot");
  if (!session) return kExitBadInput;
  const Robot& robot = *session->robot();
  const Scene* scene = session->scene();  // null: --scene none

  const auto app = render::make_gui_application();
  if (!app) return cmd.fail(app.error().message, kExitCheckFailed);
  // A screenshot is one frame: best quality, whatever the renderer.
  render::RenderOptions options;
  options.full_detail = args.has("--full-detail");
  options.msaa_samples = static_cast<int>(msaa);
  options.shadows = *shadows;
  const auto t0 = std::chrono::steady_clock::now();
  auto created = render::OffscreenRenderer::create(width, height, options);
  if (!created) return cmd.fail(created.error().message, kExitCheckFailed);
  const std::unique_ptr<render::OffscreenRenderer> offscreen = std::move(created.value());
  const std::vector<std::string> warnings = show_session(offscreen->renderer(), *session);

  const render::FrameState frame = render::still_frame(robot, scene, session->pose());
  const render::Camera camera = render::framing_camera(*preset, frame);
  const QImage image = offscreen->render(frame, camera, aids);
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!image.save(QString::fromStdString(*out), format.constData())) {
    return cmd.fail("cannot write '" + *out + "'");
  }
  const render::RenderStats stats = offscreen->renderer().stats();
  if (args.json()) {
    nlohmann::json j;
    j["out"] = *out;
    j["width"] = width;
    j["height"] = height;
    j["robot"] = robot.spec.id;
    j["scene"] = scene ? scene->name : "none";
    j["camera"] = render::to_string(*preset);
    j["full_detail"] = options.full_detail;
    j["msaa_samples"] = offscreen->msaa_samples();
    j["shadows"] = render::to_string(stats.shadows);
    j["triangles_drawn"] = stats.triangles_drawn;
    j["source_triangles"] = stats.source_triangles;
    j["meshes"] = stats.meshes_loaded;
    j["load_and_render_s"] = render_s;
    j["gl"] = offscreen->gl_description();
    j["warnings"] = warnings;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "wrote " << *out << " (" << width << "x" << height << ", "
              << render::to_string(*preset) << " camera, " << stats.triangles_drawn
              << " triangles)\n";
  }
  return kExitOk;
}

#else

int cmd_screenshot(const std::vector<std::string>&) {
  error_of("screenshot") << "built without the GUI/renderer (SCS_BUILD_GUI=OFF)\n";
  return kExitBadInput;
}

#endif

}  // namespace scs::app
