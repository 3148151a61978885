#pragma once
// Mouse and view commands -> render::Camera, without widgets or GL, so the mapping is
// tested offscreen. Conventions of RViz's orbit view and MuJoCo's simulate:
//   left drag          orbit about the focus
//   middle drag        pan (also shift + left drag, for touchpads and two-button mice)
//   right drag, wheel  zoom (drag down / wheel towards you = out)
// No keyboard binding lives here: teleoperation owns the unmodified keys, and the window
// maps Ctrl/F-key shortcuts to apply_preset() / set_follow().
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QPointF>
#include <Qt>
#include <cstdint>
#include <optional>

#include "render/camera.h"

namespace scs::ui {

class CameraController {
 public:
  enum class Drag { kNone, kOrbit, kPan, kZoom };

  static constexpr double kOrbitRadPerPx = 0.005;  // RViz's orbit gain
  static constexpr double kZoomPerPx = 0.01;       // right drag: distance *= exp(dy * k)
  static constexpr double kZoomPerWheelNotch = 0.9;

  CameraController();

  [[nodiscard]] const render::Camera& camera() const { return camera_; }
  void set_camera(const render::Camera& camera);
  // +1 on every change: the display redraws only when something changed.
  [[nodiscard]] std::uint64_t revision() const { return revision_; }

  // The region the presets frame (set when a robot loads): its centre and size.
  void set_home(const Eigen::Vector3d& focus_W, double size_m);
  [[nodiscard]] const Eigen::Vector3d& home_focus() const { return home_focus_W_; }
  [[nodiscard]] double home_size() const { return home_size_m_; }
  // Replaces the view by the preset, framing the home region (or the followed point).
  void apply_preset(render::CameraPreset preset);

  // --- mouse (widget pixels, y down) -----------------------------------------------------
  // The button pressed first decides the drag until it is released.
  void mouse_press(Qt::MouseButton button, Qt::KeyboardModifiers modifiers, const QPointF& pos);
  void mouse_move(const QPointF& pos, int viewport_height_px);
  void mouse_release(Qt::MouseButton button);
  // QWheelEvent::angleDelta().y(): 120 per notch, > 0 away from the user (= zoom in).
  void wheel(double angle_delta_y);
  [[nodiscard]] Drag drag() const { return drag_; }

  // --- follow the end-effector -------------------------------------------------------------
  // While on, the focus is the TCP position plus an offset that panning changes.
  void set_follow(bool on);
  [[nodiscard]] bool follow() const { return follow_; }
  // Called with every new frame.
  void update_follow(const Eigen::Isometry3d& X_WT);

 private:
  void changed() { ++revision_; }

  render::Camera camera_;
  std::uint64_t revision_ = 0;
  Eigen::Vector3d home_focus_W_{0.3, 0.0, 0.35};
  double home_size_m_ = 1.2;
  Drag drag_ = Drag::kNone;
  Qt::MouseButton drag_button_ = Qt::NoButton;
  QPointF last_pos_;
  bool follow_ = false;
  std::optional<Eigen::Vector3d> p_WT_;  // last followed TCP position
  Eigen::Vector3d follow_offset_W_ = Eigen::Vector3d::Zero();
};

}  // namespace scs::ui
