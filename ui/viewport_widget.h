#pragma once
// The 3-D view: render::Renderer drawing into a QOpenGLWindow (OpenGL 3.3 core) embedded
// in the window through a window container. It draws the frame the window hands it
// (show_frame) and holds no simulation state, so it never waits for the sim. Needs a real
// GL platform: never create it on "offscreen".
//
// Why a window and not a QOpenGLWidget: a QOpenGLWidget makes Qt composite the whole main
// window with OpenGL for every frame (the docks' backing store copied, uploaded and drawn
// as a full-window texture, then the full window swapped). On a software rasteriser that
// costs about as much as the 3-D frame itself. The embedded window swaps only its own
// pixels; the docks repaint through the ordinary raster backing store when they change.
//
// The embedded window is transparent for input and never takes the keyboard focus: keys
// go to the main window (its shortcuts, then the focus widget), the mouse to this widget,
// where the camera and teleoperation filters listen exactly as on the placeholder.
//
// Samples and shadows follow the renderer (render/view_quality.h): on a GPU it draws into
// a 4x multisampled framebuffer and resolves it into the window's; on a software
// rasteriser (llvmpipe) straight into the window's, without multisampling.
#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLWindow>
#include <QSurfaceFormat>
#include <QWidget>
#include <memory>
#include <optional>
#include <string>

#include "render/renderer.h"
#include "ui/fps_counter.h"
#include "ui/viewport.h"

class QOpenGLFramebufferObject;

namespace scs::ui {

class ViewportWidget;

// The GL surface of ViewportWidget (internal; public for moc).
class ViewportSurface : public QOpenGLWindow {
  Q_OBJECT

 public:
  explicit ViewportSurface(ViewportWidget* host);
  ~ViewportSurface() override;

 protected:
  void initializeGL() override;
  void paintGL() override;
  bool event(QEvent* event) override;

 private:
  friend class ViewportWidget;
  void upload_content();  // needs the context current
  void release_gl();
  // The framebuffer to draw into: the window's, or the multisampled one at this size.
  [[nodiscard]] unsigned int target_framebuffer(int width_px, int height_px);

  ViewportWidget* host_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<QOpenGLFramebufferObject> msaa_;  // null: draw into the window's directly
  int wanted_samples_ = 1;                          // render::view_quality_for()
  int samples_ = 0;  // GL_SAMPLES of the framebuffer drawn into (0 = not drawn yet)
  std::string gl_description_;
  double last_paint_ms_ = 0.0;
};

class ViewportWidget : public QWidget, public Viewport {
  Q_OBJECT

 public:
  explicit ViewportWidget(QWidget* parent = nullptr);
  ~ViewportWidget() override;

  // OpenGL 3.3 core, depth 24, stencil 8 (planar shadows), no multisampling: the view
  // multisamples itself where the renderer can afford it.
  [[nodiscard]] static QSurfaceFormat surface_format();

  [[nodiscard]] QWidget* widget() override { return this; }
  void set_content(const RobotModel* model, int tcp_link, const Scene* scene) override;
  void show_frame(const render::FrameState& frame, const render::Camera& camera,
                  const render::VisualAids& aids) override;
  [[nodiscard]] double fps() override;

  [[nodiscard]] bool renderer_ready() const { return surface_->renderer_ != nullptr; }
  // What the view draws with (for `bench gui`): samples of the framebuffer drawn into, the
  // shadows of the last frame, "OpenGL 4.5 ..., llvmpipe ..." (empty before the first
  // frame).
  [[nodiscard]] int msaa_samples() const { return surface_->samples_; }
  [[nodiscard]] std::string shadows() const;
  [[nodiscard]] const std::string& gl_description() const { return surface_->gl_description_; }
  // Wall time of the last paintGL, the renderer's frame included.
  [[nodiscard]] double last_paint_ms() const { return surface_->last_paint_ms_; }
  // The last frame as the window shows it (draws it again and reads it back; for tests).
  [[nodiscard]] QImage grab_frame();
  // The GL surface (tests: its events).
  [[nodiscard]] QWindow* surface() const { return surface_; }

 Q_SIGNALS:
  // A frame reached the screen (the surface swapped its buffers).
  void frame_presented();

 private:
  friend class ViewportSurface;

  ViewportSurface* surface_ = nullptr;  // owned by container_
  QWidget* container_ = nullptr;
  const RobotModel* model_ = nullptr;
  int tcp_link_ = -1;
  const Scene* scene_ = nullptr;
  bool content_dirty_ = false;
  std::optional<render::FrameState> frame_;
  render::Camera camera_;
  render::VisualAids aids_;
  QElapsedTimer clock_;
  FpsCounter fps_;
};

}  // namespace scs::ui
