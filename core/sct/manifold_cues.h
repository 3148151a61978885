#pragma once
// The manifold M(s) made visible (sct-integrated-autonomy §III, eq. 2): one translucent
// shape per active constraint of an SCT state, placed in the world, so a template author
// or user sees what the hand is kept on while the template runs.
//
//   max_tilt          a cone of the allowed directions of the controlled axis: apex at
//                     the controlled frame's origin, axis along `reference`, half-angle
//                     max_deg (past 90 degrees it opens the other way: OverlayShape::kCone)
//   cone              the cone the origin stays in: apex at `frame`, its axis, half-angle
//   plane             a square patch of the boundary plane, under the controlled point
//   distance          sphere shells at max (and min, if > 0) around `frame`
//   box, cylinder     the shape itself, in `frame`
//   orientation_lock  nothing: on M(s) the locked orientation is the hand's own, which
//                     the target ghost's axes already show
//
// Frames are placed by the engine (SctEngine::frame_pose, controlled_pose), in the world
// of its last step(): the same placement its projections used this tick.
#include <vector>

#include "core/common/overlay_shape.h"
#include "core/sct/sct_engine.h"

namespace scs::sct {

struct CueOptions {
  double tilt_cone_length_m = 0.12;  // slant length of a max_tilt cone
  double cone_length_m = 0.15;       // of a position cone
  double patch_size_m = 0.3;         // edge of a plane's patch
  // Distance bounds beyond this are no cue (an unbounded max is 1e9 m).
  double max_sphere_radius_m = 5.0;
};

// Orientation limits (max_tilt) and position limits (everything else) in two colours.
inline const Eigen::Vector4f kTiltCueRgba(1.00f, 0.80f, 0.10f, 0.30f);
inline const Eigen::Vector4f kRegionCueRgba(0.65f, 0.35f, 0.95f, 0.22f);

// The cues of state `s` at TCP pose H (the engine's H_t: where the constraints hold).
[[nodiscard]] std::vector<OverlayShape> manifold_cues(const SctEngine& engine, int s,
                                                      const Eigen::Isometry3d& H,
                                                      const CueOptions& options = {});

}  // namespace scs::sct
