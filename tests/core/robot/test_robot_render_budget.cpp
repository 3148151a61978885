// Every shipped robot stays under the render budget of assets/robots/README.md: fewer than
// 20k visual triangles, counting each link's meshes as drawn (a mesh used by several links,
// like a finger phalanx, counts every time).
#include <gtest/gtest.h>

#include <map>

#include "core/geometry/mesh_asset.h"
#include "core/robot/robot_registry.h"

namespace scs {
namespace {

constexpr std::size_t kRobotTriangleBudget = 20000;

TEST(RobotRenderBudget, EveryShippedRobotDrawsFewerThan20kTriangles) {
  const RobotRegistry& reg = RobotRegistry::builtin();
  ASSERT_GE(reg.robots().size(), 4u);
  std::map<std::string, std::size_t> per_file;  // a mesh is read once
  for (const RobotSpec& spec : reg.robots()) {
    auto model = load_urdf_file(spec.urdf_path);
    ASSERT_TRUE(model.ok()) << model.error().str();
    std::size_t triangles = 0;
    int meshes = 0;
    for (const Link& l : model->links) {
      for (const Geometry& v : l.visuals) {
        if (v.type != Geometry::Type::kMesh) continue;
        auto it = per_file.find(v.mesh_path);
        if (it == per_file.end()) {
          auto mesh = load_mesh_asset(v.mesh_path);
          ASSERT_TRUE(mesh.ok()) << mesh.error().str();
          it = per_file.emplace(v.mesh_path, mesh->triangle_count()).first;
        }
        triangles += it->second;
        ++meshes;
      }
    }
    EXPECT_GT(meshes, 10) << spec.id;
    EXPECT_LT(triangles, kRobotTriangleBudget) << spec.id;
    RecordProperty(spec.id + "_triangles", static_cast<int>(triangles));
  }
}

}  // namespace
}  // namespace scs
