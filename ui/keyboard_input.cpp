#include "ui/keyboard_input.h"

#include <QApplication>
#include <QEvent>
#include <QKeyEvent>
#include <QWidget>
#include <string>
#include <utility>

#include "core/input/input_source.h"
#include "ui/key_names.h"

namespace scs::ui {

KeyboardInput::KeyboardInput(std::shared_ptr<KeyboardState> keyboard, QWidget* window,
                             QWidget* viewport)
    : QObject(window), keyboard_(std::move(keyboard)), window_(window), viewport_(viewport) {
  window_->installEventFilter(this);
  viewport_->installEventFilter(this);
}

bool KeyboardInput::key_event(QKeyEvent* event, bool from_window) {
  const bool press = event->type() == QEvent::KeyPress;
  if (press && from_window) {
    // A key that reached the window from a focused child (a dock's button, a table)
    // belongs to that child's panel, not to the robot.
    const QWidget* focus = QApplication::focusWidget();
    if (focus != nullptr && focus != window_ && focus != viewport_) return false;
  }
  // Shift+Tab still moves the focus: the keyboard's way out of the viewport (leaving it
  // releases every key). Tab alone is a control (next_mode in the shipped bindings).
  if (event->key() == Qt::Key_Backtab) return false;
  const std::string name = sdl_key_name(*event);
  if (name.empty()) return false;
  // Held is held: the auto-repeat of a held key is no new press (and its releases no
  // release), whatever the platform's repeat rate.
  if (event->isAutoRepeat()) return true;
  // Releases go through from anywhere: releasing a key that is not down is harmless, and
  // one that is must never stick.
  keyboard_->set_key(name, press);
  event->accept();
  return true;
}

bool KeyboardInput::eventFilter(QObject* watched, QEvent* event) {
  if (watched != window_ && watched != viewport_) return false;
  switch (event->type()) {
    case QEvent::KeyPress:
    case QEvent::KeyRelease:
      return key_event(static_cast<QKeyEvent*>(event), watched == window_);
    case QEvent::FocusOut:
    case QEvent::WindowDeactivate:
    case QEvent::Hide:
      keyboard_->release_all();
      return false;
    default:
      return false;
  }
}

}  // namespace scs::ui
