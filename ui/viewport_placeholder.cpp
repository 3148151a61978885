#include "ui/viewport_placeholder.h"

namespace scs::ui {

ViewportPlaceholder::ViewportPlaceholder(QWidget* parent) : QLabel(parent) {
  setObjectName(QStringLiteral("viewport"));
  setAlignment(Qt::AlignCenter);
  setWordWrap(true);
  setFrameShape(QFrame::StyledPanel);
  setMinimumSize(320, 240);
  setTextInteractionFlags(Qt::TextSelectableByMouse);
  setAccessibleName(tr("Viewport"));
  refresh();
}

void ViewportPlaceholder::set_robot(const QString& description) {
  robot_ = description;
  refresh();
}

void ViewportPlaceholder::set_scene(const QString& scene) {
  scene_ = scene;
  refresh();
}

void ViewportPlaceholder::refresh() {
  const QString robot = robot_.isEmpty() ? tr("none loaded (File > Open Robot URDF…)") : robot_;
  const QString scene = scene_.isEmpty() ? tr("none") : scene_;
  setText(
      tr("Robot: %1\nScene: %2\n\nThe 3-D view comes with the OpenGL renderer.").arg(robot, scene));
}

}  // namespace scs::ui
