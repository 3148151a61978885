#pragma once
// Scenes: the objects a robot works with, loaded from YAML (assets/scenes/NAME.yaml).
// Everything is in SI units; poses are `xyz` (m) + `rpy` (rad, URDF convention
// R = Rz(yaw) Ry(pitch) Rx(roll)). Loader errors read `file:line:col: message (key path)`.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/robot_model.h"

namespace scs {

// A prismatic joint tying a dynamic object (a drawer) to a static parent object.
// Joint position 0 is the pose written in the scene.
struct SceneJoint {
  std::string parent;                                 // name of a static object
  Eigen::Vector3d axis_O = Eigen::Vector3d::UnitX();  // unit, in this object's frame O
  double lower_m = 0.0;
  double upper_m = 0.0;
  double damping_N_s_per_m = 0.0;  // viscous damping along the axis
};

struct SceneObject {
  std::string name;
  // Collision + visual primitives; X_LG is the pose of the part in the object frame O,
  // material.rgba its colour. An object has at least one part.
  std::vector<Geometry> parts;
  double mass_kg = 0.0;  // 0 = static (never moves)
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
  double friction = 0.8;
  bool graspable = false;
  std::optional<SceneJoint> joint;
  // Frames of interest (mug rim, bottle tip, drawer handle): X_OF by name.
  std::map<std::string, Eigen::Isometry3d> frames;
  int source_line = 0;  // 1-based line of the object in its file (for messages)

  [[nodiscard]] bool is_static() const { return mass_kg == 0.0; }
};

struct Scene {
  std::string name;
  std::string description;
  std::string source_file;
  // Robot base placement, overriding the robot's own (`robot:` in the file): `base` for
  // every robot, `mobile_base` for robots with a mobile base (on the floor beside the
  // table rather than on its top), `robots.<id>.base` for one robot. base_for() picks.
  std::optional<Eigen::Isometry3d> X_WB;
  std::optional<Eigen::Isometry3d> X_WB_mobile;
  std::map<std::string, Eigen::Isometry3d> X_WB_by_robot;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};
  std::vector<SceneObject> objects;

  [[nodiscard]] int object_index(const std::string& object_name) const;  // -1 if absent
  // Where robot `robot_id` (with a mobile base or not) stands: its own entry, else the
  // mobile-base placement for a mobile robot, else `base`; empty: the robot's own.
  [[nodiscard]] std::optional<Eigen::Isometry3d> base_for(const std::string& robot_id,
                                                          bool mobile) const;
  [[nodiscard]] const SceneObject* find(const std::string& object_name) const;
};

// Parses a scene file. Unknown keys, missing keys, wrong types, bad numbers and
// inconsistent values (negative mass, joint parent not static, ...) are errors.
[[nodiscard]] Expected<Scene> load_scene_file(const std::string& path);
// `source_name` is used in messages; relative mesh paths resolve against `base_dir`.
[[nodiscard]] Expected<Scene> load_scene_string(const std::string& yaml,
                                                const std::string& source_name,
                                                const std::string& base_dir = ".");
// assets_dir()/scenes/<name>.yaml
[[nodiscard]] Expected<Scene> load_scene_by_name(const std::string& name);
// Names of the shipped scenes (files in assets_dir()/scenes), sorted.
[[nodiscard]] std::vector<std::string> available_scene_names();

// The pose of a named frame of interest in the world, X_WF = X_WO X_OF.
[[nodiscard]] std::optional<Eigen::Isometry3d> frame_in_world(const SceneObject& object,
                                                              const Eigen::Isometry3d& X_WO,
                                                              const std::string& frame_name);

}  // namespace scs
