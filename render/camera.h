#pragma once
// Orbit camera (Eigen only, no GL): what the viewport, screenshots and tests share.
// The eye sits on a sphere around `focus_W`: azimuth about world z (0 = eye on +x,
// looking towards -x), elevation above the xy-plane.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace scs::render {

enum class CameraPreset { kFront, kSide, kTop, kOverShoulder, kIso };
[[nodiscard]] const char* to_string(CameraPreset preset);
[[nodiscard]] std::optional<CameraPreset> camera_preset_from_name(const std::string& name);
[[nodiscard]] std::vector<std::string> camera_preset_names();

struct Camera {
  Eigen::Vector3d focus_W{0.4, 0.0, 0.3};
  double distance_m = 2.0;
  double azimuth_rad = 0.0;
  double elevation_rad = 0.35;
  double fov_y_deg = 45.0;
  double near_m = 0.02;
  double far_m = 50.0;

  [[nodiscard]] Eigen::Vector3d eye_W() const;
  [[nodiscard]] Eigen::Matrix4f view() const;                     // world -> camera (OpenGL)
  [[nodiscard]] Eigen::Matrix4f projection(double aspect) const;  // camera -> clip (OpenGL)
  // Pixel position (x right, y down, origin top-left) of a world point; nullopt if
  // behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W, int width_px,
                                                       int height_px) const;

  void orbit(double d_azimuth_rad, double d_elevation_rad);  // elevation kept in (-89, 89) deg
  // Moves the focus in the view plane so the point under the cursor follows it.
  void pan(double dx_px, double dy_px, int height_px);
  void zoom(double factor);  // distance *= factor, kept in [0.05, 40] m

  // The preset views, framing a region of `size_m` around `focus_W`. kOverShoulder is
  // a seated wheelchair user's eye: behind and above the robot base, looking forward.
  [[nodiscard]] static Camera preset(CameraPreset preset, const Eigen::Vector3d& focus_W,
                                     double size_m = 1.2);
};

}  // namespace scs::render
