#pragma once
// GPU-side geometry of the renderer (internal to render/): one uploaded submesh, the
// submeshes of one mesh file, the per-frame vertex batches and the shadow casters.
// Every function that touches GL needs the renderer's context current.
#include <Eigen/Geometry>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLVertexArrayObject>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry/mesh_asset.h"

namespace scs::render {

// One submesh in GPU buffers.
struct GpuMesh {
  QOpenGLVertexArrayObject vao;
  QOpenGLBuffer vbo{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer ibo{QOpenGLBuffer::IndexBuffer};
  GLsizei index_count = 0;
  GLuint vertex_count = 0;
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  bool has_color = false;
  Eigen::AlignedBox3f bounds;    // of the vertices, in the mesh frame
  const SubMesh* cpu = nullptr;  // the uploaded data, kept for batching
};

// Uploads `sub` (positions and normals, attributes 0 and 1); `sub` must outlive it.
[[nodiscard]] std::unique_ptr<GpuMesh> upload_mesh(QOpenGLExtraFunctions* gl, const SubMesh& sub);

// All submeshes of one mesh file at one level of detail.
struct GpuModel {
  std::shared_ptr<const MeshAsset> asset;  // owns the SubMeshes the parts point to
  std::vector<std::unique_ptr<GpuMesh>> parts;
  SimplifyStats lod;
};

// Per-vertex-coloured, world-space triangles of many parts: one draw call for all of
// them. Software rasterisers pay tens of microseconds per draw call; transforming a
// few thousand vertices on the CPU is cheaper.
struct ColorVertex {
  float p[3];
  float n[3];
  float c[4];
};

struct Batch {
  QOpenGLVertexArrayObject vao;
  QOpenGLBuffer vbo{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer ibo{QOpenGLBuffer::IndexBuffer};
  GLsizei index_count = 0;
  std::vector<ColorVertex> vertices;
  std::vector<std::uint32_t> indices;
  Eigen::AlignedBox3f bounds;

  void clear() {
    vertices.clear();
    indices.clear();
    bounds.setEmpty();
  }
  void append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, const Eigen::Vector4f& rgba);
  void upload(QOpenGLExtraFunctions* gl);
};

// Shadow casters of a frame: world-space positions, with the index range and box of
// each caster part, so each receiver draws only the casters over it in one call.
struct CasterSet {
  struct Part {
    std::uint32_t first = 0, count = 0;            // index range in `indices`
    std::uint32_t min_vertex = 0, max_vertex = 0;  // the vertices those indices use
    Eigen::AlignedBox3f box;
    bool is_static = false;
  };
  std::vector<float> positions;  // xyz
  std::vector<std::uint32_t> indices;
  std::vector<Part> parts;
  std::uint32_t static_count = 0;     // indices of static parts come first
  std::uint32_t static_vertices = 0;  // and their vertices

  void clear() {
    positions.clear();
    indices.clear();
    parts.clear();
    static_count = 0;
  }
  void append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, bool is_static);
};

}  // namespace scs::render
