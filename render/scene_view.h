#pragma once
// A still frame of a robot in a scene without running the simulation: what
// `scstudio screenshot`, `scstudio bench render` and the GL tests draw.
#include <Eigen/Core>

#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "render/camera.h"
#include "render/frame_state.h"

namespace scs::render {

// The robot's base placement: the scene's if it gives one, else the robot's own.
[[nodiscard]] Eigen::Isometry3d base_pose(const Robot& robot, const Scene* scene);

// Links posed by forward kinematics at `q` (robot.home_q() if empty), objects at their
// scene poses, the actual TCP at the spec's TCP link; no target, no contacts.
[[nodiscard]] FrameState still_frame(const Robot& robot, const Scene* scene,
                                     const Eigen::VectorXd& q = {});

// A preset view framing the robot's working area: between its base and its TCP.
[[nodiscard]] Camera framing_camera(CameraPreset preset, const FrameState& frame,
                                    double size_m = 1.3);

}  // namespace scs::render
