#pragma once
// OpenGL 3.3 core renderer of one robot and its scene (Qt Gui/OpenGL, no widgets).
// The caller owns the context: every call except the constructor needs a current
// OpenGL 3.3 core context. OffscreenRenderer makes one for headless use.
#include <QImage>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/mesh_asset.h"
#include "core/robot/robot_model.h"
#include "core/sim/scene.h"
#include "render/camera.h"
#include "render/frame_state.h"
#include "render/render_error.h"

class QOpenGLContext;
class QOffscreenSurface;

namespace scs::render {

// How the key light's shadow is drawn.
enum class ShadowMode {
  kAuto,  // kShadowMap on a GPU, kPlanar on a software rasteriser (llvmpipe)
  kOff,
  kPlanar,     // geometry flattened onto the horizontal faces of the scene (and the
               // ground), stencil-clipped, two jittered passes for a soft edge: no texture
               // fetch per pixel, which is what software rasterisers are slow at
  kShadowMap,  // 4-tap PCF shadow map: also on the robot and the objects themselves
};
[[nodiscard]] const char* to_string(ShadowMode mode);
[[nodiscard]] std::optional<ShadowMode> shadow_mode_from_name(const std::string& name);

struct RenderOptions {
  // Level of detail: meshes above this many triangles are simplified on load
  // (meshoptimizer); full_detail keeps the original meshes (screenshots on request).
  std::size_t max_triangles_per_mesh = 4000;
  bool full_detail = false;
  Eigen::Vector4f background_rgba{0.93f, 0.94f, 0.96f, 1.0f};
  // Anti-aliasing samples of OffscreenRenderer's framebuffer: 0 = auto (4 on a GPU, 1 on
  // a software rasteriser, where 4x costs more than half the frame), 1 = off. A widget
  // sets its own through its surface format.
  int msaa_samples = 0;
  ShadowMode shadows = ShadowMode::kAuto;
  int shadow_map_size = 2048;  // texels per side (kShadowMap)
};

// True for Mesa's llvmpipe/softpipe and other CPU rasterisers (needs a current context).
[[nodiscard]] bool is_software_renderer();

struct RenderStats {
  std::size_t triangles_drawn = 0;
  std::size_t draw_calls = 0;
  std::size_t meshes_loaded = 0;          // distinct mesh files in use (robot and scene)
  std::size_t source_triangles = 0;       // of the loaded meshes, before simplification
  std::size_t simplified_triangles = 0;   // after
  std::size_t meshes_simplified = 0;      // of the loaded meshes, how many were over budget
  ShadowMode shadows = ShadowMode::kOff;  // as drawn in the last frame (kAuto resolved)
};

class Renderer {
 public:
  explicit Renderer(RenderOptions options = {});
  // With a mesh cache of the caller's (default: MeshCache::shared(), process-wide).
  Renderer(RenderOptions options, std::shared_ptr<MeshCache> cache);
  // Destroys GL objects: the context of initialize() must be current.
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Compiles shaders, creates buffers; an error if the context is unusable.
  // Calling it again (a new context) drops what was uploaded: set robot and scene again.
  [[nodiscard]] Expected<void> initialize();
  // Uploads the robot's visual and collision meshes (each file read once, through the
  // mesh cache; GPU buffers shared between robots using the same file). A mesh that
  // fails to load is drawn as a small placeholder box; the message is returned as a
  // warning naming the file. `tcp_link` (-1: the deepest link common to all branches)
  // picks the links drawn as the target ghost: the TCP's rigid body and everything
  // below the last movable joint above it.
  std::vector<std::string> set_robot(const RobotModel& model, int tcp_link = -1);
  std::vector<std::string> set_scene(const Scene& scene);
  // Draws into the currently bound framebuffer (`fbo`, 0 = default), which needs a depth
  // buffer and, for planar shadows, an 8-bit stencil buffer (without one they are off).
  void render(const FrameState& frame, const Camera& camera, const VisualAids& aids, int width_px,
              int height_px, unsigned int fbo = 0);
  [[nodiscard]] RenderStats stats() const;
  [[nodiscard]] const RenderOptions& options() const;
  // Level of detail and shadow settings; meshes are re-fetched on the next set_robot.
  void set_options(const RenderOptions& options);
  // Bounds of what set_robot/set_scene loaded, posed as in `frame` (camera framing).
  [[nodiscard]] Eigen::AlignedBox3d bounds(const FrameState& frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A renderer with its own offscreen context and multisampled framebuffer, for
// `scstudio screenshot`, `scstudio bench render` and the GL tests (xvfb-run).
class OffscreenRenderer {
 public:
  // The renderer, or what is missing (a QGuiApplication, a display, a 3.3 context, a
  // framebuffer of that size).
  [[nodiscard]] static Expected<std::unique_ptr<OffscreenRenderer>> create(int width_px,
                                                                           int height_px,
                                                                           RenderOptions options);
  ~OffscreenRenderer();
  [[nodiscard]] Renderer& renderer();
  [[nodiscard]] QImage render(const FrameState& frame, const Camera& camera,
                              const VisualAids& aids = {});
  // Samples of the framebuffer drawn into (RenderOptions::msaa_samples resolved).
  [[nodiscard]] int msaa_samples() const;
  // Renders and resolves without reading back (for timing); glFinish-ed.
  void render_only(const FrameState& frame, const Camera& camera, const VisualAids& aids = {});
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  // "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
  [[nodiscard]] std::string gl_description() const;

 private:
  OffscreenRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scs::render
