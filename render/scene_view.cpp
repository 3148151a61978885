#include "render/scene_view.h"

#include "core/robot/kinematics.h"

namespace scs::render {

Eigen::Isometry3d base_pose(const Robot& robot, const Scene* scene) {
  return scene != nullptr && scene->X_WB ? *scene->X_WB : robot.spec.X_WB;
}

FrameState still_frame(const Robot& robot, const Scene* scene, const Eigen::VectorXd& q) {
  FrameState frame;
  const Kinematics kinematics(robot.model, base_pose(robot, scene));
  frame.X_WL = kinematics.forward(q.size() == robot.model.dof ? q : robot.home_q());
  if (robot.tcp_link >= 0 && static_cast<std::size_t>(robot.tcp_link) < frame.X_WL.size()) {
    frame.X_WT = frame.X_WL[static_cast<std::size_t>(robot.tcp_link)];
  }
  if (scene != nullptr) {
    for (const SceneObject& o : scene->objects) frame.X_WO.push_back(o.X_WO);
  }
  return frame;
}

Camera framing_camera(CameraPreset preset, const FrameState& frame, double size_m) {
  const Eigen::Vector3d p_WB =
      frame.X_WL.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(frame.X_WL[0].translation());
  const Eigen::Vector3d p_WT = frame.X_WT.translation();
  // Halfway from base to TCP, a little forward and up: the arm and what it reaches.
  const Eigen::Vector3d focus_W = 0.5 * (p_WB + p_WT) + Eigen::Vector3d(0.05, 0.0, 0.05);
  return Camera::preset(preset, focus_W, size_m);
}

}  // namespace scs::render
