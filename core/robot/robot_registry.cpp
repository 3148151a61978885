#include "core/robot/robot_registry.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/common/yaml_reader.h"
#include "core/robot/joint_coupling.h"
#include "core/robot/whole_body_yaml.h"

namespace scs {
namespace fs = std::filesystem;
namespace {

class SpecParser : private YamlReader {
 public:
  explicit SpecParser(const std::string& file) : YamlReader(file) {}

  RobotSpec parse(const YAML::Node& root) const {
    if (!root.IsMap()) fail(root, "expected a map at the top level", "");
    check_keys(root, "",
               {"id", "display_name", "urdf", "base_link", "flange_link", "tcp_link", "grasp_point",
                "arm_joints", "home", "max_joint_speed_rad_s", "gripper", "base_pose",
                "mobile_base", "couplings", "arms", "active_arm", "whole_body"});
    RobotSpec spec;
    spec.source_file = file();
    spec.id = string(require(root, "id", ""), "id");
    spec.display_name =
        root["display_name"] ? string(root["display_name"], "display_name") : spec.id;
    const std::string urdf = string(require(root, "urdf", ""), "urdf");
    spec.urdf_path = fs::weakly_canonical(fs::path(file()).parent_path() / urdf).string();
    spec.base_link = string(require(root, "base_link", ""), "base_link");
    spec.flange_link = string(require(root, "flange_link", ""), "flange_link");
    spec.tcp_link = root["tcp_link"] ? string(root["tcp_link"], "tcp_link") : spec.flange_link;
    if (const YAML::Node gp = root["grasp_point"]) spec.X_TG = pose(gp, "grasp_point");
    spec.arm_joints = strings(require(root, "arm_joints", ""), "arm_joints");
    const int n_arm = static_cast<int>(spec.arm_joints.size());
    spec.home_arm =
        root["home"] ? vector(root["home"], "home", n_arm) : Eigen::VectorXd::Zero(n_arm);
    if (const YAML::Node v = root["max_joint_speed_rad_s"]) {
      // One number for every arm joint, or one per arm joint.
      spec.max_joint_speed =
          v.IsSequence() ? vector(v, "max_joint_speed_rad_s", n_arm)
                         : Eigen::VectorXd::Constant(n_arm, number(v, "max_joint_speed_rad_s"));
      for (Eigen::Index k = 0; k < spec.max_joint_speed.size(); ++k) {
        if (!(spec.max_joint_speed[k] > 0.0)) {
          fail(v.IsSequence() ? v[static_cast<std::size_t>(k)] : v, "must be a positive speed",
               "max_joint_speed_rad_s");
        }
      }
    }
    if (const YAML::Node g = root["gripper"]) {
      expect_map(g, "gripper");
      check_keys(g, "gripper",
                 {"joints", "open", "closed", "finger_links", "servo_bandwidth_rad_s"});
      spec.gripper.joints = strings(require(g, "joints", "gripper"), "gripper.joints");
      spec.gripper.open_position = number(require(g, "open", "gripper"), "gripper.open");
      spec.gripper.closed_position = number(require(g, "closed", "gripper"), "gripper.closed");
      spec.gripper.finger_links =
          strings(require(g, "finger_links", "gripper"), "gripper.finger_links");
      if (const YAML::Node w = g["servo_bandwidth_rad_s"]) {
        spec.gripper.servo_bandwidth_rad_s = number(w, "gripper.servo_bandwidth_rad_s");
        if (!(spec.gripper.servo_bandwidth_rad_s > 0.0)) {
          fail(w, "must be a positive bandwidth", "gripper.servo_bandwidth_rad_s");
        }
      }
    }
    if (const YAML::Node bp = root["base_pose"]) spec.X_WB = pose(bp, "base_pose");
    parse_whole_body_keys(*this, root, spec);
    return spec;
  }
};

}  // namespace

Expected<RobotSpec> load_robot_spec(const std::string& yaml_path) {
  auto root = load_yaml_file(yaml_path);
  if (!root) return root.error();
  return parse_yaml(yaml_path, [&] { return SpecParser(yaml_path).parse(root.value()); });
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
  // A name the model lacks is skipped: ControlLoop::create calls this on specs it has not
  // had load_robot() check.
  const auto set = [&](const std::string& name, double value) {
    const int j = model.joint_index(name);
    if (j < 0) return;
    const int qi = model.joints[static_cast<std::size_t>(j)].q_index;
    if (qi >= 0) q[qi] = value;
  };
  for (std::size_t k = 0; k < spec.arm_joints.size(); ++k) {
    if (static_cast<Eigen::Index>(k) < spec.home_arm.size())
      set(spec.arm_joints[k], spec.home_arm[static_cast<Eigen::Index>(k)]);
  }
  for (const auto& g : spec.gripper.joints) set(g, spec.gripper.open_position);
  // The other arms at their home with their hands open; coupled joints from their terms.
  for (const ArmSpec& a : spec.other_arms) {
    for (std::size_t k = 0; k < a.joints.size(); ++k) {
      if (static_cast<Eigen::Index>(k) < a.home.size())
        set(a.joints[k], a.home[static_cast<Eigen::Index>(k)]);
    }
    for (const auto& g : a.gripper_joints) set(g, spec.gripper.open_position);
  }
  apply_couplings(spec, model, q);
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
  if (auto d = check_whole_body(robot)) return *d;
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
    spec.gripper.finger_links.push_back(m.links[static_cast<std::size_t>(j.child_link)].name);
    if (j.mimic) continue;  // follows its master (the simulation drives it so)
    spec.gripper.joints.push_back(j.name);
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
