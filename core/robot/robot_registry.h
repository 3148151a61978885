#pragma once
// Robot-specific facts live in data: assets/robots/<id>/robot.yaml. Adding a robot
// (EDAN, Justin, ...) means adding a folder, not code.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/robot_model.h"
#include "core/robot/urdf_loader.h"
#include "core/robot/whole_body_spec.h"

namespace scs {

struct GripperSpec {
  std::vector<std::string> joints;  // driven together
  double open_position = 0.0;       // per joint, rad or m
  double closed_position = 0.0;
  std::vector<std::string> finger_links;  // links whose contacts count as a grasp
  // The finger servos' bandwidth; 0: the simulation's (SimOptions::gripper_bandwidth_rad_s).
  // The DLR hands' 50 g phalanges need less than the default (docs/whole-body.md).
  double servo_bandwidth_rad_s = 0.0;
};

struct RobotSpec {
  std::string id;            // "panda"
  std::string display_name;  // "Franka Emika Panda"
  std::string urdf_path;     // absolute
  std::string source_file;   // the robot.yaml it was read from (diagnostics); may be empty
  std::string base_link;
  std::string flange_link;  // end of the arm chain (IK target frame)
  std::string tcp_link;     // tool centre point, may equal flange_link
  // The grasp point in the TCP frame: where the finger pads meet, the point a grasp is
  // aimed with (templates, trials, the automaton, adaptive DoF). Identity: the TCP itself
  // (the Panda's TCP is between its pads; the Jaco's tool frame is 2-3 cm past them).
  Eigen::Isometry3d X_TG = Eigen::Isometry3d::Identity();
  std::vector<std::string> arm_joints;  // base -> flange, movable only
  GripperSpec gripper;
  Eigen::VectorXd home_arm;  // posture for arm_joints, also the IK null-space goal
  // Speed limits for arm_joints (rad/s, m/s for prismatic joints) below the URDF's
  // velocity limits: the joint command never moves faster than the smaller of the two.
  // Empty: the URDF limits alone.
  Eigen::VectorXd max_joint_speed;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // base placement in world
  // Whole-body facts (issue 19); absent/empty for a fixed-base single arm.
  std::optional<MobileBaseSpec> mobile_base;
  std::vector<JointCoupling> couplings;
  std::vector<ArmSpec> other_arms;  // arms the robot can switch to; the fields above: active
  std::string active_arm_name;      // "right" on Justin; empty for a single-arm robot
  WholeBodySpec whole_body;
};

// Parses one robot.yaml. Errors name file:line and key.
[[nodiscard]] Expected<RobotSpec> load_robot_spec(const std::string& yaml_path);

// A spec together with its loaded model, cross-checked.
struct Robot {
  RobotSpec spec;
  RobotModel model;
  int flange_link = -1;
  int tcp_link = -1;
  [[nodiscard]] Eigen::VectorXd home_q() const;  // full q: arm at home, gripper open
  [[nodiscard]] std::vector<int> arm_q_indices() const;
  [[nodiscard]] std::vector<int> gripper_q_indices() const;
};

// Loads the spec's URDF and checks that its links and joints exist and that the
// arm joints form the chain base -> flange.
[[nodiscard]] Expected<Robot> load_robot(const RobotSpec& spec,
                                         const UrdfLoadOptions& options = {});
// A URDF without robot.yaml: the flange is `ee_link`, or if empty the deepest link
// common to all branches (e.g. panda_hand); the arm is the movable joints up to it
// and any other movable joints form the gripper (mimic joints follow their masters; their
// links still count as fingers).
[[nodiscard]] Expected<Robot> load_robot_from_urdf(const std::string& urdf_path,
                                                   const UrdfLoadOptions& options = {},
                                                   const std::string& ee_link = "");
// `id_or_path` is a registry id ("panda") or a URDF file path.
[[nodiscard]] Expected<Robot> resolve_robot(const std::string& id_or_path,
                                            const UrdfLoadOptions& options = {},
                                            const std::string& ee_link = "");

class RobotRegistry {
 public:
  // Scans <dir>/*/robot.yaml. Invalid entries are reported in errors(), others kept.
  static RobotRegistry scan(const std::string& robots_dir);
  // The registry of the shipped robots (SCSTUDIO_ASSETS_DIR env or the build-time path).
  static const RobotRegistry& builtin();

  [[nodiscard]] const RobotSpec* find(const std::string& id) const;
  [[nodiscard]] const std::vector<RobotSpec>& robots() const { return robots_; }
  [[nodiscard]] const std::vector<Diagnostic>& errors() const { return errors_; }

 private:
  std::vector<RobotSpec> robots_;
  std::vector<Diagnostic> errors_;
};

// Directory of shipped assets: $SCSTUDIO_ASSETS_DIR, else the source tree's assets/.
[[nodiscard]] std::string assets_dir();

}  // namespace scs
