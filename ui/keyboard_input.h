#pragma once
// The keyboard as an input device: key presses and releases on the viewport (or on the
// main window when no other widget has the focus) go to a KeyboardState, which the control
// tick reads on the sim thread. Text fields, the editor and the docks keep their keys;
// shortcuts keep theirs too (a ShortcutOverride is never accepted here).
//
// Safety: auto-repeat is ignored (a held key is held, not pressed again), and leaving the
// viewport or the window (focus out, deactivation, hiding) releases every key, so no key
// stays "held" after the user looked away.
#include <QObject>
#include <memory>

class QKeyEvent;
class QWidget;

namespace scs {
class KeyboardState;
}

namespace scs::ui {

class KeyboardInput : public QObject {
  Q_OBJECT

 public:
  // Installs itself on `window` and `viewport` (a child of the window); owned by `window`.
  KeyboardInput(std::shared_ptr<KeyboardState> keyboard, QWidget* window, QWidget* viewport);

  [[nodiscard]] KeyboardState& keyboard() const { return *keyboard_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  // True if the event was a key this class took.
  bool key_event(QKeyEvent* event, bool from_window);

  std::shared_ptr<KeyboardState> keyboard_;
  QWidget* window_;
  QWidget* viewport_;
};

}  // namespace scs::ui
