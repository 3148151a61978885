#pragma once
// The faces that receive planar shadows (ShadowMode::kPlanar; internal to render/).
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace scs::render {

// A horizontal top face that receives planar shadows.
struct Receiver {
  std::size_t item = 0;                                // index into Renderer::Impl::objects
  Eigen::Matrix4f X_RW = Eigen::Matrix4f::Identity();  // world -> face frame R
  Eigen::Vector2f half = Eigen::Vector2f::Zero();      // half extents in R
  float z = 0.0f;                                      // face height in W
  Eigen::AlignedBox2f xy;                              // face footprint in W
  int id = 0;
};

// The casters drawn onto one receiver: indices [first, first + count) of the receivers'
// index buffer, which use the vertices [min_vertex, max_vertex].
struct CasterRange {
  std::uint32_t first = 0, count = 0, min_vertex = ~0u, max_vertex = 0;
};

// The upward face of a box drawn with M (unit box -> world), if one of its faces is
// horizontal (within 5 degrees) and large enough to show a shadow.
[[nodiscard]] std::optional<Receiver> top_face(const Eigen::Matrix4f& M);

// True if a receiver face between `box` (entirely above it) and `r` catches the whole
// shadow of `box`.
[[nodiscard]] bool shadowed_by_higher_face(const Eigen::AlignedBox3f& box, const Receiver& r,
                                           const std::vector<Receiver>& receivers,
                                           const Eigen::Vector3f& light_W);

}  // namespace scs::render
