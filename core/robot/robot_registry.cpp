#include "core/robot/robot_registry.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace scs {
namespace fs = std::filesystem;
namespace {

Diagnostic at(const std::string& file, const YAML::Mark& mark, const std::string& message,
              const std::string& key) {
  // yaml-cpp marks are 0-based; -1 when unknown.
  return Diagnostic{file, mark.line >= 0 ? mark.line + 1 : 0,
                    mark.column >= 0 ? mark.column + 1 : 0, message, key};
}

struct SpecReader {
  const std::string& file;

  Expected<std::string> str(const YAML::Node& map, const std::string& key,
                            bool required = true) const {
    const YAML::Node n = map[key];
    if (!n) {
      if (!required) return std::string();
      return at(file, map.Mark(), "missing key '" + key + "'", key);
    }
    if (!n.IsScalar()) return at(file, n.Mark(), "expected a string", key);
    return n.as<std::string>();
  }

  Expected<std::vector<double>> numbers(const YAML::Node& n, const std::string& key,
                                        std::size_t expected) const {
    if (!n.IsSequence()) return at(file, n.Mark(), "expected a list of numbers", key);
    if (expected != 0 && n.size() != expected) {
      return at(
          file, n.Mark(),
          "expected " + std::to_string(expected) + " numbers, got " + std::to_string(n.size()),
          key);
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      double v = 0.0;
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v)) {
        return at(file, n[i].Mark(),
                  "bad number '" + (n[i].IsScalar() ? n[i].Scalar() : std::string("?")) + "'",
                  key + "[" + std::to_string(i) + "]");
      }
      out.push_back(v);
    }
    return out;
  }

  Expected<double> number(const YAML::Node& map, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) return at(file, map.Mark(), "missing key '" + key + "'", key);
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      return at(file, n.Mark(),
                "bad number '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "'", key);
    }
    return v;
  }

  Expected<std::vector<std::string>> strings(const YAML::Node& map, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) return at(file, map.Mark(), "missing key '" + key + "'", key);
    if (!n.IsSequence()) return at(file, n.Mark(), "expected a list of names", key);
    std::vector<std::string> out;
    for (const auto& e : n) {
      if (!e.IsScalar()) return at(file, e.Mark(), "expected a name", key);
      out.push_back(e.as<std::string>());
    }
    return out;
  }

  std::optional<Diagnostic> unknown_keys(const YAML::Node& map, const std::set<std::string>& known,
                                         const std::string& prefix) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!known.count(k)) return at(file, kv.first.Mark(), "unknown key '" + k + "'", prefix + k);
    }
    return std::nullopt;
  }
};

#define SCS_TRY(var, expr)              \
  auto var##_r = (expr);                \
  if (!var##_r) return var##_r.error(); \
  auto var = std::move(var##_r.value())

}  // namespace

Expected<RobotSpec> load_robot_spec(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    return Diagnostic{yaml_path, 0, 0, "cannot read file", ""};
  } catch (const YAML::Exception& e) {
    return at(yaml_path, e.mark, "malformed YAML: " + e.msg, "");
  }
  if (!root.IsMap()) return at(yaml_path, root.Mark(), "expected a mapping at the top level", "");
  const SpecReader r{yaml_path};
  if (auto d = r.unknown_keys(root,
                              {"id", "display_name", "urdf", "base_link", "flange_link", "tcp_link",
                               "arm_joints", "home", "gripper", "base_pose"},
                              "")) {
    return *d;
  }
  RobotSpec spec;
  SCS_TRY(id, r.str(root, "id"));
  SCS_TRY(display, r.str(root, "display_name", false));
  SCS_TRY(urdf, r.str(root, "urdf"));
  SCS_TRY(base, r.str(root, "base_link"));
  SCS_TRY(flange, r.str(root, "flange_link"));
  SCS_TRY(tcp, r.str(root, "tcp_link", false));
  SCS_TRY(arm, r.strings(root, "arm_joints"));
  spec.id = id;
  spec.display_name = display.empty() ? id : display;
  spec.urdf_path = fs::weakly_canonical(fs::path(yaml_path).parent_path() / urdf).string();
  spec.base_link = base;
  spec.flange_link = flange;
  spec.tcp_link = tcp.empty() ? flange : tcp;
  spec.arm_joints = arm;
  if (const YAML::Node home = root["home"]) {
    SCS_TRY(h, r.numbers(home, "home", arm.size()));
    spec.home_arm =
        Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  } else {
    spec.home_arm = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(arm.size()));
  }
  if (const YAML::Node g = root["gripper"]) {
    if (!g.IsMap()) return at(yaml_path, g.Mark(), "expected a mapping", "gripper");
    if (auto d = r.unknown_keys(g, {"joints", "open", "closed", "finger_links"}, "gripper."))
      return *d;
    SCS_TRY(joints, r.strings(g, "joints"));
    SCS_TRY(open, r.number(g, "open"));
    SCS_TRY(closed, r.number(g, "closed"));
    SCS_TRY(fingers, r.strings(g, "finger_links"));
    spec.gripper = GripperSpec{joints, open, closed, fingers};
  }
  if (const YAML::Node bp = root["base_pose"]) {
    if (!bp.IsMap())
      return at(yaml_path, bp.Mark(), "expected a mapping with xyz and rpy", "base_pose");
    if (auto d = r.unknown_keys(bp, {"xyz", "rpy"}, "base_pose.")) return *d;
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
    if (bp["xyz"]) {
      SCS_TRY(v, r.numbers(bp["xyz"], "base_pose.xyz", 3));
      xyz = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (bp["rpy"]) {
      SCS_TRY(v, r.numbers(bp["rpy"], "base_pose.rpy", 3));
      rpy = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    spec.X_WB.translation() = xyz;
    // URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
    spec.X_WB.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                             .toRotationMatrix();
  }
  return spec;
}

RobotRegistry RobotRegistry::scan(const std::string& robots_dir) {
  RobotRegistry reg;
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(robots_dir, ec)) {
    const fs::path yaml = entry.path() / "robot.yaml";
    if (entry.is_directory(ec) && fs::is_regular_file(yaml, ec)) files.push_back(yaml);
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    auto spec = load_robot_spec(f.string());
    if (spec) {
      reg.robots_.push_back(std::move(spec.value()));
    } else {
      reg.errors_.push_back(spec.error());
    }
  }
  return reg;
}

const RobotRegistry& RobotRegistry::builtin() {
  static const RobotRegistry reg = scan(assets_dir() + "/robots");
  return reg;
}

const RobotSpec* RobotRegistry::find(const std::string& id) const {
  for (const RobotSpec& r : robots_) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

std::string assets_dir() {
  if (const char* env = std::getenv("SCSTUDIO_ASSETS_DIR"); env && *env) return env;
  std::error_code ec;
  // Installed layout: <prefix>/bin/scstudio and <prefix>/share/scstudio/assets.
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "scstudio" / "assets";
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return SCS_SOURCE_ASSETS_DIR;
}

}  // namespace scs

namespace scs {
namespace {

std::string link_list(const RobotModel& model) {
  std::string out;
  for (std::size_t i = 0; i < model.links.size() && i < 12; ++i)
    out += (i ? ", " : "") + model.links[i].name;
  if (model.links.size() > 12) out += ", ...";
  return out;
}

// Deepest link that lies on the path to every leaf: where the arm ends and the hand begins.
int common_branch_link(const RobotModel& model) {
  std::vector<int> children(model.links.size(), 0);
  for (const Joint& j : model.joints) ++children[static_cast<std::size_t>(j.parent_link)];
  std::vector<std::vector<int>> leaf_paths;  // links from root to leaf
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    if (children[i] != 0) continue;
    std::vector<int> links{0};
    for (int ji : model.path_to_link(static_cast<int>(i)))
      links.push_back(model.joints[static_cast<std::size_t>(ji)].child_link);
    leaf_paths.push_back(std::move(links));
  }
  int common = 0;
  for (std::size_t depth = 0;; ++depth) {
    int candidate = -1;
    for (const auto& p : leaf_paths) {
      if (depth >= p.size()) return common;
      if (candidate < 0) candidate = p[depth];
      if (p[depth] != candidate) return common;
    }
    if (candidate < 0) return common;
    common = candidate;
  }
}

}  // namespace

Eigen::VectorXd Robot::home_q() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof);
  const auto arm = arm_q_indices();
  for (std::size_t k = 0; k < arm.size() && static_cast<Eigen::Index>(k) < spec.home_arm.size();
       ++k) {
    q[arm[k]] = spec.home_arm[static_cast<Eigen::Index>(k)];
  }
  for (int qi : gripper_q_indices()) q[qi] = spec.gripper.open_position;
  return q;
}

std::vector<int> Robot::arm_q_indices() const {
  std::vector<int> out;
  for (const auto& name : spec.arm_joints)
    out.push_back(model.joints[static_cast<std::size_t>(model.joint_index(name))].q_index);
  return out;
}

std::vector<int> Robot::gripper_q_indices() const {
  std::vector<int> out;
  for (const auto& name : spec.gripper.joints)
    out.push_back(model.joints[static_cast<std::size_t>(model.joint_index(name))].q_index);
  return out;
}

Expected<Robot> load_robot(const RobotSpec& spec, const UrdfLoadOptions& options) {
  auto model = load_urdf_file(spec.urdf_path, options);
  if (!model) return model.error();
  Robot robot{spec, std::move(model.value()), -1, -1};
  const RobotModel& m = robot.model;
  const std::string& file = spec.urdf_path;
  auto need_link = [&](const std::string& name,
                       const std::string& key) -> std::optional<Diagnostic> {
    if (m.link_index(name) >= 0) return std::nullopt;
    return Diagnostic{file, 0, 0,
                      key + " link '" + name + "' not found in robot '" + m.name +
                          "' (links: " + link_list(m) + ")",
                      key};
  };
  if (auto d = need_link(spec.base_link, "base_link")) return *d;
  if (auto d = need_link(spec.flange_link, "flange_link")) return *d;
  if (auto d = need_link(spec.tcp_link, "tcp_link")) return *d;
  robot.flange_link = m.link_index(spec.flange_link);
  robot.tcp_link = m.link_index(spec.tcp_link);
  // The arm joints must be exactly the movable joints between base and flange.
  std::vector<std::string> chain;
  bool below_base = m.link_index(spec.base_link) == 0;
  for (int ji : m.path_to_link(robot.flange_link)) {
    const Joint& j = m.joints[static_cast<std::size_t>(ji)];
    if (below_base && is_movable(j.type)) chain.push_back(j.name);
    if (m.links[static_cast<std::size_t>(j.child_link)].name == spec.base_link) below_base = true;
  }
  if (!below_base) {
    return Diagnostic{file, 0, 0,
                      "no kinematic chain from base_link '" + spec.base_link +
                          "' to flange_link '" + spec.flange_link + "'",
                      "flange_link"};
  }
  if (chain != spec.arm_joints) {
    std::string got;
    for (const auto& c : chain) got += (got.empty() ? "" : ", ") + c;
    return Diagnostic{file, 0, 0,
                      "arm_joints do not match the chain to '" + spec.flange_link +
                          "' in the URDF: [" + got + "]",
                      "arm_joints"};
  }
  for (const auto& g : spec.gripper.joints) {
    const int ji = m.joint_index(g);
    if (ji < 0 || !is_movable(m.joints[static_cast<std::size_t>(ji)].type)) {
      return Diagnostic{file, 0, 0, "gripper joint '" + g + "' is not a movable joint of the robot",
                        "gripper.joints"};
    }
  }
  for (const auto& f : spec.gripper.finger_links) {
    if (auto d = need_link(f, "gripper.finger_links")) return *d;
  }
  return robot;
}

Expected<Robot> load_robot_from_urdf(const std::string& urdf_path, const UrdfLoadOptions& options,
                                     const std::string& ee_link) {
  auto model = load_urdf_file(urdf_path, options);
  if (!model) return model.error();
  const RobotModel& m = model.value();
  int ee = common_branch_link(m);
  if (!ee_link.empty()) {
    ee = m.link_index(ee_link);
    if (ee < 0) {
      return Diagnostic{urdf_path, 0, 0,
                        "end-effector link '" + ee_link + "' not found in robot '" + m.name +
                            "' (links: " + link_list(m) + ")",
                        "--ee"};
    }
  }
  RobotSpec spec;
  spec.id = m.name;
  spec.display_name = m.name;
  spec.urdf_path = urdf_path;
  spec.base_link = m.links[0].name;
  spec.flange_link = spec.tcp_link = m.links[static_cast<std::size_t>(ee)].name;
  std::set<int> arm;
  for (int ji : m.path_to_link(ee)) {
    if (is_movable(m.joints[static_cast<std::size_t>(ji)].type)) {
      spec.arm_joints.push_back(m.joints[static_cast<std::size_t>(ji)].name);
      arm.insert(ji);
    }
  }
  for (int ji : m.movable_joints()) {
    if (arm.count(ji)) continue;
    const Joint& j = m.joints[static_cast<std::size_t>(ji)];
    spec.gripper.joints.push_back(j.name);
    spec.gripper.finger_links.push_back(m.links[static_cast<std::size_t>(j.child_link)].name);
    spec.gripper.open_position = j.upper;
    spec.gripper.closed_position = j.lower;
  }
  // Home: zero where allowed, else the middle of the range.
  spec.home_arm.resize(static_cast<Eigen::Index>(spec.arm_joints.size()));
  for (std::size_t k = 0; k < spec.arm_joints.size(); ++k) {
    const Joint& j = m.joints[static_cast<std::size_t>(m.joint_index(spec.arm_joints[k]))];
    spec.home_arm[static_cast<Eigen::Index>(k)] =
        (j.lower <= 0.0 && 0.0 <= j.upper) ? 0.0 : 0.5 * (j.lower + j.upper);
  }
  Robot robot{spec, std::move(model.value()), ee, ee};
  return robot;
}

Expected<Robot> resolve_robot(const std::string& id_or_path, const UrdfLoadOptions& options,
                              const std::string& ee_link) {
  std::error_code ec;
  if (!fs::exists(id_or_path, ec)) {
    if (const RobotSpec* spec = RobotRegistry::builtin().find(id_or_path))
      return load_robot(*spec, options);
    std::string ids;
    for (const auto& r : RobotRegistry::builtin().robots()) ids += (ids.empty() ? "" : ", ") + r.id;
    return Diagnostic{id_or_path, 0, 0,
                      "neither a URDF file nor a known robot (known: " + ids + ")", "--robot"};
  }
  return load_robot_from_urdf(id_or_path, options, ee_link);
}

}  // namespace scs
