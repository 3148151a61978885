#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace scs::render {

namespace {

constexpr double kMaxElevationRad = 89.0 * std::numbers::pi / 180.0;
constexpr double kMinDistanceM = 0.05;
constexpr double kMaxDistanceM = 40.0;

struct PresetInfo {
  CameraPreset preset;
  const char* name;
};
constexpr PresetInfo kPresets[] = {{CameraPreset::kFront, "front"},
                                   {CameraPreset::kSide, "side"},
                                   {CameraPreset::kTop, "top"},
                                   {CameraPreset::kOverShoulder, "over-shoulder"},
                                   {CameraPreset::kIso, "iso"}};

}  // namespace

const char* to_string(CameraPreset preset) {
  for (const PresetInfo& p : kPresets) {
    if (p.preset == preset) return p.name;
  }
  return "?";
}

std::optional<CameraPreset> camera_preset_from_name(const std::string& name) {
  for (const PresetInfo& p : kPresets) {
    if (name == p.name) return p.preset;
  }
  if (name == "over-the-shoulder" || name == "shoulder") return CameraPreset::kOverShoulder;
  return std::nullopt;
}

std::vector<std::string> camera_preset_names() {
  std::vector<std::string> names;
  for (const PresetInfo& p : kPresets) names.emplace_back(p.name);
  return names;
}

Eigen::Vector3d Camera::eye_W() const {
  const double ce = std::cos(elevation_rad);
  return focus_W + distance_m * Eigen::Vector3d(ce * std::cos(azimuth_rad),
                                                ce * std::sin(azimuth_rad),
                                                std::sin(elevation_rad));
}

Eigen::Matrix4f Camera::view() const {
  // Rows of R_CW are the camera axes in W: x right, y up, z backwards (OpenGL).
  const Eigen::Vector3d p_WE = eye_W();
  const Eigen::Vector3d forward_W = (focus_W - p_WE).normalized();
  Eigen::Vector3d right_W = forward_W.cross(Eigen::Vector3d::UnitZ());
  if (right_W.squaredNorm() < 1e-12) right_W = Eigen::Vector3d::UnitY();  // straight down
  right_W.normalize();
  const Eigen::Vector3d up_W = right_W.cross(forward_W);
  Eigen::Matrix4d X_CW = Eigen::Matrix4d::Identity();
  X_CW.block<1, 3>(0, 0) = right_W.transpose();
  X_CW.block<1, 3>(1, 0) = up_W.transpose();
  X_CW.block<1, 3>(2, 0) = -forward_W.transpose();
  X_CW.block<3, 1>(0, 3) = -X_CW.block<3, 3>(0, 0) * p_WE;
  return X_CW.cast<float>();
}

Eigen::Matrix4f Camera::projection(double aspect) const {
  const double f = 1.0 / std::tan(fov_y_deg * std::numbers::pi / 360.0);
  const double n = near_m, fa = far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / std::max(aspect, 1e-6);
  P(1, 1) = f;
  P(2, 2) = (fa + n) / (n - fa);
  P(2, 3) = 2.0 * fa * n / (n - fa);
  P(3, 2) = -1.0;
  return P.cast<float>();
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& p_W, int width_px,
                                               int height_px) const {
  const Eigen::Vector4d clip =
      projection(static_cast<double>(width_px) / std::max(height_px, 1)).cast<double>() *
      view().cast<double>() * p_W.homogeneous();
  if (clip.w() <= 1e-9) return std::nullopt;
  const double x_ndc = clip.x() / clip.w(), y_ndc = clip.y() / clip.w();
  return Eigen::Vector2d((x_ndc + 1.0) * 0.5 * width_px, (1.0 - y_ndc) * 0.5 * height_px);
}

void Camera::orbit(double d_azimuth_rad, double d_elevation_rad) {
  azimuth_rad = std::remainder(azimuth_rad + d_azimuth_rad, 2.0 * std::numbers::pi);
  elevation_rad = std::clamp(elevation_rad + d_elevation_rad, -kMaxElevationRad, kMaxElevationRad);
}

void Camera::pan(double dx_px, double dy_px, int height_px) {
  // Metres per pixel in the plane through the focus, perpendicular to the view.
  const double m_per_px =
      2.0 * distance_m * std::tan(fov_y_deg * std::numbers::pi / 360.0) / std::max(height_px, 1);
  const Eigen::Matrix4f X_CW = view();
  const Eigen::Vector3d right_W = X_CW.block<1, 3>(0, 0).transpose().cast<double>();
  const Eigen::Vector3d up_W = X_CW.block<1, 3>(1, 0).transpose().cast<double>();
  // Dragging right moves the world right under the cursor: the focus moves left.
  focus_W += m_per_px * (-dx_px * right_W + dy_px * up_W);
}

void Camera::zoom(double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) return;
  distance_m = std::clamp(distance_m * factor, kMinDistanceM, kMaxDistanceM);
}

Camera Camera::preset(CameraPreset preset, const Eigen::Vector3d& focus_W, double size_m) {
  Camera c;
  c.focus_W = focus_W;
  // Distance that fits `size_m` into the vertical field of view, with a margin.
  auto fit = [&](double fov_deg) {
    return 1.1 * 0.5 * size_m / std::tan(fov_deg * std::numbers::pi / 360.0);
  };
  const double pi = std::numbers::pi;
  switch (preset) {
    case CameraPreset::kFront:  // facing the robot from where the table is (+x)
      c.azimuth_rad = 0.0;
      c.elevation_rad = 0.15;
      break;
    case CameraPreset::kSide:  // from the robot's right (-y)
      c.azimuth_rad = -0.5 * pi;
      c.elevation_rad = 0.15;
      break;
    case CameraPreset::kTop:  // from above, robot at the bottom of the image, +x up
      c.azimuth_rad = pi;
      c.elevation_rad = kMaxElevationRad;
      break;
    case CameraPreset::kOverShoulder:
      // A seated user beside and behind an arm mounted on the wheelchair's right: eye
      // behind (-x), left (+y) and above the base, looking forward over it. Wider lens,
      // closer, as a person sees the workspace.
      c.fov_y_deg = 55.0;
      c.azimuth_rad = pi - 0.35;
      c.elevation_rad = 0.40;
      c.distance_m = 0.85 * fit(c.fov_y_deg);
      return c;
    case CameraPreset::kIso:  // front-right, above: the shelf, objects and arm in view
      c.azimuth_rad = -0.25 * pi;
      c.elevation_rad = 0.5;
      break;
  }
  c.distance_m = std::clamp(fit(c.fov_y_deg), kMinDistanceM, kMaxDistanceM);
  return c;
}

}  // namespace scs::render
