#include "ui/viewport_placeholder.h"

#include <QGuiApplication>

namespace scs::ui {

ViewportPlaceholder::ViewportPlaceholder(QWidget* parent) : QLabel(parent) {
  setObjectName(QStringLiteral("viewport"));
  setAlignment(Qt::AlignCenter);
  setWordWrap(true);
  setFrameShape(QFrame::StyledPanel);
  setMinimumSize(320, 240);
  setAccessibleName(tr("Viewport"));
  clock_.start();
  refresh();
}

void ViewportPlaceholder::set_content(const RobotModel* model, int /*tcp_link*/,
                                      const Scene* scene) {
  robot_ = model == nullptr ? QString()
                            : tr("%1 (%2 DoF) from %3")
                                  .arg(QString::fromStdString(model->name))
                                  .arg(model->dof)
                                  .arg(QString::fromStdString(model->source_file));
  scene_ = scene == nullptr ? QString() : QString::fromStdString(scene->name);
  refresh();
}

void ViewportPlaceholder::show_frame(const render::FrameState& frame, const render::Camera& camera,
                                     const render::VisualAids& aids) {
  frame_ = frame;
  camera_ = camera;
  aids_ = aids;
  ++frames_;
  fps_.frame(static_cast<double>(clock_.nsecsElapsed()) * 1e-9);
  frame_drawn();
}

double ViewportPlaceholder::fps() {
  return fps_.fps(static_cast<double>(clock_.nsecsElapsed()) * 1e-9);
}

void ViewportPlaceholder::refresh() {
  const QString robot = robot_.isEmpty() ? tr("none loaded (File > Open Robot URDF…)") : robot_;
  const QString scene = scene_.isEmpty() ? tr("none loaded (File > Open Scene…)") : scene_;
  setText(tr("Robot: %1\nScene: %2\n\nThe 3-D view needs OpenGL, which the \"%3\" platform "
             "does not provide.")
              .arg(robot, scene, QGuiApplication::platformName()));
}

}  // namespace scs::ui
