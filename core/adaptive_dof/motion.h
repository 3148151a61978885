#pragma once
// The motion space of adaptive-dof-heuristic-behaviors §3.1 / §4.1: U in R^7, velocities
// in the end-effector frame E, in the paper's order x, y, z, yaw (about x), pitch (about
// y), roll (about z), gripper. Translations in m/s per unit, rotations in rad/s per unit,
// the gripper in "opening per second" (+ closes, the paper's <Grasp>).
#include <Eigen/Core>

namespace scs::adof {

using Motion = Eigen::Matrix<double, 7, 1>;
using MotionCov = Eigen::Matrix<double, 7, 7>;

enum MotionAxis : int {
  kX = 0,
  kY = 1,
  kZ = 2,
  kYaw = 3,    // about E's x
  kPitch = 4,  // about E's y
  kRoll = 5,   // about E's z
  kGripper = 6,
};
inline constexpr int kMotionDim = 7;

// The translational, rotational and gripper parts of a motion.
[[nodiscard]] inline Eigen::Vector3d translation_of(const Motion& u) { return u.head<3>(); }
[[nodiscard]] inline Eigen::Vector3d rotation_of(const Motion& u) { return u.segment<3>(3); }
[[nodiscard]] inline Motion make_motion(const Eigen::Vector3d& v_E, const Eigen::Vector3d& w_E,
                                        double gripper = 0.0) {
  Motion u;
  u << v_E, w_E, gripper;
  return u;
}

}  // namespace scs::adof
