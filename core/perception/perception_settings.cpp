#include "core/perception/perception_settings.h"

#include <cmath>
#include <sstream>
#include <string>

namespace scs::perception {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

Diagnostic perception_settings_error(const std::string& element, const std::string& message) {
  Diagnostic d;
  d.file = "perception settings";
  d.message = message;
  d.element = element;
  return d;
}

Eigen::Isometry3d default_X_EC() {
  Eigen::Isometry3d X_EC = Eigen::Isometry3d::Identity();
  X_EC.translation() = Eigen::Vector3d(0.05, 0.0, -0.06);
  // Rotation about E's y by -25 deg: the optical axis leans towards -x, the fingers.
  X_EC.linear() = Eigen::AngleAxisd(-25.0 * kDegToRad, Eigen::Vector3d::UnitY()).matrix();
  return X_EC;
}

std::optional<Diagnostic> validate(const CameraSettings& s) {
  const CameraIntrinsics& k = s.intrinsics;
  if (k.width_px <= 0 || k.height_px <= 0) {
    return perception_settings_error("camera.intrinsics.width_px/height_px",
                                     "image size must be positive, got " +
                                         std::to_string(k.width_px) + " x " +
                                         std::to_string(k.height_px) + " px");
  }
  if (static_cast<long long>(k.width_px) * k.height_px > 4096LL * 4096LL) {
    return perception_settings_error("camera.intrinsics.width_px/height_px",
                                     "image of " + std::to_string(k.width_px) + " x " +
                                         std::to_string(k.height_px) + " px is beyond 4096 x 4096");
  }
  if (!positive(k.fx_px) || !positive(k.fy_px)) {
    return perception_settings_error("camera.intrinsics.fx_px/fy_px",
                                     "focal lengths must be positive and finite, got " +
                                         num(k.fx_px) + ", " + num(k.fy_px) + " px");
  }
  if (!std::isfinite(k.cx_px) || !std::isfinite(k.cy_px)) {
    return perception_settings_error("camera.intrinsics.cx_px/cy_px",
                                     "principal point must be finite");
  }
  if (!s.X_EC.matrix().allFinite() ||
      !(s.X_EC.linear().transpose() * s.X_EC.linear()).isIdentity(1e-6)) {
    return perception_settings_error("camera.X_EC",
                                     "camera mount must be a finite rigid transform");
  }
  if (!positive(s.max_range_m)) {
    return perception_settings_error("camera.max_range_m",
                                     "range must be positive, got " + num(s.max_range_m) + " m");
  }
  if (!positive(s.rate_hz)) {
    return perception_settings_error("camera.rate_hz",
                                     "frame rate must be positive, got " + num(s.rate_hz) + " Hz");
  }
  if (!s.p_EZ.allFinite() || !s.grasp_zone_half_extents_m.allFinite() ||
      !(s.grasp_zone_half_extents_m.minCoeff() > 0.0)) {
    return perception_settings_error("camera.grasp_zone_half_extents_m",
                                     "grasp zone must be a finite box of positive size");
  }
  return std::nullopt;
}

std::optional<Diagnostic> validate(const DetectorSettings& s) {
  if (s.min_segment_px < 1) {
    return perception_settings_error("detector.min_segment_px",
                                     "must be at least 1, got " + std::to_string(s.min_segment_px));
  }
  if (s.ring_px < 1 || s.ring_px > 32) {
    return perception_settings_error("detector.ring_px",
                                     "must be in [1, 32], got " + std::to_string(s.ring_px));
  }
  if (!positive(s.fingertip_depth_m)) {
    return perception_settings_error("detector.fingertip_depth_m",
                                     "must be positive, got " + num(s.fingertip_depth_m) + " m");
  }
  if (!(s.min_chasm_fraction > 0.0 && s.min_chasm_fraction <= 1.0)) {
    return perception_settings_error("detector.min_chasm_fraction",
                                     "must be in (0, 1], got " + num(s.min_chasm_fraction));
  }
  if (!positive(s.gripper_max_opening_m)) {
    return perception_settings_error(
        "detector.gripper_max_opening_m",
        "must be positive, got " + num(s.gripper_max_opening_m) + " m");
  }
  if (!(std::isfinite(s.min_extent_m) && s.min_extent_m >= 0.0) ||
      !(std::isfinite(s.max_extent_m) && s.max_extent_m > s.min_extent_m)) {
    return perception_settings_error(
        "detector.min_extent_m/max_extent_m",
        "need 0 <= min < max, got " + num(s.min_extent_m) + ", " + num(s.max_extent_m) + " m");
  }
  if (!positive(s.reach_m)) {
    return perception_settings_error("detector.reach_m",
                                     "must be positive, got " + num(s.reach_m) + " m");
  }
  return std::nullopt;
}

std::optional<Diagnostic> validate(const MemorySettings& s) {
  if (!positive(s.forget_time_constant_s)) {
    return perception_settings_error(
        "memory.forget_time_constant_s",
        "t_o must be positive, got " + num(s.forget_time_constant_s) + " s");
  }
  if (!(s.drop_weight > 0.0 && s.drop_weight < 1.0)) {
    return perception_settings_error("memory.drop_weight",
                                     "must be in (0, 1), got " + num(s.drop_weight));
  }
  if (!(std::isfinite(s.merge_distance_m) && s.merge_distance_m >= 0.0)) {
    return perception_settings_error("memory.merge_distance_m", "must be finite and >= 0, got " +
                                                                    num(s.merge_distance_m) + " m");
  }
  return std::nullopt;
}

std::optional<Diagnostic> validate(const PerceptionSettings& s) {
  if (auto d = validate(s.camera)) return d;
  if (auto d = validate(s.detector)) return d;
  return validate(s.memory);
}

}  // namespace scs::perception
