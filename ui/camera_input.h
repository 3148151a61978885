#pragma once
// Feeds a viewport widget's mouse and wheel events to a CameraController. An event filter,
// so the GL view and the placeholder share it (and widget tests drive it offscreen).
#include <QObject>

namespace scs::ui {

class CameraController;

class CameraInput : public QObject {
  Q_OBJECT

 public:
  // Installs itself on `viewport`; the controller must outlive it.
  CameraInput(CameraController* controller, QWidget* viewport);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  CameraController* controller_;
  QWidget* viewport_;
};

}  // namespace scs::ui
