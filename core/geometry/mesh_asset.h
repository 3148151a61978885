#pragma once
// Triangle meshes read from files (DAE, STL, OBJ, glTF/GLB, PLY, ... whatever assimp
// reads), ready to draw: node transforms baked in, one submesh per material with the
// file's diffuse colour, normals present. Qt-free: the renderer uploads them, tests
// inspect them without a GL context.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"

namespace scs {

// Interleaved so the renderer uploads it as is and meshoptimizer reads positions
// with a 24-byte stride.
struct MeshVertex {
  float p[3];  // position in the mesh file's frame (metres as the file has them)
  float n[3];  // unit normal
};

struct SubMesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles, 3 per face
  std::string material_name;
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  bool has_color = false;  // false: the file gave no colour (assimp's default material)

  [[nodiscard]] std::size_t triangle_count() const { return indices.size() / 3; }
};

struct MeshAsset {
  std::string path;
  std::vector<SubMesh> submeshes;
  Eigen::AlignedBox3f bounds;  // of all vertices, in the file's frame

  [[nodiscard]] std::size_t triangle_count() const;
  [[nodiscard]] std::size_t vertex_count() const;
};

// Reads one file. Errors name the file and carry assimp's message; a file that reads
// but has no triangles is an error too.
[[nodiscard]] Expected<MeshAsset> load_mesh_asset(const std::string& path);

struct SimplifyStats {
  std::size_t source_triangles = 0;
  std::size_t result_triangles = 0;
  float relative_error = 0.0f;  // meshoptimizer's error, relative to the mesh extent
};

// A copy with at most `max_triangles` triangles (meshopt_simplify on vertices welded by
// position; normals recomputed with a crease angle so CAD edges stay sharp). Each
// submesh gets a share of the budget proportional to its size. A mesh already within
// budget is returned unchanged. Falls back to meshopt_simplifySloppy if the
// topology-preserving pass cannot reach the budget.
[[nodiscard]] MeshAsset simplify_mesh(const MeshAsset& mesh, std::size_t max_triangles,
                                      SimplifyStats* stats = nullptr);

// Face normals averaged over faces that meet at a vertex within `crease_deg` of each
// other; vertices on sharper edges are split. Replaces the submesh's normals.
void recompute_normals(SubMesh* submesh, float crease_deg = 50.0f);

// Path -> mesh, each file read once per cache (thread-safe; concurrent requests for
// the same file wait for one read). Simplified versions are cached per budget.
class MeshCache {
 public:
  MeshCache() = default;
  MeshCache(const MeshCache&) = delete;
  MeshCache& operator=(const MeshCache&) = delete;

  // The process-wide cache the renderer uses unless given another.
  [[nodiscard]] static std::shared_ptr<MeshCache> shared();

  [[nodiscard]] Expected<std::shared_ptr<const MeshAsset>> get(const std::string& path);
  // The mesh within `max_triangles` (0 = full detail, same object as get()).
  [[nodiscard]] Expected<std::shared_ptr<const MeshAsset>> get_lod(const std::string& path,
                                                                   std::size_t max_triangles,
                                                                   SimplifyStats* stats = nullptr);

  [[nodiscard]] std::size_t files_read() const;  // successful and failed reads
  [[nodiscard]] std::size_t reads_of(const std::string& path) const;
  void clear();

 private:
  struct Entry;
  [[nodiscard]] std::shared_ptr<Entry> entry(const std::string& key);

  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;  // key: path or path|budget
  std::map<std::string, std::size_t> reads_;
};

}  // namespace scs
