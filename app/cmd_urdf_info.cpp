#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/pose_format.h"
#include "app/robot_options.h"
#include "core/robot/kinematics.h"
#include "core/robot/robot_registry.h"
#include "core/robot/robot_summary.h"

namespace scs::app {
namespace {

constexpr const char* kUsage =
    "usage: scstudio urdf-info FILE|ROBOT_ID [--package-path NAME=DIR]... [--ee LINK] [--strict]\n"
    "                          [--json]\n"
    "\n"
    "Prints a robot description's name, degrees of freedom, joints with limits and their role\n"
    "(arm, hand, mimic, base x/y/yaw, torso, coupled, other), the mobile base, the coupled\n"
    "joints and the arms of a shipped robot, links and the end-effector pose at the zero\n"
    "configuration, then the loader's warnings (a missing\n"
    "mesh file, a moving link without <inertial>: loading continues with a fallback, see\n"
    "docs/architecture.md). Exit code 2 on bad input.\n"
    "  --package-path NAME=DIR  where package://NAME/ points (repeatable; ROS_PACKAGE_PATH\n"
    "                           is searched too)\n"
    "  --ee LINK                end-effector link (default: the robot's flange, or for a bare\n"
    "                           URDF the deepest link common to all branches)\n"
    "  --strict                 a missing mesh file or a moving link without mass is an\n"
    "                           error (exit code 2) instead of a warning\n"
    "  --json                   machine-readable output\n";

nlohmann::json limit_json(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The mobile base, coupled joints, arms and torso of a shipped robot (nothing for a bare URDF).
void print_whole_body(const RobotSpec& spec) {
  if (spec.mobile_base) std::cout << "mobile base: " << mobile_base_text(*spec.mobile_base) << "\n";
  if (!spec.couplings.empty()) {
    std::cout << "couplings:\n";
    for (const JointCoupling& c : spec.couplings) std::cout << "  " << coupling_text(c) << "\n";
  }
  if (!spec.whole_body.torso_joints.empty()) {
    std::cout << "torso joints:";
    for (const auto& t : spec.whole_body.torso_joints) std::cout << " " << t;
    std::cout << "\n";
  }
  if (!spec.other_arms.empty()) {
    std::cout << "arms: " << spec.active_arm_name << " (active, flange " << spec.flange_link << ")";
    for (const ArmSpec& a : spec.other_arms)
      std::cout << ", " << a.name << " (flange " << a.flange_link << ")";
    std::cout << "\n";
  }
}

}  // namespace

std::string pose_text(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  const Eigen::Vector3d rpy = rpy_of(X.linear());
  char buf[160];
  std::snprintf(buf, sizeof buf, "xyz [%.6f, %.6f, %.6f] m  rpy [%.6f, %.6f, %.6f] rad", p.x(),
                p.y(), p.z(), rpy.x(), rpy.y(), rpy.z());
  return buf;
}

int cmd_urdf_info(const std::vector<std::string>& argv) {
  CommandLine cmd({.name = "urdf-info",
                   .usage = kUsage,
                   .values = {"--package-path", "--ee"},
                   .switches = {"--strict"},
                   .json = true,
                   .min_positionals = 1,
                   .max_positionals = 1,
                   .positionals_message = "expected exactly one FILE"});
  if (const auto done = cmd.parse(argv)) return *done;
  const Args& args = cmd.args();
  auto options = urdf_options_from(args, cmd.name());
  if (!options) return kExitBadInput;
  options->strict = args.has("--strict");
  auto robot = resolve_robot(args.positionals()[0], *options, args.value("--ee").value_or(""));
  if (!robot) {
    std::cerr << "error: " << robot.error().str() << "\n";
    return kExitBadInput;
  }
  const RobotModel& m = robot->model;
  int counts[4] = {0, 0, 0, 0};
  for (const Joint& j : m.joints) ++counts[static_cast<int>(j.type)];
  const Kinematics kin(m);
  const Eigen::Isometry3d X_BE = kin.link_pose(Eigen::VectorXd::Zero(m.dof), robot->flange_link);
  const std::string& ee = m.links[static_cast<std::size_t>(robot->flange_link)].name;
  const std::vector<std::string> roles = joint_roles(*robot);
  const RobotSpec& spec = robot->spec;

  if (args.json()) {
    nlohmann::json j;
    j["robot"] = m.name;
    j["file"] = m.source_file;
    j["dof"] = m.dof;
    j["joint_counts"] = {{"revolute", counts[static_cast<int>(JointType::kRevolute)]},
                         {"continuous", counts[static_cast<int>(JointType::kContinuous)]},
                         {"prismatic", counts[static_cast<int>(JointType::kPrismatic)]},
                         {"fixed", counts[static_cast<int>(JointType::kFixed)]}};
    j["joints"] = nlohmann::json::array();
    for (int ji : m.movable_joints()) {
      const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
      j["joints"].push_back({{"name", jt.name},
                             {"type", to_string(jt.type)},
                             {"lower", limit_json(jt.lower)},
                             {"upper", limit_json(jt.upper)},
                             {"velocity", jt.velocity_limit},
                             {"effort", jt.effort_limit},
                             {"role", roles[static_cast<std::size_t>(ji)]}});
    }
    if (spec.mobile_base) {
      const MobileBaseSpec& b = *spec.mobile_base;
      j["mobile_base"] = {
          {"type", b.kind == MobileBaseSpec::Kind::differential ? "differential" : "holonomic"},
          {"joints", b.joints},
          {"max_linear_speed_mps", b.max_linear_speed_mps},
          {"max_angular_speed_radps", b.max_angular_speed_radps},
          {"wheel_radius_m", b.wheel_radius_m},
          {"track_m", b.track_m},
          {"footprint_m", {b.footprint_length_m, b.footprint_width_m}}};
    }
    j["couplings"] = nlohmann::json::array();
    for (const JointCoupling& c : spec.couplings) j["couplings"].push_back(coupling_text(c));
    j["arms"] = nlohmann::json::array();
    j["arms"].push_back({{"name", spec.active_arm_name},
                         {"active", true},
                         {"joints", spec.arm_joints},
                         {"flange", spec.flange_link}});
    for (const ArmSpec& a : spec.other_arms) {
      j["arms"].push_back(
          {{"name", a.name}, {"active", false}, {"joints", a.joints}, {"flange", a.flange_link}});
    }
    j["torso_joints"] = spec.whole_body.torso_joints;
    j["links"] = nlohmann::json::array();
    for (const Link& l : m.links) j["links"].push_back(l.name);
    j["end_effector"] = {{"link", ee}, {"pose_at_zero", pose_json(X_BE)}};
    j["warnings"] = m.warnings;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << "robot: " << m.name << "\n"
            << "file: " << m.source_file << "\n"
            << "dof: " << m.dof << " (" << counts[static_cast<int>(JointType::kRevolute)]
            << " revolute, " << counts[static_cast<int>(JointType::kContinuous)] << " continuous, "
            << counts[static_cast<int>(JointType::kPrismatic)] << " prismatic; "
            << counts[static_cast<int>(JointType::kFixed)] << " fixed joints)\n"
            << "joints:\n";
  for (int ji : m.movable_joints()) {
    const Joint& jt = m.joints[static_cast<std::size_t>(ji)];
    const char* unit = jt.type == JointType::kPrismatic ? "m" : "rad";
    char buf[256];
    if (jt.type == JointType::kContinuous) {
      std::snprintf(buf, sizeof buf, "  %-28s %-10s unlimited  velocity %.4g %s/s  effort %.4g\n",
                    jt.name.c_str(), to_string(jt.type), jt.velocity_limit, unit, jt.effort_limit);
    } else {
      std::snprintf(buf, sizeof buf,
                    "  %-28s %-10s [%.4f, %.4f] %s  velocity %.4g %s/s  effort %.4g\n",
                    jt.name.c_str(), to_string(jt.type), jt.lower, jt.upper, unit,
                    jt.velocity_limit, unit, jt.effort_limit);
    }
    std::string line = buf;
    line.insert(line.size() - 1, "  " + roles[static_cast<std::size_t>(ji)]);
    std::cout << line;
  }
  print_whole_body(spec);
  std::cout << "links (" << m.links.size() << "):";
  for (std::size_t i = 0; i < m.links.size(); ++i) std::cout << (i ? ", " : " ") << m.links[i].name;
  std::cout << "\nend-effector: " << ee << "\n"
            << "end-effector pose at q = 0 (in " << m.links[0].name << "): " << pose_text(X_BE)
            << "\n";
  for (const auto& w : m.warnings) std::cout << "warning: " << w << "\n";
  return kExitOk;
}

}  // namespace scs::app
