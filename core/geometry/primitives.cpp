#include "core/geometry/primitives.h"

#include <cmath>
#include <numbers>

namespace scs {

namespace {

void add_vertex(SubMesh* m, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  m->vertices.push_back(MeshVertex{{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
}

std::uint32_t next_index(const SubMesh& m) { return static_cast<std::uint32_t>(m.vertices.size()); }

}  // namespace

SubMesh make_unit_box() {
  SubMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      // Two in-face axes such that u x v = n (counter-clockwise seen from outside).
      Eigen::Vector3f u = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1.0f;
      Eigen::Vector3f v = n.cross(u);
      const std::uint32_t base = next_index(m);
      for (const auto& [a, b] :
           {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        add_vertex(&m, 0.5f * (n + a * u + b * v), n);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
  }
  return m;
}

SubMesh make_unit_cylinder(int segments) {
  SubMesh m;
  const float two_pi = 2.0f * std::numbers::pi_v<float>;
  // Side: a ring of vertices at each end, normals radial.
  const std::uint32_t side = next_index(m);
  for (int i = 0; i <= segments; ++i) {
    const float t = two_pi * static_cast<float>(i) / static_cast<float>(segments);
    const Eigen::Vector3f r(std::cos(t), std::sin(t), 0.0f);
    add_vertex(&m, r + Eigen::Vector3f(0, 0, -0.5f), r);
    add_vertex(&m, r + Eigen::Vector3f(0, 0, 0.5f), r);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t a = side + 2 * static_cast<std::uint32_t>(i);
    for (std::uint32_t k : {0u, 2u, 3u, 0u, 3u, 1u}) m.indices.push_back(a + k);
  }
  // Caps: a fan around a centre vertex.
  for (float z : {-0.5f, 0.5f}) {
    const Eigen::Vector3f n(0, 0, z > 0 ? 1.0f : -1.0f);
    const std::uint32_t centre = next_index(m);
    add_vertex(&m, Eigen::Vector3f(0, 0, z), n);
    for (int i = 0; i <= segments; ++i) {
      const float t = two_pi * static_cast<float>(i) / static_cast<float>(segments);
      add_vertex(&m, Eigen::Vector3f(std::cos(t), std::sin(t), z), n);
    }
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(i);
      m.indices.push_back(centre);
      m.indices.push_back(z > 0 ? a : a + 1);
      m.indices.push_back(z > 0 ? a + 1 : a);
    }
  }
  return m;
}

SubMesh make_unit_sphere(int segments, int rings) {
  SubMesh m;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float phi = pi * static_cast<float>(r) / static_cast<float>(rings);  // from +z
    for (int s = 0; s <= segments; ++s) {
      const float theta = 2.0f * pi * static_cast<float>(s) / static_cast<float>(segments);
      const Eigen::Vector3f p(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                              std::cos(phi));
      add_vertex(&m, p, p);
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(s);
      const std::uint32_t b = a + row;
      // At the poles one triangle of each quad has no area: leave it out.
      if (r > 0) {
        for (std::uint32_t i : {a, b + 1, a + 1}) m.indices.push_back(i);
      }
      if (r + 1 < rings) {
        for (std::uint32_t i : {a, b, b + 1}) m.indices.push_back(i);
      }
    }
  }
  return m;
}

SubMesh make_unit_quad() {
  SubMesh m;
  const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  add_vertex(&m, {-1, -1, 0}, n);
  add_vertex(&m, {1, -1, 0}, n);
  add_vertex(&m, {1, 1, 0}, n);
  add_vertex(&m, {-1, 1, 0}, n);
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

}  // namespace scs
