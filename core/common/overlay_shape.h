#pragma once
// A translucent 3-D cue the viewport draws over the scene: the active constraints of the
// running SCT state (core/sct/manifold_cues.h), later the automaton's ghost command and
// the adaptive-DoF arrows. Plain data (no Qt, no GL): computed on the sim thread, copied
// into render::FrameState::overlay, drawn blended by the renderer.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace scs {

struct OverlayShape {
  // What `size` means, in the shape's own frame S (all lengths in metres):
  enum class Kind {
    // Apex at S's origin, axis +z. The rim circle has radius size.x (= size.y) and lies at
    // z = size.z; the slant length is hypot(size.x, size.z). The half-angle is atan2(size.x,
    // size.z): a
    // negative size.z opens the cone against +z (half-angles past 90 degrees). No base cap.
    kCone,
    // A flat rectangle in S's xy-plane centred at its origin, normal +z, size.x by size.y.
    kPatch,
    // An ellipsoid centred at S's origin with semi-axes size (a sphere: all equal).
    kSphere,
    // A box centred at S's origin, edge lengths size along S's axes.
    kBox,
    // A closed cylinder about S's z axis centred at its origin: radius size.x (= size.y),
    // length size.z.
    kCylinder,
    // An arrow from S's origin along +z: total length size.z, shaft radius size.x; the head
    // is a cone of radius 2 size.x and length min(size.z / 3, 6 size.x) ending at z = size.z.
    kArrow,
  };
  Kind kind = Kind::kSphere;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // the shape's frame S in W
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Vector4f rgba{1.0f, 1.0f, 1.0f, 0.25f};  // alpha < 1: blended
};

}  // namespace scs
