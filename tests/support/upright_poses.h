#pragma once
// Situations for the adaptive-DoF tests: an end-effector held upright (E's x up, E's z
// level), as RotateUprightSettings' default defines upright, turned about the vertical.
#include <Eigen/Geometry>
#include <cmath>

#include "core/adaptive_dof/behavior.h"

namespace scs::adof::test {

inline constexpr double kPi = 3.14159265358979323846;

// E at p_WE with its z-axis level at `heading_rad` from W's +x (positive: turned left,
// towards +y), its x-axis up.
inline Eigen::Isometry3d upright_pose(const Eigen::Vector3d& p_WE, double heading_rad) {
  const Eigen::Vector3d z = Eigen::Vector3d(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  X_WE.linear().col(0) = x;
  X_WE.linear().col(1) = z.cross(x);
  X_WE.linear().col(2) = z;
  X_WE.translation() = p_WE;
  return X_WE;
}

// A direction of W in E.
inline Eigen::Vector3d in_E(const DofSituation& s, const Eigen::Vector3d& d_W) {
  return s.X_WE.rotation().transpose() * d_W;
}

}  // namespace scs::adof::test
