#include "render/render_math.h"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace scs::render {

Eigen::Matrix4f scaled(const Eigen::Isometry3d& X, const Eigen::Vector3d& scale) {
  Eigen::Matrix4d M = X.matrix();
  M.block<3, 3>(0, 0) = M.block<3, 3>(0, 0) * scale.asDiagonal();
  return M.cast<float>();
}

Eigen::Matrix4f primitive_transform(const Geometry& g) {
  switch (g.type) {
    case Geometry::Type::kBox:
      return scaled(g.X_LG, g.box_size_m);
    case Geometry::Type::kCylinder:
      return scaled(g.X_LG, Eigen::Vector3d(g.radius_m, g.radius_m, g.length_m));
    case Geometry::Type::kSphere:
      return scaled(g.X_LG, Eigen::Vector3d::Constant(g.radius_m));
    case Geometry::Type::kMesh:
      return scaled(g.X_LG, g.mesh_scale);
  }
  return Eigen::Matrix4f::Identity();
}

SubMesh make_unit_cone(int segments, bool cap) {
  SubMesh m;
  const float two_pi = 2.0f * std::numbers::pi_v<float>;
  const float k = std::sqrt(0.5f);
  auto vertex = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    m.vertices.push_back(MeshVertex{{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
  };
  for (int i = 0; i < segments; ++i) {
    const float t0 = two_pi * static_cast<float>(i) / static_cast<float>(segments);
    const float t1 = two_pi * static_cast<float>(i + 1) / static_cast<float>(segments);
    const float tm = 0.5f * (t0 + t1);
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    vertex(Eigen::Vector3f::Zero(), k * Eigen::Vector3f(std::cos(tm), std::sin(tm), -1.0f));
    vertex(Eigen::Vector3f(std::cos(t0), std::sin(t0), 1.0f),
           k * Eigen::Vector3f(std::cos(t0), std::sin(t0), -1.0f));
    vertex(Eigen::Vector3f(std::cos(t1), std::sin(t1), 1.0f),
           k * Eigen::Vector3f(std::cos(t1), std::sin(t1), -1.0f));
    // Counter-clockwise seen from outside (from below the rim, away from the axis).
    for (std::uint32_t v : {0u, 2u, 1u}) m.indices.push_back(base + v);
  }
  if (cap) {
    const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
    const auto centre = static_cast<std::uint32_t>(m.vertices.size());
    vertex(Eigen::Vector3f(0.0f, 0.0f, 1.0f), n);
    for (int i = 0; i <= segments; ++i) {
      const float t = two_pi * static_cast<float>(i) / static_cast<float>(segments);
      vertex(Eigen::Vector3f(std::cos(t), std::sin(t), 1.0f), n);
    }
    for (int i = 0; i < segments; ++i) {
      const auto a = centre + 1 + static_cast<std::uint32_t>(i);
      for (std::uint32_t v : {centre, a, a + 1}) m.indices.push_back(v);
    }
  }
  return m;
}

Eigen::Matrix3f normal_matrix(const Eigen::Matrix4f& M) {
  const Eigen::Matrix3f A = M.block<3, 3>(0, 0);
  const float det = A.determinant();
  if (std::abs(det) < 1e-18f) return Eigen::Matrix3f::Identity();
  return A.inverse().transpose();
}

Eigen::Matrix4f ortho(float l, float r, float b, float t, float n, float f) {
  Eigen::Matrix4f P = Eigen::Matrix4f::Identity();
  P(0, 0) = 2.0f / (r - l);
  P(1, 1) = 2.0f / (t - b);
  P(2, 2) = -2.0f / (f - n);
  P(0, 3) = -(r + l) / (r - l);
  P(1, 3) = -(t + b) / (t - b);
  P(2, 3) = -(f + n) / (f - n);
  return P;
}

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                        const Eigen::Vector3f& up_hint) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up_hint);
  if (s.squaredNorm() < 1e-8f) s = f.cross(Eigen::Vector3f::UnitY());
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f V = Eigen::Matrix4f::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V.block<3, 1>(0, 3) = -V.block<3, 3>(0, 0) * eye;
  return V;
}

Eigen::AlignedBox3f transformed_box(const Eigen::Matrix4f& M, const Eigen::AlignedBox3f& local) {
  Eigen::AlignedBox3f box;
  box.setEmpty();
  if (local.isEmpty()) return box;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f corner = local.corner(static_cast<Eigen::AlignedBox3f::CornerType>(c));
    box.extend((M * corner.homogeneous()).head<3>());
  }
  return box;
}

Eigen::Matrix4f pose_matrix(const std::vector<Eigen::Isometry3d>& poses, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= poses.size()) return Eigen::Matrix4f::Identity();
  return poses[static_cast<std::size_t>(i)].matrix().cast<float>();
}

}  // namespace scs::render
