#pragma once
// Matrix helpers of the renderer (internal to render/; Eigen only, no GL).
#include <Eigen/Geometry>
#include <vector>

#include "core/geometry/mesh_asset.h"
#include "core/robot/robot_model.h"

namespace scs::render {

// X with its linear part scaled per axis (a unit primitive sized and posed).
[[nodiscard]] Eigen::Matrix4f scaled(const Eigen::Isometry3d& X, const Eigen::Vector3d& scale);

// The geometry's pose and size as a matrix applied to the unit primitive.
[[nodiscard]] Eigen::Matrix4f primitive_transform(const Geometry& g);

// The unit cone of OverlayShape::kCone: apex at the origin, rim of radius 1 at z = 1,
// smooth sides (the normal of a ring vertex points away from the axis and the rim), an
// apex vertex per segment so each facet gets its own normal there. `cap`: a disc closes
// the rim (arrow heads).
[[nodiscard]] SubMesh make_unit_cone(int segments, bool cap);

// The inverse transpose of M's linear part (identity if it is singular).
[[nodiscard]] Eigen::Matrix3f normal_matrix(const Eigen::Matrix4f& M);

// OpenGL's glOrtho and gluLookAt.
[[nodiscard]] Eigen::Matrix4f ortho(float l, float r, float b, float t, float n, float f);
[[nodiscard]] Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                                      const Eigen::Vector3f& up_hint);

// World-frame box of the local box `local` under M.
[[nodiscard]] Eigen::AlignedBox3f transformed_box(const Eigen::Matrix4f& M,
                                                  const Eigen::AlignedBox3f& local);

// poses[i] as a float matrix; identity for an index out of range.
[[nodiscard]] Eigen::Matrix4f pose_matrix(const std::vector<Eigen::Isometry3d>& poses, int i);

}  // namespace scs::render
