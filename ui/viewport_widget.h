#pragma once
// The 3-D view: a QOpenGLWidget (OpenGL 3.3 core) hosting render::Renderer. It draws the
// frame the window hands it (show_frame) and holds no simulation state, so it never waits
// for the sim. Needs a real GL platform: never create it on "offscreen".
//
// Samples and shadows follow the renderer (render/view_quality.h): on a GPU it draws into
// its own 4x multisampled framebuffer and resolves it into the widget's; on a software
// rasteriser (llvmpipe) straight into the widget's, without multisampling.
#include <QElapsedTimer>
#include <QOpenGLWidget>
#include <QSurfaceFormat>
#include <memory>
#include <optional>
#include <string>

#include "render/renderer.h"
#include "ui/fps_counter.h"
#include "ui/viewport.h"

class QOpenGLFramebufferObject;

namespace scs::ui {

class ViewportWidget : public QOpenGLWidget, public Viewport {
  Q_OBJECT

 public:
  explicit ViewportWidget(QWidget* parent = nullptr);
  ~ViewportWidget() override;

  // OpenGL 3.3 core, depth 24, stencil 8 (planar shadows), no multisampling: the widget
  // multisamples itself where the renderer can afford it.
  [[nodiscard]] static QSurfaceFormat surface_format();

  [[nodiscard]] QWidget* widget() override { return this; }
  void set_content(const RobotModel* model, int tcp_link, const Scene* scene) override;
  void show_frame(const render::FrameState& frame, const render::Camera& camera,
                  const render::VisualAids& aids) override;
  [[nodiscard]] double fps() override;

  [[nodiscard]] bool renderer_ready() const { return renderer_ != nullptr; }
  // What the view draws with (for `bench gui`): samples of the context's framebuffer, the
  // shadows of the last frame, "OpenGL 4.5 ..., llvmpipe ..." (empty before initializeGL).
  [[nodiscard]] int msaa_samples() const { return samples_; }
  [[nodiscard]] std::string shadows() const;
  [[nodiscard]] const std::string& gl_description() const { return gl_description_; }
  // Wall time of the last paintGL, the renderer's frame included.
  [[nodiscard]] double last_paint_ms() const { return last_paint_ms_; }

 protected:
  void initializeGL() override;
  void paintGL() override;

 private:
  void upload_content();  // needs the context current
  void release_gl();
  // The framebuffer to draw into: the widget's, or the multisampled one at this size.
  [[nodiscard]] unsigned int target_framebuffer(int width_px, int height_px);

  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<QOpenGLFramebufferObject> msaa_;  // null: draw into the widget's directly
  int wanted_samples_ = 1;                          // render::view_quality_for()
  const RobotModel* model_ = nullptr;
  int tcp_link_ = -1;
  const Scene* scene_ = nullptr;
  bool content_dirty_ = false;
  std::optional<render::FrameState> frame_;
  render::Camera camera_;
  render::VisualAids aids_;
  QElapsedTimer clock_;
  FpsCounter fps_;
  std::string gl_description_;
  double last_paint_ms_ = 0.0;
  int samples_ = 0;  // GL_SAMPLES of the framebuffer drawn into (0 = not drawn yet)
};

}  // namespace scs::ui
