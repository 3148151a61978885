#pragma once
// The adaptive-DoF arrows the 3-D view draws at the end-effector (adaptive-dof §5: "DoFs are
// represented with a set of simplified 3D arrows"), as overlay shapes in W: the translational
// part of a DoF as a straight arrow, the rotational part as a curved arrow about its axis
// (right-handed: positive c turns the way the arc points), the gripper part as two short
// arrows closing on E's y axis. The controlled DoF and the suggestion get distinct colours.
// Plain data (core/common/overlay_shape.h), into render::FrameState::adof_arrows.
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "core/adaptive_dof/motion.h"
#include "core/common/overlay_shape.h"

namespace scs::adof {

struct DofArrowOptions {
  double length_m = 0.15;  // a pure translation's arrow
  double shaft_radius_m = 0.006;
  double arc_radius_m = 0.08;  // a pure rotation's arc around the TCP
  double arc_sweep_deg = 270.0;
  int arc_segments = 9;
  // A part (translation, rotation, gripper) shorter than this in the unit DoF is not drawn:
  // it would be a stub the eye cannot read.
  double min_part = 0.2;
};

// Bright, opaque-ish: they must read at a glance over the scene.
inline const Eigen::Vector4f kControlledDofRgba(0.15f, 0.95f, 0.30f, 0.85f);  // green
inline const Eigen::Vector4f kSuggestedDofRgba(1.00f, 0.70f, 0.05f, 0.85f);   // amber

// The shapes of one DoF (a unit Motion in E) at the TCP pose X_WE. Parts are scaled by
// their share of the DoF (a diagonal DoF shows a shorter arrow and a smaller arc).
[[nodiscard]] std::vector<OverlayShape> dof_arrow_shapes(const Motion& dof_E,
                                                         const Eigen::Isometry3d& X_WE,
                                                         const Eigen::Vector4f& rgba,
                                                         const DofArrowOptions& options = {});

// The controlled DoF's columns in kControlledDofRgba and, when shown, the suggestion's in
// kSuggestedDofRgba: what FrameState::adof_arrows takes.
[[nodiscard]] std::vector<OverlayShape> dof_arrows(std::span<const Motion> controlled_E,
                                                   std::span<const Motion> suggested_E,
                                                   const Eigen::Isometry3d& X_WE,
                                                   const DofArrowOptions& options = {});

}  // namespace scs::adof
