// Renderer::set_robot and set_scene: mesh files through the cache into GPU models, and
// the draw items (and shadow casters) of each link and scene object.
#include <algorithm>
#include <atomic>
#include <optional>
#include <thread>

#include "render/renderer_impl.h"

namespace scs::render {

namespace {

int parent_of(const RobotModel& model, int l) {
  const int j = model.links[static_cast<std::size_t>(l)].parent_joint;
  return j < 0 ? -1 : model.joints[static_cast<std::size_t>(j)].parent_link;
}

// Default TCP: the deepest link on every root-to-leaf path.
int default_tcp_link(const RobotModel& model) {
  std::vector<int> common;
  bool first = true;
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    bool leaf = true;
    for (const Joint& j : model.joints) leaf = leaf && j.parent_link != static_cast<int>(l);
    if (!leaf) continue;
    std::vector<int> path;
    for (int k = static_cast<int>(l); k >= 0; k = parent_of(model, k)) path.push_back(k);
    std::reverse(path.begin(), path.end());  // root first
    if (first) {
      common = path;
      first = false;
    } else {
      std::size_t n = 0;
      while (n < common.size() && n < path.size() && common[n] == path[n]) ++n;
      common.resize(n);
    }
  }
  return common.empty() ? 0 : common.back();
}

// Ghost: the rigid body of the TCP up to the last movable joint, and all below it.
std::vector<bool> ghost_links(const RobotModel& model, int tcp_link) {
  int ghost_root = tcp_link;
  while (ghost_root > 0) {
    const int j = model.links[static_cast<std::size_t>(ghost_root)].parent_joint;
    if (j < 0 || is_movable(model.joints[static_cast<std::size_t>(j)].type)) break;
    ghost_root = parent_of(model, ghost_root);
  }
  std::vector<bool> ghost(model.links.size(), false);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const int p = parent_of(model, static_cast<int>(l));
    ghost[l] = static_cast<int>(l) == ghost_root || (p >= 0 && ghost[static_cast<std::size_t>(p)]);
  }
  return ghost;
}

// Workspace: from the first movable joint, the longest chain of joint offsets.
void measure_workspace(const RobotModel& model, int* shoulder_link, double* reach_m) {
  std::vector<double> chain(model.links.size(), 0.0);
  std::vector<bool> past_shoulder(model.links.size(), false);
  bool found_shoulder = false;
  for (std::size_t l = 1; l < model.links.size(); ++l) {
    const Joint& j = model.joints[static_cast<std::size_t>(model.links[l].parent_joint)];
    const auto p = static_cast<std::size_t>(j.parent_link);
    if (past_shoulder[p]) {
      chain[l] = chain[p] + j.X_PJ.translation().norm();
      past_shoulder[l] = true;
    } else if (is_movable(j.type) && !found_shoulder) {
      found_shoulder = true;
      *shoulder_link = static_cast<int>(l);
      past_shoulder[l] = true;
    }
    *reach_m = std::max(*reach_m, chain[l]);
  }
}

}  // namespace

// The GPU model of a mesh file within `max_triangles` (0 = full), or an error message.
Expected<GpuModel*> Renderer::Impl::gpu_model(const std::string& path, std::size_t max_triangles) {
  const std::string key = path + "|" + std::to_string(max_triangles);
  auto it = gpu_models.find(key);
  if (it != gpu_models.end()) return it->second.get();
  SimplifyStats lod;
  auto mesh = cache->get_lod(path, max_triangles, &lod);
  if (!mesh) return mesh.error();
  auto model = std::make_unique<GpuModel>();
  model->lod = lod;
  model->asset = mesh.value();
  for (const SubMesh& sub : model->asset->submeshes) model->parts.push_back(upload(sub));
  return gpu_models.emplace(key, std::move(model)).first->second.get();
}

// Reads and simplifies mesh files on worker threads (the cache is thread-safe), so
// that add_geometry() below finds them ready: startup time is mostly mesh parsing.
void Renderer::Impl::preload(const std::vector<std::string>& paths) {
  std::vector<std::string> todo(paths);
  std::sort(todo.begin(), todo.end());
  todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
  if (todo.size() < 2) return;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < todo.size(); i = next++) {
      (void)cache->get_lod(todo[i], budget());
      (void)cache->get_lod(todo[i], shadow_budget());
    }
  };
  const std::size_t n =
      std::min<std::size_t>(todo.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < n; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
}

// Draw items of one URDF/scene geometry. `rgba_override` wins when set (URDF
// material colour, collision colour); else the mesh file's colour; else `fallback`.
// With `shadow_out`, also the items its shadow is drawn from.
void Renderer::Impl::add_geometry(const Geometry& g, int frame,
                                  const Eigen::Vector4f* rgba_override,
                                  const Eigen::Vector4f& fallback, std::vector<DrawItem>* out,
                                  std::vector<DrawItem>* shadow_out,
                                  std::map<std::string, SimplifyStats>* meshes,
                                  std::vector<std::string>* warnings) {
  const Eigen::Matrix4f X_FG = primitive_transform(g);
  const std::size_t first = out->size();
  auto push = [&](std::vector<DrawItem>* list, GpuMesh* mesh, const Eigen::Matrix4f& X,
                  const Eigen::Vector4f& rgba) {
    DrawItem item;
    item.mesh = mesh;
    item.frame = frame;
    item.X_FG = X;
    item.rgba = rgba;
    item.source = list == out ? out->size() : first;
    list->push_back(item);
  };
  auto push_both = [&](GpuMesh* mesh, const Eigen::Matrix4f& X, const Eigen::Vector4f& rgba) {
    push(out, mesh, X, rgba);
    GpuMesh* coarse = mesh == cylinder.get() ? cylinder_coarse.get()
                      : mesh == sphere.get() ? sphere_coarse.get()
                                             : mesh;
    if (shadow_out != nullptr) push(shadow_out, coarse, X, rgba);
  };
  const Eigen::Vector4f base = rgba_override != nullptr ? *rgba_override : fallback;
  switch (g.type) {
    case Geometry::Type::kBox:
      push_both(box.get(), X_FG, base);
      return;
    case Geometry::Type::kCylinder:
      push_both(cylinder.get(), X_FG, base);
      return;
    case Geometry::Type::kSphere:
      push_both(sphere.get(), X_FG, base);
      return;
    case Geometry::Type::kMesh:
      break;
  }
  const std::string path = g.mesh_path.empty() ? g.mesh_uri : g.mesh_path;
  const Expected<GpuModel*> loaded = gpu_model(path, budget());
  if (!loaded) {
    warnings->push_back(loaded.error().str());
    push_both(box.get(), scaled(g.X_LG, Eigen::Vector3d::Constant(0.05)), kMissingMesh);
    return;
  }
  GpuModel* model = *loaded;
  (*meshes)[path] = model->lod;
  for (const auto& part : model->parts) {
    const Eigen::Vector4f rgba =
        rgba_override != nullptr ? *rgba_override : (part->has_color ? part->rgba : fallback);
    push(out, part.get(), X_FG, rgba);
  }
  if (shadow_out == nullptr) return;
  const Expected<GpuModel*> coarse = gpu_model(path, shadow_budget());
  GpuModel* proxy = coarse ? *coarse : model;
  for (const auto& part : proxy->parts) push(shadow_out, part.get(), X_FG, base);
}

// World-frame box of a draw item's geometry under X_WG.
Eigen::AlignedBox3f Renderer::Impl::world_box(const GpuMesh* mesh,
                                              const Eigen::Matrix4f& X_WG) const {
  if (mesh == box.get()) {
    return transformed_box(X_WG, Eigen::AlignedBox3f(Eigen::Vector3f::Constant(-0.5f),
                                                     Eigen::Vector3f::Constant(0.5f)));
  }
  if (mesh == cylinder.get() || mesh == sphere.get()) {
    return transformed_box(X_WG, Eigen::AlignedBox3f(Eigen::Vector3f::Constant(-1.0f),
                                                     Eigen::Vector3f::Constant(1.0f)));
  }
  return transformed_box(X_WG, mesh->bounds);
}

std::vector<std::string> Renderer::set_robot(const RobotModel& model, int tcp_link) {
  Impl& d = *impl_;
  std::vector<std::string> warnings;
  d.visuals.clear();
  d.collisions.clear();
  d.collision_geometry.clear();
  d.collisions_loaded = false;
  d.visual_casters.clear();
  d.robot_meshes.clear();
  d.collision_meshes.clear();
  d.n_links = model.links.size();
  d.ghost_link.assign(model.links.size(), false);
  d.reach_m = 0.0;
  d.shoulder_link = 0;
  if (!d.ready) {
    warnings.push_back("Renderer::set_robot before initialize()");
    return warnings;
  }
  std::vector<std::string> mesh_paths;
  for (const Link& link : model.links) {
    for (const Geometry& g : link.visuals) {
      if (g.type == Geometry::Type::kMesh) mesh_paths.push_back(g.mesh_path);
    }
  }
  d.preload(mesh_paths);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Link& link = model.links[l];
    for (const Geometry& g : link.visuals) {
      const Eigen::Vector4f rgba = g.material.rgba.cast<float>();
      d.add_geometry(g, static_cast<int>(l), g.material.has_color ? &rgba : nullptr, kDefaultGrey,
                     &d.visuals, &d.visual_casters, &d.robot_meshes, &warnings);
    }
    for (const Geometry& g : link.collisions) {
      d.collision_geometry.emplace_back(static_cast<int>(l), g);
    }
  }
  if (tcp_link < 0 || static_cast<std::size_t>(tcp_link) >= model.links.size()) {
    tcp_link = default_tcp_link(model);
  }
  d.ghost_link = ghost_links(model, tcp_link);
  measure_workspace(model, &d.shoulder_link, &d.reach_m);
  return warnings;
}

std::vector<std::string> Renderer::set_scene(const Scene& scene) {
  Impl& d = *impl_;
  std::vector<std::string> warnings;
  d.objects.clear();
  d.object_casters.clear();
  d.object_static.clear();
  for (const SceneObject& o : scene.objects) d.object_static.push_back(o.is_static());
  d.scene_meshes.clear();
  d.static_valid = false;
  d.static_batch_valid = false;
  d.has_floor = false;
  d.ground_z = 0.0;
  d.scene_bounds.setEmpty();
  if (!d.ready) {
    warnings.push_back("Renderer::set_scene before initialize()");
    return warnings;
  }
  std::vector<std::string> mesh_paths;
  for (const SceneObject& o : scene.objects) {
    for (const Geometry& g : o.parts) {
      if (g.type == Geometry::Type::kMesh) mesh_paths.push_back(g.mesh_path);
    }
  }
  d.preload(mesh_paths);
  std::optional<double> floor_top, lowest;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const Eigen::Vector4f object_rgba = o.rgba.cast<float>();
    const Eigen::Matrix4f X_WO = o.X_WO.matrix().cast<float>();
    for (const Geometry& g : o.parts) {
      const Eigen::Vector4f rgba = g.material.rgba.cast<float>();
      const std::size_t first = d.objects.size(), first_caster = d.object_casters.size();
      d.add_geometry(g, static_cast<int>(i), g.material.has_color ? &rgba : nullptr, object_rgba,
                     &d.objects, &d.object_casters, &d.scene_meshes, &warnings);
      for (std::size_t k = first_caster; k < d.object_casters.size(); ++k) {
        d.object_casters[k].is_static = o.is_static();
      }
      Eigen::AlignedBox3d box;
      box.setEmpty();
      for (std::size_t k = first; k < d.objects.size(); ++k) {
        DrawItem& item = d.objects[k];
        item.is_static = o.is_static();
        box.extend(d.world_box(item.mesh, X_WO * item.X_FG).cast<double>());
      }
      if (box.isEmpty()) continue;
      const Eigen::Vector3d size = box.sizes();
      // A large thin static slab is the floor: the grid lies on it, it casts nothing.
      const bool floor = o.is_static() && g.type == Geometry::Type::kBox &&
                         size.x() * size.y() >= 2.0 && size.z() < 0.5;
      if (floor) {
        for (std::size_t k = first; k < d.objects.size(); ++k) d.objects[k].floor = true;
        for (std::size_t k = first_caster; k < d.object_casters.size(); ++k) {
          d.object_casters[k].floor = true;
        }
        floor_top = floor_top ? std::min(*floor_top, box.max().z()) : box.max().z();
      } else {
        d.scene_bounds.extend(box);
      }
      lowest = lowest ? std::min(*lowest, box.min().z()) : box.min().z();
    }
  }
  if (floor_top) {
    d.has_floor = true;
    d.ground_z = *floor_top;
  } else if (lowest) {
    d.ground_z = std::min(0.0, *lowest);
  }
  return warnings;
}

}  // namespace scs::render
