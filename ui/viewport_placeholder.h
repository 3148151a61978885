#pragma once
// The central view where OpenGL is unavailable (the offscreen platform of the widget
// tests). Says what is loaded and that the 3-D view needs OpenGL; draws nothing, so nobody
// mistakes it for a rendering. It still takes every frame like the GL view does (and
// counts it), so the window's display loop, camera and visual aids are testable offscreen.
#include <QElapsedTimer>
#include <QLabel>
#include <QString>

#include "ui/fps_counter.h"
#include "ui/viewport.h"

namespace scs::ui {

class ViewportPlaceholder : public QLabel, public Viewport {
  Q_OBJECT

 public:
  explicit ViewportPlaceholder(QWidget* parent = nullptr);

  [[nodiscard]] QWidget* widget() override { return this; }
  void set_content(const RobotModel* model, int tcp_link, const Scene* scene) override;
  void show_frame(const render::FrameState& frame, const render::Camera& camera,
                  const render::VisualAids& aids) override;
  [[nodiscard]] double fps() override;

  // e.g. "panda (9 DoF) from /path/panda.urdf"; empty = no robot loaded.
  [[nodiscard]] const QString& robot() const { return robot_; }
  [[nodiscard]] const QString& scene() const { return scene_; }
  // What the GL view would have drawn last.
  [[nodiscard]] const render::FrameState& last_frame() const { return frame_; }
  [[nodiscard]] const render::Camera& last_camera() const { return camera_; }
  [[nodiscard]] const render::VisualAids& last_aids() const { return aids_; }
  [[nodiscard]] long long frames_shown() const { return frames_; }

 private:
  void refresh();

  QString robot_;
  QString scene_;
  render::FrameState frame_;
  render::Camera camera_;
  render::VisualAids aids_;
  long long frames_ = 0;
  QElapsedTimer clock_;
  FpsCounter fps_;
};

}  // namespace scs::ui
