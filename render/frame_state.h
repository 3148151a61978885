#pragma once
// What one rendered frame shows: a snapshot the simulation thread hands over. Plain
// data (no Qt, no GL), so the sim never waits for a frame and tests can build one.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/common/overlay_shape.h"

namespace scs::render {

struct FrameState {
  std::vector<Eigen::Isometry3d> X_WL;  // per model link (RobotModel::links order)
  std::vector<Eigen::Isometry3d> X_WO;  // per scene object (Scene::objects order)
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // actual TCP (camera follow)
  std::optional<Eigen::Isometry3d> X_WT_target;            // commanded TCP (ghost)
  std::vector<Eigen::Vector3d> contact_points_W;
  // Translucent cues in W: the running template's manifold (VisualAids::manifold_cues).
  std::vector<OverlayShape> overlay;
  // The SCIA automaton's command arrows at the TCP (VisualAids::automaton_ghost).
  std::vector<OverlayShape> automaton_arrows;
  // Adaptive DoF control's arrows at the TCP: the controlled DoF and, when shown, the
  // suggestion, in distinct colours (core/adaptive_dof/dof_arrows.h, VisualAids::dof_arrows).
  std::vector<OverlayShape> dof_arrows;
  double sim_time_s = 0.0;
};

// Toggles of the View menu.
struct VisualAids {
  bool link_frames = false;
  bool target_ghost = true;
  bool collision_geometry = false;
  bool contact_points = false;
  bool workspace_bounds = false;
  bool manifold_cues = true;    // FrameState::overlay
  bool automaton_ghost = true;  // FrameState::automaton_arrows
  bool dof_arrows = true;       // FrameState::dof_arrows
};

}  // namespace scs::render
