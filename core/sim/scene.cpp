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

#include "core/robot/robot_registry.h"

namespace scs {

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

// Thrown inside the parser only; load_* turn it into an Expected.
struct SceneError {
  Diagnostic diagnostic;
};

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const char* kind_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

// Levenshtein distance for "did you mean" hints on misspelt keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

Eigen::Matrix3d rpy_to_rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

class SceneParser {
 public:
  SceneParser(std::string file, std::string base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  Scene parse(const YAML::Node& root) {
    if (!root.IsMap())
      fail(root, std::string("expected a map at the top level, got ") + kind_name(root), "");
    check_keys(root, "", {"name", "description", "robot", "gravity", "objects"});
    Scene scene;
    scene.source_file = file_;
    scene.name = string(require(root, "name", ""), "name");
    if (root["description"]) scene.description = string(root["description"], "description");
    if (const YAML::Node robot = root["robot"]) {
      expect_map(robot, "robot");
      check_keys(robot, "robot", {"base"});
      scene.X_WB = pose(require(robot, "base", "robot"), "robot.base");
    }
    if (root["gravity"]) scene.gravity_W = vector3(root["gravity"], "gravity");

    const YAML::Node objects = require(root, "objects", "");
    if (!objects.IsSequence()) {
      fail(objects, std::string("expected a list of objects, got ") + kind_name(objects),
           "objects");
    }
    std::map<std::string, std::pair<std::size_t, int>> first_seen;  // name -> (index, line)
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::string path = index_path("objects", i);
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
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message,
                         const std::string& path) const {
    YAML::Mark mark = YAML::Mark::null_mark();
    if (at.IsDefined()) mark = at.Mark();
    fail_at(mark, message, path);
  }

  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& message,
                            const std::string& path) const {
    Diagnostic d;
    d.file = file_;
    if (!mark.is_null()) {
      d.line = mark.line + 1;  // yaml-cpp counts from 0
      d.column = mark.column + 1;
    }
    d.message = message;
    d.element = path;
    throw SceneError{std::move(d)};
  }

  void expect_map(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) fail(node, std::string("expected a map, got ") + kind_name(node), path);
  }

  // Unknown and duplicate keys are errors: a typo must not silently fall back to a default.
  // With `any_name` every key is accepted (maps of user-chosen names), duplicates are not.
  void check_keys(const YAML::Node& map, const std::string& path,
                  std::initializer_list<const char*> allowed, bool any_name = false) const {
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, "keys must be plain names", path);
      const std::string key = it->first.Scalar();
      if (!seen.insert(key).second) fail(it->first, "duplicate key '" + key + "'", join(path, key));
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
      if (known || any_name) continue;
      std::string message = "unknown key '" + key + "'";
      std::string best;
      std::size_t best_distance = 3;  // only suggest close matches
      for (const char* a : allowed) {
        const std::size_t d = edit_distance(key, a);
        if (d < best_distance) {
          best_distance = d;
          best = a;
        }
      }
      if (!best.empty()) message += "; did you mean '" + best + "'?";
      fail(it->first, message, join(path, key));
    }
  }

  YAML::Node require(const YAML::Node& map, const char* key, const std::string& path) const {
    const YAML::Node node = map[key];
    if (!node) fail(map, std::string("missing required key '") + key + "'", join(path, key));
    return node;
  }

  std::string string(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar())
      fail(node, std::string("expected a string, got ") + kind_name(node), path);
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar())
      fail(node, std::string("expected a number, got ") + kind_name(node), path);
    const std::string& text = node.Scalar();
    // Quoted scalars carry the "!" tag: "0.5" is a string, not a number.
    if (node.Tag() == "!") fail(node, "expected a number, got the string \"" + text + "\"", path);
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(value)) {
      fail(node, "bad number '" + text + "'", path);
    }
    return value;
  }

  bool boolean(const YAML::Node& node, const std::string& path) const {
    if (node.IsScalar() && node.Tag() != "!") {
      const std::string& t = node.Scalar();
      if (t == "true" || t == "True" || t == "TRUE") return true;
      if (t == "false" || t == "False" || t == "FALSE") return false;
    }
    fail(
        node,
        "expected true or false, got '" + (node.IsScalar() ? node.Scalar() : kind_name(node)) + "'",
        path);
  }

  Eigen::VectorXd vector(const YAML::Node& node, const std::string& path, int n) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
      std::string got = node.IsSequence() ? std::to_string(node.size()) + " entries"
                                          : std::string(kind_name(node));
      fail(node, "expected a list of " + std::to_string(n) + " numbers, got " + got, path);
    }
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) {
      v[i] =
          number(node[static_cast<std::size_t>(i)], index_path(path, static_cast<std::size_t>(i)));
    }
    return v;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& path) const {
    return vector(node, path, 3);
  }

  double positive(const YAML::Node& node, const std::string& path, const char* what) const {
    const double v = number(node, path);
    if (!(v > 0.0)) {
      fail(node, std::string(what) + " must be > 0, got " + node.Scalar(), path);
    }
    return v;
  }

  Eigen::Isometry3d pose(const YAML::Node& node, const std::string& path) const {
    expect_map(node, path);
    check_keys(node, path, {"xyz", "rpy"});
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = vector3(require(node, "xyz", path), join(path, "xyz"));
    if (node["rpy"]) X.linear() = rpy_to_rotation(vector3(node["rpy"], join(path, "rpy")));
    return X;
  }

  Eigen::Vector4d rgba(const YAML::Node& node, const std::string& path) const {
    const Eigen::Vector4d c = vector(node, path, 4);
    for (int i = 0; i < 4; ++i) {
      if (c[i] < 0.0 || c[i] > 1.0) {
        fail(node[static_cast<std::size_t>(i)], "colour components must lie in [0, 1]",
             index_path(path, static_cast<std::size_t>(i)));
      }
    }
    return c;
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
          fail(size[i], "box size must be > 0, got " + size[i].Scalar(), index_path(size_path, i));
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
            fail(scale[i], "mesh scale must be > 0", index_path(join(path, "scale"), i));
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
        o.parts.push_back(part(parts[i], index_path(parts_path, i), o.rgba));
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
      const std::string path = join(index_path("objects", i), "joint.parent");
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

  std::string file_;
  std::string base_dir_;
};

}  // namespace

Expected<Scene> load_scene_string(const std::string& yaml, const std::string& source_name,
                                  const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    Diagnostic d;
    d.file = source_name;
    if (!e.mark.is_null()) {
      d.line = e.mark.line + 1;
      d.column = e.mark.column + 1;
    }
    d.message = "YAML syntax error: " + e.msg;
    return d;
  }
  try {
    SceneParser parser(source_name, base_dir);
    return parser.parse(root);
  } catch (const SceneError& e) {
    return e.diagnostic;
  } catch (const YAML::Exception& e) {
    // Should not happen (every access is checked), but a loader must not throw.
    Diagnostic d;
    d.file = source_name;
    d.message = std::string("cannot read scene: ") + e.what();
    return d;
  }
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

std::vector<std::string> available_scene_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(assets_dir() + "/scenes", ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace scs
