#include "core/sim/mesh_hull.h"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btShapeHull.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>

namespace scs {

namespace {

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             std::vector<Eigen::Vector3d>* points) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[node.mMeshes[m]];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = T * mesh->mVertices[v];
      points->emplace_back(p.x, p.y, p.z);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], T, points);
}

Expected<std::vector<Eigen::Vector3d>> compute(const std::string& path,
                                               const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  // URDF meshes are authored in the link frame: keep Collada's axes as written (as ROS does).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    Diagnostic d;
    d.file = path;
    d.message = std::string("cannot read mesh: ") + importer.GetErrorString();
    return d;
  }
  std::vector<Eigen::Vector3d> raw;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), &raw);
  for (Eigen::Vector3d& p : raw) p = p.cwiseProduct(scale);
  if (raw.size() < 4) {
    Diagnostic d;
    d.file = path;
    d.message = "mesh has " + std::to_string(raw.size()) + " vertices; a hull needs at least 4";
    return d;
  }
  for (const Eigen::Vector3d& p : raw) {
    if (!p.allFinite()) {
      Diagnostic d;
      d.file = path;
      d.message = "mesh has non-finite vertex coordinates";
      return d;
    }
  }
  btConvexHullShape full;
  for (const Eigen::Vector3d& p : raw) full.addPoint(btVector3(p.x(), p.y(), p.z()), false);
  full.recalcLocalAabb();
  full.setMargin(0.0);  // the support mapping must not inflate the hull
  btShapeHull reducer(&full);
  std::vector<Eigen::Vector3d> out;
  if (reducer.buildHull(0.0) && reducer.numVertices() >= 4) {
    const btVector3* v = reducer.getVertexPointer();
    for (int i = 0; i < reducer.numVertices(); ++i) out.emplace_back(v[i].x(), v[i].y(), v[i].z());
  } else {
    out = std::move(raw);  // degenerate for the reducer (flat, tiny): keep all points
  }
  return out;
}

}  // namespace

Expected<std::vector<Eigen::Vector3d>> convex_hull_points(const std::string& path,
                                                          const Eigen::Vector3d& scale) {
  static std::mutex mutex;
  static std::map<std::string, std::vector<Eigen::Vector3d>> cache;
  char key_scale[96];
  std::snprintf(key_scale, sizeof(key_scale), "|%.17g|%.17g|%.17g", scale.x(), scale.y(),
                scale.z());
  const std::string key = path + key_scale;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  Expected<std::vector<Eigen::Vector3d>> points = compute(path, scale);
  if (points.ok()) {
    const std::lock_guard<std::mutex> lock(mutex);
    cache.emplace(key, points.value());
  }
  return points;
}

}  // namespace scs
