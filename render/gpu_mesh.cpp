#include "render/gpu_mesh.h"

#include <algorithm>
#include <cstddef>

#include "render/render_math.h"

namespace scs::render {

namespace {

// The triangles of `sub`, their vertices numbered from `base`. A mirroring transform
// turns counter-clockwise fronts clockwise: its triangles are reversed, so fronts
// (gl_FrontFacing, and the planar shadows' culling) stay counter-clockwise.
void append_triangles(const SubMesh& sub, std::uint32_t base, bool mirrored,
                      std::vector<std::uint32_t>* indices) {
  for (std::size_t t = 0; t + 2 < sub.indices.size(); t += 3) {
    indices->push_back(base + sub.indices[t]);
    indices->push_back(base + sub.indices[mirrored ? t + 2 : t + 1]);
    indices->push_back(base + sub.indices[mirrored ? t + 1 : t + 2]);
  }
}

}  // namespace

std::unique_ptr<GpuMesh> upload_mesh(QOpenGLExtraFunctions* gl, const SubMesh& sub) {
  auto m = std::make_unique<GpuMesh>();
  m->vao.create();
  m->vao.bind();
  m->vbo.create();
  m->vbo.bind();
  m->vbo.allocate(sub.vertices.data(), static_cast<int>(sub.vertices.size() * sizeof(MeshVertex)));
  m->ibo.create();
  m->ibo.bind();  // the element buffer binding is part of the VAO
  m->ibo.allocate(sub.indices.data(), static_cast<int>(sub.indices.size() * sizeof(std::uint32_t)));
  gl->glEnableVertexAttribArray(0);
  gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), nullptr);
  gl->glEnableVertexAttribArray(1);
  gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                            reinterpret_cast<const void*>(offsetof(MeshVertex, n)));
  m->vao.release();
  m->vbo.release();
  m->index_count = static_cast<GLsizei>(sub.indices.size());
  m->vertex_count = static_cast<GLuint>(sub.vertices.size());
  m->rgba = sub.rgba;
  m->has_color = sub.has_color;
  m->cpu = &sub;
  m->bounds.setEmpty();
  for (const MeshVertex& v : sub.vertices)
    m->bounds.extend(Eigen::Vector3f(v.p[0], v.p[1], v.p[2]));
  return m;
}

void Batch::append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, const Eigen::Vector4f& rgba) {
  const Eigen::Matrix3f N = normal_matrix(X_WG);
  const bool mirrored = X_WG.block<3, 3>(0, 0).determinant() < 0.0f;
  const auto base = static_cast<std::uint32_t>(vertices.size());
  for (const MeshVertex& v : sub.vertices) {
    const Eigen::Vector3f p_W = (X_WG * Eigen::Vector4f(v.p[0], v.p[1], v.p[2], 1.0f)).head<3>();
    const Eigen::Vector3f n_W = N * Eigen::Vector3f(v.n[0], v.n[1], v.n[2]);
    vertices.push_back(ColorVertex{{p_W.x(), p_W.y(), p_W.z()},
                                   {n_W.x(), n_W.y(), n_W.z()},
                                   {rgba.x(), rgba.y(), rgba.z(), rgba.w()}});
    bounds.extend(p_W);
  }
  append_triangles(sub, base, mirrored, &indices);
}

void Batch::upload(QOpenGLExtraFunctions* gl) {
  if (!vao.isCreated()) {
    vao.create();
    vao.bind();
    vbo.create();
    vbo.setUsagePattern(QOpenGLBuffer::StreamDraw);
    vbo.bind();
    ibo.create();
    ibo.setUsagePattern(QOpenGLBuffer::StreamDraw);
    ibo.bind();
    gl->glEnableVertexAttribArray(0);
    gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), nullptr);
    gl->glEnableVertexAttribArray(1);
    gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex),
                              reinterpret_cast<const void*>(offsetof(ColorVertex, n)));
    gl->glEnableVertexAttribArray(2);
    gl->glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(ColorVertex),
                              reinterpret_cast<const void*>(offsetof(ColorVertex, c)));
  } else {
    vao.bind();
    vbo.bind();
  }
  vbo.allocate(vertices.data(), static_cast<int>(vertices.size() * sizeof(ColorVertex)));
  ibo.bind();
  ibo.allocate(indices.data(), static_cast<int>(indices.size() * sizeof(std::uint32_t)));
  vao.release();
  vbo.release();
  index_count = static_cast<GLsizei>(indices.size());
}

void CasterSet::append(const SubMesh& sub, const Eigen::Matrix4f& X_WG, bool is_static) {
  Part part;
  part.first = static_cast<std::uint32_t>(indices.size());
  part.is_static = is_static;
  part.box.setEmpty();
  const auto base = static_cast<std::uint32_t>(positions.size() / 3);
  for (const MeshVertex& v : sub.vertices) {
    const Eigen::Vector3f p_W = (X_WG * Eigen::Vector4f(v.p[0], v.p[1], v.p[2], 1.0f)).head<3>();
    positions.insert(positions.end(), {p_W.x(), p_W.y(), p_W.z()});
    part.box.extend(p_W);
  }
  part.min_vertex = base;
  part.max_vertex =
      base + static_cast<std::uint32_t>(std::max<std::size_t>(sub.vertices.size(), 1)) - 1;
  const bool mirrored = X_WG.block<3, 3>(0, 0).determinant() < 0.0f;
  append_triangles(sub, base, mirrored, &indices);
  part.count = static_cast<std::uint32_t>(indices.size()) - part.first;
  parts.push_back(part);
}

}  // namespace scs::render
