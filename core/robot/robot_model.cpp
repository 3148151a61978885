#include "core/robot/robot_model.h"

#include <limits>

namespace scs {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

int RobotModel::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::joint_index(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> RobotModel::movable_joints() const {
  std::vector<int> out(static_cast<std::size_t>(dof), -1);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].q_index >= 0)
      out[static_cast<std::size_t>(joints[i].q_index)] = static_cast<int>(i);
  }
  return out;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd lo(dof);
  for (const Joint& j : joints) {
    if (j.q_index >= 0) lo[j.q_index] = j.lower;
  }
  return lo;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd hi(dof);
  for (const Joint& j : joints) {
    if (j.q_index >= 0) hi[j.q_index] = j.upper;
  }
  return hi;
}

void RobotModel::apply_mimic(Eigen::VectorXd* q) const {
  for (const Joint& j : joints) {
    if (j.mimic && j.q_index >= 0) (*q)[j.q_index] = joint_position(j, *q);
  }
}

std::vector<int> RobotModel::path_to_link(int link) const {
  std::vector<int> path;
  if (link < 0 || link >= static_cast<int>(links.size())) return path;
  for (int l = link; links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int j = links[static_cast<std::size_t>(l)].parent_joint;
    path.push_back(j);
    l = joints[static_cast<std::size_t>(j)].parent_link;
  }
  return {path.rbegin(), path.rend()};
}

}  // namespace scs
