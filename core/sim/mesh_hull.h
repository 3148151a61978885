#pragma once
// Convex hulls of mesh files, for collision shapes (Bullet wants convex pieces; a
// hull of a link's collision mesh is the usual approximation for robot links).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs {

// Vertices of the convex hull of every mesh in `path` (node transforms applied,
// then scaled per axis), reduced to at most a few dozen with btShapeHull so contact
// queries stay cheap. Results are cached per (path, scale) for the process.
[[nodiscard]] Expected<std::vector<Eigen::Vector3d>> convex_hull_points(
    const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace scs
