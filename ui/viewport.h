#pragma once
// What the main window needs from its central 3-D view. Two implementations: the OpenGL
// ViewportWidget, and ViewportPlaceholder for platforms without OpenGL (the offscreen
// platform of the widget tests, where QOpenGLWidget crashes).
#include <QString>
#include <functional>

#include "core/robot/robot_model.h"
#include "core/sim/scene.h"
#include "render/camera.h"
#include "render/frame_state.h"
#include "ui/log_view.h"

class QWidget;

namespace scs::ui {

class Viewport {
 public:
  virtual ~Viewport() = default;

  [[nodiscard]] virtual QWidget* widget() = 0;
  // What the frames show. Either may be null (nothing loaded); the caller keeps both
  // alive until the next call. `tcp_link` picks the links of the target ghost.
  virtual void set_content(const RobotModel* model, int tcp_link, const Scene* scene) = 0;
  // Draws this frame now or at the next paint; returns at once.
  virtual void show_frame(const render::FrameState& frame, const render::Camera& camera,
                          const render::VisualAids& aids) = 0;
  // Frames drawn per second, over the last second.
  [[nodiscard]] virtual double fps() = 0;

  // Called after every drawn frame.
  void set_frame_callback(std::function<void()> callback) { on_frame_ = std::move(callback); }
  // Mesh warnings, a context without OpenGL 3.3, ...
  void set_message_callback(std::function<void(LogLevel, const QString&)> callback) {
    on_message_ = std::move(callback);
  }

 protected:
  void frame_drawn() {
    if (on_frame_) on_frame_();
  }
  void message(LogLevel level, const QString& text) {
    if (on_message_) on_message_(level, text);
  }

 private:
  std::function<void()> on_frame_;
  std::function<void(LogLevel, const QString&)> on_message_;
};

}  // namespace scs::ui
