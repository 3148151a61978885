#pragma once
// Poses as users read them (xyz in m, URDF roll-pitch-yaw in rad) and as JSON.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

namespace scs::app {

// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return {ypr[2], ypr[1], ypr[0]};
}

inline nlohmann::json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  const Eigen::Vector3d rpy = rpy_of(X.linear());
  const Eigen::Quaterniond quat(X.linear());
  return {{"xyz", {p.x(), p.y(), p.z()}},
          {"rpy", {rpy.x(), rpy.y(), rpy.z()}},
          {"quat_wxyz", {quat.w(), quat.x(), quat.y(), quat.z()}}};
}

std::string pose_text(const Eigen::Isometry3d& X);

}  // namespace scs::app
