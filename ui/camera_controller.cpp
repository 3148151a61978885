#include "ui/camera_controller.h"

#include <cmath>

namespace scs::ui {

CameraController::CameraController() {
  camera_ = render::Camera::preset(render::CameraPreset::kIso, home_focus_W_, home_size_m_);
}

void CameraController::set_camera(const render::Camera& camera) {
  camera_ = camera;
  changed();
}

void CameraController::set_home(const Eigen::Vector3d& focus_W, double size_m) {
  home_focus_W_ = focus_W;
  home_size_m_ = size_m;
}

void CameraController::apply_preset(render::CameraPreset preset) {
  // While following, the preset looks at the TCP, else following would yank it away.
  const Eigen::Vector3d focus = follow_ && p_WT_ ? *p_WT_ : home_focus_W_;
  camera_ = render::Camera::preset(preset, focus, home_size_m_);
  follow_offset_W_.setZero();
  changed();
}

void CameraController::mouse_press(Qt::MouseButton button, Qt::KeyboardModifiers modifiers,
                                   const QPointF& pos) {
  if (drag_ != Drag::kNone) return;  // a second button does not change the drag
  switch (button) {
    case Qt::LeftButton:
      drag_ = modifiers.testFlag(Qt::ShiftModifier) ? Drag::kPan : Drag::kOrbit;
      break;
    case Qt::MiddleButton:
      drag_ = Drag::kPan;
      break;
    case Qt::RightButton:
      drag_ = Drag::kZoom;
      break;
    default:
      return;
  }
  drag_button_ = button;
  last_pos_ = pos;
}

void CameraController::mouse_move(const QPointF& pos, int viewport_height_px) {
  if (drag_ == Drag::kNone) return;
  const double dx = pos.x() - last_pos_.x();
  const double dy = pos.y() - last_pos_.y();
  last_pos_ = pos;
  if (dx == 0.0 && dy == 0.0) return;
  switch (drag_) {
    case Drag::kOrbit:
      // "Grab the world": drag right turns it right (eye goes left), drag down shows
      // more of its top (eye goes up).
      camera_.orbit(-dx * kOrbitRadPerPx, dy * kOrbitRadPerPx);
      break;
    case Drag::kPan: {
      const Eigen::Vector3d before = camera_.focus_W;
      camera_.pan(dx, dy, viewport_height_px);
      follow_offset_W_ += camera_.focus_W - before;
      break;
    }
    case Drag::kZoom:
      camera_.zoom(std::exp(dy * kZoomPerPx));
      break;
    case Drag::kNone:
      break;
  }
  changed();
}

void CameraController::mouse_release(Qt::MouseButton button) {
  if (button == drag_button_) {
    drag_ = Drag::kNone;
    drag_button_ = Qt::NoButton;
  }
}

void CameraController::wheel(double angle_delta_y) {
  if (angle_delta_y == 0.0) return;
  camera_.zoom(std::pow(kZoomPerWheelNotch, angle_delta_y / 120.0));
  changed();
}

void CameraController::set_follow(bool on) {
  if (on == follow_) return;
  follow_ = on;
  follow_offset_W_.setZero();
  if (follow_ && p_WT_) {
    camera_.focus_W = *p_WT_;
    changed();
  }
}

void CameraController::update_follow(const Eigen::Isometry3d& X_WT) {
  p_WT_ = X_WT.translation();
  if (!follow_) return;
  const Eigen::Vector3d focus = *p_WT_ + follow_offset_W_;
  if (focus == camera_.focus_W) return;
  camera_.focus_W = focus;
  changed();
}

}  // namespace scs::ui
