#pragma once
// A combo box for scrolling panels. A plain QComboBox takes every wheel event that passes
// over it, so scrolling the Input dock down past the bindings choosers changed the
// keyboard's bindings. This one takes the wheel only once the user has clicked into it
// (or tabbed to it); otherwise the wheel scrolls the panel as the user meant.
#include <QComboBox>
#include <QWheelEvent>

namespace scs::ui {

class ScrollSafeComboBox : public QComboBox {
 public:
  explicit ScrollSafeComboBox(QWidget* parent = nullptr) : QComboBox(parent) {
    setFocusPolicy(Qt::StrongFocus);  // no focus from the wheel alone
  }

 protected:
  void wheelEvent(QWheelEvent* event) override {
    if (hasFocus()) {
      QComboBox::wheelEvent(event);
    } else {
      event->ignore();  // propagates to the scroll area
    }
  }
};

}  // namespace scs::ui
