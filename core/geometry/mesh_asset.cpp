#include "core/geometry/mesh_asset.h"

#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <optional>

namespace scs {

namespace {

Diagnostic mesh_error(const std::string& path, const std::string& message) {
  Diagnostic d;
  d.file = path;
  d.message = message;
  return d;
}

// The diffuse colour of a material; glTF puts it in the base colour.
bool material_color(const aiMaterial& material, Eigen::Vector4f* rgba) {
  aiString name;
  if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
      std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) {
    return false;  // assimp made it up for a file without materials (STL, bare OBJ)
  }
  aiColor4D c;
  if (material.Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS &&
      material.Get(AI_MATKEY_COLOR_DIFFUSE, c) != AI_SUCCESS) {
    return false;
  }
  float opacity = 1.0f;
  // Exporters disagree on Collada's transparency convention; a near-zero opacity is
  // almost always the inverted one, so only plausible values are taken.
  if (material.Get(AI_MATKEY_OPACITY, opacity) != AI_SUCCESS || opacity < 0.05f || opacity > 1.0f) {
    opacity = 1.0f;
  }
  *rgba = Eigen::Vector4f(c.r, c.g, c.b, std::min(c.a, 1.0f) * opacity);
  return rgba->allFinite();
}

struct Baker {
  const aiScene& scene;
  std::map<unsigned, SubMesh> by_material;

  void visit(const aiNode& node, const aiMatrix4x4& X_parent) {
    const aiMatrix4x4 X_FN = X_parent * node.mTransformation;  // node in file frame
    aiMatrix3x3 N(X_FN);  // normals transform with the inverse transpose
    const bool mirrored = N.Determinant() < 0.0f;
    N.Inverse().Transpose();
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
      if ((mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
      SubMesh& out = by_material[mesh.mMaterialIndex];
      const auto base = static_cast<std::uint32_t>(out.vertices.size());
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D p = X_FN * mesh.mVertices[v];
        aiVector3D n = mesh.HasNormals() ? N * mesh.mNormals[v] : aiVector3D(0, 0, 1);
        const float len = n.Length();
        n = len > 1e-12f ? n / len : aiVector3D(0, 0, 1);
        out.vertices.push_back(MeshVertex{{p.x, p.y, p.z}, {n.x, n.y, n.z}});
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;
        const unsigned a = face.mIndices[0], b = face.mIndices[1], c = face.mIndices[2];
        out.indices.push_back(base + a);
        out.indices.push_back(base + (mirrored ? c : b));  // keep counter-clockwise fronts
        out.indices.push_back(base + (mirrored ? b : c));
      }
      if (mesh.HasVertexColors(0) && !out.has_color) {
        // Vertex-coloured files (PLY, some STL) without a material colour: their mean.
        Eigen::Vector4f sum = Eigen::Vector4f::Zero();
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
          const aiColor4D& c = mesh.mColors[0][v];
          sum += Eigen::Vector4f(c.r, c.g, c.b, c.a);
        }
        if (mesh.mNumVertices > 0) out.rgba = sum / static_cast<float>(mesh.mNumVertices);
        out.has_color = out.rgba.allFinite();
      }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], X_FN);
  }
};

}  // namespace

std::size_t MeshAsset::triangle_count() const {
  std::size_t n = 0;
  for (const SubMesh& s : submeshes) n += s.triangle_count();
  return n;
}

std::size_t MeshAsset::vertex_count() const {
  std::size_t n = 0;
  for (const SubMesh& s : submeshes) n += s.vertices.size();
  return n;
}

Expected<MeshAsset> load_mesh_asset(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return mesh_error(path, "cannot read mesh: no such file");
  }
  Assimp::Importer importer;
  // URDF meshes are authored in the link frame: keep Collada's axes as written (as ROS
  // does, and as core/sim/mesh_hull does for the collision shapes).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 60.0f);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_SortByPType | aiProcess_GenSmoothNormals);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return mesh_error(path, std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  Baker baker{*scene, {}};
  baker.visit(*scene->mRootNode, aiMatrix4x4());

  MeshAsset asset;
  asset.path = path;
  asset.bounds.setEmpty();
  for (auto& [material_index, sub] : baker.by_material) {
    if (sub.indices.empty()) continue;
    if (material_index < scene->mNumMaterials) {
      const aiMaterial& material = *scene->mMaterials[material_index];
      aiString name;
      if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) sub.material_name = name.C_Str();
      Eigen::Vector4f rgba;
      if (material_color(material, &rgba)) {
        sub.rgba = rgba;
        sub.has_color = true;
      }
    }
    for (const MeshVertex& v : sub.vertices) {
      const Eigen::Vector3f p(v.p[0], v.p[1], v.p[2]);
      if (!p.allFinite()) return mesh_error(path, "mesh has non-finite vertex coordinates");
      asset.bounds.extend(p);
    }
    asset.submeshes.push_back(std::move(sub));
  }
  if (asset.submeshes.empty()) return mesh_error(path, "mesh file contains no triangles");
  return asset;
}

void recompute_normals(SubMesh* submesh, float crease_deg) {
  SubMesh& s = *submesh;
  const std::size_t n_idx = s.indices.size() - s.indices.size() % 3;
  if (n_idx == 0) return;
  // Weld by position so faces of a smooth region find each other even when the file
  // split its vertices (STL stores every triangle separately).
  std::vector<float> positions(s.vertices.size() * 3);
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    std::copy_n(s.vertices[i].p, 3, &positions[3 * i]);
  }
  std::vector<unsigned> remap(s.vertices.size());
  const std::size_t n_unique =
      meshopt_generateVertexRemap(remap.data(), s.indices.data(), n_idx, positions.data(),
                                  s.vertices.size(), sizeof(float) * 3);
  std::vector<unsigned> welded(n_idx);
  meshopt_remapIndexBuffer(welded.data(), s.indices.data(), n_idx, remap.data());
  std::vector<float> unique_pos(n_unique * 3);
  meshopt_remapVertexBuffer(unique_pos.data(), positions.data(), s.vertices.size(),
                            sizeof(float) * 3, remap.data());

  const std::size_t n_faces = n_idx / 3;
  std::vector<Eigen::Vector3f> area_n(n_faces), unit_n(n_faces);
  auto P = [&](unsigned v) { return Eigen::Vector3f(&unique_pos[3 * v]); };
  for (std::size_t f = 0; f < n_faces; ++f) {
    const Eigen::Vector3f a = P(welded[3 * f]), b = P(welded[3 * f + 1]), c = P(welded[3 * f + 2]);
    area_n[f] = (b - a).cross(c - a);  // length = twice the area: larger faces weigh more
    const float len = area_n[f].norm();
    unit_n[f] = len > 0.0f ? Eigen::Vector3f(area_n[f] / len) : Eigen::Vector3f::Zero();
  }
  // Faces around each welded vertex (compressed rows).
  std::vector<unsigned> start(n_unique + 1, 0), faces(n_idx);
  for (unsigned v : welded) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<unsigned> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n_idx; ++i) faces[fill[welded[i]]++] = static_cast<unsigned>(i / 3);

  const float cos_crease = std::cos(crease_deg * std::numbers::pi_v<float> / 180.0f);
  std::vector<MeshVertex> corners(n_idx);
  for (std::size_t i = 0; i < n_idx; ++i) {
    const unsigned v = welded[i];
    const std::size_t f = i / 3;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (unsigned k = start[v]; k < start[v + 1]; ++k) {
      const unsigned g = faces[k];
      if (unit_n[g].dot(unit_n[f]) >= cos_crease) sum += area_n[g];
    }
    const float len = sum.norm();
    const Eigen::Vector3f n = len > 0.0f ? Eigen::Vector3f(sum / len) : Eigen::Vector3f::UnitZ();
    const Eigen::Vector3f p = P(v);
    corners[i] = MeshVertex{{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}};
  }
  // Corners with the same position and (bitwise) normal become one vertex again.
  std::vector<unsigned> corner_remap(n_idx);
  const std::size_t n_out = meshopt_generateVertexRemap(corner_remap.data(), nullptr, n_idx,
                                                        corners.data(), n_idx, sizeof(MeshVertex));
  s.vertices.resize(n_out);
  meshopt_remapVertexBuffer(s.vertices.data(), corners.data(), n_idx, sizeof(MeshVertex),
                            corner_remap.data());
  s.indices.resize(n_idx);
  meshopt_remapIndexBuffer(s.indices.data(), nullptr, n_idx, corner_remap.data());
}

namespace {

// One submesh down to `target_tris` triangles; returns the relative error.
float simplify_submesh(SubMesh* s, std::size_t target_tris) {
  const std::size_t n_idx = s->indices.size();
  std::vector<float> positions(s->vertices.size() * 3);
  for (std::size_t i = 0; i < s->vertices.size(); ++i) {
    std::copy_n(s->vertices[i].p, 3, &positions[3 * i]);
  }
  // Weld by position first: files split vertices at normal seams, which the
  // simplifier would otherwise treat as borders it may not move.
  std::vector<unsigned> remap(s->vertices.size());
  const std::size_t n_unique =
      meshopt_generateVertexRemap(remap.data(), s->indices.data(), n_idx, positions.data(),
                                  s->vertices.size(), sizeof(float) * 3);
  std::vector<unsigned> idx(n_idx);
  meshopt_remapIndexBuffer(idx.data(), s->indices.data(), n_idx, remap.data());
  std::vector<float> pos(n_unique * 3);
  meshopt_remapVertexBuffer(pos.data(), positions.data(), s->vertices.size(), sizeof(float) * 3,
                            remap.data());

  const std::size_t target_idx = target_tris * 3;
  std::vector<unsigned> out(n_idx);
  float error = 0.0f;
  // No error limit: the triangle budget is what the frame rate needs.
  std::size_t n_out = meshopt_simplify(out.data(), idx.data(), n_idx, pos.data(), n_unique,
                                       sizeof(float) * 3, target_idx, 1.0f, 0, &error);
  if (n_out > target_idx) {
    // Topology (many small disconnected parts) stopped it: cluster the vertices.
    n_out = meshopt_simplifySloppy(out.data(), idx.data(), n_idx, pos.data(), n_unique,
                                   sizeof(float) * 3, target_idx, 1.0f, &error);
  }
  out.resize(std::min(n_out, target_idx - target_idx % 3));
  // Compact the vertices the result still uses.
  std::vector<float> compact(n_unique * 3);
  const std::size_t n_used = meshopt_optimizeVertexFetch(compact.data(), out.data(), out.size(),
                                                         pos.data(), n_unique, sizeof(float) * 3);
  s->vertices.resize(n_used);
  for (std::size_t i = 0; i < n_used; ++i) {
    s->vertices[i] =
        MeshVertex{{compact[3 * i], compact[3 * i + 1], compact[3 * i + 2]}, {0, 0, 1}};
  }
  s->indices = std::move(out);
  recompute_normals(s);
  return error;
}

}  // namespace

MeshAsset simplify_mesh(const MeshAsset& mesh, std::size_t max_triangles, SimplifyStats* stats) {
  const std::size_t total = mesh.triangle_count();
  SimplifyStats local;
  local.source_triangles = total;
  if (total <= max_triangles) {
    local.result_triangles = total;
    if (stats != nullptr) *stats = local;
    return mesh;
  }
  MeshAsset result;
  result.path = mesh.path;
  result.bounds = mesh.bounds;
  // Share the budget in proportion to size; small submeshes that fit their share stay
  // whole and leave the rest to the others.
  std::vector<std::size_t> order(mesh.submeshes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return mesh.submeshes[a].triangle_count() < mesh.submeshes[b].triangle_count();
  });
  std::vector<std::optional<SubMesh>> out(mesh.submeshes.size());
  std::size_t budget_left = max_triangles, tris_left = total;
  for (std::size_t i : order) {
    const SubMesh& src = mesh.submeshes[i];
    const std::size_t t = src.triangle_count();
    const std::size_t share = tris_left > 0 ? budget_left * t / tris_left : 0;
    tris_left -= t;
    SubMesh s = src;
    if (t > share) {
      if (share == 0) continue;  // too small to keep any of it
      local.relative_error = std::max(local.relative_error, simplify_submesh(&s, share));
    }
    budget_left -= std::min(budget_left, s.triangle_count());
    if (!s.indices.empty()) out[i] = std::move(s);
  }
  for (auto& s : out) {
    if (s) result.submeshes.push_back(std::move(*s));
  }
  local.result_triangles = result.triangle_count();
  if (stats != nullptr) *stats = local;
  return result;
}

// ---------------------------------------------------------------------------------
// MeshCache

struct MeshCache::Entry {
  std::mutex mutex;  // held while the file is read, so a second caller waits for it
  std::optional<Expected<std::shared_ptr<const MeshAsset>>> result;
  SimplifyStats stats;
};

std::shared_ptr<MeshCache> MeshCache::shared() {
  static const std::shared_ptr<MeshCache> cache = std::make_shared<MeshCache>();
  return cache;
}

std::shared_ptr<MeshCache::Entry> MeshCache::entry(const std::string& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::shared_ptr<Entry>& e = entries_[key];
  if (!e) e = std::make_shared<Entry>();
  return e;
}

namespace {

// One key per file, however the URDF spelled the path (relative, via symlinks).
std::string cache_key(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : canonical.string();
}

}  // namespace

Expected<std::shared_ptr<const MeshAsset>> MeshCache::get(const std::string& path_in) {
  const std::string path = cache_key(path_in);
  const std::shared_ptr<Entry> e = entry(path);
  const std::lock_guard<std::mutex> lock(e->mutex);
  if (!e->result) {
    {
      const std::lock_guard<std::mutex> count_lock(mutex_);
      ++reads_[path];
    }
    Expected<MeshAsset> loaded = load_mesh_asset(path);
    if (loaded) {
      e->result.emplace(std::shared_ptr<const MeshAsset>(
          std::make_shared<const MeshAsset>(std::move(loaded).value())));
    } else {
      e->result.emplace(loaded.error());
    }
    e->stats.source_triangles = e->stats.result_triangles =
        e->result->ok() ? e->result->value()->triangle_count() : 0;
  }
  return *e->result;
}

Expected<std::shared_ptr<const MeshAsset>> MeshCache::get_lod(const std::string& path,
                                                              std::size_t max_triangles,
                                                              SimplifyStats* stats) {
  Expected<std::shared_ptr<const MeshAsset>> full = get(path);
  if (!full || max_triangles == 0 || full.value()->triangle_count() <= max_triangles) {
    if (stats != nullptr) {
      *stats = SimplifyStats{};
      if (full) stats->source_triangles = stats->result_triangles = full.value()->triangle_count();
    }
    return full;
  }
  const std::shared_ptr<Entry> e = entry(cache_key(path) + "|lod" + std::to_string(max_triangles));
  const std::lock_guard<std::mutex> lock(e->mutex);
  if (!e->result) {
    e->result.emplace(std::shared_ptr<const MeshAsset>(
        std::make_shared<const MeshAsset>(simplify_mesh(*full.value(), max_triangles, &e->stats))));
  }
  if (stats != nullptr) *stats = e->stats;
  return *e->result;
}

std::size_t MeshCache::files_read() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [path, count] : reads_) n += count;
  return n;
}

std::size_t MeshCache::reads_of(const std::string& path) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = reads_.find(cache_key(path));
  return it == reads_.end() ? 0 : it->second;
}

void MeshCache::clear() {
  const std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
  reads_.clear();
}

}  // namespace scs
