#pragma once
// Stands where the 3-D view will be: says what is loaded and that the view comes with the
// renderer. Deliberately draws nothing, so nobody mistakes it for a rendering.
#include <QLabel>
#include <QString>

namespace scs::ui {

class ViewportPlaceholder : public QLabel {
  Q_OBJECT

 public:
  explicit ViewportPlaceholder(QWidget* parent = nullptr);

  // e.g. "Franka Panda (7 DoF) from /path/panda.urdf"; empty = no robot loaded.
  void set_robot(const QString& description);
  void set_scene(const QString& scene);

  [[nodiscard]] const QString& robot() const { return robot_; }
  [[nodiscard]] const QString& scene() const { return scene_; }

 private:
  void refresh();

  QString robot_;
  QString scene_;
};

}  // namespace scs::ui
