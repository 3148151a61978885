#pragma once
// A robot description independent of urdfdom: a tree of links joined by joints,
// links stored parents-first so one forward pass computes every frame.
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace scs {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

[[nodiscard]] const char* to_string(JointType type);
[[nodiscard]] inline bool is_movable(JointType t) { return t != JointType::kFixed; }

struct Material {
  std::string name;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
  bool has_color = false;
};

struct Geometry {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // full extents
  double radius_m = 0.0;                                 // cylinder, sphere
  double length_m = 0.0;                                 // cylinder, along z
  std::string mesh_uri;                                  // as written in the URDF
  std::string mesh_path;                                 // resolved absolute path
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry in link frame
  Material material;                                       // visuals only
};

struct Inertial {
  double mass_kg = 0.0;
  Eigen::Isometry3d X_LC = Eigen::Isometry3d::Identity();  // COM frame in link frame
  Eigen::Matrix3d I_C = Eigen::Matrix3d::Zero();           // about COM, in frame C
};

struct Link {
  std::string name;
  int parent_joint = -1;  // index into RobotModel::joints; -1 for the root
  std::optional<Inertial> inertial;
  std::vector<Geometry> visuals;
  std::vector<Geometry> collisions;
};

// A joint that follows another (URDF <mimic>, e.g. coupled fingers): its position is
// multiplier * q_master + offset, never a value of its own.
struct Mimic {
  int master_joint = -1;  // index into RobotModel::joints; never itself a mimic joint
  double multiplier = 1.0;
  double offset = 0.0;  // rad or m
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in parent link
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit, in joint frame
  double lower = 0.0;                                      // rad or m; +-inf for continuous
  double upper = 0.0;
  double velocity_limit = 0.0;  // rad/s or m/s; 0 = unspecified
  double effort_limit = 0.0;    // Nm or N
  int q_index = -1;             // index into the configuration vector; -1 if fixed
  // A mimic joint keeps its entry in q (configuration vectors stay the same size), but
  // that entry is derived: kinematics and the simulation use the master's.
  std::optional<Mimic> mimic;
};

struct RobotModel {
  std::string name;
  std::string source_file;
  std::vector<Link> links;            // parents before children; links[0] is the root
  std::vector<Joint> joints;          // joints[links[i].parent_joint].child_link == i
  int dof = 0;                        // number of movable joints = size of q
  std::vector<std::string> warnings;  // non-fatal findings of the loader (urdfdom's included)

  [[nodiscard]] int link_index(const std::string& link_name) const;    // -1 if absent
  [[nodiscard]] int joint_index(const std::string& joint_name) const;  // -1 if absent
  // Movable joints, ordered by q_index.
  [[nodiscard]] std::vector<int> movable_joints() const;
  [[nodiscard]] Eigen::VectorXd lower_limits() const;
  [[nodiscard]] Eigen::VectorXd upper_limits() const;
  // Joint indices on the path root -> link, root side first. Empty if link is the root.
  [[nodiscard]] std::vector<int> path_to_link(int link) const;
  // Position of joint `joint` in configuration q: a mimic joint's from its master, a
  // fixed joint's 0.
  [[nodiscard]] double joint_position(const Joint& joint, const Eigen::VectorXd& q) const {
    if (joint.mimic) {
      const Joint& master = joints[static_cast<std::size_t>(joint.mimic->master_joint)];
      return joint.mimic->multiplier * q[master.q_index] + joint.mimic->offset;
    }
    return joint.q_index >= 0 ? q[joint.q_index] : 0.0;
  }
  // Sets the entries of mimic joints in q from their masters.
  void apply_mimic(Eigen::VectorXd* q) const;
};

}  // namespace scs
