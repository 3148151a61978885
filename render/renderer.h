#pragma once
// OpenGL 3.3 core renderer of one robot and its scene (Qt Gui/OpenGL, no widgets).
// The caller owns the context: every call except the constructor needs a current
// OpenGL 3.3 core context. OffscreenRenderer makes one for headless use.
#include <QImage>
#include <memory>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/sim/scene.h"
#include "render/camera.h"
#include "render/frame_state.h"

class QOpenGLContext;
class QOffscreenSurface;

namespace scs::render {

struct RenderOptions {
  // Level of detail: meshes above this many triangles are simplified on load
  // (meshoptimizer); full_detail keeps the original meshes (screenshots on request).
  std::size_t max_triangles_per_mesh = 4000;
  bool full_detail = false;
  Eigen::Vector4f background_rgba{0.93f, 0.94f, 0.96f, 1.0f};
};

struct RenderStats {
  std::size_t triangles_drawn = 0;
  std::size_t draw_calls = 0;
  std::size_t meshes_loaded = 0;        // distinct mesh files read
  std::size_t source_triangles = 0;     // of the loaded meshes, before simplification
  std::size_t simplified_triangles = 0; // after
};

class Renderer {
 public:
  explicit Renderer(RenderOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Compiles shaders, creates buffers. False + message if the context is unusable.
  [[nodiscard]] bool initialize(std::string* error);
  // Uploads the robot's visual meshes (each file read once, through the mesh cache).
  // A mesh that fails to load is drawn as its bounding primitive; the message is
  // returned as a warning naming the file.
  std::vector<std::string> set_robot(const RobotModel& model);
  std::vector<std::string> set_scene(const Scene& scene);
  // Draws into the currently bound framebuffer (`fbo`, 0 = default).
  void render(const FrameState& frame, const Camera& camera, const VisualAids& aids, int width_px,
              int height_px, unsigned int fbo = 0);
  [[nodiscard]] RenderStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A renderer with its own offscreen context and multisampled framebuffer, for
// `scstudio screenshot`, `scstudio bench render` and the GL tests (xvfb-run).
class OffscreenRenderer {
 public:
  [[nodiscard]] static std::unique_ptr<OffscreenRenderer> create(int width_px, int height_px,
                                                                 RenderOptions options,
                                                                 std::string* error);
  ~OffscreenRenderer();
  [[nodiscard]] Renderer& renderer();
  [[nodiscard]] QImage render(const FrameState& frame, const Camera& camera,
                              const VisualAids& aids = {});
  // Renders without reading back (for timing); glFinish-ed.
  void render_only(const FrameState& frame, const Camera& camera, const VisualAids& aids = {});

 private:
  OffscreenRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scs::render
