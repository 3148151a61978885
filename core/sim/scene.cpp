#include "core/sim/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include "core/common/shipped_files.h"
#include "core/common/yaml_reader.h"
#include "core/robot/robot_registry.h"

namespace scs {

std::optional<Eigen::Isometry3d> Scene::base_for(const std::string& robot_id, bool mobile) const {
  if (const auto it = X_WB_by_robot.find(robot_id); it != X_WB_by_robot.end()) return it->second;
  if (mobile && X_WB_mobile) return X_WB_mobile;
  return X_WB;
}

int Scene::object_index(const std::string& object_name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == object_name) return static_cast<int>(i);
  }
  return -1;
}

const SceneObject* Scene::find(const std::string& object_name) const {
  const int i = object_index(object_name);
  return i < 0 ? nullptr : &objects[static_cast<std::size_t>(i)];
}

std::optional<Eigen::Isometry3d> frame_in_world(const SceneObject& object,
                                                const Eigen::Isometry3d& X_WO,
                                                const std::string& frame_name) {
  const auto it = object.frames.find(frame_name);
  if (it == object.frames.end()) return std::nullopt;
  return X_WO * it->second;
}

namespace {

// Scene-specific structure on top of the shared strict YAML reading.
class SceneParser : private YamlReader {
 public:
  SceneParser(std::string file, std::string base_dir)
      : YamlReader(std::move(file)), base_dir_(std::move(base_dir)) {}

  Scene parse(const YAML::Node& root) {
    if (!root.IsMap())
      fail(root, std::string("expected a map at the top level, got ") + kind_name(root), "");
    check_keys(root, "", {"name", "description", "robot", "gravity", "objects"});
    Scene scene;
    scene.source_file = file();
    scene.name = string(require(root, "name", ""), "name");
    if (root["description"]) scene.description = string(root["description"], "description");
    if (const YAML::Node robot = root["robot"]) placements(robot, scene);
    if (root["gravity"]) scene.gravity_W = vector3(root["gravity"], "gravity");

    const YAML::Node objects = require(root, "objects", "");
    if (!objects.IsSequence()) {
      fail(objects, std::string("expected a list of objects, got ") + kind_name(objects),
           "objects");
    }
    std::map<std::string, std::pair<std::size_t, int>> first_seen;  // name -> (index, line)
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::string path = index("objects", i);
      scene.objects.push_back(object(objects[i], path));
      const SceneObject& added = scene.objects.back();
      const auto [it, inserted] = first_seen.emplace(added.name, std::pair{i, added.source_line});
      if (!inserted) {
        fail(objects[i]["name"],
             "duplicate object name '" + added.name + "' (first defined at line " +
                 std::to_string(it->second.second) + ")",
             join(path, "name"));
      }
    }
    check_joints(scene, objects);
    return scene;
  }

 private:
  // `robot:` — where robots stand: `base` (all), `mobile_base` (robots with a mobile base:
  // a table scene puts arms on the table top and wheeled robots on the floor beside it),
  // `robots: {ID: {base: POSE}}` (one shipped robot).
  void placements(const YAML::Node& robot, Scene& scene) const {
    expect_map(robot, "robot");
    check_keys(robot, "robot", {"base", "mobile_base", "robots"});
    if (robot.size() == 0) fail(robot, "expected base, mobile_base or robots", "robot");
    if (robot["base"]) scene.X_WB = pose(robot["base"], "robot.base");
    if (robot["mobile_base"]) scene.X_WB_mobile = pose(robot["mobile_base"], "robot.mobile_base");
    const YAML::Node robots = robot["robots"];
    if (!robots) return;
    expect_map(robots, "robot.robots");
    check_keys(robots, "robot.robots", {}, true);
    std::vector<std::string> known;
    for (const RobotSpec& spec : RobotRegistry::builtin().robots()) known.push_back(spec.id);
    std::sort(known.begin(), known.end());
    for (const auto& kv : robots) {
      const std::string id = kv.first.as<std::string>();
      const std::string path = join("robot.robots", id);
      if (std::find(known.begin(), known.end(), id) == known.end()) {
        fail(kv.first,
             "unknown robot '" + id + "' (known: " + comma_list(known) + ")" +
                 did_you_mean(id, known),
             path);
      }
      expect_map(kv.second, path);
      check_keys(kv.second, path, {"base"});
      scene.X_WB_by_robot[id] = pose(require(kv.second, "base", path), join(path, "base"));
    }
  }

  // Reads `shape` and its size keys from `map` (an object or a part).
  Geometry shape(const YAML::Node& map, const std::string& path) const {
    const YAML::Node shape_node = require(map, "shape", path);
    const std::string kind = string(shape_node, join(path, "shape"));
    Geometry g;
    std::vector<const char*> used;
    if (kind == "box") {
      g.type = Geometry::Type::kBox;
      const std::string size_path = join(path, "size");
      const YAML::Node size = require(map, "size", path);
      g.box_size_m = vector3(size, size_path);
      for (std::size_t i = 0; i < 3; ++i) {
        if (!(g.box_size_m[static_cast<int>(i)] > 0.0)) {
          fail(size[i], "box size must be > 0, got " + size[i].Scalar(), index(size_path, i));
        }
      }
      used = {"size"};
    } else if (kind == "cylinder") {
      g.type = Geometry::Type::kCylinder;
      g.radius_m = positive(require(map, "radius", path), join(path, "radius"), "radius");
      g.length_m = positive(require(map, "length", path), join(path, "length"), "length");
      used = {"radius", "length"};
    } else if (kind == "sphere") {
      g.type = Geometry::Type::kSphere;
      g.radius_m = positive(require(map, "radius", path), join(path, "radius"), "radius");
      used = {"radius"};
    } else if (kind == "mesh") {
      g.type = Geometry::Type::kMesh;
      g.mesh_uri = string(require(map, "mesh", path), join(path, "mesh"));
      std::filesystem::path p(g.mesh_uri);
      if (p.is_relative()) p = std::filesystem::path(base_dir_) / p;
      std::error_code ec;
      const auto resolved = std::filesystem::weakly_canonical(p, ec);
      g.mesh_path = ec ? p.string() : resolved.string();
      if (!std::filesystem::is_regular_file(g.mesh_path)) {
        fail(map["mesh"], "mesh file not found: " + g.mesh_path, join(path, "mesh"));
      }
      if (const YAML::Node scale = map["scale"]) {
        g.mesh_scale = vector3(scale, join(path, "scale"));
        for (std::size_t i = 0; i < 3; ++i) {
          if (!(g.mesh_scale[static_cast<int>(i)] > 0.0)) {
            fail(scale[i], "mesh scale must be > 0", index(join(path, "scale"), i));
          }
        }
      }
      used = {"mesh", "scale"};
    } else {
      fail(shape_node, "unknown shape '" + kind + "' (expected box, cylinder, sphere or mesh)",
           join(path, "shape"));
    }
    // Size keys of another shape are a mistake (e.g. `radius` on a box).
    for (const char* key : {"size", "radius", "length", "mesh", "scale"}) {
      const bool applies = std::any_of(used.begin(), used.end(),
                                       [&](const char* u) { return std::string(u) == key; });
      if (!applies && map[key]) {
        fail(map[key], std::string("key '") + key + "' does not apply to shape '" + kind + "'",
             join(path, key));
      }
    }
    return g;
  }

  SceneObject object(const YAML::Node& node, const std::string& path) const {
    expect_map(node, path);
    check_keys(node, path,
               {"name", "shape", "size", "radius", "length", "mesh", "scale", "parts", "mass",
                "pose", "rgba", "friction", "graspable", "joint", "frames"});
    SceneObject o;
    o.source_line = node.Mark().line + 1;
    o.name = string(require(node, "name", path), join(path, "name"));
    if (o.name.empty()) fail(node["name"], "object name must not be empty", join(path, "name"));

    const YAML::Node mass = require(node, "mass", path);
    o.mass_kg = number(mass, join(path, "mass"));
    if (o.mass_kg < 0.0) {
      fail(mass, "mass must be >= 0 (0 = static), got " + mass.Scalar(), join(path, "mass"));
    }
    o.X_WO = pose(require(node, "pose", path), join(path, "pose"));
    if (node["rgba"]) o.rgba = rgba(node["rgba"], join(path, "rgba"));
    if (const YAML::Node friction = node["friction"]) {
      o.friction = number(friction, join(path, "friction"));
      if (o.friction < 0.0) {
        fail(friction, "friction must be >= 0, got " + friction.Scalar(), join(path, "friction"));
      }
    }
    if (node["graspable"]) o.graspable = boolean(node["graspable"], join(path, "graspable"));
    if (o.graspable && o.is_static()) {
      fail(node["graspable"], "a static object (mass 0) cannot be graspable",
           join(path, "graspable"));
    }

    const YAML::Node parts = node["parts"];
    if (parts && node["shape"]) {
      fail(parts, "an object has either 'shape' or 'parts', not both", join(path, "parts"));
    }
    if (parts) {
      const std::string parts_path = join(path, "parts");
      if (!parts.IsSequence() || parts.size() == 0) {
        fail(parts, "expected a non-empty list of parts", parts_path);
      }
      for (std::size_t i = 0; i < parts.size(); ++i) {
        o.parts.push_back(part(parts[i], index(parts_path, i), o.rgba));
      }
    } else {
      if (!node["shape"])
        fail(node, "missing required key 'shape' (or 'parts')", join(path, "shape"));
      Geometry g = shape(node, path);
      g.material.rgba = o.rgba;
      g.material.has_color = true;
      o.parts.push_back(std::move(g));
    }

    if (const YAML::Node joint = node["joint"]) o.joint = scene_joint(joint, join(path, "joint"));
    if (o.joint && o.is_static()) {
      fail(node["joint"], "an object on a joint must have mass > 0", join(path, "joint"));
    }
    if (const YAML::Node frames = node["frames"]) {
      const std::string frames_path = join(path, "frames");
      expect_map(frames, frames_path);
      check_keys(frames, frames_path, {}, /*any_name=*/true);
      for (auto it = frames.begin(); it != frames.end(); ++it) {
        const std::string frame_name = it->first.Scalar();
        o.frames[frame_name] = pose(it->second, join(frames_path, frame_name));
      }
    }
    return o;
  }

  Geometry part(const YAML::Node& node, const std::string& path,
                const Eigen::Vector4d& object_rgba) const {
    expect_map(node, path);
    check_keys(node, path,
               {"name", "shape", "size", "radius", "length", "mesh", "scale", "pose", "rgba"});
    Geometry g = shape(node, path);
    if (node["name"]) g.material.name = string(node["name"], join(path, "name"));
    if (node["pose"]) g.X_LG = pose(node["pose"], join(path, "pose"));
    g.material.rgba = node["rgba"] ? rgba(node["rgba"], join(path, "rgba")) : object_rgba;
    g.material.has_color = true;
    return g;
  }

  SceneJoint scene_joint(const YAML::Node& node, const std::string& path) const {
    expect_map(node, path);
    check_keys(node, path, {"type", "parent", "axis", "lower", "upper", "damping"});
    const YAML::Node type = require(node, "type", path);
    const std::string kind = string(type, join(path, "type"));
    if (kind != "prismatic") {
      fail(type, "unknown joint type '" + kind + "' (only prismatic is supported)",
           join(path, "type"));
    }
    SceneJoint j;
    j.parent = string(require(node, "parent", path), join(path, "parent"));
    const YAML::Node axis = require(node, "axis", path);
    const Eigen::Vector3d a = vector3(axis, join(path, "axis"));
    if (!(a.norm() > 1e-9)) fail(axis, "joint axis must be non-zero", join(path, "axis"));
    j.axis_O = a.normalized();
    j.lower_m = number(require(node, "lower", path), join(path, "lower"));
    const YAML::Node upper = require(node, "upper", path);
    j.upper_m = number(upper, join(path, "upper"));
    if (!(j.lower_m <= 0.0 && 0.0 <= j.upper_m)) {
      fail(upper, "joint limits must satisfy lower <= 0 <= upper (0 is the pose in the scene)",
           join(path, "upper"));
    }
    if (const YAML::Node damping = node["damping"]) {
      j.damping_N_s_per_m = number(damping, join(path, "damping"));
      if (j.damping_N_s_per_m < 0.0) {
        fail(damping, "damping must be >= 0, got " + damping.Scalar(), join(path, "damping"));
      }
    }
    return j;
  }

  // Joint parents may be declared after their children, so they are checked last.
  void check_joints(const Scene& scene, const YAML::Node& objects) const {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const SceneObject& o = scene.objects[i];
      if (!o.joint) continue;
      const std::string path = join(index("objects", i), "joint.parent");
      const YAML::Node at = objects[i]["joint"]["parent"];
      const SceneObject* parent = scene.find(o.joint->parent);
      if (parent == nullptr) {
        fail(at, "joint parent '" + o.joint->parent + "' is not an object of this scene", path);
      }
      if (parent == &o) fail(at, "an object cannot be its own joint parent", path);
      if (!parent->is_static()) {
        fail(at, "joint parent '" + o.joint->parent + "' must be static (mass 0)", path);
      }
    }
  }

  std::string base_dir_;
};

}  // namespace

Expected<Scene> load_scene_string(const std::string& yaml, const std::string& source_name,
                                  const std::string& base_dir) {
  auto root = load_yaml_string(yaml, source_name);
  if (!root) return root.error();
  return parse_yaml(source_name,
                    [&] { return SceneParser(source_name, base_dir).parse(root.value()); });
}

Expected<Scene> load_scene_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostic d;
    d.file = path;
    d.message = "cannot open scene file";
    return d;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return load_scene_string(buffer.str(), path, dir.empty() ? "." : dir);
}

Expected<Scene> load_scene_by_name(const std::string& name) {
  const bool plain =
      !name.empty() && name.find('/') == std::string::npos && name.find("..") == std::string::npos;
  if (!plain) {
    Diagnostic d;
    d.message = "bad scene name '" + name + "' (expected a name like 'table')";
    return d;
  }
  const std::string path = assets_dir() + "/scenes/" + name + ".yaml";
  if (!std::filesystem::is_regular_file(path)) {
    Diagnostic d;
    d.file = path;
    std::string known;
    for (const std::string& n : available_scene_names()) known += (known.empty() ? "" : ", ") + n;
    d.message =
        "no scene named '" + name + "' (available: " + (known.empty() ? "none" : known) + ")";
    return d;
  }
  return load_scene_file(path);
}

std::vector<std::string> available_scene_names() { return yaml_stems(assets_dir() + "/scenes"); }

}  // namespace scs
