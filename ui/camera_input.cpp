#include "ui/camera_input.h"

#include <QMouseEvent>
#include <QWheelEvent>
#include <QWidget>

#include "ui/camera_controller.h"

namespace scs::ui {

CameraInput::CameraInput(CameraController* controller, QWidget* viewport)
    : QObject(viewport), controller_(controller), viewport_(viewport) {
  viewport_->installEventFilter(this);
}

bool CameraInput::eventFilter(QObject* watched, QEvent* event) {
  if (watched != viewport_) return false;
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      const auto* e = static_cast<QMouseEvent*>(event);
      controller_->mouse_press(e->button(), e->modifiers(), e->position());
      // Clicking the view gives it the keyboard, where teleoperation will listen.
      viewport_->setFocus(Qt::MouseFocusReason);
      return true;
    }
    case QEvent::MouseMove: {
      const auto* e = static_cast<QMouseEvent*>(event);
      controller_->mouse_move(e->position(), viewport_->height());
      return true;
    }
    case QEvent::MouseButtonRelease: {
      const auto* e = static_cast<QMouseEvent*>(event);
      controller_->mouse_release(e->button());
      return true;
    }
    case QEvent::Wheel: {
      const auto* e = static_cast<QWheelEvent*>(event);
      controller_->wheel(e->angleDelta().y());
      return true;
    }
    default:
      return false;
  }
}

}  // namespace scs::ui
