// Mesh files for drawing (core/geometry): formats, colours, errors, the cache, LOD.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/geometry/mesh_asset.h"
#include "core/geometry/primitives.h"
#include "support/external_data.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

// Every normal unit length, every index in range, bounds around every vertex.
void expect_well_formed(const MeshAsset& mesh) {
  ASSERT_FALSE(mesh.submeshes.empty());
  for (const SubMesh& s : mesh.submeshes) {
    ASSERT_EQ(s.indices.size() % 3, 0u);
    for (std::uint32_t i : s.indices) ASSERT_LT(i, s.vertices.size());
    for (const MeshVertex& v : s.vertices) {
      const Eigen::Vector3f n(v.n[0], v.n[1], v.n[2]);
      ASSERT_NEAR(n.norm(), 1.0f, 1e-3f) << mesh.path;
      ASSERT_TRUE(mesh.bounds.contains(Eigen::Vector3f(v.p[0], v.p[1], v.p[2])));
    }
  }
}

const SubMesh* find_color(const MeshAsset& mesh, const Eigen::Vector3f& rgb, float tol) {
  for (const SubMesh& s : mesh.submeshes) {
    if (s.has_color && (s.rgba.head<3>() - rgb).cwiseAbs().maxCoeff() < tol) return &s;
  }
  return nullptr;
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

// One triangle, glTF 2.0 with an embedded buffer and a base colour.
std::string triangle_gltf() {
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint16_t indices[] = {0, 1, 2, 0};  // padded to 4-byte alignment
  std::string buffer(reinterpret_cast<const char*>(positions), sizeof(positions));
  buffer.append(reinterpret_cast<const char*>(indices), sizeof(indices));
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": [0, 0, 2]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
  "materials": [{"name": "orange", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.5, 0.1, 1.0]}}],
  "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
         base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
}

// A UV sphere of radius 0.1 as OBJ text (a vertex at each pole, counter-clockwise
// faces seen from outside): many triangles, smooth, closed.
std::string dense_sphere_obj(int rings, int segments) {
  const double pi = 3.14159265358979323846;
  auto v = [](double x, double y, double z) {
    return "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
  };
  std::string obj = v(0, 0, 0.1);  // 1: top
  for (int r = 1; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const double phi = pi * r / rings, theta = 2 * pi * s / segments;
      obj += v(0.1 * std::sin(phi) * std::cos(theta), 0.1 * std::sin(phi) * std::sin(theta),
               0.1 * std::cos(phi));
    }
  }
  const int bottom = 2 + (rings - 1) * segments;
  obj += v(0, 0, -0.1);
  auto ring = [&](int r, int s) { return 2 + (r - 1) * segments + (s % segments); };
  auto f = [](int a, int b, int c) {
    return "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
  };
  for (int s = 0; s < segments; ++s) {
    obj += f(1, ring(1, s), ring(1, s + 1));
    obj += f(ring(rings - 1, s), bottom, ring(rings - 1, s + 1));
    for (int r = 1; r + 1 < rings; ++r) {
      obj += f(ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      obj += f(ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  }
  return obj;
}

TEST(MeshAsset, ReadsAnObjWithItsMaterialColourAndGeneratesNormals) {
  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/part.mtl", "newmtl red_paint\nKd 0.8 0.1 0.1\n");
  test::write_file(dir + "/part.obj",
                   "mtllib part.mtl\nusemtl red_paint\n"
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const auto mesh = load_mesh_asset(dir + "/part.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.error().str();
  expect_well_formed(mesh.value());
  EXPECT_EQ(mesh->triangle_count(), 2u) << "the quad is triangulated";
  const SubMesh* red = find_color(mesh.value(), {0.8f, 0.1f, 0.1f}, 1e-4f);
  ASSERT_NE(red, nullptr);
  EXPECT_EQ(red->material_name, "red_paint");
  EXPECT_NEAR(std::abs(red->vertices[0].n[2]), 1.0f, 1e-5f) << "generated normal of the xy-plane";
  EXPECT_TRUE(mesh->bounds.min().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(mesh->bounds.max().isApprox(Eigen::Vector3f(1, 1, 0)));
}

TEST(MeshAsset, ReadsAnAsciiStlWithoutColour) {
  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/tet.stl",
                   "solid tet\n"
                   " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n"
                   "   vertex 1 0 0\n  endloop\n endfacet\n"
                   " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                   "   vertex 0 0 1\n  endloop\n endfacet\n"
                   " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n"
                   "   vertex 0 1 0\n  endloop\n endfacet\n"
                   " facet normal 0.577 0.577 0.577\n  outer loop\n   vertex 1 0 0\n"
                   "   vertex 0 1 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
                   "endsolid tet\n");
  const auto mesh = load_mesh_asset(dir + "/tet.stl");
  ASSERT_TRUE(mesh.ok()) << mesh.error().str();
  expect_well_formed(mesh.value());
  EXPECT_EQ(mesh->triangle_count(), 4u);
  for (const SubMesh& s : mesh->submeshes) EXPECT_FALSE(s.has_color) << "STL has no material";
}

TEST(MeshAsset, ReadsGltfWithItsBaseColourAndNodeTransform) {
  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/tri.gltf", triangle_gltf());
  const auto mesh = load_mesh_asset(dir + "/tri.gltf");
  ASSERT_TRUE(mesh.ok()) << mesh.error().str();
  expect_well_formed(mesh.value());
  EXPECT_EQ(mesh->triangle_count(), 1u);
  EXPECT_NE(find_color(mesh.value(), {1.0f, 0.5f, 0.1f}, 1e-3f), nullptr);
  EXPECT_NEAR(mesh->bounds.min().z(), 2.0f, 1e-6f) << "node translation baked in";
}

TEST(MeshAsset, ReadsEveryShippedRobotMesh) {
  int files = 0;
  for (const char* robot : {"panda", "jaco"}) {
    for (const auto& entry :
         std::filesystem::directory_iterator(test::assets_dir() + "/robots/" + robot + "/meshes")) {
      if (entry.path().extension() != ".obj") continue;
      const auto mesh = load_mesh_asset(entry.path().string());
      ASSERT_TRUE(mesh.ok()) << mesh.error().str();
      expect_well_formed(mesh.value());
      EXPECT_GT(mesh->triangle_count(), 50u) << entry.path();
      EXPECT_LT(mesh->bounds.diagonal().norm(), 0.6f) << "metres, one link: " << entry.path();
      ++files;
    }
  }
  EXPECT_GE(files, 30);
}

TEST(MeshAsset, ExternalDaeMeshesCarryTheirColours) {
  SCS_NEEDS_EXTERNAL_DATA();
  const std::string robots = test::external_robots_dir();
  // Franka's link0.dae: white shells and dark grey parts.
  const auto link0 = load_mesh_asset(robots + "/panda_description/meshes/visual/link0.dae");
  ASSERT_TRUE(link0.ok()) << link0.error().str();
  expect_well_formed(link0.value());
  EXPECT_GT(link0->triangle_count(), 5000u);
  EXPECT_NE(find_color(link0.value(), {0.9019608f, 0.9215686f, 0.9294118f}, 1e-4f), nullptr);
  EXPECT_NE(find_color(link0.value(), {0.2509804f, 0.2509804f, 0.2509804f}, 1e-4f), nullptr);
  // Kinova: carbon arm and the silver ring of the joints.
  const auto arm = load_mesh_asset(robots + "/kinova_description/meshes/arm.dae");
  ASSERT_TRUE(arm.ok()) << arm.error().str();
  EXPECT_NE(find_color(arm.value(), {0.1788232f, 0.1788232f, 0.1788232f}, 1e-4f), nullptr);
  const auto ring = load_mesh_asset(robots + "/kinova_description/meshes/ring_big.dae");
  ASSERT_TRUE(ring.ok()) << ring.error().str();
  EXPECT_NE(find_color(ring.value(), {0.627451f, 0.627451f, 0.627451f}, 1e-4f), nullptr);
  // Metres, Z up, as the URDF expects (Collada's up axis is not applied).
  EXPECT_LT(link0->bounds.diagonal().norm(), 0.5f);
  EXPECT_GT(link0->bounds.max().z(), 0.1f);
}

TEST(MeshAsset, EveryExternalVisualMeshLoads) {
  SCS_NEEDS_EXTERNAL_DATA();
  std::size_t triangles = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           test::external_robots_dir() + "/panda_description/meshes/visual")) {
    const auto mesh = load_mesh_asset(entry.path().string());
    ASSERT_TRUE(mesh.ok()) << mesh.error().str();
    triangles += mesh->triangle_count();
  }
  EXPECT_GT(triangles, 100000u) << "the external Panda is the large-mesh case";
}

TEST(MeshAsset, MissingAndCorruptFilesNameThePath) {
  const auto missing = load_mesh_asset("/nonexistent/dir/link.dae");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "/nonexistent/dir/link.dae");
  EXPECT_THAT(missing.error().str(), HasSubstr("/nonexistent/dir/link.dae"));
  EXPECT_THAT(missing.error().message, HasSubstr("cannot read mesh"));

  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/broken.dae", "<?xml version=\"1.0\"?><COLLADA><library_geometries>");
  const auto corrupt = load_mesh_asset(dir + "/broken.dae");
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().file, dir + "/broken.dae");
  EXPECT_THAT(corrupt.error().message, HasSubstr("cannot read mesh: "));
  EXPECT_GT(corrupt.error().message.size(), std::string("cannot read mesh: ").size())
      << "assimp's reason follows";

  test::write_file(dir + "/empty.obj", "# nothing here\n");
  const auto empty = load_mesh_asset(dir + "/empty.obj");
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().file, dir + "/empty.obj");
}

TEST(MeshCache, ReadsEachFileOnceHoweverItIsNamed) {
  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::filesystem::create_directories(dir + "/sub");
  std::filesystem::create_directory_symlink(dir, dir + "/link");
  MeshCache cache;
  const auto first = cache.get(dir + "/a.obj");
  ASSERT_TRUE(first.ok()) << first.error().str();
  const auto again = cache.get(dir + "/sub/../a.obj");
  const auto via_link = cache.get(dir + "/link/a.obj");
  ASSERT_TRUE(again.ok() && via_link.ok());
  EXPECT_EQ(first.value().get(), again.value().get());
  EXPECT_EQ(first.value().get(), via_link.value().get());
  EXPECT_EQ(cache.reads_of(dir + "/a.obj"), 1u);
  EXPECT_EQ(cache.files_read(), 1u);

  // A failure is remembered too: a broken file is not re-read every frame.
  EXPECT_FALSE(cache.get(dir + "/missing.obj").ok());
  EXPECT_FALSE(cache.get(dir + "/missing.obj").ok());
  EXPECT_EQ(cache.reads_of(dir + "/missing.obj"), 1u);
}

TEST(MeshCache, ConcurrentRequestsShareOneRead) {
  SCS_NEEDS_EXTERNAL_DATA();
  const std::string path =
      test::external_robots_dir() + "/panda_description/meshes/visual/link1.dae";
  MeshCache cache;
  std::vector<const MeshAsset*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&, i] {
      auto mesh = cache.get(path);
      if (mesh) seen[i] = mesh.value().get();
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(cache.reads_of(path), 1u);
  for (const MeshAsset* m : seen) EXPECT_EQ(m, seen[0]);
  EXPECT_NE(seen[0], nullptr);
}

TEST(MeshSimplify, ReducesToTheBudgetAndKeepsTheShape) {
  SCS_NEEDS_EXTERNAL_DATA();
  const std::string path =
      test::external_robots_dir() + "/panda_description/meshes/visual/link0.dae";
  const auto full = load_mesh_asset(path);
  ASSERT_TRUE(full.ok()) << full.error().str();
  for (std::size_t budget : {4000u, 1000u, 300u}) {
    SimplifyStats stats;
    const MeshAsset lod = simplify_mesh(full.value(), budget, &stats);
    expect_well_formed(lod);
    EXPECT_LE(lod.triangle_count(), budget);
    EXPECT_GT(lod.triangle_count(), budget / 4) << "not collapsed to nothing";
    EXPECT_EQ(stats.source_triangles, full->triangle_count());
    EXPECT_EQ(stats.result_triangles, lod.triangle_count());
    // Same extent within 3 % of the size; colours kept.
    Eigen::AlignedBox3f box;
    box.setEmpty();
    for (const SubMesh& s : lod.submeshes) {
      for (const MeshVertex& v : s.vertices) box.extend(Eigen::Vector3f(v.p[0], v.p[1], v.p[2]));
    }
    const float tol = 0.03f * full->bounds.diagonal().norm();
    EXPECT_LT((box.min() - full->bounds.min()).cwiseAbs().maxCoeff(), tol) << budget;
    EXPECT_LT((box.max() - full->bounds.max()).cwiseAbs().maxCoeff(), tol) << budget;
    EXPECT_NE(find_color(lod, {0.2509804f, 0.2509804f, 0.2509804f}, 1e-4f), nullptr) << budget;
  }
}

TEST(MeshSimplify, LeavesMeshesWithinBudgetAlone) {
  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/sphere.obj", dense_sphere_obj(40, 60));
  const auto full = load_mesh_asset(dir + "/sphere.obj");
  ASSERT_TRUE(full.ok()) << full.error().str();
  SimplifyStats stats;
  const MeshAsset same = simplify_mesh(full.value(), full->triangle_count(), &stats);
  EXPECT_EQ(same.triangle_count(), full->triangle_count());
  EXPECT_EQ(stats.result_triangles, stats.source_triangles);

  // A smooth sphere simplified stays round: every vertex near the radius.
  const MeshAsset lod = simplify_mesh(full.value(), 400);
  EXPECT_LE(lod.triangle_count(), 400u);
  for (const SubMesh& s : lod.submeshes) {
    for (const MeshVertex& v : s.vertices) {
      EXPECT_NEAR(Eigen::Vector3f(v.p[0], v.p[1], v.p[2]).norm(), 0.1f, 2e-3f);
    }
  }
}

TEST(MeshCache, KeepsFullDetailBesideTheLevelsOfDetail) {
  SCS_NEEDS_EXTERNAL_DATA();
  const std::string path =
      test::external_robots_dir() + "/panda_description/meshes/visual/link2.dae";
  MeshCache cache;
  SimplifyStats stats;
  const auto lod = cache.get_lod(path, 2000, &stats);
  const auto full = cache.get_lod(path, 0);
  const auto lod_again = cache.get_lod(path, 2000);
  ASSERT_TRUE(lod.ok() && full.ok() && lod_again.ok());
  EXPECT_LE(lod.value()->triangle_count(), 2000u);
  EXPECT_GT(full.value()->triangle_count(), 2000u);
  EXPECT_EQ(stats.source_triangles, full.value()->triangle_count());
  EXPECT_EQ(lod.value().get(), lod_again.value().get()) << "simplified once";
  EXPECT_EQ(cache.reads_of(path), 1u);
}

TEST(Primitives, AreClosedWithOutwardNormals) {
  for (const SubMesh& m : {make_unit_box(), make_unit_cylinder(), make_unit_sphere()}) {
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const auto P = [&](std::size_t k) {
        const MeshVertex& v = m.vertices[m.indices[t + k]];
        return Eigen::Vector3f(v.p[0], v.p[1], v.p[2]);
      };
      const Eigen::Vector3f face = (P(1) - P(0)).cross(P(2) - P(0));
      const Eigen::Vector3f centroid = (P(0) + P(1) + P(2)) / 3.0f;
      // Counter-clockwise seen from outside: the face normal points away from the centre.
      ASSERT_GT(face.norm(), 1e-6f) << "no degenerate triangles";
      EXPECT_GT(face.normalized().dot(centroid.normalized()), 0.0f);
    }
  }
  EXPECT_EQ(make_unit_box().indices.size(), 36u);
}

TEST(RecomputeNormals, KeepsCreasesAndSmoothsCurves) {
  SubMesh box = make_unit_box();
  recompute_normals(&box);
  EXPECT_EQ(box.vertices.size(), 24u) << "90-degree edges stay sharp: 4 vertices per face";
  const std::string dir = test::make_temp_dir("scs-mesh");
  test::write_file(dir + "/sphere.obj", dense_sphere_obj(12, 16));
  auto sphere = load_mesh_asset(dir + "/sphere.obj");
  ASSERT_TRUE(sphere.ok());
  SubMesh s = sphere->submeshes[0];
  recompute_normals(&s);
  for (const MeshVertex& v : s.vertices) {
    const Eigen::Vector3f p(v.p[0], v.p[1], v.p[2]), n(v.n[0], v.n[1], v.n[2]);
    EXPECT_GT(n.dot(p.normalized()), 0.95f) << "smooth: the normal is the radial direction";
  }
}

}  // namespace
}  // namespace scs
